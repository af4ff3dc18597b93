"""Table 7.4 of the dissertation for racingline's built-in scenarios: ``c1``, ``c1-c2`` and ``c1+c2`` on the
plastic cover and the dashboard casing, minimising C-space distance and PTP time.

    python benchmarks/table_7_4.py [--scenario NAME] [--strategies c1,c1-c2,c1+c2]

Each cell is one ``racingline.sequence(...)`` call, the same as ``racingline sequence SCENARIO --strategy S
--metric M --json``; every result passes ``racingline.verify_sequence``. Wall-clock and CPU seconds are
reported (the CPU time of the process, all threads; the machine is shared, so wall time depends on the load).
Improvements are relative to ``c1`` (positive = lower cost).
"""

from __future__ import annotations

import argparse
import time

import racingline
from racingline.sequence import SCENARIO_NAMES, sequence, verify_sequence

ROWS = (("Cartesian dist. (m)", "cartesian_m"), ("Time (s)", "time_s"), ("C-space dist. (rad)", "cspace_rad"))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", choices=SCENARIO_NAMES, action="append")
    ap.add_argument("--strategies", default="c1,c1-c2,c1+c2")
    args = ap.parse_args()
    strategies = args.strategies.split(",")
    print(f"racingline {racingline.__version__}")
    for name in args.scenario or SCENARIO_NAMES:
        for metric in ("cspace", "time"):
            results = {}
            for st in strategies:
                w0, c0 = time.perf_counter(), time.process_time()
                r = sequence(name, strategy=st, metric=metric)
                results[st] = (r, time.perf_counter() - w0, time.process_time() - c0)
                problem = verify_sequence(name, r)
                assert problem is None, problem
            print(f"\n{name}, minimising {'C-space distance' if metric == 'cspace' else 'Time'}:\n")
            head = "| | " + " | ".join(f"{st} value" + ("" if st == "c1" else f" | {st} improvement (%)")
                                       for st in strategies) + " |"
            print(head)
            print("|" + "---|" * (1 + 2 * len(strategies) - (1 if "c1" in strategies else 0)))
            base = results.get("c1")
            for label, key in ROWS:
                cells = []
                for st in strategies:
                    v = getattr(results[st][0], key)
                    cells.append(f"{v:.3f}")
                    if st != "c1":
                        cells.append(f"{100 * (1 - v / getattr(base[0], key)):.2f}" if base else "")
                print(f"| {label} | " + " | ".join(cells) + " |")
            cells = []
            for st in strategies:
                _, wall, cpu = results[st]
                cells.append(f"{wall:.2f} wall / {cpu:.2f} CPU")
                if st != "c1":
                    cells.append(f"{len(results[st][0].history) - 1} iterations")
            print("| Calculation time (s) | " + " | ".join(cells) + " |")
            if base and base[0].c1_layered:
                c = base[0].c1_layered
                print(f"\nc1 with layered-graph configurations: {c['cartesian_m']:.3f} m, {c['time_s']:.3f} s, "
                      f"{c['cspace_rad']:.3f} rad")


if __name__ == "__main__":
    main()
