"""The cell as solids in job files (issue 13 item 1): the issue's keys, poses converted from the cell frame
into the robot base frame, and every bad solid one line naming its field (item 6)."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Callable, Dict, List

import numpy as np
import pytest
import yaml

from racingline.job import JobError, load_job
from racingline.job.frames import pose

EXAMPLES = Path(__file__).resolve().parent.parent / "examples" / "jobs"

SOLIDS: Dict[str, Any] = {
    "obstacles": [
        # The issue's clamp bar, moved off the board (across it the border cannot be cut: the bar is 8 cm above it).
        {"name": "clamp-bar", "box": {"size": [0.03, 0.70, 0.10]}, "pose": {"xyz": [1.9, 0.95, 0.63], "rpy_deg": [0, 0, 0]}},
        {"name": "pipe", "cylinder": {"radius": 0.05, "length": 1.2}, "pose": {"xyz": [1.2, -0.8, 0.6]}},
        {"name": "ball", "sphere": {"radius": 0.1}, "pose": {"xyz": [1.0, 1.0, 1.6], "rpy_deg": [0, 0, 30]}},
    ],
    "collision": {"margin": 0.004, "allow": [["tool", "pipe"]]},
}


def cover_doc() -> Dict[str, Any]:
    d = yaml.safe_load((EXAMPLES / "plastic-cover.yaml").read_text())
    d["tool"]["radius"] = 0.012
    d["workpiece"]["body"] = {"box": {"size": [0.9, 0.5, 0.02]}, "pose": {"xyz": [0, 0, -0.011]}}
    return d


def scenario_of(doc: Dict[str, Any], base_dir: Path = EXAMPLES) -> Dict[str, Any]:
    return yaml.safe_load(load_job(doc, base_dir=base_dir).scenario_yaml)


def test_the_issues_keys_reach_the_scenario_unchanged_without_a_base():
    d = cover_doc()
    d.update(SOLIDS)
    s = scenario_of(d)
    assert s["tool_radius"] == 0.012
    assert s["workpiece"]["body"]["box"] == {"size": [0.9, 0.5, 0.02]}
    assert [o["name"] for o in s["obstacles"]] == ["clamp-bar", "pipe", "ball"]
    assert s["obstacles"][1]["cylinder"] == {"radius": 0.05, "length": 1.2}
    assert np.allclose(s["obstacles"][2]["pose"]["xyz"], [1.0, 1.0, 1.6])
    assert np.allclose(s["obstacles"][2]["pose"]["rpy_deg"], [0, 0, 30])
    assert s["collision"] == {"margin": 0.004, "allow": [["tool", "pipe"]]}
    assert "floor" not in s  # the core's default: z = 0 of the robot base


def test_obstacle_poses_and_the_floor_move_into_the_robot_base_frame():
    d = cover_doc()
    d.update(SOLIDS)
    base = {"xyz": [0.5, -0.2, 0.3], "rpy_deg": [0, 0, 40]}
    d["robot"] = {"preset": "kr30l16", "base": base}
    d["workpiece"]["origin"] = [2.3, 1.0, 0.8]  # reachable from the moved base
    d["floor"] = 0.0
    s = scenario_of(d)
    b = pose(base["xyz"], base["rpy_deg"])
    for o, written in zip(s["obstacles"], SOLIDS["obstacles"]):
        p = written.get("pose", {})
        cell = pose(p.get("xyz", [0, 0, 0]), p.get("rpy_deg", [0, 0, 0]))
        assert np.allclose(b @ pose(o["pose"]["xyz"], o["pose"]["rpy_deg"]), cell, atol=1e-9)
    assert s["floor"] == pytest.approx(-0.3)
    d["floor"] = None
    assert scenario_of(d)["floor"] is None


def test_a_mesh_file_is_resolved_against_the_job(tmp_path):
    # A closed tetrahedron of 100 mm edges, out of the robot's way.
    v = [(0, 0, 0), (100, 0, 0), (0, 100, 0), (0, 0, 100)]
    faces = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]
    facets = "".join("facet normal 0 0 0\n outer loop\n" + "".join(f"  vertex {x} {y} {z}\n" for x, y, z in
                     (v[i] for i in f)) + " endloop\nendfacet\n" for f in faces)
    (tmp_path / "fixture.stl").write_text(f"solid x\n{facets}endsolid x\n")
    d = cover_doc()
    d["obstacles"] = [{"name": "fixture", "mesh": {"file": "fixture.stl", "scale": 0.001},
                       "pose": {"xyz": [0.0, -2.0, 1.0]}}]
    s = scenario_of(d, tmp_path)
    assert s["obstacles"][0]["mesh"] == {"file": str((tmp_path / "fixture.stl").resolve()), "scale": 0.001}


def _obstacle(o: Dict[str, Any]) -> Callable[[Dict[str, Any]], None]:
    return lambda d: d.setdefault("obstacles", []).append(o)


def _set(*keys: Any, value: Any) -> Callable[[Dict[str, Any]], None]:
    def f(d: Dict[str, Any]) -> None:
        node = d
        for k in keys[:-1]:
            node = node[k]
        node[keys[-1]] = value
    return f


BOX = {"size": [0.1, 0.1, 0.1]}
BAD: List[Any] = [
    ("unknown shape", _obstacle({"name": "a", "cone": {"radius": 1}}),
     "obstacles[0].cone: unknown key; known: box, cylinder, mesh, name, pose, sphere"),
    ("no shape", _obstacle({"name": "a", "pose": {"xyz": [0, 0, 0]}}),
     "obstacles[0]: give exactly one shape key: box, cylinder, sphere or mesh"),
    ("two shapes", _obstacle({"name": "a", "box": BOX, "sphere": {"radius": 1}}),
     "obstacles[0]: give exactly one shape key: box, cylinder, sphere or mesh"),
    ("no name", _obstacle({"box": BOX}), "obstacles[0].name: missing (required)"),
    ("zero edge", _obstacle({"name": "a", "box": {"size": [0.1, 0, 0.1]}}), "obstacles[0].box.size[1]: 0: must be > 0"),
    ("negative radius", _obstacle({"name": "a", "cylinder": {"radius": -0.05, "length": 1}}),
     "obstacles[0].cylinder.radius: -0.05: must be > 0"),
    ("unknown pose key", _obstacle({"name": "a", "box": BOX, "pose": {"xyz": [0, 0, 0], "rpy": [0, 0, 0]}}),
     "obstacles[0].pose.rpy: unknown key; known: rpy_deg, xyz"),
    ("short xyz", _obstacle({"name": "a", "box": BOX, "pose": {"xyz": [0, 0]}}),
     "obstacles[0].pose.xyz: [0, 0]: needs exactly 3 items"),
    ("reserved name", _obstacle({"name": "floor", "box": BOX}),
     "obstacles[0].name: floor: reserved for the cell's own solids (tool, workpiece, floor, robot)"),
    ("missing mesh", _obstacle({"name": "a", "mesh": {"file": "nowhere.stl"}}),
     "obstacles[0].mesh.file: no such file: nowhere.stl (in {dir})"),
    ("mesh scale", _obstacle({"name": "a", "mesh": {"file": "x.stl", "scale": 0}}), "obstacles[0].mesh.scale: 0: must be > 0"),
    ("tool radius", _set("tool", "radius", value=0), "tool.radius: 0: must be > 0"),
    ("body shape", _set("workpiece", "body", value={"plate": {}}),
     "workpiece.body.plate: unknown key; known: box, cylinder, mesh, pose, sphere"),
    ("negative margin", _set("collision", value={"margin": -0.001}), "collision.margin: -0.001: must be >= 0"),
    ("unknown collision key", _set("collision", value={"marg": 1}), "collision.marg: unknown key; known: allow, margin"),
    ("allow a single", _set("collision", value={"allow": [["tool"]]}), "collision.allow[0]: [tool]: needs exactly 2 items"),
    ("allow a pair of one", _set("collision", value={"allow": [["tool", "tool"]]}),
     "collision.allow[0]: [tool, tool]: a pair names two different solids"),
    ("floor text", _set("floor", value="low"), "floor: low: must be a number or null"),
    ("tilted base floor", lambda d: d.update(robot={"preset": "kr30l16", "base": {"rpy_deg": [0, 10, 0]}}, floor=0.0),
     "floor: 0: the robot base is tilted (its z axis is [0.173648, 0, 0.984808] in the cell); give the floor as a box obstacle instead"),
]


@pytest.mark.parametrize("mutate,expected", [b[1:] for b in BAD], ids=[b[0] for b in BAD])
def test_every_bad_solid_gives_one_line_with_its_path(mutate, expected):
    d = cover_doc()
    mutate(d)
    with pytest.raises(JobError) as e:
        load_job(d, base_dir=EXAMPLES)
    msg = str(e.value)
    assert "\n" not in msg
    assert msg == "<job>: " + expected.replace("{dir}", str(EXAMPLES))


def test_duplicate_obstacle_names_are_refused():
    d = cover_doc()
    d["obstacles"] = [{"name": "a", "box": BOX}, {"name": "a", "sphere": {"radius": 0.1}}]
    with pytest.raises(JobError, match=r"^<job>: obstacles\[1\]\.name: a: already the name of obstacles\[0\]$"):
        load_job(d, base_dir=EXAMPLES)
