"""A job's ``robot: {urdf: FILE, package_path: [DIR, ...], base_link, tip_link, joint_limits}``: the robot
read from a URDF (or xacro) description, and the scenario's robot mapping with every name made absolute (the
core reads the description again when it plans). Relative names are relative to the job file's folder."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Dict, Mapping, Tuple

from .. import _core
from ..robot import Robot
from .tasks import resolve_file


def urdf_robot(spec: Mapping[str, Any], base_dir: Path, rep: Any) -> Tuple[Robot, Dict[str, Any]]:
    """(the robot, the scenario's ``robot`` mapping)."""
    urdf = resolve_file(("robot", "urdf"), spec["urdf"], base_dir, rep)
    dirs = []
    for i, d in enumerate(spec.get("package_path", [])):
        p = Path(d).expanduser()
        p = p if p.is_absolute() else base_dir / p
        if not p.is_dir():
            raise rep(("robot", "package_path", i), f"no such folder: {d}")
        dirs.append(str(p.resolve()))
    limits = spec.get("joint_limits")
    limits_path = None if limits is None else str(resolve_file(("robot", "joint_limits"), limits, base_dir, rep))
    try:
        robot = Robot.from_urdf(urdf, package_path=dirs, base_link=spec.get("base_link"),
                                tip_link=spec.get("tip_link"), joint_limits=limits_path)
    except _core.InvalidInputError as e:
        raise rep(("robot", "urdf"), str(e)) from None
    model: Dict[str, Any] = {"urdf": str(urdf.resolve()), "package_path": dirs}
    for key in ("base_link", "tip_link"):
        if key in spec:
            model[key] = spec[key]
    if limits_path is not None:
        model["joint_limits"] = limits_path
    if str(urdf).lower().endswith(".xacro"):
        # The core reads URDF only: hand it the detected model inline (same kinematics, limits and speeds).
        import yaml
        model = {k: v for k, v in yaml.safe_load(robot.to_yaml("deg")).items() if k not in ("base", "tool")}
    return robot, model
