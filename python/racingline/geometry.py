"""Regions (neighbourhoods) of a TSPN instance, constructible from Python.

Each class is a small frozen dataclass whose fields mirror the Rust struct of the same kind
(``crates/racingline/src/geometry``, described in ``docs/instance-format.md``); :meth:`Region.to_dict` gives the
serde form the core reads, e.g. ``{"kind": "ellipse", "center": [x, y], "a": 1.0, "b": 2.0, "angle": 0.0}``,
and :func:`from_dict` turns such a dict back into an object. Lengths are in the instance's unit, angles in
radians. Validation (positive sizes, finite numbers) happens in the core when a region is used, with a
message naming the field.

2-D kinds: :class:`Ellipse`, :class:`Disk`, :class:`Polygon`, :class:`Contour` (a closed curve entered at any
of its points), :class:`Point`. 3-D kinds: :class:`Sphere`, :class:`Box`, :class:`Ellipsoid`, :class:`Planar`
(a 2-D region in the plane of a :class:`Frame`). A dict of a kind without a class here is kept as a
:class:`RawRegion`, so instances with newer kinds still round-trip.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any, ClassVar, Dict, Mapping, Optional, Sequence, Tuple, Type, Union

__all__ = [
    "Region", "Ellipse", "Disk", "Point", "Polygon", "Contour", "Sphere", "Box", "Ellipsoid", "Planar",
    "RawRegion", "Rotation", "Frame", "Polyline", "Circle", "RoundedRectangle", "Stadium",
    "from_dict", "to_dict", "REGION_KINDS",
]

Vec2 = Tuple[float, float]
Vec3 = Tuple[float, float, float]


def _plain(x: Any) -> Any:
    """Serde-ready data: objects with ``to_dict`` as dicts, tuples and numpy arrays as lists, None fields dropped."""
    if hasattr(x, "to_dict") and not isinstance(x, Mapping):
        return x.to_dict()
    if isinstance(x, Mapping):
        return {k: _plain(v) for k, v in x.items() if v is not None}
    if isinstance(x, (list, tuple)):
        return [_plain(v) for v in x]
    if hasattr(x, "tolist"):
        return _plain(x.tolist())
    return x


def _vec(xs: Sequence[float]) -> Tuple[float, ...]:
    return tuple(float(v) for v in xs)


def _vecs(xss: Sequence[Sequence[float]]) -> Tuple[Tuple[float, ...], ...]:
    return tuple(_vec(xs) for xs in xss)


class _Data:
    """A frozen dataclass serialised field by field; ``tag`` / ``tag_key`` name its serde variant."""

    tag: ClassVar[str] = ""
    tag_key: ClassVar[str] = "kind"
    _vectors: ClassVar[Tuple[str, ...]] = ()  # fields normalised to tuples of floats
    _vector_lists: ClassVar[Tuple[str, ...]] = ()  # fields normalised to tuples of tuples

    def __post_init__(self) -> None:
        for name in self._vectors:
            object.__setattr__(self, name, _vec(getattr(self, name)))
        for name in self._vector_lists:
            object.__setattr__(self, name, _vecs(getattr(self, name)))

    def to_dict(self) -> Dict[str, Any]:
        """The serde form, as the core reads it."""
        d: Dict[str, Any] = {self.tag_key: self.tag} if self.tag else {}
        for f in dataclasses.fields(self):  # type: ignore[arg-type]
            v = getattr(self, f.name)
            if v is not None:
                d[f.name] = _plain(v)
        return d

    @classmethod
    def _from(cls, d: Mapping[str, Any]) -> Any:
        return cls(**{k: v for k, v in d.items() if k != cls.tag_key})


class Region(_Data):
    """Base class of the region kinds; ``kind`` is the serde name."""

    @property
    def kind(self) -> str:
        return self.tag


# --- placements -------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Rotation(_Data):
    """A rotation of local axes into global ones: roll-pitch-yaw in radians (``R = Rz(yaw) Ry(pitch) Rx(roll)``)
    or a matrix given row by row (its columns are the local axes). Give exactly one."""

    rpy: Optional[Vec3] = None
    matrix: Optional[Tuple[Vec3, Vec3, Vec3]] = None

    def __post_init__(self) -> None:
        if self.rpy is not None:
            object.__setattr__(self, "rpy", _vec(self.rpy))
        if self.matrix is not None:
            object.__setattr__(self, "matrix", _vecs(self.matrix))


@dataclass(frozen=True)
class Frame(_Data):
    """A rigid placement: local coordinates q are at ``origin + R q``; ``rotation`` None is the identity."""

    origin: Vec3
    rotation: Optional[Rotation] = None
    _vectors: ClassVar[Tuple[str, ...]] = ("origin",)

    @classmethod
    def _from(cls, d: Mapping[str, Any]) -> "Frame":
        rot = d.get("rotation")
        return cls(d["origin"], Rotation(**rot) if isinstance(rot, Mapping) else rot)


# --- closed curves of a Contour (serde tag "type") --------------------------------------------------------


@dataclass(frozen=True)
class Polyline(_Data):
    """The closed polyline through ``vertices`` (x, y); the last vertex joins the first."""

    tag: ClassVar[str] = "polyline"
    tag_key: ClassVar[str] = "type"
    vertices: Tuple[Vec2, ...]
    _vector_lists: ClassVar[Tuple[str, ...]] = ("vertices",)


@dataclass(frozen=True)
class Circle(_Data):
    """A circle of ``radius`` around ``center`` (x, y)."""

    tag: ClassVar[str] = "circle"
    tag_key: ClassVar[str] = "type"
    center: Vec2
    radius: float
    _vectors: ClassVar[Tuple[str, ...]] = ("center",)


@dataclass(frozen=True)
class RoundedRectangle(_Data):
    """A ``width`` x ``height`` rectangle around ``center`` with corner arcs of ``corner_radius``, rotated by
    ``angle`` (radians)."""

    tag: ClassVar[str] = "rounded_rectangle"
    tag_key: ClassVar[str] = "type"
    center: Vec2
    width: float
    height: float
    corner_radius: float = 0.0
    angle: float = 0.0
    _vectors: ClassVar[Tuple[str, ...]] = ("center",)


@dataclass(frozen=True)
class Stadium(_Data):
    """A slot: overall ``length`` x ``width`` around ``center``, half circles at the short ends, rotated by
    ``angle`` (radians)."""

    tag: ClassVar[str] = "stadium"
    tag_key: ClassVar[str] = "type"
    center: Vec2
    length: float
    width: float
    angle: float = 0.0
    _vectors: ClassVar[Tuple[str, ...]] = ("center",)


Curve = Union[Polyline, Circle, RoundedRectangle, Stadium]
CURVE_TYPES: Dict[str, Type[_Data]] = {c.tag: c for c in (Polyline, Circle, RoundedRectangle, Stadium)}


# --- region kinds -----------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Ellipse(Region):
    """A filled ellipse ``(u/a)^2 + (v/b)^2 <= 1`` in the plane z = 0: centre (x, y), semi-axes ``a``, ``b``
    (> 0) along its own axes, which are rotated by ``angle`` (radians; 0 = axis-aligned) from the x axis."""

    tag: ClassVar[str] = "ellipse"
    center: Vec2
    a: float
    b: float
    angle: float = 0.0
    _vectors: ClassVar[Tuple[str, ...]] = ("center",)


@dataclass(frozen=True)
class Disk(Region):
    """A filled disk of ``radius`` around ``center`` = (x, y) in the plane z = 0 (a Close-Enough TSP target)."""

    tag: ClassVar[str] = "disk"
    center: Vec2
    radius: float
    _vectors: ClassVar[Tuple[str, ...]] = ("center",)


@dataclass(frozen=True)
class Point(Region):
    """A single point, a radius-0 region (a depot). ``at`` = (x, y) means z = 0 and ``dim`` 2; (x, y, z)
    means ``dim`` 3 unless given. ``dim`` is the dimension of the instance the point belongs to."""

    tag: ClassVar[str] = "point"
    at: Tuple[float, ...]
    dim: int = 0

    def __post_init__(self) -> None:
        at = _vec(self.at)
        object.__setattr__(self, "dim", self.dim or (2 if len(at) == 2 else 3))
        object.__setattr__(self, "at", at + (0.0,) if len(at) == 2 else at)


@dataclass(frozen=True)
class Polygon(Region):
    """A filled convex polygon in the plane z = 0; ``vertices`` (x, y) in either orientation."""

    tag: ClassVar[str] = "polygon"
    vertices: Tuple[Vec2, ...]
    _vector_lists: ClassVar[Tuple[str, ...]] = ("vertices",)


@dataclass(frozen=True)
class Contour(Region):
    """A closed curve entered at any of its points (a closed-contour task): the ``curve`` in local
    coordinates, placed in 3-D by ``frame`` (None: the curve lies in z = 0)."""

    tag: ClassVar[str] = "contour"
    curve: Union[Curve, Mapping[str, Any]]
    frame: Optional[Frame] = None

    @classmethod
    def _from(cls, d: Mapping[str, Any]) -> "Contour":
        c = d["curve"]
        ctype = CURVE_TYPES.get(str(c.get("type")))
        frame = d.get("frame")
        return cls(ctype._from(c) if ctype else dict(c), Frame._from(frame) if frame else None)


@dataclass(frozen=True)
class Sphere(Region):
    """A solid sphere of ``radius`` around ``center`` (x, y, z)."""

    tag: ClassVar[str] = "sphere"
    center: Vec3
    radius: float
    _vectors: ClassVar[Tuple[str, ...]] = ("center",)


@dataclass(frozen=True)
class Box(Region):
    """A solid axis-aligned box between the corners ``min`` and ``max`` (x, y, z)."""

    tag: ClassVar[str] = "box"
    min: Vec3
    max: Vec3
    _vectors: ClassVar[Tuple[str, ...]] = ("min", "max")


@dataclass(frozen=True)
class Ellipsoid(Region):
    """A solid ellipsoid around ``center`` with ``semi_axes`` (a, b, c) along its local axes, oriented by
    ``rotation`` (None: axis-aligned)."""

    tag: ClassVar[str] = "ellipsoid"
    center: Vec3
    semi_axes: Vec3
    rotation: Optional[Rotation] = None
    _vectors: ClassVar[Tuple[str, ...]] = ("center", "semi_axes")

    @classmethod
    def _from(cls, d: Mapping[str, Any]) -> "Ellipsoid":
        rot = d.get("rotation")
        return cls(d["center"], d["semi_axes"], Rotation(**rot) if isinstance(rot, Mapping) else rot)


@dataclass(frozen=True)
class Planar(Region):
    """A 2-D ``region`` (Ellipse, Disk or Polygon in local x-y coordinates) in the plane z = 0 of ``frame``."""

    tag: ClassVar[str] = "planar"
    region: Union[Ellipse, Disk, Polygon, Mapping[str, Any]]
    frame: Frame

    @classmethod
    def _from(cls, d: Mapping[str, Any]) -> "Planar":
        return cls(from_dict(d["region"]), Frame._from(d["frame"]))


@dataclass(frozen=True)
class RawRegion(Region):
    """A region of a kind without a Python class here: its serde dict, passed through unchanged."""

    data: Mapping[str, Any] = dataclasses.field(default_factory=dict)

    @property
    def kind(self) -> str:
        return str(self.data.get("kind", ""))

    def to_dict(self) -> Dict[str, Any]:
        return _plain(dict(self.data))


#: Region classes by their serde ``kind``.
REGION_KINDS: Dict[str, Type[Region]] = {
    c.tag: c for c in (Ellipse, Disk, Point, Polygon, Contour, Sphere, Box, Ellipsoid, Planar)
}


def from_dict(d: Mapping[str, Any]) -> Region:
    """The region object of a serde dict (``{"kind": ..., ...}``); unknown kinds or fields give a :class:`RawRegion`."""
    cls = REGION_KINDS.get(str(d.get("kind")))
    if cls is None:
        return RawRegion(dict(d))
    try:
        return cls._from(d)
    except (TypeError, KeyError, AttributeError, ValueError):
        return RawRegion(dict(d))


def to_dict(region: Any) -> Dict[str, Any]:
    """The serde dict of a region object or a dict (returned as plain Python data)."""
    if isinstance(region, Mapping) or hasattr(region, "to_dict"):
        return _plain(region)
    raise TypeError(f"not a region: {region!r} (expected a racingline.geometry object or a dict)")
