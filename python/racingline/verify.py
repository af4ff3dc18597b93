"""``racingline.verify(plan, job)``: the independent check of a plan (the core's ``racingline::verify``).

The plan is re-checked from its time stamps ``t`` and joint positions ``q`` alone, against the job: joint
limits, velocity and acceleration by finite differences, every effective sample's tool tip within the task's
relaxation and its orientation within the window at the point being processed, the direction of processing,
each task visited once, home at both ends, and the costs recomputed by formula. docs/verify.md.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Dict, Optional, Union

from . import _core

__all__ = ["VerifyResult", "verify"]


@dataclass(frozen=True)
class VerifyResult:
    """The verdict: ``ok``; ``summary`` (one line: the figures when it holds, the first violation when it does
    not); ``violation`` (``None`` or a dict with ``kind``, ``sample``, ``time``, ``joint`` (1-based), ``task``,
    ``value``, ``bound``, ``unit``, ``what``, ``message``)."""

    ok: bool
    summary: str
    violation: Optional[Dict[str, Any]]

    def __bool__(self) -> bool:
        return self.ok


def _plan_text(plan: Any) -> "tuple[str, str, Optional[Dict[str, Any]]]":
    """(JSON text, name for messages, the job reference if readable)."""
    if hasattr(plan, "data"):
        plan = plan.data
    if isinstance(plan, dict):
        return json.dumps(plan), "<plan>", plan.get("job")
    path = Path(os.fspath(plan))
    text = path.read_bytes().decode("utf-8", errors="replace")
    try:
        job = json.loads(text).get("job")
    except (ValueError, AttributeError):
        job = None  # the core reports the malformed file with its line
    return text, str(path), job if isinstance(job, dict) else None


def verify(plan: Any, job: Any = None) -> VerifyResult:
    """Checks ``plan`` (a :class:`racingline.Plan`, its ``plan.json`` dict, or a path to the file) against
    ``job`` (a job file, a packaged job name, a mapping or a :class:`racingline.job.Job`; default the job file
    named in the plan's ``job.source``).

    Raises :class:`racingline.InvalidInputError` for an unreadable plan or job (the message names the file and
    the field); a plan that violates a requirement is not an error: ``result.ok`` is ``False``."""
    from .job import load_job

    text, name, ref = _plan_text(plan)
    if job is None:
        source = (ref or {}).get("source")
        if not source:
            raise _core.InvalidInputError(f"{name}: job.source: the plan names no job file; pass the job")
        job = source
    j = job if hasattr(job, "scenario_yaml") else load_job(job)
    out = json.loads(_core.verify(text, j.scenario_yaml, text=True, plan_source=name,
                                  source=str(j.source or j.name)))
    return VerifyResult(bool(out["ok"]), str(out["summary"]), out["violation"])
