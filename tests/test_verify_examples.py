"""Every plan the example jobs produce passes ``racingline verify`` with the verifier's default allowances
(issue 15; docs/verify.md, *Findings*: the Smoothed RBA's guard keeps the disk's plane and all three window
angles between its via points, and the planner refuses a plan its verifier fails — no plan is written with a
violation in its notes). Each job of examples/jobs/ at small budgets (2 Smoothed RBA iterations per task, 3
sequence iterations, so that the result does not depend on the machine's speed), planned, written and
re-checked by the CLI from its file; and the same plan with the knife turned 10° about the tool axis on one
effective sample still fails, as an orientation violation at that sample.

One example is refused, not written: the dashboard casing's instrument cluster (a 40-vertex polyline from a
point file, about 9° of turn at each vertex 21 mm apart, at 50 mm/s) has no start path inside the window at
any via count — the spline through 24 to 192 vias overshoots ``c``, through more it turns A6 faster than it
may accelerate — and the repair from its entries' start paths fails (docs/verify.md, *Findings*). The test
holds the planner to refusing it with the task named (it fails, to be updated, once that plan is made)."""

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
# Jobs the planner refuses today, with the task its message names (module docstring).
REFUSED = {"dashboard-casing": "task instrument-cluster"}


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
    if name in REFUSED:
        e = planned[name]
        assert isinstance(e, racingline.RacinglineError), "the plan is made now: update REFUSED"
        assert REFUSED[name] in str(e) and "\n" not in str(e), str(e)
        return
    p, plan, job = planned[name]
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
