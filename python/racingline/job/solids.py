"""The cell as solids in a job file: the tool body, the workpiece's body, the obstacles, the collision
settings and the floor (issue 13; ``docs/job-format.md``, section Solids).

The JSON Schema has checked keys, types and sizes before; this module checks what a schema cannot say
(obstacle names unique and not reserved, mesh files that exist, a floor the robot base stands upright on)
and converts the solids into the core scenario's terms: poses in the robot base frame (the job gives them
in the cell frame; the workpiece's body stays in the workpiece frame, which the loader converts), mesh
files as absolute paths.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional

import numpy as np

from .errors import show
from .frames import pose, rpy_deg_of
from .tasks import Fail, resolve_file

__all__ = ["RESERVED_NAMES", "SHAPES", "add_to_scenario", "scenario_solids"]

#: The names of the cell's own solids, which an obstacle may not take.
RESERVED_NAMES = ("tool", "workpiece", "floor", "robot")
#: The shape keys of a solid.
SHAPES = ("box", "cylinder", "sphere", "mesh")


def _shape(path: tuple, solid: Mapping[str, Any], base_dir: Path, fail: Fail) -> Dict[str, Any]:
    """The one shape of ``solid`` as the scenario writes it (mesh files resolved)."""
    kind = next(k for k in SHAPES if k in solid)
    spec = dict(solid[kind])
    if kind == "mesh":
        spec["file"] = str(resolve_file(path + (kind, "file"), spec["file"], base_dir, fail).resolve())
    return {kind: spec}


def _pose(solid: Mapping[str, Any]) -> np.ndarray:
    p = solid.get("pose", {})
    return pose(p.get("xyz", (0.0, 0.0, 0.0)), p.get("rpy_deg", (0.0, 0.0, 0.0)))


def _written(t: np.ndarray) -> Dict[str, List[float]]:
    return {"xyz": [float(x) for x in t[:3, 3]], "rpy_deg": [float(a) for a in rpy_deg_of(t)]}


def _floor(doc: Mapping[str, Any], base: Optional[np.ndarray], fail: Fail) -> Any:
    """The floor's z in the robot base frame, None for no floor, or ... when the job gives none (the core's
    default: z = 0 of the robot base)."""
    if "floor" not in doc:
        return ...
    z = doc["floor"]
    if z is None or base is None:
        return z if z is None else float(z)
    up = base[:3, 2]
    if not np.allclose(up, (0.0, 0.0, 1.0), atol=1e-9):
        raise fail(("floor",), f"{show(z)}: the robot base is tilted (its z axis is {show([round(float(u), 6) for u in up])} "
                               f"in the cell); give the floor as a box obstacle instead")
    return float(z) - float(base[2, 3])


def scenario_solids(doc: Mapping[str, Any], base: Optional[np.ndarray], base_dir: Path,
                    fail: Fail) -> Dict[str, Any]:
    """The scenario keys of the job's solids: ``tool_radius``, ``body`` (for the scenario's workpiece),
    ``obstacles``, ``collision``, ``floor`` — only those the job gives.

    Parameters
    ----------
    doc : mapping
        The job document, already checked against the schema.
    base : np.ndarray or None, shape (4, 4)
        The robot base in the cell frame (None: the cell frame is the robot base frame).
    base_dir : Path
        The folder mesh files are relative to.
    fail : callable
        Builds the loader's one-line error from a field path and a message.
    """
    out: Dict[str, Any] = {}
    if "radius" in doc.get("tool", {}):
        out["tool_radius"] = float(doc["tool"]["radius"])
    body = doc.get("workpiece", {}).get("body")
    if body is not None:
        path = ("workpiece", "body")
        out["body"] = {**_shape(path, body, base_dir, fail), "pose": _written(_pose(body))}
    to_base = np.eye(4) if base is None else np.linalg.inv(base)
    obstacles = []
    seen: Dict[str, int] = {}
    for i, o in enumerate(doc.get("obstacles", [])):
        name = o["name"]
        if name in RESERVED_NAMES:
            raise fail(("obstacles", i, "name"), f"{show(name)}: reserved for the cell's own solids "
                                                 f"({', '.join(RESERVED_NAMES)})")
        if name in seen:
            raise fail(("obstacles", i, "name"), f"{show(name)}: already the name of obstacles[{seen[name]}]")
        seen[name] = i
        obstacles.append({"name": name, **_shape(("obstacles", i), o, base_dir, fail),
                          "pose": _written(to_base @ _pose(o))})
    if obstacles:
        out["obstacles"] = obstacles
    if "collision" in doc:
        col = doc["collision"]
        for i, pair in enumerate(col.get("allow", [])):
            if pair[0] == pair[1]:
                raise fail(("collision", "allow", i), f"{show(pair)}: a pair names two different solids")
        out["collision"] = {k: col[k] for k in ("margin", "allow") if k in col}
    floor = _floor(doc, base, fail)
    if floor is not ...:
        out["floor"] = floor
    return out


def add_to_scenario(scenario: Dict[str, Any], solids: Mapping[str, Any]) -> None:
    """Puts the keys of :func:`scenario_solids` into the core scenario mapping ``scenario``."""
    for k, v in solids.items():
        if k == "body":
            scenario["workpiece"]["body"] = v
        else:
            scenario[k] = v

