"""Rigid frames of the cell: roll-pitch-yaw in degrees at the edge, 4x4 matrices inside.

``R = Rz(yaw) · Ry(pitch) · Rx(roll)`` (fixed axes X, then Y, then Z), as in the scenario and robot files.
"""

from __future__ import annotations

import math
from typing import Optional, Sequence, Tuple

import numpy as np

__all__ = ["pose", "rpy_deg_of", "tool0_tip"]


def pose(xyz: Sequence[float], rpy_deg: Sequence[float]) -> np.ndarray:
    """np.ndarray, shape (4, 4): the frame at ``xyz`` (m) turned by roll-pitch-yaw ``rpy_deg`` (degrees)."""
    r, p, y = (math.radians(float(a)) for a in rpy_deg)
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    t = np.eye(4)
    t[:3, :3] = [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                 [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                 [-sp, cp * sr, cp * cr]]
    t[:3, 3] = [float(v) for v in xyz]
    return t


def rpy_deg_of(t: np.ndarray) -> Tuple[float, float, float]:
    """Roll, pitch, yaw in degrees of the rotation of ``t`` (shape (4, 4) or (3, 3)); at pitch ±90° the
    roll is 0 and the yaw carries the whole rotation about z."""
    m = np.asarray(t, float)[:3, :3]
    sp = -m[2, 0]
    if abs(sp) >= 1.0 - 1e-12:
        pitch = math.copysign(math.pi / 2, sp)
        roll = 0.0
        yaw = math.atan2(-m[0, 1], m[1, 1])
    else:
        pitch = math.asin(sp)
        roll = math.atan2(m[2, 1], m[2, 2])
        yaw = math.atan2(m[1, 0], m[0, 0])
    return math.degrees(roll), math.degrees(pitch), math.degrees(yaw)


def tool0_tip(flange: str, length: float, mount: Optional[np.ndarray] = None) -> np.ndarray:
    """np.ndarray, shape (4, 4): the TCP of a tool ``length`` m along the z axis of its mount frame
    ``mount`` (shape (4, 4), in ``tool0``; None: ``tool0`` itself), expressed in the robot's flange frame
    (``"ros"``: tool0 itself; ``"kuka"``: x out of the flange, tool0 = flange turned +90° about y)."""
    t = np.eye(4)
    t[2, 3] = float(length)
    if mount is not None:
        t = np.asarray(mount, float) @ t
    if flange == "kuka":
        # tool0 in the KUKA flange frame is Ry(+90 deg): its z axis is the flange's x axis.
        f = np.eye(4)
        f[:3, :3] = [[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]]
        t = f @ t
    return t
