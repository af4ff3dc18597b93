"""Component3 acceptance table (issue 5): every case study with the unoptimised (trapezoidal) and the
optimised law, at 500 Hz, each run bounded by 100 s (law optimisation included).

    python benchmarks/smooth_cases.py [--iterations 200] [--time-limit 100] [--frequency 500]

Prints a markdown table; the same runs as ``racingline smooth CASE --law LAW --iterations N --time-limit S``.
"""

import argparse
import time

import numpy as np

import racingline

CASES = ("plastic-cover/rectangle", "plastic-cover/circle", "c-arm")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--iterations", type=int, default=200)
    ap.add_argument("--time-limit", type=float, default=100.0)
    ap.add_argument("--frequency", type=float, default=500.0)
    ap.add_argument("--cases", nargs="*", default=list(CASES))
    ap.add_argument("--laws", nargs="*", default=["trapezoidal", "optimised"])
    a = ap.parse_args()
    print("| case | law | initial max jerk, unoptimised law | initial max jerk, this law | final max jerk | "
          "reduction vs unoptimised initial | final at 2x frequency (change) | iterations | wall s | "
          "max deviation m | limits |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for case in a.cases:
        for law in a.laws:
            t0 = time.time()
            r = racingline.smooth(case, law=law, iterations=a.iterations, time_limit=a.time_limit,
                                  frequency=a.frequency)
            wall = time.time() - t0
            change = 100.0 * (r.final_max_jerk_double_frequency / r.final_max_jerk - 1.0)
            robot = racingline.Robot.preset("kr30l16")
            ok = (np.all(np.abs(r.qd) <= np.asarray(robot.max_velocity) + 1e-12)
                  and np.all(np.abs(r.qdd) <= np.asarray(robot.max_acceleration) + 1e-12)
                  and np.all(r.q >= np.asarray(robot.lower_limits) - 1e-12)
                  and np.all(r.q <= np.asarray(robot.upper_limits) + 1e-12))
            print(f"| {case} | {law} | {r.unoptimised_initial_max_jerk:.3f} | {r.initial_max_jerk:.3f} | "
                  f"{r.final_max_jerk:.3f} | {r.reduction:.1f} % | {r.final_max_jerk_double_frequency:.3f} "
                  f"({change:+.2f} %) | {r.iterations} | {wall:.1f} | {r.max_deviation_m:.1g} | "
                  f"{'within' if ok else 'VIOLATED'} |", flush=True)


if __name__ == "__main__":
    main()
