"""The plan's sampled trajectory as data: ``trajectory.csv`` and a ROS ``trajectory_msgs/JointTrajectory`` in
YAML (``joint_trajectory.yaml``), with their readers. Both carry every sample at full float precision."""

from __future__ import annotations

import csv
import io
import json
import math
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Sequence

import numpy as np

from .._files import csv_text, csv_text_read
from ._common import PathLike, ascii_text, target_path, write_files
from ._plan import JOINTS, PlanView

__all__ = ["CSV_NAME", "ROS_NAME", "CSV_HEADER", "write_csv", "read_csv", "write_ros", "read_ros"]

CSV_NAME = "trajectory.csv"
ROS_NAME = "joint_trajectory.yaml"
#: The first line of ``trajectory.csv``.
CSV_HEADER = ["t"] + [f"q{i}" for i in range(1, JOINTS + 1)] + ["segment", "task"]


def _sample_labels(view: PlanView) -> List[tuple]:
    """(segment kind, task name or "") of every sample."""
    per_segment = []
    for s in view.segments:
        name = str(view.tasks[s["task"]].get("name", "")) if s["kind"] == "effective" else ""
        per_segment.append((s["kind"], name))
    return [per_segment[j] for j in view.sample_segment]


def write_csv(plan: Mapping[str, Any], path: PathLike) -> Path:
    """Writes ``trajectory.csv``: one row per sample, ``t,q1,...,q6,segment,task``.

    ``t`` in s and ``q1..q6`` in rad with every digit of the float (``repr``); ``segment`` is the kind of the
    sample's segment (``supporting`` or ``effective``), ``task`` the task's name on effective samples and empty
    on supporting ones. ``path`` is the file, or a directory to write ``trajectory.csv`` into.

    Raises
    ------
    ValueError
        For a malformed plan or a configuration outside the joint limits (nothing is written).
    """
    view = PlanView.checked(plan)
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(CSV_HEADER)
    for t, q, (kind, task) in zip(view.t, view.q, _sample_labels(view)):
        w.writerow([repr(float(t))] + [repr(float(x)) for x in q] + [kind, csv_text(task)])
    out = target_path(path, CSV_NAME)
    write_files({out: buf.getvalue()})
    return out


