"""Example 2: the whole job (the README's example) — plan a job file, print what the plan does, and write the
controller programs, the trajectory exports and the report.

    python examples/02_plan.py [TIME_LIMIT_S] [OUT_DIR]      # defaults: 30 s, ./out
"""
import sys
from pathlib import Path

import racingline

job = Path(__file__).resolve().parent / "jobs" / "plastic-cover.yaml"
time_limit = float(sys.argv[1]) if len(sys.argv) > 1 else 30.0
out = Path(sys.argv[2]) if len(sys.argv) > 2 else Path("out")

plan = racingline.plan(str(job), time_limit=time_limit)
print(f"order {' -> '.join(plan.order)}; cycle {plan.cycle_time:.2f} s ({plan.status})")
sup = plan.cost["supporting"]
print(f"supporting motions {sup['plan']:.3f} s against {sup['c1']:.3f} s for the c1 baseline "
      f"({100 * sup['improvement']:.1f} % less)")
for path in plan.write(out, ["json", "csv", "krl", "report"]):  # staged, then moved into place together
    print(f"wrote {path}")
