"""Every plan the example jobs produce passes ``racingline verify`` with the verifier's default allowances
(issue 15; docs/verify.md, *Findings*: the Smoothed RBA's guard keeps the disk's plane and all three window
angles between its via points, and the planner refuses a plan its verifier fails — no plan is written with a
violation in its notes). Each job of examples/jobs/ at small budgets (2 Smoothed RBA iterations per task, 3
sequence iterations, so that the result does not depend on the machine's speed), planned, written and
re-checked by the CLI from its file: the test fails if the planner refuses any of them or the verifier fails
one. And the same plan with the knife turned 10° about the tool axis on one effective sample still fails, as
an orientation violation at that sample (the check can fail).

The sharp-cornered contours (the plastic cover's rectangle, the dashboard's instrument cluster, cutouts and
vents) plan from the led start path (``smoothed::lead``: the knife's heading follows the tangent smoothed
along the path), where the tangent-following start path leaves the window or A6's acceleration bound at
every via count."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import yaml

import racingline
from racingline.cli import main
from racingline.job import load_job

EXAMPLES = Path(__file__).resolve().parents[1] / "examples" / "jobs"
JOBS = sorted(EXAMPLES.glob("*.yaml"))


def small(path: Path):
    doc = yaml.safe_load(path.read_text())
    plan = doc.setdefault("plan", {})
    plan.setdefault("smooth", {})["iterations"] = 2
    plan.setdefault("sequence", {})["iterations"] = 3
    plan["time_limit"] = 120
    return load_job(doc, base_dir=path.parent)


@pytest.fixture(scope="module")
def planned(tmp_path_factory):
    out = {}
    for path in JOBS:
        d = tmp_path_factory.mktemp(path.stem)
        j = small(path)
        try:
            p = racingline.plan(j)
        except racingline.RacinglineError as e:
            out[path.stem] = e
            continue
        plan = d / "plan.json"
        plan.write_text(json.dumps(p.data))
        job = d / "job.yaml"
        doc = yaml.safe_load(path.read_text())
        job.write_text(yaml.safe_dump(doc))
        out[path.stem] = (p, plan, path)
    return out


@pytest.mark.parametrize("name", [p.stem for p in JOBS])
def test_the_example_plan_passes_the_verifier(planned, name, capsys):
    got = planned[name]
    assert not isinstance(got, Exception), f"{name}: the planner refused the example job: {got}"
    p, plan, job = got
    assert not [n for n in p.notes if "independent check" in n], p.notes
    code = main(["verify", str(plan), "--job", str(job)])
    out = capsys.readouterr().out
    assert code == 0, out
    assert "OK:" in out and "costs agree" in out


def test_a_knife_turned_out_of_its_window_still_fails(planned, tmp_path, capsys):
    p, _, job = planned["clamped-plate"]
    data = json.loads(json.dumps(p.data))
    seg = next(s for s in data["segments"] if s["kind"] == "effective")
    k = (seg["start"] + seg["end"]) // 2
    q = np.asarray(data["trajectory"]["q"])
    q[k, 5] += np.radians(10.0)  # A6 turns the knife about its own axis: angle c
    data["trajectory"]["q"] = q.tolist()
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(data))
    r = racingline.verify(bad, job)
    assert not r.ok and r.violation["kind"] == "orientation", r.violation
    assert r.violation["sample"] == k, r.violation
    assert main(["verify", str(bad), "--job", str(job)]) == 1
    assert "window angle c" in capsys.readouterr().out
