"""``racingline robot show NAME|FILE`` and ``racingline robot ik NAME|FILE --pose x y z rx ry rz``.

A robot is a preset name (``kr30l16``, ``ur10e``, ...), a robot file (racingline YAML or a ROS-Industrial
``opw_kinematics`` file) or a URDF/xacro description (``--package-path`` for its ``package://`` meshes). Angles are in degrees at this edge: ``--pose`` takes x, y, z in m and rx, ry, rz in
degrees about the fixed x, then y, then z axis (R = Rz(rz)·Ry(ry)·Rx(rx); KUKA's A, B, C are rz, ry, rx).
"""

from __future__ import annotations

import argparse
import json
import os
from typing import Any, List

import numpy as np

from ..robot import PRESETS, Robot, pose_matrix, pose_xyz_rpy

JOINTS = ("J1", "J2", "J3", "J4", "J5", "J6")


def add_parser(subparsers: Any) -> None:
    """Registers ``robot show`` and ``robot ik``."""
    robot = subparsers.add_parser(
        "robot", help="robot models: show parameters, list inverse-kinematics solutions",
        description="6-axis OPW robots: presets (" + ", ".join(PRESETS) + ") or robot files (.yaml).")
    sub = robot.add_subparsers(dest="robot_command", metavar="COMMAND")

    p = sub.add_parser("show", help="parameters and limits of a robot",
                       description="Print a robot's OPW parameters, joint limits, speeds and accelerations.")
    p.add_argument("robot", metavar="NAME|FILE", help="preset name, robot file or URDF/xacro file")
    _urdf_arguments(p)
    p.add_argument("--yaml", action="store_true", help="print the robot as a racingline robot file instead")
    p.set_defaults(func=run_show)

    p = sub.add_parser("ik", help="all inverse-kinematics solutions of a pose",
                       description="List every joint configuration within the limits that reaches a TCP pose "
                                   "(degrees). Rotation: fixed axes X, Y, Z, R = Rz(rz)·Ry(ry)·Rx(rx); "
                                   "KUKA's A, B, C are rz, ry, rx.")
    p.add_argument("robot", metavar="NAME|FILE", help="preset name, robot file or URDF/xacro file")
    _urdf_arguments(p)
    p.add_argument("--pose", nargs=6, type=float, required=True, metavar=("X", "Y", "Z", "RX", "RY", "RZ"),
                   help="TCP pose: position in m, rotation in degrees (fixed X-Y-Z)")
    p.add_argument("--flange", action="store_true", help="the pose is the flange's, not the TCP's")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run_ik)


def _urdf_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--package-path", action="append", default=[], metavar="DIR",
                   help="URDF: a folder holding ROS packages, for package:// names (repeatable)")
    p.add_argument("--base-link", default=None, help="URDF: the chain's base link (default: the root)")
    p.add_argument("--tip-link", default=None, help="URDF: the chain's tip link (default: tool0)")
    p.add_argument("--joint-limits", default=None, metavar="YAML",
                   help="URDF: MoveIt joint_limits.yaml with accelerations")


def load_robot(spec: str, args: Any = None) -> Robot:
    """A preset by name, a URDF/xacro file (``.urdf``/``.xacro``), or a robot file when ``spec`` names an
    existing file or ends in .yaml/.yml."""
    if spec.lower().endswith((".urdf", ".xacro")):
        return Robot.from_urdf(spec, package_path=getattr(args, "package_path", []) or [],
                               base_link=getattr(args, "base_link", None), tip_link=getattr(args, "tip_link", None),
                               joint_limits=getattr(args, "joint_limits", None))
    if os.path.exists(spec) or spec.lower().endswith((".yaml", ".yml")):
        return Robot.from_file(spec)
    return Robot.preset(spec)


def _fmt(x: float) -> str:
    return f"{x:.6g}"


def _frame(t: np.ndarray) -> str:
    xyz, rpy = pose_xyz_rpy(t, degrees=True)
    return f"xyz [{', '.join(_fmt(v) for v in xyz)}] m, rpy [{', '.join(_fmt(v + 0.0) for v in rpy)}] deg"


