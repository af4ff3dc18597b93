"""The plastic-cover demo job with and without solids (issue 13 target: "with the board as a body and the
floor, stays within +10 % of today's run time and finds the same entries").

Plans ``examples/jobs/plastic-cover.yaml`` as shipped (no solids) and with ``workpiece.body`` (the 0.90 x
0.50 x 0.02 m board under its surface) and ``floor: 0``, ``--runs`` times each, alternating, and prints the
median wall time of each, their ratio, the minimal clearance and whether the two plans have the same task
order and entries (same task, parameter k and entry configuration to 1e-9 rad).

``--fixed-work`` replaces the job's time budget by a fixed Smoothed RBA iteration cap (``plan.smooth.
iterations``, no ``time_limit``), so that the time measures the work of the collision checks rather than
the anytime budget (with the budget, both runs last about the job's 20 s by construction).

``--per-task`` adds Component3 with collision checking on, per task (in the with-solids plan's order):
the Smoothed RBA's final max jerk (Equation 7.1, ``tasks[i].effective.final_max_jerk``) and its status in
each plan, whether the effective motion is the same (the same samples to 1e-9 rad), and its minimal
clearance in processing mode — the with-solids plan's ``segments[j].clearance.min`` and pair, and the
no-solids plan's effective samples measured with the with-solids plan's collision model
(``CollisionModel.clearance_batch``). The jerks and clearances are deterministic at fixed work.

Run on an idle machine::

    python benchmarks/collision-plan/demo_solids.py --runs 5
    python benchmarks/collision-plan/demo_solids.py --runs 5 --fixed-work 30
    python benchmarks/collision-plan/demo_solids.py --runs 1 --fixed-work 2 --per-task
"""

from __future__ import annotations

import argparse
import copy
import statistics
import time
from pathlib import Path

import numpy as np
import yaml

import racingline
import racingline.job

REPO = Path(__file__).resolve().parents[2]
COVER = REPO / "examples" / "jobs" / "plastic-cover.yaml"


def jobs(fixed_work: int | None) -> dict:
    plain = yaml.safe_load(COVER.read_text())
    if fixed_work is not None:
        plain["plan"].pop("time_limit", None)
        plain["plan"]["smooth"]["iterations"] = fixed_work
    solids = copy.deepcopy(plain)
    solids["name"] = "plastic-cover-solids"
    solids["workpiece"]["body"] = {"box": {"size": [0.9, 0.5, 0.02]}, "pose": {"xyz": [0, 0, -0.01]}}
    solids["floor"] = 0.0
    return {"without solids": plain, "with solids": solids}


def entries(p: racingline.Plan) -> list:
    return [(t["name"], round(t["k"], 12), np.round(t["q_entry"], 9).tolist()) for t in p.tasks]


def effective(p: racingline.Plan, name: str) -> dict:
    """The effective segment of the task ``name`` in ``p``."""
    return next(g for g in p.segments if g["kind"] == "effective" and p.tasks[g["task"]]["name"] == name)


def per_task(plans: dict) -> None:
    a, b = plans["without solids"], plans["with solids"]
    model = b.collision
    print(f"{'task':17s} {'max jerk, rad/s^3: without':>27s} {'(status)':16s} {'with':>9s} {'(status)':16s} "
          f"{'same':>4s}  min clearance, processing mode: with solids (pair) / without")
    for tb in b.tasks:
        name = tb["name"]
        ta = next(t for t in a.tasks if t["name"] == name)
        ga, gb = effective(a, name), effective(b, name)
        qa, qb = (p.q[g["start"]:g["end"] + 1] for p, g in ((a, ga), (b, gb)))
        same = qa.shape == qb.shape and float(np.abs(qa - qb).max()) <= 1e-9
        ea, eb = ta["effective"], tb["effective"]
        c = gb["clearance"]
        without = float(np.min(model.clearance_batch(qa, mode="processing")))
        print(f"{name:17s} {ea['final_max_jerk']:27.2f} {ea['status']:16s} {eb['final_max_jerk']:9.2f} "
              f"{eb['status']:16s} {'yes' if same else 'no':>4s}  {1000 * c['min']:.1f} mm "
              f"({c['pair'][0]} / {c['pair'][1]}) / {1000 * without:.1f} mm")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--fixed-work", type=int, default=None, metavar="ITERATIONS")
    ap.add_argument("--per-task", action="store_true", help="Component3 per task (module docs)")
    args = ap.parse_args()
    times: dict = {k: [] for k in jobs(args.fixed_work)}
    plans: dict = {}
    for _ in range(args.runs):
        for name, d in jobs(args.fixed_work).items():
            job = racingline.job.load_job(d, base_dir=COVER.parent)
            t0 = time.perf_counter()
            plans[name] = racingline.plan(job)
            times[name].append(time.perf_counter() - t0)
    for name, ts in times.items():
        p = plans[name]
        c = p.min_clearance
        clear = "not checked" if c is None else f"{1000 * c['min']:.1f} mm ({c['pair'][0]} / {c['pair'][1]})"
        print(f"{name:15s} median {statistics.median(ts):7.2f} s over {len(ts)} runs; cycle {p.cycle_time:.2f} s; "
              f"min clearance {clear}")
    a, b = (statistics.median(times[k]) for k in ("without solids", "with solids"))
    print(f"ratio with/without: {b / a:.3f} (target <= 1.10)")
    same = entries(plans["without solids"]) == entries(plans["with solids"])
    print(f"same order and entries: {same}")
    if args.per_task:
        per_task(plans)


if __name__ == "__main__":
    main()
