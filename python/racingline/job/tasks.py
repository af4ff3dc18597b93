"""Tasks of a job file -> tasks of the core's scenario format, plus each task's processing settings.

One job task gives one scenario task, except ``dxf``, which gives one per closed contour of the drawing.
Angles are degrees in the job file and radians in the scenario (curve rotations); windows stay in degrees
(the scenario's ``window_deg``). The job's ``orientation`` merges per angle: a task's ``orientation: {a:
[60, 120]}`` keeps ``b`` and ``c`` of ``defaults``.
"""

from __future__ import annotations

import copy
import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Dict, List, Mapping, Sequence, Tuple

from .. import _core
from .contours import DEFAULT_CHORD_TOLERANCE, clean_loop
from .csvfile import CsvProblem, read_csv_contour
from .dxf import DxfProblem, read_dxf
from .errors import JobError, field_path, show

__all__ = ["ExpandedTask", "expand_tasks", "resolve_file", "GEOMETRIES", "FIXED_WINDOW"]

#: The geometry keys of a job task.
GEOMETRIES = ("circle", "rectangle", "rounded_rectangle", "slot", "polyline", "csv", "dxf", "segment", "point")
#: The orientation window when none is given: the tool perpendicular to the surface, no freedom (degrees).
FIXED_WINDOW: Dict[str, List[float]] = {"a": [90.0, 90.0], "b": [0.0, 0.0], "c": [0.0, 0.0]}

Fail = Callable[[Sequence[Any], str], JobError]


@dataclass
class ExpandedTask:
    """One task of the scenario: its ``scenario`` dict (core format), its ``settings`` entry (the
    ``job.settings["tasks"]`` item), and ``origin``: where it was written (``tasks[3]`` or ``tasks[3].dxf
    (contour 2 of 4: LWPOLYLINE #2F on layer CUT)``), ``path`` the task's path in the job document and
    ``geometry`` its geometry key."""

    scenario: Dict[str, Any]
    settings: Dict[str, Any]
    origin: str
    path: Tuple[Any, ...]
    geometry: str


def _window(path: Sequence[Any], w: Mapping[str, Sequence[float]], fail: Fail) -> None:
    """The core's window check (``_core.check_window``, the one a scenario's ``window_deg`` goes through) of the
    angles given, the others at their fixed defaults; a failure names the job's field of the bad angle."""
    full = {k: [float(x) for x in w.get(k, FIXED_WINDOW[k])] for k in ("a", "b", "c")}
    try:
        _core.check_window(full["a"], full["b"], full["c"])
    except _core.InvalidInputError as e:
        angle = str(getattr(e, "field", "")).rsplit(".", 1)[-1]
        raise fail(list(path) + [angle], f"{getattr(e, 'value', '')}: {getattr(e, 'reason', e)}") from None


def _law(path: Sequence[Any], law: Any, fail: Fail) -> Dict[str, Any]:
    """The law (``None``: the default law) with the core's defaults filled in, checked by the core
    (``_core.check_law``: the check the planner makes); a failure names the job's field at ``path``."""
    try:
        return json.loads(_core.check_law(None if law is None else json.dumps(law)))
    except _core.InvalidInputError as e:
        sub: List[Any] = str(getattr(e, "field", "law")).split(".")[1:]
        index = getattr(e, "index", None)
        raise fail(list(path) + sub + ([] if index is None else [index]),
                   f"{getattr(e, 'value', '')}: {getattr(e, 'reason', e)}") from None


def _curves(path: Tuple[Any, ...], geo: str, g: Mapping[str, Any], base_dir: Path,
            fail: Fail) -> List[Tuple[Dict[str, Any], str]]:
    """The scenario curves of a contour geometry with, for expansions, a label per contour."""
    rot = math.radians(float(g.get("angle_deg", 0.0)))
    c = [float(x) for x in g.get("center", (0.0, 0.0))]
    if geo == "circle":
        return [({"type": "circle", "center": c, "radius": float(g["radius"])}, "")]
    if geo in ("rectangle", "rounded_rectangle"):
        w, h = float(g["width"]), float(g["height"])
        r = float(g.get("corner_radius", 0.0))
        if r > min(w, h) / 2.0:
            raise fail(path + (geo, "corner_radius"), f"{show(r)}: must not exceed half the smaller side "
                                                      f"({show(min(w, h) / 2.0)})")
        return [({"type": "rounded_rectangle", "center": c, "width": w, "height": h, "corner_radius": r,
                  "angle": rot}, "")]
    if geo == "slot":
        return [({"type": "stadium", "center": c, "length": float(g["length"]), "width": float(g["width"]),
                  "angle": rot}, "")]
    if geo == "polyline":
        v = clean_loop([(float(x), float(y)) for x, y in g["vertices"]], 1e-12)
        if len(v) < 3:
            raise fail(path + (geo, "vertices"), "fewer than 3 distinct vertices")
        return [({"type": "polyline", "vertices": [list(p) for p in v]}, "")]
    file = resolve_file(path + (geo, "file"), g["file"], base_dir, fail)
    offset = tuple(float(x) for x in g.get("offset", (0.0, 0.0)))
    if geo == "csv":
        try:
            pts = read_csv_contour(file, g.get("columns"), float(g.get("scale", 1.0)), offset)  # type: ignore[arg-type]
        except CsvProblem as e:
            raise fail(path + (geo, e.field), str(e)) from None
        v = clean_loop(pts, 1e-12)
        if len(v) < 3:
            raise fail(path + (geo, "file"), f"{file.name}: fewer than 3 distinct points")
        return [({"type": "polyline", "vertices": [list(p) for p in v]}, "")]
    try:
        scale = float(g["scale"]) if "scale" in g else None
        chord = float(g.get("chord_tolerance", DEFAULT_CHORD_TOLERANCE))
        found = read_dxf(file, g.get("layer"), scale, offset, chord)  # type: ignore[arg-type]
    except DxfProblem as e:
        raise fail(path + (geo, e.field), str(e)) from None
    out = []
    for j, d in enumerate(found):
        label = f" (contour {j + 1} of {len(found)}: {d.source})"
        if d.kind == "circle":
            out.append(({"type": "circle", "center": list(d.center), "radius": d.radius}, label))
        else:
            out.append(({"type": "polyline", "vertices": [list(p) for p in d.vertices]}, label))
    return out


