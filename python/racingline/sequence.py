"""Relaxed effective tasks and Component2 (the Nested RBA): entry poses and robot configurations for a task
sequence, with the strategies ``c1``, ``c1-c2`` and ``c1+c2`` of Table 7.4 of the dissertation.

A scenario is a built-in name (:data:`SCENARIO_NAMES`: ``plastic-cover``, ``dashboard-casing``), a scenario
file (YAML, see ``crates/racingline/src/task/scenario.rs``), or a :class:`Scenario` built here. Angles are
in degrees at this edge (windows, workpiece rotation, output ``angles_deg``); joint values in rad.

>>> import racingline
>>> r = racingline.sequence("plastic-cover", strategy="c1", metric="cspace")
>>> len(r.entries), r.q.shape
(6, (6, 6))
>>> racingline.verify_sequence("plastic-cover", r) is None
True

The computations are in Rust (``racingline::strategy``); a run releases the GIL, and Ctrl-C returns the best
sequence so far with ``status == "interrupted"``.
"""

from __future__ import annotations

import json
import logging
import os
from dataclasses import dataclass, field
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _core

__all__ = [
    "SCENARIO_NAMES",
    "STRATEGY_NAMES",
    "Window",
    "Tolerance",
    "Task",
    "Scenario",
    "SequenceEntry",
    "SequenceResult",
    "sequence",
    "verify_sequence",
    "scenario_info",
]

log = logging.getLogger("racingline")

#: The built-in scenarios.
SCENARIO_NAMES: Tuple[str, ...] = tuple(_core.SCENARIO_NAMES)
#: The strategies: Component1 alone, Component1 then Component2, Component1 with Component2 as its step.
STRATEGY_NAMES: Tuple[str, ...] = tuple(_core.STRATEGY_NAMES)

_Vec3 = Tuple[float, float, float]


@dataclass(frozen=True)
class Window:
    """An orientation window in degrees: polar angle ``a``, azimuth ``b``, rotation about the tool axis ``c``,
    in the neighbourhood frame (X = surface normal, Z = tangent in the direction of processing)."""

    a: Tuple[float, float] = (30.0, 150.0)
    b: Tuple[float, float] = (-15.0, 15.0)
    c: Tuple[float, float] = (-5.0, 5.0)

    def to_dict(self) -> Dict[str, Any]:
        return {"a": list(self.a), "b": list(self.b), "c": list(self.c)}


@dataclass(frozen=True)
class Tolerance:
    """A position relaxation: ``kind`` is ``none``, ``disk`` (in the surface plane), ``sphere`` (``radius``,
    m) or ``box`` (``extent``: edge lengths along normal, side, tangent, m)."""

    kind: str = "none"
    radius: float = 0.0
    extent: Optional[_Vec3] = None

    def to_dict(self) -> Dict[str, Any]:
        if self.kind in ("disk", "sphere"):
            return {"type": self.kind, "radius": self.radius}
        if self.kind == "box":
            return {"type": "box", "extent": list(self.extent or (0.0, 0.0, 0.0))}
        return {"type": self.kind}


def _curve_dict(curve: Any) -> Any:
    if hasattr(curve, "to_dict"):
        d = curve.to_dict()
        return d.get("curve", d) if isinstance(d, Mapping) else d
    return dict(curve)


