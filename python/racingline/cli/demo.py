"""``racingline demo``: plan the built-in plastic-cover job end to end (sequence, entry points and
configurations, Smoothed RBA motions along the cuts, PTP motions between them) and write the program, the
exports and the report into ./racingline-demo/.

The whole run aims at :data:`DEMO_WALL` seconds of wall time (issue 17: ≤ 20 s): the planner gets what is left
of it after the interpreter's start-up and :data:`OUTPUT_RESERVE` for loading the job and writing the outputs
(the PNG figures, the report and the controller programs took ~4.6 s of the 24.3 s measured in round 5 when
the planner had the job's whole 20 s).

``racingline demo --tspn`` instead solves the bundled Gentilini instance of Figure 4.4 and draws the tour.
"""

from __future__ import annotations

import argparse
import os
from importlib import resources
from pathlib import Path
from typing import Any

from ._common import EXIT_FAILED, EXIT_OK, deviation_pct, fmt_seconds

#: The bundled TSPN instance: 12 ellipses, the example of Figure 4.4 (Gentilini et al. 2013).
DEMO_INSTANCE = "tspn2DE12_2"
#: The packaged job of ``racingline demo``.
DEMO_JOB = "plastic-cover"
#: The wall time (s) of the whole ``racingline demo`` run: start-up, planning, outputs.
DEMO_WALL = 20.0
#: What the planner leaves of :data:`DEMO_WALL` (s) for loading the job and writing the outputs. Round 7 (idle,
#: a slower machine than round 6): 21.1 s wall with 3.5 s, 20.9 s with 5.0 s, 19.65 s with 6.0 s, the same plan.
#: Round 8 (idle; main before this change also took 20.6 and 21.0 s with 6.0 s): 20.3-21.1 s with 6.0 s,
#: 19.3-20.1 s with 7.0 s, 19.1-19.5 s with 7.5 s, three runs each, the same plan (4.3104 s supporting,
#: 113.43-113.65 rad/s^3).
OUTPUT_RESERVE = 7.5
#: The least planning time (s) the demo gives the planner, however slow the start-up was.
MIN_PLANNING = 5.0


def add_parser(subparsers: Any) -> None:
    p = subparsers.add_parser("demo", help="plan the built-in plastic-cover job into ./racingline-demo/",
                              description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", metavar="DIR", default="racingline-demo", help="output directory (default ./racingline-demo)")
    p.add_argument("--tspn", action="store_true", help="the Component1 demo: a Gentilini TSPN instance")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=run_demo)


def run_demo(args: argparse.Namespace) -> int:
    if args.tspn:
        return _tspn_demo(args)
    from .plan import execute

    args.formats, args.strategy, args.metric = None, None, None
    args.time_limit = planning_budget(seconds_since_start())
    return execute(DEMO_JOB, Path(args.out), args, label="racingline demo")


def planning_budget(elapsed: float) -> float:
    """The planner's time limit (s) when ``elapsed`` seconds of the run have gone already: the rest of
    :data:`DEMO_WALL` less :data:`OUTPUT_RESERVE`, at least :data:`MIN_PLANNING`."""
    return max(MIN_PLANNING, DEMO_WALL - elapsed - OUTPUT_RESERVE)


def seconds_since_start() -> float:
    """Wall seconds since this process started (interpreter start-up and imports), from Linux's /proc; 0.0
    where that is not available (the start-up is then not counted)."""
    try:
        with open("/proc/self/stat", encoding="ascii") as f:
            # Field 22 (starttime, clock ticks after boot) is the 20th after the command name's ")".
            start = int(f.read().rsplit(")", 1)[1].split()[19]) / os.sysconf("SC_CLK_TCK")
        with open("/proc/uptime", encoding="ascii") as f:
            uptime = float(f.read().split()[0])
    except (OSError, ValueError, IndexError, AttributeError):
        return 0.0
    return max(0.0, uptime - start)


def _tspn_demo(args: argparse.Namespace) -> int:
    from ..tspn import DEFAULT_ALGORITHM, read_gentilini_optima, read_instance, solve

    data = resources.files("racingline") / "data"
    with resources.as_file(data / f"{DEMO_INSTANCE}.dat") as dat, resources.as_file(data / "optima.csv") as csv:
        inst = read_instance(dat)
        optimum = read_gentilini_optima(csv)[DEMO_INSTANCE]
    result = solve(inst, DEFAULT_ALGORITHM)
    problem = result.verify(inst)
    print(f"racingline demo: {inst.name}, {len(inst)} ellipses (Gentilini et al. 2013; Figure 4.4), "
          f"algorithm {result.algorithm}")
    print(f"length     {result.length:.4f}  (known optimum {optimum:.3f}: "
          f"deviation {deviation_pct(result.length, optimum):+.3f} %)")
    print(f"time       {fmt_seconds(result.seconds)}")
    print(f"feasible   {'yes' if problem is None else 'NO: ' + problem} (independent check)")
    picture = Path(args.out) / "tour.png"
    try:
        from ..plot import save_tour_plot

        save_tour_plot(picture, inst, result, title=f"{inst.name}: {result.algorithm}, length {result.length:.3f}")
        print(f"picture    {picture.resolve()}")
    except ImportError:
        print("picture    not drawn: matplotlib is missing; install it with: pip install 'racingline[plot]'")
    return EXIT_OK if problem is None else EXIT_FAILED
