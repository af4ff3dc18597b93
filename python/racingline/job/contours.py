"""Closed planar contours as vertex lists: arcs flattened to chords, orientation, area and perimeter.

Vertices are (x, y) in m in the workpiece plane. A flattened arc keeps its end points and puts every
vertex on the arc, with no chord farther than the chord tolerance (the sagitta) from the arc.
"""

from __future__ import annotations

import math
from collections import deque
from typing import List, Sequence, Tuple

__all__ = ["arc_points", "bulge_points", "clean_loop", "signed_area", "perimeter", "DEFAULT_CHORD_TOLERANCE"]

Vertex = Tuple[float, float]

#: Largest distance (m) of a chord from the arc it replaces when arcs and bulges are flattened.
DEFAULT_CHORD_TOLERANCE = 1e-4


#: Most chords one flattened arc may have (a ``chord_tolerance: 1e-300`` asked for 1e150 of them).
MAX_ARC_CHORDS = 100_000


def _steps(radius: float, sweep: float, chord_tolerance: float) -> int:
    """The number of chords for an arc of ``sweep`` rad so that each chord's sagitta is <= the tolerance.

    Raises
    ------
    ValueError
        When that takes more than :data:`MAX_ARC_CHORDS` chords (the message gives the tolerance needed).
    """
    if not (chord_tolerance > 0 and math.isfinite(chord_tolerance)):
        raise ValueError(f"{chord_tolerance}: must be a positive length in m")
    if chord_tolerance >= radius:
        step = math.pi / 2
    else:
        # sagitta = r (1 - cos(step / 2)), written with asin so that a tiny tolerance does not round to 0
        step = min(math.pi / 2, 4.0 * math.asin(math.sqrt(chord_tolerance / (2.0 * radius))))
    n = abs(sweep) / step
    if not n <= MAX_ARC_CHORDS:
        raise ValueError(f"chord_tolerance: an arc would need {n:.3g} chords (at most {MAX_ARC_CHORDS}); "
                         "use a larger chord tolerance")
    return max(1, math.ceil(n - 1e-9))


def arc_points(center: Vertex, radius: float, start: float, sweep: float, chord_tolerance: float) -> List[Vertex]:
    """Points from angle ``start`` (rad) through ``sweep`` (rad, > 0 counter-clockwise), both ends included."""
    n = _steps(radius, sweep, chord_tolerance)
    cx, cy = center
    return [(cx + radius * math.cos(start + sweep * i / n), cy + radius * math.sin(start + sweep * i / n))
            for i in range(n + 1)]


def bulge_points(p: Vertex, q: Vertex, bulge: float, chord_tolerance: float) -> List[Vertex]:
    """The polyline edge from ``p`` to ``q`` with DXF ``bulge`` (tan of a quarter of the included angle,
    > 0 counter-clockwise), flattened: its points after ``p`` up to and including ``q``."""
    if bulge == 0.0:
        return [q]
    dx, dy = q[0] - p[0], q[1] - p[1]
    chord = math.hypot(dx, dy)
    if chord == 0.0:
        return [q]
    sweep = 4.0 * math.atan(bulge)
    radius = chord / (2.0 * abs(math.sin(sweep / 2.0)))
    # The centre lies on the chord's perpendicular bisector, to the left for a counter-clockwise arc.
    h = radius * math.cos(sweep / 2.0) * math.copysign(1.0, bulge)
    mx, my = (p[0] + q[0]) / 2.0, (p[1] + q[1]) / 2.0
    cx, cy = mx - dy / chord * h, my + dx / chord * h
    start = math.atan2(p[1] - cy, p[0] - cx)
    pts = arc_points((cx, cy), radius, start, sweep, chord_tolerance)
    return pts[1:-1] + [q]


def signed_area(v: Sequence[Vertex]) -> float:
    """Shoelace area of the closed polygon ``v``: > 0 when counter-clockwise."""
    return 0.5 * sum(v[i - 1][0] * v[i][1] - v[i][0] * v[i - 1][1] for i in range(len(v)))


def perimeter(v: Sequence[Vertex]) -> float:
    """Length of the closed polygon ``v`` (the last vertex joins the first)."""
    return sum(math.hypot(v[i][0] - v[i - 1][0], v[i][1] - v[i - 1][1]) for i in range(len(v)))


def _straight(a: Vertex, b: Vertex, c: Vertex, eps: float) -> bool:
    """Whether ``b`` is a collinear middle vertex between ``a`` and ``c`` (not a reversal)."""
    cross = (b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0])
    dot = (b[0] - a[0]) * (c[0] - b[0]) + (b[1] - a[1]) * (c[1] - b[1])
    return abs(cross) <= eps * eps and dot > 0


def clean_loop(v: Sequence[Vertex], eps: float) -> List[Vertex]:
    """The closed loop ``v`` without a repeated closing vertex, without vertices closer than ``eps`` to
    their predecessor and without collinear middle vertices, turned counter-clockwise.

    Linear in the number of vertices (one pass with a stack, then the seam where the loop closes): a
    100 000-vertex polyline took minutes when every removal restarted the scan."""
    out: List[Vertex] = []
    for p in v:
        if not out or math.hypot(p[0] - out[-1][0], p[1] - out[-1][1]) > eps:
            out.append((float(p[0]), float(p[1])))
    while len(out) > 1 and math.hypot(out[0][0] - out[-1][0], out[0][1] - out[-1][1]) <= eps:
        out.pop()
    st: List[Vertex] = []
    for p in out:
        while len(st) >= 2 and _straight(st[-2], st[-1], p, eps):
            st.pop()
        st.append(p)
    loop = deque(st)
    changed = True
    while changed and len(loop) > 3:  # the seam: the last vertices against the first
        changed = False
        if _straight(loop[-2], loop[-1], loop[0], eps):
            loop.pop()
            changed = True
        elif _straight(loop[-1], loop[0], loop[1], eps):
            loop.popleft()
            changed = True
    out = list(loop)
    if signed_area(out) < 0:
        out.reverse()
    return out
