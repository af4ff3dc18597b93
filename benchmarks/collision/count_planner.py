"""Instruction counts per plan of racingline's planner on bench_planner.py's shelf pairs (the same
draw, seeds 1..N): a speed-independent figure for the median plan, for loaded machines. Run under callgrind:

    cd benchmarks/collision
    valgrind --tool=callgrind --collect-atstart=no \
        --toggle-collect='racingline::collision::planner::plan' --dump-after='racingline::collision::planner::plan' \
        --callgrind-out-file=OUT/cg.out python count_planner.py --pairs 100
    python count_planner.py --summarize OUT

Counted: racingline's `plan` (the Rust core, without the Python dict it returns). The time limit is raised
to 100 s (valgrind runs ~50x slower), so that no plan is cut by the clock. OMPL (`--ompl`, toggling
`*SimpleSetup::solve*` and `*SimpleSetup::simplifySolution*`, dumping after the latter) is counted too, but
that count is NOT usable: it came out at a median 2.3 M instructions per plan, less than its 812 validity
checks through Python would cost, so the checker's calls are not collected; compare OMPL by time only.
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
    if runs["ompl"]:
        print("  (the OMPL count misses its Python validity checker's calls: not comparable, see the docstring)")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--pairs", type=int, default=100)
    ap.add_argument("--ompl", action="store_true", help="also run OMPL (its count is not usable, see above)")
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
    if a.ompl:
        found = sum(bp.ompl_plan(model, lo, hi, q0, q1, 100.0, [0])[0] is not None for q0, q1 in ps)
        print(f"OMPL: {found}/{len(ps)} found")


if __name__ == "__main__":
    main()