def resolve_file(path: Sequence[Any], name: str, base_dir: Path, fail: Fail) -> Path:
    """The file ``name`` (relative to ``base_dir``) named at ``path`` of the job; a missing one is an error."""
    p = Path(name).expanduser()
    p = p if p.is_absolute() else base_dir / p
    if not p.is_file():
        raise fail(path, f"no such file: {name}" + ("" if Path(name).is_absolute() else f" (in {base_dir})"))
    return p


def _timing(path: Tuple[Any, ...], t: Mapping[str, Any], defaults: Mapping[str, Any],
            fail: Fail) -> Dict[str, Any]:
    """The task's settings: speed/duration, dwell and law (already-checked defaults apply where the task
    gives none)."""
    if "point" in t:
        return {"speed": None, "duration": None, "dwell": float(t.get("dwell", defaults.get("dwell", 0.0))),
                "law": defaults.get("law") or _law(path, None, fail)}
    src = t if ("speed" in t or "duration" in t) else defaults
    if "speed" not in src and "duration" not in src:
        raise fail(path, "needs speed (m/s) or duration (s), in the task or in defaults")
    law = _law(path + ("law",), t["law"], fail) if "law" in t else defaults.get("law") or _law(path, None, fail)
    return {"speed": float(src["speed"]) if "speed" in src else None,
            "duration": float(src["duration"]) if "duration" in src else None, "dwell": 0.0, "law": law}


def expand_tasks(doc: Mapping[str, Any], base_dir: Path, fail: Fail) -> List[ExpandedTask]:
    """The scenario tasks of the job document ``doc`` (schema-valid), in file order."""
    defaults = dict(doc.get("defaults", {}))
    if "orientation" in defaults:
        _window(("defaults", "orientation"), defaults["orientation"], fail)
    if "law" in defaults:
        defaults["law"] = _law(("defaults", "law"), defaults["law"], fail)
    window0 = {**FIXED_WINDOW, **defaults.get("orientation", {})}
    out: List[ExpandedTask] = []
    counts: Dict[str, int] = {}
    for i, t in enumerate(doc["tasks"]):
        path: Tuple[Any, ...] = ("tasks", i)
        geo = next(k for k in GEOMETRIES if k in t)
        g = t[geo]
        if "orientation" in t:
            _window(path + ("orientation",), t["orientation"], fail)
        window = {k: [float(x) for x in v] for k, v in {**window0, **t.get("orientation", {})}.items()}
        tol = t.get("tolerance", defaults.get("tolerance", "none"))
        common: Dict[str, Any] = {"window_deg": window, "tolerance": {"type": "none"} if tol == "none" else tol}
        if geo != "point":
            common["direction"] = t.get("direction", defaults.get("direction", "either"))
        timing = _timing(path, t, defaults, fail)
        if geo in ("segment", "point"):
            # The core checks and normalises the directions and picks a point's default reference
            # (task/scenario_tasks.rs); its errors come back in the job's terms (translate.py).
            keys = ("from", "to", "normal") if geo == "segment" else ("at", "normal", "reference")
            kinds = [({"kind": geo, **{k: [float(x) for x in g[k]] for k in keys if k in g}}, "")]
        else:
            kinds = [({"kind": "contour", "curve": curve}, label)
                     for curve, label in _curves(path, geo, g, base_dir, fail)]
        stem = Path(g["file"]).stem if geo in ("csv", "dxf") else geo
        for j, (kind, label) in enumerate(kinds):
            if "name" in t:
                name = t["name"] if len(kinds) == 1 else f"{t['name']}-{j + 1}"
            else:
                counts[stem] = counts.get(stem, 0) + 1
                name = f"{stem}-{counts[stem]}"
            origin = field_path(path + ((geo,) if label else ())) + label
            settings = {"name": name, **copy.deepcopy(timing)}
            out.append(ExpandedTask({"name": name, **kind, **copy.deepcopy(common)}, settings, origin, path, geo))
    seen: Dict[str, str] = {}
    for e in out:
        if e.scenario["name"] in seen:
            raise fail(e.path + ("name",), f"{e.scenario['name']}: already the name of {seen[e.scenario['name']]}")
        seen[e.scenario["name"]] = e.origin
    return out
