"""Instruction counts per plan, racingline against OMPL, on bench_planner.py's shelf pairs (a
speed-independent stand-in for the median-time comparison, for loaded machines). Run under callgrind:

    valgrind --tool=callgrind --collect-atstart=no \
        --toggle-collect='racingline::collision::planner::plan' --dump-after='racingline::collision::planner::plan' \
        --toggle-collect='*SimpleSetup::solve*' --toggle-collect='*SimpleSetup::simplifySolution*' \
        --dump-after='*SimpleSetup::simplifySolution*' --callgrind-out-file=OUT/cg.out \
        python benchmarks/collision/count_planner.py --pairs 100
    python benchmarks/collision/count_planner.py --summarize OUT

Counted: racingline's `plan` (the Rust core, without the Python dict it returns); OMPL's `solve` plus
`simplifySolution`, with the Python validity checker they call (racingline's `check` behind it) — what
bench_planner.py times for each, less the path's conversion to arrays. OMPL's sampler is not seeded, so
its counts vary from run to run. The time limit is raised to 100 s (valgrind runs ~50x slower), so that no
plan is cut by the clock.
"""
import argparse
import glob
import statistics
from pathlib import Path

import numpy as np

HERE = Path(__file__).parent


def summarize(out):
    runs = {"racingline": [], "ompl": []}
    for f in sorted(glob.glob(f"{out}/cg.out.*"), key=lambda f: int(f.rsplit(".", 1)[1])):
        trigger, total = "", 0
        for line in open(f):
            if line.startswith("desc: Trigger:"):
                trigger = line
            elif line.startswith(("totals:", "summary:")):
                total = int(line.split()[1])
        if "planner::plan" in trigger:
            runs["racingline"].append(total)
        elif "simplifySolution" in trigger:
            runs["ompl"].append(total)
    for k, v in runs.items():
        if v:
            print(f"{k}: {len(v)} plans, median {statistics.median(v) / 1e6:.2f} M instructions, "
                  f"mean {statistics.mean(v) / 1e6:.2f} M, max {max(v) / 1e6:.1f} M")
    r, o = runs["racingline"], runs["ompl"]
    if r and o:
        print(f"median ratio racingline/OMPL: {statistics.median(r) / statistics.median(o):.2f}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--pairs", type=int, default=100)
    ap.add_argument("--no-ompl", action="store_true")
    ap.add_argument("--summarize", metavar="OUT", help="print the counts of the dumps in OUT")
    a = ap.parse_args()
    if a.summarize:
        summarize(a.summarize)
        return
    import bench_planner as bp
    from cell import limits, load

    model, robot = load(HERE / "kr30_shelf.json")
    lo, hi = limits(robot)
    ps = bp.pairs(model, lo, hi, a.pairs, np.random.default_rng(3))
    found = sum(model.plan(q0, q1, seed=i + 1, time_limit=100.0)["found"] for i, (q0, q1) in enumerate(ps))
    print(f"racingline: {found}/{len(ps)} found")
    if not a.no_ompl:
        found = sum(bp.ompl_plan(model, lo, hi, q0, q1, 100.0, [0])[0] is not None for q0, q1 in ps)
        print(f"OMPL: {found}/{len(ps)} found")


if __name__ == "__main__":
    main()
