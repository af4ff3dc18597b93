"""How much the C-arm's relaxation buys depends on where the arc lies for the robot (issue 5, case A).

The built-in `c-arm` scenario with its isocentre moved over a grid in front of the KR 30 L16 (x = distance
from the base, z = height; the arc, its plane x = const, the law and the relaxation unchanged), each run as
`racingline smooth FILE --law trapezoidal --iterations 200 --time-limit 100 --frequency 500`:

    python benchmarks/carm_placements.py [--xs 1.3 1.5 1.7] [--zs 0.7 0.9 1.1]

Prints a markdown table (placements the robot cannot sweep on one branch within its limits say so). The
built-in placement, chosen before any of this was measured, is x = 1.5, z = 0.9.
"""

import argparse
import tempfile
import time
from pathlib import Path

import racingline
from racingline import RacinglineError

SCENARIO = Path(__file__).resolve().parent.parent / "crates" / "racingline" / "data" / "smooth" / "c-arm.yaml"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--xs", nargs="*", type=float, default=[1.3, 1.5, 1.7])
    ap.add_argument("--zs", nargs="*", type=float, default=[0.7, 0.9, 1.1])
    ap.add_argument("--iterations", type=int, default=200)
    ap.add_argument("--time-limit", type=float, default=100.0)
    a = ap.parse_args()
    text = SCENARIO.read_text()
    assert "isocentre: [1.5, 0.0, 0.9]" in text
    print("| isocentre x, z [m] | initial max jerk [rad/s³] | final | reduction | iterations | wall s |")
    print("|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for x in a.xs:
            for z in a.zs:
                path = Path(tmp) / f"c-arm-{x}-{z}.yaml"
                path.write_text(text.replace("isocentre: [1.5, 0.0, 0.9]", f"isocentre: [{x}, 0.0, {z}]"))
                t0 = time.time()
                try:
                    r = racingline.smooth(str(path), law="trapezoidal", iterations=a.iterations,
                                          time_limit=a.time_limit, frequency=500.0)
                except RacinglineError as e:
                    print(f"| {x}, {z} | {str(e).split(': ', 1)[-1][:90]} | | | | |", flush=True)
                    continue
                red = 100.0 * (1.0 - r.final_max_jerk / r.initial_max_jerk)
                print(f"| {x}, {z} | {r.initial_max_jerk:.3f} | {r.final_max_jerk:.3f} | {red:.1f} % | "
                      f"{r.iterations} | {time.time() - t0:.1f} |", flush=True)


if __name__ == "__main__":
    main()