def read_csv(path: PathLike) -> Dict[str, Any]:
    """Reads a ``trajectory.csv`` back.

    Returns
    -------
    dict
        ``t`` (np.ndarray, shape (n,), s), ``q`` (shape (n, 6), rad), ``segment`` (list of n str), ``task``
        (list of n str).

    Raises
    ------
    ValueError
        ``<file>:<line>: ...`` for a wrong header, a wrong number of columns or a value that is not a number.
    """
    p = target_path(path, CSV_NAME)
    with open(p, newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    if not rows or rows[0] != CSV_HEADER:
        raise ValueError(f"{p}:1: header {','.join(rows[0]) if rows else '(empty file)'!r}: expected "
                         f"{','.join(CSV_HEADER)!r}")
    t, q, seg, task = [], [], [], []
    for line, row in enumerate(rows[1:], start=2):
        if len(row) != len(CSV_HEADER):
            raise ValueError(f"{p}:{line}: {len(row)} columns, expected {len(CSV_HEADER)}")
        try:
            values = [float(x) for x in row[: 1 + JOINTS]]
        except ValueError:
            raise ValueError(f"{p}:{line}: {','.join(row[:1 + JOINTS])!r}: t and q1..q6 must be numbers") from None
        t.append(values[0])
        q.append(values[1:])
        seg.append(row[1 + JOINTS])
        task.append(csv_text_read(row[2 + JOINTS]))
    return {"t": np.asarray(t), "q": np.asarray(q).reshape(-1, JOINTS), "segment": seg, "task": task}


def _stamp(t: float, ros: int) -> str:
    """``{sec: 1, nanosec: 880000000}``: ``t`` s as a ROS duration, rounded to the nearest ns."""
    sec = int(math.floor(t))
    nanosec = int(round((t - sec) * 1e9))
    if nanosec >= 1_000_000_000:
        sec, nanosec = sec + 1, nanosec - 1_000_000_000
    return f"{{sec: {sec}, nanosec: {nanosec}}}" if ros == 2 else f"{{secs: {sec}, nsecs: {nanosec}}}"


def _floats(values: np.ndarray) -> str:
    """A YAML flow sequence of every digit of ``values``: ``repr``, with ``1e-05`` as ``1.0e-05`` (YAML 1.1
    reads a float's exponent only after a dot)."""
    out = []
    for x in values.tolist():
        r = repr(x)
        out.append(r.replace("e", ".0e", 1) if "e" in r and "." not in r else r)
    return "[" + ", ".join(out) + "]"


def write_ros(plan: Mapping[str, Any], path: PathLike, frame_id: str = "base_link",
              joint_names: Optional[Sequence[str]] = None, ros: int = 2) -> Path:
    """Writes ``joint_trajectory.yaml``: the trajectory as a ROS ``trajectory_msgs/JointTrajectory`` message.

    Every sample is a point with ``positions`` (rad), ``velocities`` (rad/s), ``accelerations`` (rad/s²),
    ``effort: []`` and ``time_from_start``. Field names are ROS 2's (``builtin_interfaces/Duration``:
    ``sec``, ``nanosec``); ``ros=1`` writes ROS 1's (``secs``, ``nsecs``, and ``header.seq``). A header
    stamp of zero means "start when received". ``time_from_start`` has the message's resolution of 1 ns.
    The YAML is emitted directly (every float with ``repr``), which is 20 times faster than ``yaml.dump``
    for a long cycle; :func:`read_ros` reads it with PyYAML.

    Parameters
    ----------
    frame_id : str
        ``header.frame_id``.
    joint_names : sequence of 6 str, optional
        The names your URDF uses (e.g. ``joint_a1`` ...); default ``plan["robot"]["joint_names"]``.
    ros : int
        1 or 2.

    Raises
    ------
    ValueError
        For a malformed plan, a configuration outside the joint limits, or bad ``joint_names`` / ``ros``.
    """
    view = PlanView.checked(plan)
    if ros not in (1, 2):
        raise ValueError(f"write_ros: ros = {ros!r}: must be 1 or 2")
    names = view.joint_names if joint_names is None else [str(n) for n in joint_names]
    if len(names) != JOINTS:
        raise ValueError(f"write_ros: joint_names: {len(names)} names, expected {JOINTS}")
    lines = [f"# trajectory_msgs/{'msg/' if ros == 2 else ''}JointTrajectory (ROS {ros}) written by racingline",
             f"# job: {ascii_text(view.job_name)}; robot: {ascii_text(view.robot_name)}; {len(view.t)} points, "
             f"dt = {view.dt!r} s; rad, rad/s, rad/s^2",
             "header:", *(["  seq: 0"] if ros == 1 else []), f"  stamp: {_stamp(0.0, ros)}",
             f"  frame_id: {json.dumps(str(frame_id))}",  # a JSON string is a YAML double-quoted scalar
             f"joint_names: {json.dumps(names)}", "points:"]
    for t, q, qd, qdd in zip(view.t, view.q, view.qd, view.qdd):
        lines += [f"- positions: {_floats(q)}", f"  velocities: {_floats(qd)}", f"  accelerations: {_floats(qdd)}",
                  "  effort: []", f"  time_from_start: {_stamp(float(t), ros)}"]
    out = target_path(path, ROS_NAME)
    write_files({out: "\n".join(lines) + "\n"})
    return out


def read_ros(path: PathLike) -> Dict[str, Any]:
    """Reads a ``joint_trajectory.yaml`` back (ROS 2 or ROS 1 field names).

    Returns
    -------
    dict
        ``frame_id`` (str), ``joint_names`` (list of 6 str), ``t`` (np.ndarray, shape (n,), s), ``q``, ``qd``,
        ``qdd`` (each shape (n, 6): rad, rad/s, rad/s²).

    Raises
    ------
    ValueError
        ``<file>: <field>: ...`` for a missing field or a point of the wrong size.
    """
    import yaml

    p = target_path(path, ROS_NAME)
    with open(p, encoding="utf-8") as f:
        msg = yaml.load(f, Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))
    if not isinstance(msg, dict) or "points" not in msg or "joint_names" not in msg:
        raise ValueError(f"{p}: not a JointTrajectory message (no 'joint_names' and 'points')")
    out: Dict[str, List[Any]] = {"t": [], "q": [], "qd": [], "qdd": []}
    for i, pt in enumerate(msg["points"]):
        tfs = pt.get("time_from_start") or {}
        sec, ns = tfs.get("sec", tfs.get("secs")), tfs.get("nanosec", tfs.get("nsecs"))
        if sec is None or ns is None:
            raise ValueError(f"{p}: points[{i}].time_from_start: {tfs!r}: needs sec and nanosec (or secs, nsecs)")
        out["t"].append(sec + ns * 1e-9)
        for key, field in (("q", "positions"), ("qd", "velocities"), ("qdd", "accelerations")):
            values = pt.get(field)
            if not isinstance(values, list) or len(values) != JOINTS:
                raise ValueError(f"{p}: points[{i}].{field}: {values!r}: expected {JOINTS} numbers")
            out[key].append([float(x) for x in values])
    header = msg.get("header") or {}
    return {"frame_id": header.get("frame_id", ""), "joint_names": list(msg["joint_names"]),
            "t": np.asarray(out["t"]), **{k: np.asarray(out[k]).reshape(-1, JOINTS) for k in ("q", "qd", "qdd")}}
