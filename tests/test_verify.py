"""``racingline verify`` and ``racingline.verify`` (issue 15): a real plan passes with exit 0 and a summary;
the same plan with one joint spiked fails with exit 1 and the violation; unreadable input is exit 2 with one
line. The tamper kinds one by one are tested in the core (crates/racingline/tests/verify.rs)."""

from __future__ import annotations

import json

import pytest
import yaml

import racingline
import racingline.job
from racingline.cli import main
from test_plan import COVER, small_job


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    d = tmp_path_factory.mktemp("verify")
    job = d / "cover-three.yaml"
    doc = small_job()
    job.write_text(yaml.safe_dump(doc))
    p = racingline.plan(racingline.job.load_job(doc, base_dir=COVER.parent))
    path = d / "plan.json"
    path.write_text(json.dumps(p.data))
    return path, job, p


def test_a_real_plan_passes(files, capsys):
    """The planner runs the same verifier and refuses a plan that fails it (no exception since the Smoothed
    RBA's guard keeps the disk's plane and the whole window, docs/verify.md): the written plan passes."""
    path, job, p = files
    assert not [n for n in p.notes if "independent check" in n], p.notes
    code = main(["verify", str(path), "--job", str(job)])
    out = capsys.readouterr().out
    r = racingline.verify(p, job)
    assert code == 0, out
    assert out.startswith(f"racingline verify: {path}: OK: 3 tasks,") and "costs agree" in out
    assert r.ok and r.violation is None


def test_a_spiked_joint_fails_with_the_violation(files, capsys, tmp_path):
    path, job, p = files
    d = json.loads(path.read_text())
    seg = d["segments"][0]
    k = (seg["start"] + seg["end"]) // 2
    d["trajectory"]["q"][k][2] += 0.05
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(d))
    assert main(["verify", str(bad), "--job", str(job)]) == 1
    out = capsys.readouterr().out
    assert "FAILED" in out and f"sample {k}" in out and "joint 3" in out, out
    v = racingline.verify(d, job).violation
    assert v["kind"] in ("velocity", "acceleration") and v["joint"] == 3 and v["sample"] == k
    assert abs(v["value"]) > v["bound"]


def test_unreadable_input_is_one_line_and_exit_2(files, capsys, tmp_path):
    path, job, _ = files
    broken = tmp_path / "broken.json"
    broken.write_text('{"format": "racingline-plan",\n "version": 1,\n "status": 3}')
    assert main(["verify", str(broken), "--job", str(job)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"racingline: error: {broken}:3: status = : invalid type") and err.count("\n") == 1, err
    # The plan names no job file (a mapping job): the user must pass one.
    assert main(["verify", str(path)]) == 2
    assert "names no job file" in capsys.readouterr().err
