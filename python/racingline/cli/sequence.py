"""``racingline sequence SCENARIO|FILE --strategy c1|c1-c2|c1+c2 --metric cspace|time``.

Sequences the tasks of a scenario (a built-in name or a scenario YAML file) and prints the entries in visiting
order with the three costs of Table 7.4, or one JSON object with ``--json``:
``{"strategy", "metric", "seconds", "order", "entries": [{"task", "k", "point", "angles_deg", "direction",
"q", "q_exit"}], "cartesian_m", "time_s", "cspace_rad", ...}``. A bad scenario file gives one line naming
the file, the line, the task and the field.
"""

from __future__ import annotations

import argparse
import json
import sys
import threading
import time
from typing import Any, Dict

import numpy as np

from ..sequence import SCENARIO_NAMES, STRATEGY_NAMES, sequence
from ._common import fmt_seconds, non_negative_int, positive_float


def add_parser(subparsers: Any) -> None:
    """Registers ``sequence``."""
    p = subparsers.add_parser(
        "sequence", help="sequence robot tasks and optimise entry poses and configurations (Component2)",
        description="Sequence the tasks of a scenario and optimise each entry's position, orientation and IK "
                    "solution for the robot metric (Table 7.4 of the dissertation). Built-in scenarios: "
                    + ", ".join(SCENARIO_NAMES) + ".")
    p.add_argument("scenario", metavar="SCENARIO|FILE", help="built-in scenario name or scenario file (.yaml)")
    p.add_argument("--strategy", choices=STRATEGY_NAMES, default="c1-c2",
                   help="c1: CIH+2-Opt with nearest IK solutions; c1-c2: then the Nested RBA; c1+c2: CIH with the "
                        "Nested RBA as its constricting step (default c1-c2)")
    p.add_argument("--metric", choices=("cspace", "time"), default="cspace",
                   help="cost of a supporting motion: C-space distance (rad) or PTP time (s) (default cspace)")
    p.add_argument("--iterations", type=non_negative_int, metavar="N", help="Nested RBA iterations (default 100)")
    p.add_argument("--time-limit", type=positive_float, metavar="SEC", help="wall-clock budget of the optimisation")
    p.add_argument("--accuracy", type=float, metavar="A",
                   help="stop when an iteration gains less than this fraction of the cost (default 1e-3; 0: never)")
    p.add_argument("--seed", type=non_negative_int, default=0, metavar="S", help="random seed (default 0)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def _run_with_progress(args: argparse.Namespace, **kw: Any) -> Any:
    """Runs the solve; on a terminal, shows the elapsed time on stderr while it runs."""
    if args.json or not sys.stderr.isatty():
        return sequence(args.scenario, **kw)
    out: Dict[str, Any] = {}

    def work() -> None:
        try:
            out["r"] = sequence(args.scenario, **kw)
        except BaseException as e:  # re-raised in the main thread
            out["e"] = e

    t = threading.Thread(target=work, daemon=True)
    t0 = time.monotonic()
    t.start()
    while t.is_alive():
        t.join(0.25)
        if time.monotonic() - t0 > 1.0:
            print(f"\rracingline: {kw['strategy']} {kw['metric']} on {args.scenario}: {time.monotonic() - t0:5.1f} s",
                  end="", file=sys.stderr, flush=True)
    if time.monotonic() - t0 > 1.0:
        print(file=sys.stderr)
    if "e" in out:
        raise out["e"]
    return out["r"]


def text_report(r: Any) -> str:
    """The entries and costs as text."""
    lines = [f"{r.scenario}: {r.strategy}, minimising {r.metric} ({r.status}, {len(r.history) - 1} iterations, "
             f"{fmt_seconds(r.seconds)})",
             f"{'#':>3}  {'task':<20}{'k':>8} {'dir':>4} {'a,b,c deg':>20}   q (deg)"]
    for i, e in enumerate(r.entries):
        ang = ", ".join(f"{v:.1f}" for v in e.angles_deg)
        q = " ".join(f"{v:7.1f}" for v in np.degrees(e.q))
        lines.append(f"{i + 1:>3}  {e.name:<20}{e.k:>8.4f} {e.direction:>4} {ang:>20}   {q}")
    lines.append(f"Cartesian distance {r.cartesian_m:.3f} m, time {r.time_s:.3f} s, C-space distance "
                 f"{r.cspace_rad:.3f} rad")
    if r.c1_layered:
        c = r.c1_layered
        lines.append(f"c1 with layered-graph configurations: {c['cartesian_m']:.3f} m, {c['time_s']:.3f} s, "
                     f"{c['cspace_rad']:.3f} rad")
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    r = _run_with_progress(args, strategy=args.strategy, metric=args.metric, iterations=args.iterations,
                           time_limit=args.time_limit, accuracy=args.accuracy, seed=args.seed)
    if args.json:
        print(json.dumps(r.to_dict()))
    else:
        print(text_report(r))
    return 0
