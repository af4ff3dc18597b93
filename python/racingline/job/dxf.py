"""The closed contours of a DXF drawing, read with ``ezdxf`` (``pip install 'racingline[dxf]'``).

Every closed contour of the model space (or of one layer) becomes one contour task, in drawing order:

- ``CIRCLE``: an exact circle;
- ``LWPOLYLINE`` / 2-D ``POLYLINE`` with the closed flag (or whose last vertex is its first): a polyline,
  bulges flattened to chords;
- ``ELLIPSE`` (full) and closed ``SPLINE``: flattened by ezdxf to the chord tolerance;
- ``LINE`` and ``ARC`` entities, and open polylines, whose ends meet (within 1e-6 of the drawing's size):
  chained into closed loops, each loop placed at its first entity.

Open chains are left out and logged (``racingline`` logger). Coordinates are scaled to m with ``scale``
(default from the drawing's ``$INSUNITS``; a drawing without units needs ``scale``) and shifted by
``offset`` (m). Arcs are flattened so that no chord is farther than ``chord_tolerance`` (m, default
:data:`~racingline.job.contours.DEFAULT_CHORD_TOLERANCE`) from its arc.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Dict, List, Optional, Tuple

from .contours import DEFAULT_CHORD_TOLERANCE, Vertex, arc_points, bulge_points, clean_loop

__all__ = ["DxfContour", "DxfProblem", "read_dxf", "UNIT_SCALES"]

log = logging.getLogger("racingline")

#: m per drawing unit for the ``$INSUNITS`` codes of length units (0 = unitless is absent).
UNIT_SCALES: Dict[int, float] = {1: 0.0254, 2: 0.3048, 4: 0.001, 5: 0.01, 6: 1.0, 8: 2.54e-8, 9: 2.54e-5,
                                 10: 0.9144, 13: 1e-6, 14: 0.1}


class DxfProblem(ValueError):
    """A DXF file that gives no contours; ``field`` is the key of the ``dxf`` mapping it concerns."""

    def __init__(self, field: str, message: str) -> None:
        super().__init__(message)
        self.field = field


@dataclass(frozen=True)
class DxfContour:
    """One closed contour: ``circle`` (centre, radius) or ``polyline`` (vertices, counter-clockwise), m;
    ``source`` names the entity (``CIRCLE #3 on layer CUT``)."""

    kind: str
    vertices: Tuple[Vertex, ...] = ()
    center: Vertex = (0.0, 0.0)
    radius: float = 0.0
    source: str = ""


def _ezdxf() -> Any:
    try:
        import ezdxf
    except ImportError as e:
        raise DxfProblem("file", "reading DXF drawings needs ezdxf: pip install 'racingline[dxf]'") from e
    return ezdxf


@dataclass
class _Piece:
    """An open piece of a chain, in drawing units: points from start to end."""

    points: List[Vertex]
    source: str


def _poly_points(vertices: List[Tuple[float, float, float]], closed: bool, tol: float) -> List[Vertex]:
    pts: List[Vertex] = [(vertices[0][0], vertices[0][1])]
    n = len(vertices)
    for i in range(n if closed else n - 1):
        x0, y0, b = vertices[i]
        x1, y1, _ = vertices[(i + 1) % n]
        pts.extend(bulge_points((x0, y0), (x1, y1), b, tol))
    return pts


def _entity_points(e: Any, tol: float) -> Tuple[Optional[List[Vertex]], Optional[List[Vertex]]]:
    """(closed loop, open piece) of one entity in drawing units; either may be None."""
    kind = e.dxftype()
    if kind in ("LWPOLYLINE", "POLYLINE"):
        if kind == "LWPOLYLINE":
            v = [(float(x), float(y), float(b)) for x, y, b in e.get_points("xyb")]
            closed = bool(e.closed)
        elif e.is_2d_polyline:
            v = [(float(p.dxf.location.x), float(p.dxf.location.y), float(p.dxf.get("bulge", 0.0)))
                 for p in e.vertices]
            closed = bool(e.is_closed)
        else:
            return None, None
        if len(v) < 2:
            return None, None
        pts = _poly_points(v, closed, tol)
        return (pts, None) if closed else (None, pts)
    if kind == "LINE":
        s, t = e.dxf.start, e.dxf.end
        return None, [(float(s.x), float(s.y)), (float(t.x), float(t.y))]
    if kind == "ARC":
        c, r = e.dxf.center, float(e.dxf.radius)
        a0, a1 = math.radians(e.dxf.start_angle), math.radians(e.dxf.end_angle)
        sweep = (a1 - a0) % (2.0 * math.pi) or 2.0 * math.pi
        return None, arc_points((float(c.x), float(c.y)), r, a0, sweep, tol)
    if kind in ("ELLIPSE", "SPLINE"):
        pts = [(float(p.x), float(p.y)) for p in e.flattening(tol)]
        if len(pts) < 2:
            return None, None
        closed = math.hypot(pts[0][0] - pts[-1][0], pts[0][1] - pts[-1][1]) <= 1e-9 * (1.0 + max(map(abs, pts[0])))
        return (pts, None) if closed else (None, pts)
    return None, None


def _chain(pieces: List[_Piece], eps: float) -> List[Tuple[int, List[Vertex], str]]:
    """Closed loops made of ``pieces`` whose ends meet within ``eps``: (index of the loop's first piece,
    points, source). Pieces that close no loop are logged and left out."""
    left = list(range(len(pieces)))
    loops: List[Tuple[int, List[Vertex], str]] = []
    near = lambda a, b: math.hypot(a[0] - b[0], a[1] - b[1]) <= eps  # noqa: E731
    while left:
        first = left.pop(0)
        pts = list(pieces[first].points)
        used = 1
        while not near(pts[0], pts[-1]):
            for j, i in enumerate(left):
                p = pieces[i].points
                if near(p[0], pts[-1]):
                    pts.extend(p[1:])
                elif near(p[-1], pts[-1]):
                    pts.extend(reversed(p[:-1]))
                else:
                    continue
                del left[j]
                used += 1
                break
            else:
                break
        src = pieces[first].source + (f" and {used - 1} more" if used > 1 else "")
        if near(pts[0], pts[-1]) and len(pts) > 3:
            loops.append((first, pts, src))
        else:
            log.warning("DXF: the open chain %s is not a closed contour; left out", src)
    return loops


def read_dxf(path: Path, layer: Optional[str] = None, scale: Optional[float] = None,
             offset: Tuple[float, float] = (0.0, 0.0),
             chord_tolerance: float = DEFAULT_CHORD_TOLERANCE) -> List[DxfContour]:
    """The closed contours of the DXF file ``path`` (see the module documentation), in m.

    Raises
    ------
    DxfProblem
        The file cannot be read, has no units and no ``scale`` was given, or has no closed contour.
    """
    ezdxf = _ezdxf()
    try:
        doc = ezdxf.readfile(str(path))
    except Exception as e:  # noqa: BLE001 - ezdxf fails on damaged files in many ways (StopIteration on a
        # truncated one, UnicodeDecodeError, ValueError, ...): each means this file is not a readable drawing
        raise DxfProblem("file", f"{path.name}: not a readable DXF drawing ({_one_line(e)})") from None
    try:
        return _contours(doc, path, layer, scale, offset, chord_tolerance)
    except DxfProblem:
        raise
    except (ValueError, TypeError, AttributeError, KeyError, IndexError, ZeroDivisionError, OverflowError) as e:
        # a damaged entity (a missing or non-numeric attribute) or a chord count beyond the bound
        if str(e).startswith("chord_tolerance: "):
            raise DxfProblem("chord_tolerance", f"{chord_tolerance:g}: {path.name}: {str(e)[17:]}") from None
        raise DxfProblem("file", f"{path.name}: {_one_line(e)}") from None


def _one_line(e: BaseException) -> str:
    text = " ".join(str(e).split()) or type(e).__name__
    return text if len(text) <= 120 else text[:117] + "..."


def _contours(doc: Any, path: Path, layer: Optional[str], scale: Optional[float], offset: Tuple[float, float],
              chord_tolerance: float) -> List[DxfContour]:
    """The closed contours of the drawing ``doc`` read from ``path`` (see :func:`read_dxf`)."""
    if scale is None:
        units = int(doc.header.get("$INSUNITS", 0))
        if units not in UNIT_SCALES:
            raise DxfProblem("scale", f"{path.name} has no length unit ($INSUNITS = {units}): give scale "
                                      "(m per drawing unit, 0.001 for mm)")
        scale = UNIT_SCALES[units]
    tol = chord_tolerance / scale
    msp = doc.modelspace()
    entities = [e for e in msp if layer is None or e.dxf.get("layer", "0") == layer]
    if layer is not None and not entities:
        layers = sorted({e.dxf.get("layer", "0") for e in msp})
        raise DxfProblem("layer", f"{layer}: no entity of {path.name} is on this layer; layers: {', '.join(layers)}")
    loops: List[Tuple[int, Any]] = []  # (drawing position, contour in drawing units)
    pieces: List[Tuple[int, _Piece]] = []
    size = 0.0
    for pos, e in enumerate(entities):
        src = f"{e.dxftype()} #{e.dxf.handle} on layer {e.dxf.get('layer', '0')}"
        if e.dxftype() == "CIRCLE":
            c, r = e.dxf.center, float(e.dxf.radius)
            loops.append((pos, ("circle", (float(c.x), float(c.y)), r, src)))
            size = max(size, abs(c.x) + r, abs(c.y) + r)
            continue
        closed, open_ = _entity_points(e, tol)
        for pts in (closed, open_):
            if pts:
                size = max(size, max(max(abs(x), abs(y)) for x, y in pts))
        if closed is not None:
            loops.append((pos, ("polyline", closed, src)))
        elif open_ is not None:
            pieces.append((pos, _Piece(open_, src)))
    eps = 1e-6 * max(size, 1e-9)
    for first, pts, src in _chain([p for _, p in pieces], eps):
        loops.append((pieces[first][0], ("polyline", pts, src)))
    loops.sort(key=lambda item: item[0])
    out: List[DxfContour] = []
    ox, oy = offset
    for _, c in loops:
        if c[0] == "circle":
            (cx, cy), r, src = c[1], c[2], c[3]
            out.append(DxfContour("circle", center=(cx * scale + ox, cy * scale + oy), radius=r * scale, source=src))
        else:
            v = clean_loop([(x * scale + ox, y * scale + oy) for x, y in c[1]], eps * scale)
            if len(v) >= 3:
                out.append(DxfContour("polyline", vertices=tuple(v), source=c[2]))
    if not out:
        where = f" on layer {layer}" if layer else ""
        raise DxfProblem("file", f"{path.name}: no closed contour{where} (found {len(entities)} entities: "
                                 "closed LWPOLYLINE/POLYLINE, CIRCLE, full ELLIPSE, closed SPLINE, or LINE/ARC "
                                 "chains whose ends meet)")
    return out
