"""Outlines of regions projected onto the x-y plane, for pictures (numpy only; no matplotlib).

Every function takes a region's serde dict and returns an (m, 2) array: the vertices of a closed polygon
(filled regions) or a closed curve (contours). 3-D regions give their shadow on the x-y plane.
"""

from __future__ import annotations

import math
from typing import Any, Callable, Dict, Mapping, Optional

import numpy as np

Outline = Callable[[Mapping[str, Any], int], np.ndarray]


def rotation_matrix(rot: Optional[Mapping[str, Any]]) -> np.ndarray:
    """The 3x3 matrix of a serde rotation (``{"rpy": [r, p, y]}`` or ``{"matrix": rows}``); None: identity."""
    if not rot:
        return np.eye(3)
    if "matrix" in rot:
        return np.asarray(rot["matrix"], dtype=float)
    r, p, y = rot["rpy"]
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    return rz @ ry @ rx


def _place(local_xy: np.ndarray, frame: Optional[Mapping[str, Any]]) -> np.ndarray:
    """Local x-y points (z = 0) of a frame, projected to global x-y."""
    if not frame:
        return local_xy
    q = np.column_stack([local_xy, np.zeros(len(local_xy))])
    g = q @ rotation_matrix(frame.get("rotation")).T + np.asarray(frame["origin"], dtype=float)
    return g[:, :2]


def _conic(center: Any, a: float, b: float, angle: float, n: int) -> np.ndarray:
    t = np.linspace(0.0, 2.0 * math.pi, n, endpoint=False)
    u, v = a * np.cos(t), b * np.sin(t)
    c, s = math.cos(angle), math.sin(angle)
    return np.column_stack([center[0] + c * u - s * v, center[1] + s * u + c * v])


def _rounded_rect(center: Any, w: float, h: float, r: float, angle: float, n: int) -> np.ndarray:
    """A w x h rectangle with corner arcs of radius r, rotated by angle about its centre."""
    hw, hh = w / 2 - r, h / 2 - r
    k = max(n // 4, 2)
    pts = []
    for (sx, sy), start in zip(((1, 1), (-1, 1), (-1, -1), (1, -1)), (0.0, 0.5, 1.0, 1.5)):
        t = np.linspace(start * math.pi, (start + 0.5) * math.pi, k)
        pts.append(np.column_stack([sx * hw + r * np.cos(t), sy * hh + r * np.sin(t)]))
    local = np.vstack(pts)
    c, s = math.cos(angle), math.sin(angle)
    return local @ np.array([[c, s], [-s, c]]) + np.asarray(center, dtype=float)


def _curve(c: Mapping[str, Any], n: int) -> np.ndarray:
    t = c.get("type")
    if t == "polyline":
        return np.asarray(c["vertices"], dtype=float)
    if t == "circle":
        return _conic(c["center"], c["radius"], c["radius"], 0.0, n)
    if t == "rounded_rectangle":
        return _rounded_rect(c["center"], c["width"], c["height"], c.get("corner_radius", 0.0),
                             c.get("angle", 0.0), n)
    if t == "stadium":
        r = min(c["length"], c["width"]) / 2
        return _rounded_rect(c["center"], c["length"], c["width"], r, c.get("angle", 0.0), n)
    raise KeyError(t)


def _turn(o: Any, a: Any, b: Any) -> float:
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def _hull(p: np.ndarray) -> np.ndarray:
    """Convex hull of 2-D points (Andrew's monotone chain), counter-clockwise."""
    pts = sorted(set(map(tuple, np.round(p, 12))))
    if len(pts) < 3:
        return np.asarray(pts)

    def half(seq: Any) -> list:
        out: list = []
        for q in seq:
            while len(out) >= 2 and _turn(out[-2], out[-1], q) <= 0:
                out.pop()
            out.append(q)
        return out

    lower, upper = half(pts), half(reversed(pts))
    return np.asarray(lower[:-1] + upper[:-1])


def _ellipsoid(d: Mapping[str, Any], n: int) -> np.ndarray:
    u, v = np.meshgrid(np.linspace(0, 2 * math.pi, n // 2), np.linspace(0, math.pi, n // 4))
    a, b, c = d["semi_axes"]
    local = np.column_stack([(a * np.cos(u) * np.sin(v)).ravel(), (b * np.sin(u) * np.sin(v)).ravel(),
                             (c * np.cos(v)).ravel()])
    g = local @ rotation_matrix(d.get("rotation")).T + np.asarray(d["center"], dtype=float)
    return _hull(g[:, :2])


def _box(d: Mapping[str, Any], n: int) -> np.ndarray:
    (x0, y0, _), (x1, y1, _) = d["min"], d["max"]
    return np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]], dtype=float)


def _planar(d: Mapping[str, Any], n: int) -> np.ndarray:
    inner = OUTLINES[d["region"]["kind"]](d["region"], n)
    return _place(inner, d["frame"])


#: Outline functions by region kind.
OUTLINES: Dict[str, Outline] = {
    "ellipse": lambda d, n: _conic(d["center"], d["a"], d["b"], d.get("angle", 0.0), n),
    "disk": lambda d, n: _conic(d["center"], d["radius"], d["radius"], 0.0, n),
    "point": lambda d, n: np.asarray([d["at"][:2]], dtype=float),
    "polygon": lambda d, n: np.asarray(d["vertices"], dtype=float),
    "contour": lambda d, n: _place(_curve(d["curve"], n), d.get("frame")),
    "sphere": lambda d, n: _conic(d["center"], d["radius"], d["radius"], 0.0, n),
    "box": _box,
    "ellipsoid": _ellipsoid,
    "planar": _planar,
}

#: Kinds that live in 3-D (a contour is 3-D when it has a frame).
SPATIAL_KINDS = frozenset({"sphere", "box", "ellipsoid", "planar"})

#: Kinds whose region is the curve itself (drawn as a line, not filled).
CURVE_KINDS = frozenset({"contour"})


def outline(d: Mapping[str, Any], n: int = 128) -> Optional[np.ndarray]:
    """The x-y outline of a region dict, or None for a kind (or malformed dict) without one."""
    f = OUTLINES.get(str(d.get("kind")))
    if f is None:
        return None
    try:
        return np.asarray(f(d, n), dtype=float)
    except (KeyError, TypeError, ValueError, IndexError):
        return None
