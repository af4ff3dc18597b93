"""Plans of the example jobs through the independent verifier (issue 15): every plan the examples produce,
and the plastic cover's four strategy × metric cells of the plan table (``c1-c2`` and ``c1+c2``, minimising
time and C-space distance), each planned and then re-checked by ``racingline.verify`` from its file.

    python benchmarks/verify/plans.py [--cells] [--jobs] [--time-limit S]

Prints one row per plan: the verdict and the costs (supporting cycle and closed tour in the metric, with
their ``c1`` baselines) — costs, not timings, so they may be compared between builds and machines.
"""

from __future__ import annotations

import argparse
import json
import tempfile
from pathlib import Path

import racingline
from racingline.job import load_job

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "jobs"
CELLS = [(s, m) for s in ("c1-c2", "c1+c2") for m in ("time", "cspace")]


def row(label: str, job: str, time_limit: "float | None", **kw: str) -> None:
    j = load_job(job)
    try:
        p = racingline.plan(j, time_limit=time_limit, **kw)
    except racingline.RacinglineError as e:  # the planner's own run of the verifier refused it
        print(f"| {label} | refused: {e} |")
        return
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "plan.json"
        path.write_text(json.dumps(p.data))
        r = racingline.verify(path, j)
    c = p.cost
    print(f"| {label} | {c['metric']} | {c['supporting']['plan']:.4f} | {c['supporting']['c1']:.4f} | "
          f"{c['tour']['plan']:.4f} | {c['tour']['c1']:.4f} | {'OK' if r.ok else 'FAILED'} | {r.summary} |")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cells", action="store_true", help="only the four plastic-cover cells")
    ap.add_argument("--jobs", action="store_true", help="only the example jobs with their own settings")
    ap.add_argument("--time-limit", type=float, default=None, help="override plan.time_limit, s")
    args = ap.parse_args()
    both = not (args.cells or args.jobs)
    print("| plan | metric | supporting | c1 | tour | c1 tour | verify | summary |\n|---|---|---|---|---|---|---|---|")
    if args.jobs or both:
        for f in sorted(EXAMPLES.glob("*.yaml")):
            row(f.stem, str(f), args.time_limit)
    if args.cells or both:
        for s, m in CELLS:
            row(f"plastic-cover {s}", str(EXAMPLES / "plastic-cover.yaml"), args.time_limit, strategy=s, metric=m)


if __name__ == "__main__":
    main()
