"""``racingline verify PLAN.json [--job JOB]``: re-checks a plan file — racingline's or another tool's in the
format of docs/plan-format.md — from its ``t`` and ``q`` alone against the job (default: the job file the plan
names). Exit 0 and a one-line summary when every requirement holds; exit 1 and the first violation (sample,
time, joint or task, value, bound) when one does not; exit 2 for an unreadable plan or job. docs/verify.md.
"""

from __future__ import annotations

import argparse
from typing import Any

from ._common import EXIT_FAILED, EXIT_OK


def add_parser(subparsers: Any) -> None:
    p = subparsers.add_parser("verify", help="check a plan.json independently against its job",
                              description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("plan", metavar="PLAN.json", help="the plan file")
    p.add_argument("--job", metavar="JOB", default=None,
                   help="job file or packaged job name (default: the job named in the plan)")
    p.set_defaults(func=run_verify)


def run_verify(args: argparse.Namespace) -> int:
    from ..verify import verify

    r = verify(args.plan, args.job)  # a bad plan or job: RacinglineError, exit 2 (cli.main)
    if r.ok:
        print(f"racingline verify: {args.plan}: OK: {r.summary}")
        return EXIT_OK
    print(f"racingline verify: {args.plan}: FAILED: {r.summary}")
    return EXIT_FAILED