@dataclass(frozen=True)
class Task:
    """A relaxed effective task in workpiece coordinates (m).

    ``kind="contour"`` with ``curve`` (a dict such as ``{"type": "circle", "center": [0, 0], "radius": 0.05}``
    or a :class:`racingline.geometry.Contour`); ``kind="segment"`` with ``from_`` and ``to`` (3-D); or
    ``kind="point"`` with ``at``. ``direction`` is ``ccw``, ``cw`` or ``either``; ``window`` and
    ``tolerance`` default to the scenario's defaults when None.
    """

    name: str
    kind: str = "contour"
    curve: Any = None
    from_: Optional[_Vec3] = None
    to: Optional[_Vec3] = None
    at: Optional[_Vec3] = None
    normal: Optional[_Vec3] = None
    reference: Optional[_Vec3] = None
    window: Optional[Window] = None
    tolerance: Optional[Tolerance] = None
    direction: Optional[str] = None

    def to_dict(self) -> Dict[str, Any]:
        d: Dict[str, Any] = {"name": self.name, "kind": self.kind}
        if self.curve is not None:
            d["curve"] = _curve_dict(self.curve)
        for key, value in (("from", self.from_), ("to", self.to), ("at", self.at), ("normal", self.normal),
                           ("reference", self.reference)):
            if value is not None:
                d[key] = [float(v) for v in value]
        if self.window is not None:
            d["window_deg"] = self.window.to_dict()
        if self.tolerance is not None:
            d["tolerance"] = self.tolerance.to_dict()
        if self.direction is not None:
            d["direction"] = self.direction
        return d


@dataclass(frozen=True)
class Scenario:
    """A robot cell and its tasks: robot preset, tool length R (m, along the flange z axis), workpiece frame
    (origin in m, roll-pitch-yaw in degrees), home configuration (degrees) and defaults for the tasks."""

    name: str
    tasks: Sequence[Task]
    robot: str = "kr30l16"
    tool_length: float = 0.25
    origin: _Vec3 = (0.0, 0.0, 0.0)
    rpy_deg: _Vec3 = (0.0, 0.0, 0.0)
    home_deg: Tuple[float, ...] = (0.0, -90.0, 90.0, 0.0, 0.0, 0.0)
    window: Window = field(default_factory=Window)
    tolerance: Tolerance = field(default_factory=Tolerance)
    direction: str = "either"

    def to_dict(self) -> Dict[str, Any]:
        """The scenario in the file format (what ``to_json`` writes and the core reads)."""
        return {
            "name": self.name,
            "robot": self.robot,
            "tool_length": float(self.tool_length),
            "home_deg": [float(v) for v in self.home_deg],
            "workpiece": {"origin": [float(v) for v in self.origin], "rpy_deg": [float(v) for v in self.rpy_deg]},
            "defaults": {"window_deg": self.window.to_dict(), "tolerance": self.tolerance.to_dict(),
                         "direction": self.direction},
            "tasks": [t.to_dict() for t in self.tasks],
        }

    def to_json(self) -> str:
        """Scenario text (JSON is valid YAML, so this is also a scenario file)."""
        return json.dumps(self.to_dict())


_ScenarioLike = Union[str, "os.PathLike[str]", Scenario]


def _source(scenario: _ScenarioLike) -> Tuple[str, bool]:
    if isinstance(scenario, Scenario):
        return scenario.to_json(), True
    return os.fspath(scenario), False


@dataclass(frozen=True)
class SequenceEntry:
    """One entry in visiting order: task index, ``k`` on its path, tool-tip ``point`` (m, world), angles
    (a, b, c) in degrees, ``direction`` (``ccw``/``cw``), entry and exit configurations (rad, shape (6,))."""

    task: int
    name: str
    k: float
    point: np.ndarray
    angles_deg: np.ndarray
    direction: str
    q: np.ndarray
    q_exit: np.ndarray