def show_text(robot: Robot) -> str:
    """The text of ``robot show``."""
    o, u = robot.opw, robot.urdf
    if robot.kinematics == "ur":
        geometry = "UR DH parameters (m): " + "  ".join(f"{k} = {_fmt(v)}" for k, v in robot.ur.items())
    else:
        geometry = "OPW parameters (m): " + "  ".join(f"{k} = {_fmt(o[k])}" for k in ("a1", "a2", "b", "c1", "c2",
                                                                                     "c3", "c4"))
    lines = [f"{robot.name} (flange convention: {robot.flange})"]
    if u is not None:
        lines.append(f"URDF {u['path']}: {u['base_link']} .. {u['tip_link']} (the flange), joints "
                     f"{', '.join(u['joint_names'])}; detected {u['model']}, FK check "
                     f"{u['fk_check'][0]:.1e} m / {u['fk_check'][1]:.1e} rad")
    lines += [
        geometry,
        f"{'joint':<6}{'offset deg':>11}{'sign':>6}{'min deg':>10}{'max deg':>10}{'vmax deg/s':>12}{'amax deg/s2':>13}",
    ]
    deg = np.degrees
    cols = zip(JOINTS, deg(robot.offsets), robot.sign_corrections, deg(robot.lower_limits), deg(robot.upper_limits),
               deg(robot.max_velocity), deg(robot.max_acceleration))
    assumed = u["acceleration_assumed"] if u is not None else [False] * 6
    for (name, off, sign, lo, hi, v, a), guess in zip(cols, assumed):
        mark = "*" if guess else ""
        lines.append(f"{name:<6}{_fmt(off + 0.0):>11}{sign:>6}{_fmt(lo):>10}{_fmt(hi):>10}{_fmt(v):>12}"
                     f"{_fmt(a) + mark:>13}")
    if any(assumed):
        lines.append("* assumed acceleration (2.5/s x the speed): give a MoveIt joint_limits.yaml (--joint-limits)")
    if u is not None:
        for link in u["links"]:
            meshes = [c.get("path", c["kind"]) for c in link["collision"]]
            if meshes:
                lines.append(f"link {link['name']} (frame {link['frame']}): collision {', '.join(meshes)}")
    lines.append(f"base: {_frame(robot.base)}")
    lines.append(f"tool: {_frame(robot.tool)}")
    return "\n".join(lines)


def run_show(args: argparse.Namespace) -> int:
    robot = load_robot(args.robot, args)
    print(robot.to_yaml("deg") if args.yaml else show_text(robot), end="" if args.yaml else "\n")
    return 0


def ik_table(robot: Robot, q: np.ndarray, branches: List[str]) -> str:
    """Solutions as a table in degrees, one row per solution."""
    head = f"{'#':>3}  {'branch':<17}" + "".join(f"{j:>10}" for j in JOINTS)
    rows = [f"{i + 1:>3}  {b:<17}" + "".join(f"{round(v, 4) + 0.0:>10.4f}" for v in np.degrees(row))
            for i, (row, b) in enumerate(zip(q, branches))]
    return "\n".join([head, *rows])


def run_ik(args: argparse.Namespace) -> int:
    robot = load_robot(args.robot, args)
    x, y, z, rx, ry, rz = args.pose
    target = pose_matrix((x, y, z), (rx, ry, rz), degrees=True)
    if args.flange:
        # Solve for the flange: the same robot with no tool.
        robot = robot.with_tool(np.eye(4))
    q, branches = robot.ik_with_branches(target)
    frame = "flange" if args.flange else "TCP"
    if args.json:
        print(json.dumps({
            "robot": robot.name,
            "frame": frame,
            "pose": {"xyz_m": [x, y, z], "rpy_deg": [rx, ry, rz], "convention": "fixed XYZ: R = Rz(rz) Ry(ry) Rx(rx)"},
            "solutions": [{"branch": b, "q_deg": np.degrees(row).tolist()} for row, b in zip(q, branches)],
        }))
        return 0
    print(f"{robot.name}: {frame} at xyz [{x:g}, {y:g}, {z:g}] m, rpy [{rx:g}, {ry:g}, {rz:g}] deg (fixed X-Y-Z)")
    if len(q) == 0:
        print("no solution: the pose is out of reach or needs joints beyond their limits")
        return 0
    print(f"{len(q)} solution{'s' if len(q) != 1 else ''} (degrees):")
    print(ik_table(robot, q, branches))
    return 0
