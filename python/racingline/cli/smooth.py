"""``racingline smooth SCENARIO|FILE``: the Smoothed RBA (Component3) on a relaxed task.

Prints the maximal joint jerk of the initial and the optimised trajectory (Equation 7.1), the reduction, the
time, the limit check and the largest deviation of the sampled tool path from the relaxation; ``--json`` prints
one JSON object instead, ``--plot DIR`` writes Figures 9.3/9.4, 7.10 and 7.11.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from typing import Any

import numpy as np

from ._common import EXIT_INTERRUPTED, EXIT_OK, CliError, int_in, non_negative_int, positive_float


def add_parser(subparsers: Any) -> None:
    """Registers ``smooth``."""
    p = subparsers.add_parser(
        "smooth", help="Smoothed RBA: the jerk-optimal tool path inside a relaxed task (Component3)",
        description="Optimise the tool path of a relaxed task for minimal joint jerk under a motion law "
                    "(Algorithms 6.1/6.2). Built-in scenarios: plastic-cover/rectangle, plastic-cover/circle, "
                    "c-arm; or a scenario file (YAML).")
    p.add_argument("scenario", metavar="SCENARIO|FILE", help="built-in scenario name or scenario file")
    p.add_argument("--law", choices=("trapezoidal", "min-jerk", "optimised"), default="trapezoidal",
                   help="motion law: the scenario's trapezoid (case A), min-jerk, or the trapezoid optimised "
                        "for the initial path (case B); default trapezoidal")
    p.add_argument("--iterations", type=non_negative_int, default=None, metavar="N",
                   help="cap on the iterations (default: none, the time budget decides)")
    p.add_argument("--time-limit", type=positive_float, default=30.0, metavar="SEC",
                   help="time budget in s (default 30): the search returns its best path when it is up")
    p.add_argument("--frequency", type=positive_float, default=None, metavar="HZ",
                   help="output frequency in Hz (default: the scenario's, 500)")
    p.add_argument("--vias", type=int_in(3, 1000), default=None, metavar="M", help="via intervals (default: the scenario's)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--plot", metavar="DIR", default=None, help="write joints.png, path.png, convergence.png to DIR")
    p.set_defaults(func=run)


def _payload(r: Any) -> dict:
    return {
        "scenario": r.scenario,
        "law": r.law,
        "initial_max_jerk": r.initial_max_jerk,
        "final_max_jerk": r.final_max_jerk,
        "unoptimised_initial_max_jerk": r.unoptimised_initial_max_jerk,
        "final_max_jerk_double_frequency": r.final_max_jerk_double_frequency,
        "reduction_pct": r.reduction,
        "iterations": r.iterations,
        "evaluations": r.evaluations,
        "seconds": r.seconds,
        "feasible": r.feasible,
        "status": r.status,
        "max_deviation_m": r.max_deviation_m,
        "dt": r.dt,
        "q": np.round(r.q, 12).tolist(),
        "via_points": [{"point": list(map(float, p)), "angles_deg": list(map(float, np.degrees(a)))}
                       for p, a in zip(r.via_points, r.via_angles)],
    }


def _bar(total: int, disable: bool, unit: str = "it") -> Any:
    """A tqdm progress bar on stderr (iterations), or None without tqdm or with --json."""
    if disable:
        return None
    try:
        from tqdm import tqdm
    except ImportError:
        return None
    return tqdm(total=total, unit=unit, file=sys.stderr, disable=None, dynamic_ncols=True)


def run(args: argparse.Namespace) -> int:
    if args.plot is not None:
        try:
            import matplotlib  # noqa: F401
        except ImportError:
            raise CliError("--plot needs matplotlib: pip install 'racingline[plot]'") from None
    if args.iterations is not None and args.iterations < 0:
        raise CliError(f"--iterations: {args.iterations}: must be >= 0")
    from ..smooth import smooth

    if not args.json:
        cap = "" if args.iterations is None else f"up to {args.iterations} iterations, "
        print(f"smoothing {args.scenario} ({args.law} law, {cap}{args.time_limit:g} s) ...", file=sys.stderr)
    # The bar counts iterations under a cap, else seconds of the time budget.
    bar = (_bar(args.iterations, disable=args.json) if args.iterations is not None
           else _bar(max(1, int(args.time_limit)), disable=args.json, unit="s"))
    started = time.monotonic()

    def progress(it: int, cost: float) -> None:
        if bar is not None:
            bar.n = it if args.iterations is not None else min(int(time.monotonic() - started), bar.total)
            bar.set_postfix_str(f"it {it}, max jerk {cost:.4g} rad/s^3", refresh=True)

    try:
        r = smooth(args.scenario, law=args.law, iterations=args.iterations, time_limit=args.time_limit,
                   frequency=args.frequency, vias=args.vias, progress=progress)
    finally:
        if bar is not None:
            bar.close()
    if args.json:
        print(json.dumps(_payload(r)))
    else:
        print(f"{r.scenario}: law {r.law}, {len(r.q)} samples at {1.0 / r.dt:.4g} Hz")
        if r.law != "trapezoidal":
            print(f"  initial path, unoptimised law: max jerk {r.unoptimised_initial_max_jerk:.4g} rad/s^3")
        print(f"  initial path:   max jerk {r.initial_max_jerk:.4g} rad/s^3")
        print(f"  Smoothed RBA:   max jerk {r.final_max_jerk:.4g} rad/s^3 "
              f"({r.reduction:.1f} % below the initial path with the unoptimised law)")
        print(f"  resampled at {2.0 / r.dt:.4g} Hz: max jerk {r.final_max_jerk_double_frequency:.4g} rad/s^3")
        print(f"  {r.iterations} iterations, {r.evaluations} trajectory evaluations, {r.seconds:.1f} s ({r.status})")
        print(f"  within joint position/velocity/acceleration limits; tool path outside the relaxation by at most "
              f"{r.max_deviation_m:.2g} m, {np.degrees(r.max_deviation_rad):.2g} deg")
    if args.plot is not None:
        from ..plot_smooth import save_smooth_plots

        for p in save_smooth_plots(r, args.plot):
            if not args.json:
                print(f"wrote {p}")
    if r.interrupted:
        print(f"racingline smooth: interrupted after {r.iterations} iterations: the best path found so far",
              file=sys.stderr)
        return EXIT_INTERRUPTED
    return EXIT_OK