@dataclass(frozen=True)
class SequenceResult:
    """The result of :func:`sequence`.

    ``cartesian_m`` is the closed tour length of the flange positions; ``time_s`` / ``cspace_rad`` the sums of
    PTP times / joint distances of the supporting motions, each from ``q_exit`` of one entry to ``q`` of the
    next. ``c1_layered`` (``c1``, ``c1-c2``): the costs of ``c1``'s entries with layered-graph configurations.
    ``history``: the optimised metric after construction and after every Nested RBA iteration.
    """

    scenario: str
    strategy: str
    metric: str
    seconds: float
    order: List[int]
    entries: List[SequenceEntry]
    cartesian_m: float
    time_s: float
    cspace_rad: float
    status: str
    history: List[float]
    c1_layered: Optional[Dict[str, float]]
    counts: Dict[str, int]
    raw: Dict[str, Any] = field(repr=False, default_factory=dict)

    @property
    def q(self) -> np.ndarray:
        """np.ndarray, shape (n, 6): entry configurations in visiting order, rad."""
        return np.array([e.q for e in self.entries]).reshape(-1, 6)

    @property
    def q_exit(self) -> np.ndarray:
        """np.ndarray, shape (n, 6): exit configurations in visiting order, rad."""
        return np.array([e.q_exit for e in self.entries]).reshape(-1, 6)

    @property
    def points(self) -> np.ndarray:
        """np.ndarray, shape (n, 3): tool-tip targets in visiting order, m."""
        return np.array([e.point for e in self.entries]).reshape(-1, 3)

    def to_dict(self) -> Dict[str, Any]:
        """The result as ``racingline sequence --json`` prints it."""
        return dict(self.raw)

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> "SequenceResult":
        entries = [SequenceEntry(int(e["task"]), str(e.get("name", "")), float(e["k"]), np.asarray(e["point"], float),
                                 np.asarray(e["angles_deg"], float), str(e["direction"]), np.asarray(e["q"], float),
                                 np.asarray(e["q_exit"], float)) for e in d["entries"]]
        return cls(str(d.get("scenario", "")), str(d["strategy"]), str(d["metric"]), float(d["seconds"]),
                   [int(i) for i in d["order"]], entries, float(d["cartesian_m"]), float(d["time_s"]),
                   float(d["cspace_rad"]), str(d.get("status", "")), [float(x) for x in d.get("history", [])],
                   d.get("c1_layered"), dict(d.get("counts", {})), dict(d))


def sequence(
    scenario: _ScenarioLike,
    strategy: str = "c1-c2",
    metric: str = "cspace",
    iterations: Optional[int] = None,
    time_limit: Optional[float] = None,
    accuracy: Optional[float] = None,
    seed: int = 0,
) -> SequenceResult:
    """Sequences the tasks of ``scenario`` and optimises their entry points.

    Parameters
    ----------
    scenario : str, path or Scenario
        A built-in name, a scenario file, or a :class:`Scenario`.
    strategy : {"c1", "c1-c2", "c1+c2"}
    metric : {"cspace", "time"}
        C-space distance (rad) or PTP time (s) of the supporting motions.
    iterations : int, optional
        Nested RBA iterations (default 100); ``time_limit`` in s; ``accuracy``: stop when an iteration gains
        less than this fraction of the cost (default 1e-3, 0 disables).

    Raises
    ------
    InvalidInputError
        A bad scenario (the message names the file, line, task and field) or parameter.
    InfeasibleError
        A task has no reachable entry.
    """
    text, is_text = _source(scenario)
    d = _core.sequence(text, strategy=strategy, metric=metric, iterations=iterations, time_limit=time_limit,
                       accuracy=accuracy, seed=seed, text=is_text)
    r = SequenceResult.from_dict(d)
    log.info("%s %s on %s: %.4g (%s) in %.3g s", r.strategy, r.metric, r.scenario,
             r.cspace_rad if r.metric == "cspace" else r.time_s, r.status, r.seconds)
    return r


def verify_sequence(scenario: _ScenarioLike, result: Union[SequenceResult, Mapping[str, Any]]) -> Optional[str]:
    """The independent feasibility check: None when every entry is within the joint limits, FK(q_exit) =
    FK(q), the tool tip is on its task within tolerance + 1e-6 m with the tool axis in the window, processing
    from q tracks to q_exit, and the three costs equal recomputed ones; otherwise the first violation."""
    text, is_text = _source(scenario)
    d = result.to_dict() if isinstance(result, SequenceResult) else dict(result)
    return _core.verify_sequence(text, d, text=is_text)


def scenario_info(scenario: _ScenarioLike) -> Dict[str, Any]:
    """Name, robot, tool length and tasks (name, kind, direction, length_m) of a scenario (validates it)."""
    text, is_text = _source(scenario)
    return dict(_core.scenario_info(text, text=is_text))
