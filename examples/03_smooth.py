"""Example 3: Component3 alone — the Smoothed RBA on the circle of the plastic cover, under the scenario's
trapezoidal law (case A), and the returned joint trajectory as numpy arrays.

    python examples/03_smooth.py [ITERATIONS]      # default 25
"""
import sys

import numpy as np

import racingline

iterations = int(sys.argv[1]) if len(sys.argv) > 1 else 25
r = racingline.smooth("plastic-cover/circle", law="trapezoidal", iterations=iterations, time_limit=60)
print(f"max joint jerk {r.initial_max_jerk:.3f} -> {r.final_max_jerk:.3f} rad/s^3 ({r.reduction:.1f} % lower), "
      f"{r.iterations} iterations in {r.seconds:.1f} s ({r.status})")
print(f"{len(r.q)} samples every {r.dt * 1e3:.0f} ms; largest |velocity| per joint [rad/s]: "
      f"{np.round(np.abs(r.qd).max(axis=0), 3)}")
