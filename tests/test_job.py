"""Job files (racingline.job): the shipped examples through the core's scenario parser and the c1 sequencer,
the plan-settings layout, frames (robot base, tool), the one-line path message of every kind of bad field,
JSON jobs, and CSV / DXF contours checked against their analytic areas and perimeters."""

from __future__ import annotations

import filecmp
import json
import math
from pathlib import Path
from typing import Any, Callable, Dict, List

import numpy as np
import pytest
import yaml

import racingline
from racingline.job import JOB_NAMES, OUTPUT_FORMATS, JobError, load_job, schema
from racingline.robot import PRESETS, Robot
from racingline.sequence import scenario_info

REPO = Path(__file__).resolve().parents[1]
EXAMPLES = REPO / "examples" / "jobs"
EXAMPLE_NAMES = ["plastic-cover", "dashboard-casing", "camera-inspection", "clamped-plate"]

ezdxf = pytest.importorskip("ezdxf")
jsonschema = pytest.importorskip("jsonschema")


def shoelace(v: np.ndarray) -> float:
    x, y = v[:, 0], v[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def ring_length(v: np.ndarray) -> float:
    return float(np.sum(np.linalg.norm(np.roll(v, -1, axis=0) - v, axis=1)))


def scenario_of(job) -> Dict[str, Any]:
    return yaml.safe_load(job.scenario_yaml)


def cover_doc() -> Dict[str, Any]:
    return yaml.safe_load((EXAMPLES / "plastic-cover.yaml").read_text())


# -- the examples ------------------------------------------------------------------------------------------

@pytest.mark.parametrize("name", EXAMPLE_NAMES)
def test_every_example_loads_and_every_task_has_a_reachable_entry(name, tmp_path):
    job = load_job(EXAMPLES / f"{name}.yaml")
    assert job.name == name and job.source == str(EXAMPLES / f"{name}.yaml")
    assert job.base_dir == EXAMPLES
    jsonschema.validate(yaml.safe_load((EXAMPLES / f"{name}.yaml").read_text()), schema())
    # The core's own parser reads the scenario, and the c1 sequencer finds an entry for every task that
    # the independent check accepts.
    path = tmp_path / "scenario.yaml"
    path.write_text(job.scenario_yaml)
    info = scenario_info(path)
    assert [t["name"] for t in info["tasks"]] == job.task_names
    result = racingline.sequence(path, strategy="c1", metric="time")
    assert sorted(e.name for e in result.entries) == sorted(job.task_names)
    assert racingline.verify_sequence(path, result) is None
    assert len(job.settings["tasks"]) == len(job.task_names)


def test_plastic_cover_job_is_the_builtin_scenario():
    job = load_job(EXAMPLES / "plastic-cover.yaml")
    mine = scenario_info("plastic-cover")
    theirs = racingline._core.scenario_info(job.scenario_yaml, text=True)
    assert [t["name"] for t in theirs["tasks"]] == [t["name"] for t in mine["tasks"]]
    for a, b in zip(theirs["tasks"], mine["tasks"]):
        if a["name"] == "rectangle-140x80":
            # The job rounds the rectangle's corners (10 mm): 4 quarter circles replace 4 corners.
            assert a["length_m"] == pytest.approx(b["length_m"] - (8 - 2 * math.pi) * 0.01, rel=1e-12)
        else:
            assert a["length_m"] == pytest.approx(b["length_m"], rel=1e-12)
    builtin = yaml.safe_load((REPO / "crates/racingline/data/scenarios/plastic-cover.yaml").read_text())
    sc = scenario_of(job)
    assert sc["workpiece"] == {"origin": [1.9, 0.0, 0.5], "rpy_deg": [0.0, 0.0, 0.0]}
    assert sc["tool_length"] == builtin["tool_length"] and sc["robot"] == builtin["robot"]
    for t, b in zip(sc["tasks"], builtin["tasks"]):
        assert t["tolerance"] == b.get("tolerance", builtin["defaults"]["tolerance"])
        assert t["window_deg"] == builtin["defaults"]["window_deg"]
    # Speeds of 0.03-0.1 m/s (within A6's acceleration bound on the small holes): 1-2 minutes of processing.
    lengths = [t["length_m"] for t in theirs["tasks"]]
    total = sum(l / s["speed"] for l, s in zip(lengths, job.settings["tasks"]))
    assert 30.0 < total < 120.0


def test_dashboard_job_matches_the_builtin_contours_within_the_chord_tolerance():
    job = load_job(EXAMPLES / "dashboard-casing.yaml")
    theirs = {t["name"]: t["length_m"] for t in racingline._core.scenario_info(job.scenario_yaml, text=True)["tasks"]}
    builtin = {t["name"]: t["length_m"] for t in racingline._core.scenario_info("dashboard-casing")["tasks"]}
    same = {"cutout-1": "radio", "cutout-2": "glovebox", "cutout-3": "hazard-switch",
            "instrument-cluster": "instrument-cluster", "border": "border", "vent-2": "vent-2"}
    for mine, ref in same.items():
        # Chords are shorter than their arcs: at most ~0.3 % for 10-degree chords, far less at 0.1 mm.
        assert theirs[mine] <= builtin[ref] + 1e-12 and theirs[mine] == pytest.approx(builtin[ref], rel=4e-3), mine
    assert "tasks[2].dxf (contour 2 of 3: ARC" in job.task_origins[3]


def test_packaged_job_is_the_example_and_loads_by_name():
    assert "plastic-cover" in JOB_NAMES
    packaged = Path(racingline.job.loader.__file__).parent.parent / "data" / "jobs" / "plastic-cover.yaml"
    assert filecmp.cmp(packaged, EXAMPLES / "plastic-cover.yaml", shallow=False)
    by_name, by_path = load_job("plastic-cover"), load_job(EXAMPLES / "plastic-cover.yaml")
    assert by_name.settings == by_path.settings and by_name.task_names == by_path.task_names
    assert scenario_of(by_name) == scenario_of(by_path)


def test_published_schema_is_the_packaged_one_and_lists_the_cores_names():
    assert json.loads((REPO / "docs" / "job-schema.json").read_text()) == schema()
    jsonschema.Draft202012Validator.check_schema(schema())
    assert schema()["$defs"]["preset"]["enum"] == list(PRESETS)
    assert schema()["properties"]["plan"]["properties"]["strategy"]["enum"] == list(racingline.STRATEGY_NAMES)
    assert schema()["properties"]["output"]["properties"]["formats"]["items"]["enum"] == list(OUTPUT_FORMATS)


def test_the_annotated_example_of_the_docs_loads(tmp_path):
    text = (REPO / "docs" / "job-format.md").read_text()
    block = text.split("```yaml\n", 1)[1].split("```", 1)[0]
    data = tmp_path / "data"
    data.mkdir()
    for f in ("dashboard-cutouts.dxf", "instrument-cluster.csv"):
        (data / f).write_bytes((EXAMPLES / "data" / f).read_bytes())
    (tmp_path / "job.yaml").write_text(block)
    job = load_job(tmp_path / "job.yaml")
    assert len(job.task_names) >= 6
    assert {t["name"] for t in job.settings["tasks"]} == set(job.task_names)


# -- settings ----------------------------------------------------------------------------------------------

def test_settings_have_exactly_the_contracts_keys_and_defaults():
    d = {"name": "m", "robot": "kr30l16", "tool": {"length": 0.25}, "workpiece": {"origin": [1.9, 0, 0.5]},
         "defaults": {"orientation": {"a": [30, 150], "b": [-15, 15], "c": [-5, 5]}, "duration": 4.0},
         "tasks": [{"circle": {"center": [0, 0], "radius": 0.05}},
                   {"circle": {"center": [0.2, 0], "radius": 0.05}, "speed": 0.05, "law": {"type": "min-jerk"}},
                   {"point": {"at": [0.1, 0.1, 0]}},
                   {"segment": {"from": [0, -0.1, 0], "to": [0.2, -0.1, 0]},
                    "law": {"type": "sampled", "t": [0, 0.3, 0.7, 1], "s": [0, 0.2, 0.8, 1]}}]}
    job = load_job(d)
    s = job.settings
    assert set(s) == {"strategy", "metric", "seed", "time_limit", "frequency", "sequence", "smooth", "tasks",
                      "slow_down", "effective_weight"}
    assert (s["strategy"], s["metric"], s["seed"], s["time_limit"], s["frequency"]) == ("c1-c2", "time", 0, None, 100.0)
    assert s["slow_down"] == 1.0 and s["effective_weight"] is None
    assert s["sequence"] == {"iterations": None, "time_limit": None}
    assert s["smooth"] == {"enabled": True, "vias": None, "iterations": None, "time_limit": None}
    assert json.loads(json.dumps(s)) == s
    assert job.task_names == ["circle-1", "circle-2", "point-1", "segment-1"]
    t = s["tasks"]
    assert all(set(x) == {"name", "speed", "duration", "dwell", "law"} for x in t)
    trapezoid = {"type": "trapezoidal", "accel": 0.2, "decel": 0.2, "blend": 0.5}
    assert (t[0]["speed"], t[0]["duration"], t[0]["law"]) == (None, 4.0, trapezoid)
    assert (t[1]["speed"], t[1]["duration"], t[1]["law"]) == (0.05, None, {"type": "min-jerk"})
    assert (t[2]["speed"], t[2]["duration"], t[2]["dwell"]) == (None, None, 0.0)
    assert t[3]["law"] == {"type": "sampled", "t": [0.0, 0.3, 0.7, 1.0], "s": [0.0, 0.2, 0.8, 1.0]}
    assert job.outputs == list(OUTPUT_FORMATS) and job.robot is None and job.source is None
    d["plan"] = {"strategy": "c1+c2", "metric": "cspace", "seed": 7, "time_limit": 30, "effective": "nominal",
                 "slow_down": 2.5, "effective_weight": 0.002,
                 "sequence": {"iterations": 5, "time_limit": 2}, "smooth": {"vias": 8, "iterations": 3,
                                                                            "time_limit": 1.5, "frequency": 250}}
    d["output"] = {"formats": ["png", "json"]}
    job = load_job(d)
    s = job.settings
    top = (s["strategy"], s["metric"], s["seed"], s["time_limit"], s["frequency"])
    assert top == ("c1+c2", "cspace", 7, 30.0, 250.0) and s["slow_down"] == 2.5
    assert s["effective_weight"] == 0.002
    assert s["sequence"] == {"iterations": 5, "time_limit": 2.0}
    assert s["smooth"] == {"enabled": False, "vias": 8, "iterations": 3, "time_limit": 1.5}
    assert job.outputs == ["json", "png"]


def test_orientation_merges_per_angle_and_angles_become_radians():
    d = cover_doc()
    d["tasks"][4]["orientation"] = {"a": [60, 120]}
    d["tasks"][4]["slot"]["angle_deg"] = 30
    d["tasks"][3] = {"name": "rectangle-140x80", "rectangle": {"center": [0.0, 0.05], "width": 0.14, "height": 0.08,
                                                            "angle_deg": -45}, "speed": 0.03}
    sc = scenario_of(load_job(d, base_dir=EXAMPLES))
    assert sc["tasks"][4]["window_deg"] == {"a": [60.0, 120.0], "b": [-15.0, 15.0], "c": [-5.0, 5.0]}
    assert sc["tasks"][4]["curve"]["angle"] == pytest.approx(math.pi / 6, abs=1e-15)
    assert sc["tasks"][3]["curve"] == {"type": "rounded_rectangle", "center": [0.0, 0.05], "width": 0.14,
                                       "height": 0.08, "corner_radius": 0.0, "angle": pytest.approx(-math.pi / 4)}


# -- frames: base and tool ---------------------------------------------------------------------------------

def test_robot_base_moves_the_workpiece_into_the_base_frame_and_the_tcp_is_the_tool_tip(tmp_path):
    d = cover_doc()
    d["robot"] = {"preset": "kr30l16", "base": {"xyz": [0.4, -0.3, 0.2], "rpy_deg": [0, 0, 25]}}
    d["workpiece"] = {"origin": [2.0, 0.5, 0.7], "rpy_deg": [0, 0, 25]}
    job = load_job(d, base_dir=EXAMPLES)
    assert job.robot is not None
    path = tmp_path / "s.yaml"
    path.write_text(job.scenario_yaml)
    r = racingline.sequence(path, strategy="c1", metric="time")
    assert racingline.verify_sequence(path, r) is None
    base = job.robot.base
    for e in r.entries:
        world = base[:3, :3] @ e.point + base[:3, 3]
        # The TCP of the job's robot (tool on the flange, robot on its base) is the tool tip in the cell.
        assert np.allclose(job.robot.fk(e.q)[:3, 3], world, atol=1e-9)
    # The board centre in the base frame: R(-25 deg) (p - b).
    c, s = math.cos(math.radians(25)), math.sin(math.radians(25))
    dx, dy = 2.0 - 0.4, 0.5 + 0.3
    origin = scenario_of(job)["workpiece"]["origin"]
    assert origin == pytest.approx([c * dx + s * dy, -s * dx + c * dy, 0.5], abs=1e-12)
    assert scenario_of(job)["workpiece"]["rpy_deg"] == pytest.approx([0, 0, 0], abs=1e-12)


def test_robot_file_of_a_preset_is_accepted_and_other_models_are_refused(tmp_path):
    (tmp_path / "kr30.yaml").write_text(Robot.preset("kr30l16").to_yaml())
    d = cover_doc()
    d["robot"] = {"file": "kr30.yaml"}
    job = load_job(d, base_dir=tmp_path)
    assert scenario_of(job)["robot"] == "kr30l16" and job.robot is not None
    q = np.radians([10, -80, 100, 20, 45, -30])
    tip = Robot.preset("kr30l16").fk_flange(q) @ np.array([0.25, 0, 0, 1])  # KUKA flange: x out of it
    assert np.allclose(job.robot.fk(q)[:3, 3], tip[:3], atol=1e-12)
    # A model that matches no preset goes into the scenario inline, in the base frame and without a tool.
    other = Robot.preset("kr30l16").to_yaml().replace("max: [185,", "max: [170,")
    (tmp_path / "other.yaml").write_text(other.replace("base: {xyz: [0, 0, 0]", "base: {xyz: [0, 0, 0.5]"))
    d["robot"] = {"file": "other.yaml"}
    job = load_job(d, base_dir=tmp_path)
    inline = scenario_of(job)["robot"]
    assert isinstance(inline, dict) and "base" not in inline and "tool" not in inline
    assert inline["joint_limits"]["max"][0] == 170
    assert np.allclose(job.robot.base[:3, 3], [0, 0, 0.5]) and np.allclose(np.degrees(job.robot.upper_limits[0]), 170)
    (tmp_path / "bad.yaml").write_text("name: x\nopw: {a1: 1}\n")
    d["robot"] = {"file": "bad.yaml"}
    with pytest.raises(JobError, match=r"^<job>: robot.file: .*bad.yaml"):
        load_job(d, base_dir=tmp_path)


# -- bad fields: one line with the path ---------------------------------------------------------------------

def _set(*keys: Any, value: Any) -> Callable[[Dict[str, Any]], None]:
    def f(d: Dict[str, Any]) -> None:
        node = d
        for k in keys[:-1]:
            node = node[k]
        node[keys[-1]] = value
    return f


def _add(task: Dict[str, Any]) -> Callable[[Dict[str, Any]], None]:
    return lambda d: d["tasks"].append(task)


PRESET_LIST = ", ".join(PRESETS)
BAD: List[Any] = [
    ("window order", _set("tasks", 3, "orientation", value={"a": [150, 30]}),
     "tasks[3].orientation.a: [150, 30]: lower bound must not exceed upper bound"),
    ("window order in defaults", _set("defaults", "orientation", "c", value=[5, -5]),
     "defaults.orientation.c: [5, -5]: lower bound must not exceed upper bound"),
    ("window span", _set("tasks", 2, "orientation", value={"b": [-200, 200]}),
     "tasks[2].orientation.b: [-200, 200]: span must not exceed 360 deg"),
    ("polar angle range", _set("tasks", 0, "orientation", value={"a": [-10, 100]}),
     "tasks[0].orientation.a: [-10, 100]: the polar angle must lie within [0, 180] deg"),
    ("wrong type", _set("tasks", 1, "speed", value="fast"), "tasks[1].speed: fast: must be a number"),
    ("wrong type list", _set("workpiece", "origin", value=[1, "x", 0]),
     "workpiece.origin[1]: x: must be a number"),
    ("negative speed", _set("tasks", 1, "speed", value=-0.1), "tasks[1].speed: -0.1: must be > 0"),
    ("negative tool", _set("tool", "length", value=-0.25), "tool.length: -0.25: must be >= 0"),
    ("unknown key", _set("tasks", 1, "radus", value=3),
     "tasks[1].radus: unknown key; known: circle, csv, direction, duration, dwell, dxf, law, name, orientation, "
     "point, polyline, rectangle, rounded_rectangle, segment, slot, speed, tolerance"),
    ("unknown top key", _set("plann", value={}), "plann: unknown key; known: collision, defaults, floor, home_deg, "
                                                 "name, obstacles, output, plan, robot, tasks, tool, workpiece"),
    ("unknown strategy", _set("plan", "strategy", value="c3"), "plan.strategy: c3: must be one of c1, c1-c2, c1+c2"),
    ("unknown metric", _set("plan", "metric", value="jerk"), "plan.metric: jerk: must be one of time, cspace"),
    ("unknown law", _set("defaults", "law", value={"type": "cubic"}),
     "defaults.law.type: cubic: must be one of trapezoidal, min-jerk, sampled"),
    ("unknown preset", _set("robot", value="kr99"), f"robot: kr99: must be one of {PRESET_LIST}"),
    ("unknown preset in mapping", _set("robot", value={"preset": "kr99"}),
     f"robot.preset: kr99: must be one of {PRESET_LIST}"),
    ("robot without model", _set("robot", value={"base": {"xyz": [0, 0, 0]}}),
     "robot: give exactly one of preset, file, urdf"),
    ("short vector", _set("robot", value={"preset": "kr30l16", "base": {"xyz": [1, 2]}}),
     "robot.base.xyz: [1, 2]: needs exactly 3 items"),
    ("missing robot file", _set("robot", value={"file": "nope.yaml"}),
     "robot.file: no such file: nope.yaml (in {dir})"),
    ("missing dxf", _add({"dxf": {"file": "x.dxf"}, "name": "d"}), "tasks[6].dxf.file: no such file: x.dxf (in {dir})"),
    ("missing csv", _add({"csv": {"file": "p.csv"}}), "tasks[6].csv.file: no such file: p.csv (in {dir})"),
    ("empty tasks", _set("tasks", value=[]), "tasks: []: needs at least 1 item"),
    ("missing tasks", lambda d: d.pop("tasks"), "tasks: missing (required)"),
    ("no geometry", _add({"name": "q"}), "tasks[6]: give exactly one geometry key: circle, rectangle, "
                                         "rounded_rectangle, slot, polyline, csv, dxf, segment or point"),
    ("two geometries", _add({"circle": {"center": [0, 0], "radius": 0.01},
                             "slot": {"center": [0, 0], "length": 0.1, "width": 0.01}}),
     "tasks[6]: give exactly one geometry key: circle, rectangle, rounded_rectangle, slot, polyline, csv, dxf, "
     "segment or point"),
    ("tolerance radius missing", _set("tasks", 0, "tolerance", value={"type": "disk"}),
     "tasks[0].tolerance.radius: missing (required)"),
    ("tolerance extent with disk", _set("tasks", 0, "tolerance", value={"type": "disk", "radius": 0.1,
                                                                         "extent": [1, 1, 1]}),
     "tasks[0].tolerance.extent: not allowed with type disk"),
    ("tolerance shorthand", _set("tasks", 0, "tolerance", value="disk"),
     "tasks[0].tolerance: disk: must be none or a mapping {type: none|disk|sphere|box, ...}"),
    ("negative tolerance", _set("defaults", "tolerance", value={"type": "sphere", "radius": -0.001}),
     "defaults.tolerance.radius: -0.001: must be >= 0"),
    ("speed and duration", _set("tasks", 0, "duration", value=3), "tasks[0]: give speed or duration, not both"),
    ("no speed", lambda d: d["defaults"].pop("speed"),
     "tasks[1]: needs speed (m/s) or duration (s), in the task or in defaults"),
    ("dwell on a contour", _set("tasks", 0, "dwell", value=3), "tasks[0].dwell: dwell applies to point tasks only"),
    ("speed on a point", _add({"point": {"at": [0, 0, 0]}, "speed": 1}),
     "tasks[6].speed: a point task has no speed, duration, law or direction (it stands still for dwell s)"),
    ("law phases", _set("tasks", 1, "law", value={"type": "trapezoidal", "accel": 0.6, "decel": 0.6}),
     "tasks[1].law: accel 0.6 + decel 0.6 > 1: the phases must fit in the duration"),
    ("law fraction", _set("tasks", 1, "law", value={"type": "trapezoidal", "accel": 0}),
     "tasks[1].law.accel: 0: must be > 0"),
    ("sampled order", _set("tasks", 1, "law", value={"type": "sampled", "t": [0, 0.3, 0.2, 1],
                                                       "s": [0, 0.2, 0.8, 1]}),
     "tasks[1].law.t[2]: 0.2 after 0.3: must increase strictly"),
    ("sampled ends", _set("tasks", 1, "law", value={"type": "sampled", "t": [0, 0.3, 0.6, 2],
                                                      "s": [0, 0.2, 0.8, 1]}),
     "tasks[1].law.t: [0, 0.3, 0.6, 2]: must start at 0 and end at 1 (fractions)"),
    ("law key for another type", _set("tasks", 1, "law", value={"type": "min-jerk", "accel": 0.3}),
     "tasks[1].law.accel: not allowed with law type min-jerk"),
    ("duplicate name", _set("tasks", 1, "name", value="border"), "tasks[1].name: border: already the name of tasks[0]"),
    ("not finite", _set("tasks", 1, "circle", "radius", value=float("nan")),
     "tasks[1].circle.radius: nan: must be a finite number"),
    ("corner radius", _add({"rounded_rectangle": {"center": [0, 0], "width": 0.1, "height": 0.05,
                                                  "corner_radius": 0.03}}),
     "tasks[6].rounded_rectangle.corner_radius: 0.03: must not exceed half the smaller side (0.025)"),
    ("self-intersecting", _add({"polyline": {"vertices": [[0, 0], [0.1, 0.1], [0.1, 0], [0, 0.1]]}}),
     "tasks[6].polyline.vertices[2]: [0.1, 0]: the edge from here crosses the edge from "
     "tasks[6].polyline.vertices[0] (self-intersecting)"),
    ("unreachable", _set("tasks", 2, "circle", "center", value=[5, 0]),
     "tasks[2] (hole-d80): the robot cannot reach this task anywhere inside its window and joint limits"),
    ("home outside limits", _set("home_deg", value=[0, -140, 90, 0, 0, 0]),
     "home_deg[1]: -140: outside the joint limits [-135, 35] deg of axis 2 of KUKA KR 30 L16"),
    ("home length", _set("home_deg", value=[0, -90, 90, 0, 0]), "home_deg: [0, -90, 90, 0, 0]: needs exactly 6 items"),
    ("unknown format", _set("output", "formats", value=["json", "pdf"]),
     "output.formats[1]: pdf: must be one of json, csv, ros, krl, rapid, urscript, report, png"),
    ("format twice", _set("output", "formats", value=["json", "json"]), "output.formats: json is listed twice"),
    ("seed not whole", _set("plan", "seed", value=1.5), "plan.seed: 1.5: must be a whole number"),
    ("seed a boolean", _set("plan", "seed", value=True), "plan.seed: true: must be a whole number"),
    ("zero normal", _add({"segment": {"from": [0, 0, 0], "to": [0.1, 0, 0], "normal": [0, 0, 0]}}),
     "tasks[6].segment.normal: [0, 0, 0]: must be a non-zero direction"),
    ("normal along the segment", _add({"segment": {"from": [0, 0, 0], "to": [0, 0, 0.1]}}),
     "tasks[6].segment.normal: [0, 0, 1]: must not be parallel to the segment"),
    ("segment of no length", _add({"segment": {"from": [0, 0, 0], "to": [0, 0, 0]}}),
     "tasks[6].segment.to: [0, 0, 0]: must differ from `from`"),
    ("reference along the normal", _add({"point": {"at": [0, 0, 0], "reference": [0, 0, 2]}}),
     "tasks[6].point.reference: [0, 0, 2]: must not be parallel to the normal"),
    ("not a task", _set("tasks", 0, value="circle"), "tasks[0]: circle: must be a mapping"),
    ("robot a number", _set("robot", value=5), "robot: 5: must be a preset name or a mapping with `preset` or `file`"),
]


@pytest.mark.parametrize("mutate,expected", [b[1:] for b in BAD], ids=[b[0] for b in BAD])
def test_every_bad_field_gives_one_line_with_its_path(mutate, expected):
    d = cover_doc()
    mutate(d)
    with pytest.raises(JobError) as e:
        load_job(d, base_dir=EXAMPLES)
    msg = str(e.value)
    assert "\n" not in msg
    assert msg == "<job>: " + expected.replace("{dir}", str(EXAMPLES))


def test_errors_name_the_file_and_bad_syntax_its_line(tmp_path):
    d = cover_doc()
    d["tasks"][3]["orientation"] = {"a": [150, 30]}
    p = tmp_path / "job.yaml"
    p.write_text(yaml.safe_dump(d))
    with pytest.raises(JobError, match=r"^.*job\.yaml: tasks\[3\]\.orientation\.a: \[150, 30\]: lower bound must not exceed upper bound$"):
        load_job(p)
    p.write_text("name: x\ntasks: [a, b\n")
    with pytest.raises(JobError, match=r"job\.yaml: line 3: not valid YAML"):
        load_job(p)
    with pytest.raises(JobError, match=r"^missing\.yaml: no such job file; packaged jobs: plastic-cover"):
        load_job("missing.yaml")
    p.write_text("- 1\n")
    with pytest.raises(JobError, match=r"job\.yaml: \(job\): a list: a job file must be a mapping$"):
        load_job(p)


def test_schema_alone_rejects_every_structural_mistake():
    """The published schema is what the loader checks first: each structural bad case fails it too."""
    v = jsonschema.Draft202012Validator(schema())
    structural = [b for b in BAD if b[0] in {"wrong type", "negative speed", "unknown key", "unknown strategy",
                                             "unknown law", "unknown preset", "empty tasks", "no geometry",
                                             "two geometries", "tolerance extent with disk", "speed and duration",
                                             "dwell on a contour", "speed on a point", "format twice"}]
    assert len(structural) == 14
    for name, mutate, _ in structural:
        d = cover_doc()
        mutate(d)
        assert not v.is_valid(d), name
    assert v.is_valid(cover_doc())


def test_a_json_job_is_accepted(tmp_path):
    d = cover_doc()
    (tmp_path / "cover.json").write_text(json.dumps(d, indent=1))
    a, b = load_job(tmp_path / "cover.json"), load_job(EXAMPLES / "plastic-cover.yaml")
    assert a.settings == b.settings and a.task_names == b.task_names and scenario_of(a) == scenario_of(b)
    (tmp_path / "bad.json").write_text('{"name": "x",}')
    with pytest.raises(JobError, match=r"bad\.json: line 1: not valid JSON"):
        load_job(tmp_path / "bad.json")


# -- CSV contours ------------------------------------------------------------------------------------------

def _csv_job(tmp_path: Path, text: str, **csv: Any) -> Any:
    (tmp_path / "pts.csv").write_text(text)
    d = cover_doc()
    d["tasks"] = [{"name": "c", "csv": {"file": "pts.csv", **csv}}]
    return load_job(d, base_dir=tmp_path)


def test_csv_contour_in_mm_with_header_is_turned_counter_clockwise(tmp_path):
    # A 100 x 60 mm rectangle written clockwise, the first point repeated at the end.
    job = _csv_job(tmp_path, "# comment\nY_mm;X_mm\n30;-50\n30;50\n-30;50\n-30;-50\n30;-50\n",
                   columns=["x_mm", "y_mm"], scale=0.001, offset=[0.1, 0.0])
    v = np.array(scenario_of(job)["tasks"][0]["curve"]["vertices"])
    assert v.shape == (4, 2)
    assert shoelace(v) == pytest.approx(0.1 * 0.06, rel=1e-12)   # > 0: counter-clockwise
    assert ring_length(v) == pytest.approx(0.32, rel=1e-12)
    assert np.allclose(v.mean(axis=0), [0.1, 0.0])


def test_csv_bad_row_names_the_line(tmp_path):
    with pytest.raises(JobError, match=r"^<job>: tasks\[0\]\.csv\.file: pts\.csv:4: 'abc' is not a finite number$"):
        _csv_job(tmp_path, "x,y\n0,0\n0.1,0\nabc,0.1\n")
    with pytest.raises(JobError, match=r"^<job>: tasks\[0\]\.csv\.columns: z: no such column in pts\.csv; "
                                       r"columns: x, y$"):
        _csv_job(tmp_path, "x,y\n0,0\n0.1,0\n0,0.1\n", columns=["x", "z"])
    with pytest.raises(JobError, match=r"^<job>: tasks\[0\]\.csv\.file: pts\.csv: 2 points; a closed "
                                       r"contour needs at least 3$"):
        _csv_job(tmp_path, "0,0\n0.1,0\n")


# -- DXF contours ------------------------------------------------------------------------------------------

def _dxf_job(tmp_path: Path, build: Callable[[Any], None], units: int = 6, **dxf: Any) -> Any:
    doc = ezdxf.new("R2010")
    doc.header["$INSUNITS"] = units
    build(doc.modelspace())
    doc.saveas(tmp_path / "d.dxf")
    d = cover_doc()
    d["tasks"] = [{"name": "cut", "dxf": {"file": "d.dxf", **dxf}}]
    return load_job(d, base_dir=tmp_path)


def _stadium_distance(p: np.ndarray, length: float, width: float) -> float:
    """Distance of p from the stadium boundary (centre 0, straight part along x)."""
    half = (length - width) / 2
    x = np.clip(p[0], -half, half)
    return abs(math.hypot(p[0] - x, p[1]) - width / 2)


def test_dxf_circle_bulged_polyline_and_line_chain_give_the_expected_contours(tmp_path):
    L, W, s = 0.16, 0.05, 0.04   # stadium overall length and width, square side, m
    half = (L - W) / 2

    def build(msp):
        msp.add_circle((-0.2, 0.1), 0.05)
        # Stadium as a closed LWPOLYLINE: two straight edges and two half-circle bulges (bulge 1).
        msp.add_lwpolyline([(-half, -W / 2, 0), (half, -W / 2, 1), (half, W / 2, 0), (-half, W / 2, 1)],
                           format="xyb", close=True)
        # A square as four LINEs, out of order and partly reversed.
        a, b, c, e = (0.2, 0.0), (0.2 + s, 0.0), (0.2 + s, s), (0.2, s)
        msp.add_line(c, b)
        msp.add_line(a, b)
        msp.add_line(e, a)
        msp.add_line(c, e)
        msp.add_line((1, 1), (1.2, 1))  # an open line: left out

    tol = 5e-5
    job = _dxf_job(tmp_path, build, chord_tolerance=tol)
    assert job.task_names == ["cut-1", "cut-2", "cut-3"]
    sc = scenario_of(job)["tasks"]
    assert sc[0]["curve"] == {"type": "circle", "center": [-0.2, 0.1], "radius": 0.05}
    v = np.array(sc[1]["curve"]["vertices"])
    exact_area, exact_length = (L - W) * W + math.pi * W * W / 4, 2 * (L - W) + math.pi * W
    # Inscribed chords: the area and the length fall short of the stadium's by little.
    assert 0 < exact_area - shoelace(v) < tol * math.pi * W
    assert 0 < exact_length - ring_length(v) < 1e-3 * exact_length
    assert max(_stadium_distance(p, L, W) for p in v) < 1e-12        # every vertex is on the curve
    mids = (v + np.roll(v, -1, axis=0)) / 2
    assert max(_stadium_distance(p, L, W) for p in mids) <= tol + 1e-12  # no chord farther than tol
    sq = np.array(sc[2]["curve"]["vertices"])
    assert sq.shape == (4, 2) and shoelace(sq) == pytest.approx(s * s, rel=1e-12)
    assert ring_length(sq) == pytest.approx(4 * s, rel=1e-12)
    # The core agrees on the lengths.
    lengths = [t["length_m"] for t in racingline._core.scenario_info(job.scenario_yaml, text=True)["tasks"]]
    assert lengths == pytest.approx([2 * math.pi * 0.05, ring_length(v), 4 * s], rel=1e-12)


def test_dxf_chain_of_lines_and_arcs_in_mm_and_layer_filter(tmp_path):
    def build(msp):
        # A 40 x 20 mm slot: two lines and two half-circle ARCs, on layer CUT; a circle on layer NOTES.
        msp.add_line((-10, -10), (10, -10), dxfattribs={"layer": "CUT"})
        msp.add_arc((10, 0), 10, -90, 90, dxfattribs={"layer": "CUT"})
        msp.add_line((-10, 10), (10, 10), dxfattribs={"layer": "CUT"})
        msp.add_arc((-10, 0), 10, 90, 270, dxfattribs={"layer": "CUT"})
        msp.add_circle((0, 0), 100, dxfattribs={"layer": "NOTES"})

    job = _dxf_job(tmp_path, build, units=4, layer="CUT")
    v = np.array(scenario_of(job)["tasks"][0]["curve"]["vertices"])
    assert job.task_names == ["cut"]
    # The default chord tolerance, 0.1 mm: the area lost is at most tolerance x arc length.
    tol, arcs = racingline.job.contours.DEFAULT_CHORD_TOLERANCE, 2 * math.pi * 0.01
    assert 0 < 0.02 * 0.02 + math.pi * 0.01**2 - shoelace(v) < tol * arcs
    # A chord of angle t is shorter than its arc by the fraction ~t^2/24, and t^2 ~ 8 tol / r.
    assert 0 < 0.04 + arcs - ring_length(v) < arcs * tol / 0.01 / 3
    with pytest.raises(JobError, match=r"^<job>: tasks\[0\]\.dxf\.layer: HOLES: no entity of d\.dxf is on this "
                                       r"layer; layers: CUT, NOTES$"):
        _dxf_job(tmp_path, build, units=4, layer="HOLES")


def test_dxf_without_closed_contours_or_units_is_refused(tmp_path):
    def open_lines(msp):
        msp.add_line((0, 0), (0.1, 0))
        msp.add_line((0.1, 0), (0.1, 0.1))

    with pytest.raises(JobError, match=r"^<job>: tasks\[0\]\.dxf\.file: d\.dxf: no closed contour \(found 2 entities"):
        _dxf_job(tmp_path, open_lines)
    with pytest.raises(JobError, match=r"^<job>: tasks\[0\]\.dxf\.scale: d\.dxf has no length unit \(\$INSUNITS = 0\)"):
        _dxf_job(tmp_path, lambda m: m.add_circle((0, 0), 50), units=0)
    job = _dxf_job(tmp_path, lambda m: m.add_circle((0, 0), 50), units=0, scale=0.001)
    assert scenario_of(job)["tasks"][0]["curve"]["radius"] == pytest.approx(0.05)


def test_dxf_old_style_polyline_and_full_ellipse(tmp_path):
    def build(msp):
        # A 2-D POLYLINE drawn clockwise: a 0.1 m square whose right edge bulges out by a half circle.
        pl = msp.add_polyline2d([(0, 0.1), (0.1, 0.1), (0.1, 0), (0, 0)], close=True)
        pl.vertices[1].dxf.bulge = -1.0   # clockwise half circle from (0.1, 0.1) to (0.1, 0)
        msp.add_ellipse((0.5, 0), major_axis=(0.1, 0), ratio=0.5)

    job = _dxf_job(tmp_path, build, chord_tolerance=2e-5)
    v, e = (np.array(t["curve"]["vertices"]) for t in scenario_of(job)["tasks"])
    half_disk = math.pi * 0.05**2 / 2
    assert 0 < 0.01 + half_disk - shoelace(v) < 2e-5 * math.pi * 0.05   # turned counter-clockwise
    assert v[:, 0].max() == pytest.approx(0.15, abs=2e-5)
    assert shoelace(e) == pytest.approx(math.pi * 0.1 * 0.05, rel=1e-3)


def test_yaml_exponents_are_numbers_and_mappings_must_be_json_like(tmp_path):
    p = tmp_path / "job.yaml"
    p.write_text((EXAMPLES / "plastic-cover.yaml").read_text().replace("  speed: 0.05 ", "  speed: 5e-2 "))
    assert "speed: 5e-2 " in p.read_text()
    assert load_job(p).settings["tasks"][1]["speed"] == 0.05
    d = cover_doc()
    d["tasks"][1]["speed"] = object()
    with pytest.raises(JobError, match=r"^<job>: \(job\): not a JSON-like document"):
        load_job(d)


def test_a_crossing_contour_from_a_file_names_its_vertices(tmp_path):
    with pytest.raises(JobError, match=r"^<job>: tasks\[0\]\.csv: vertex \[0\.1, 0\]: the edge from here crosses "
                                       r"the edge from vertex \[0, 0\] \(self-intersecting\)$"):
        _csv_job(tmp_path, "x,y\n0,0\n0.1,0.1\n0.1,0\n0,0.1\n")


@pytest.mark.parametrize("preset,origin,home", [("kr30l16", [1.6, 0.2, 0.4], [0, -90, 90, 0, 0, 0]),
                                                ("irb2400", [0.9, 0.1, 0.6], [0, 0, 0, 0, 30, 0])])
def test_the_job_robots_tcp_is_the_scenarios_tool_tip_for_both_flange_conventions(preset, origin, home, tmp_path):
    d = {"name": "p", "robot": {"preset": preset, "base": {"xyz": [0.1, 0.0, 0.0]}}, "tool": {"length": 0.2},
         "home_deg": home,
         "workpiece": {"origin": origin}, "defaults": {"orientation": {"a": [70, 110], "b": [-20, 20]}},
         "tasks": [{"point": {"at": [0, 0, 0]}}, {"point": {"at": [0.1, -0.1, 0], "normal": [0, -1, 1]}}]}
    job = load_job(d)
    assert job.robot.flange == Robot.preset(preset).flange
    path = tmp_path / "s.yaml"
    path.write_text(job.scenario_yaml)
    r = racingline.sequence(path, strategy="c1", metric="cspace")
    assert racingline.verify_sequence(path, r) is None and len(r.entries) == 2
    for e in r.entries:
        assert np.allclose(job.robot.fk(e.q)[:3, 3], e.point + [0.1, 0.0, 0.0], atol=1e-9)


# -- properties of the flattening ---------------------------------------------------------------------------

hypothesis = pytest.importorskip("hypothesis")
st = hypothesis.strategies


@hypothesis.settings(max_examples=200, deadline=None, derandomize=True)
@hypothesis.given(px=st.floats(-1, 1), py=st.floats(-1, 1), qx=st.floats(-1, 1), qy=st.floats(-1, 1),
                  bulge=st.floats(-3, 3).filter(lambda b: abs(b) > 1e-3), tol=st.floats(1e-5, 1e-2))
def test_a_flattened_bulge_lies_on_its_arc_within_the_chord_tolerance(px, py, qx, qy, bulge, tol):
    from racingline.job.contours import bulge_points

    p, q = np.array([px, py]), np.array([qx, qy])
    chord = float(np.linalg.norm(q - p))
    hypothesis.assume(chord > 1e-3)
    pts = np.array([p] + bulge_points((px, py), (qx, qy), bulge, tol))
    assert np.array_equal(pts[-1], q)
    # The arc of DXF bulge b: included angle 4 atan(b), radius chord / (2 |sin(2 atan b)|).
    theta = 4 * math.atan(bulge)
    radius = chord / (2 * abs(math.sin(theta / 2)))
    if len(pts) == 2:  # one chord: its sagitta is within the tolerance
        assert radius * (1 - math.cos(theta / 2)) <= tol * (1 + 1e-9)
        return
    # The circle through both ends and a middle point: every point is on it, and it has the bulge's radius.
    a, m, c = p, pts[len(pts) // 2], q
    d = 2 * (a[0] * (m[1] - c[1]) + m[0] * (c[1] - a[1]) + c[0] * (a[1] - m[1]))
    centre = np.array([
        (a @ a * (m[1] - c[1]) + m @ m * (c[1] - a[1]) + c @ c * (a[1] - m[1])) / d,
        (a @ a * (c[0] - m[0]) + m @ m * (a[0] - c[0]) + c @ c * (m[0] - a[0])) / d])
    assert np.allclose(np.linalg.norm(pts - centre, axis=1), radius, rtol=1e-7)
    mids = (pts[1:] + pts[:-1]) / 2
    assert np.all(radius - np.linalg.norm(mids - centre, axis=1) <= tol * (1 + 1e-9))
    # The points turn the included angle, in the bulge's sense.
    ang = np.unwrap(np.arctan2(pts[:, 1] - centre[1], pts[:, 0] - centre[0]))
    assert ang[-1] - ang[0] == pytest.approx(theta, abs=1e-7)


@hypothesis.settings(max_examples=100, deadline=None, derandomize=True)
@hypothesis.given(n=st.integers(3, 12), r0=st.floats(0.1, 2), seed=st.integers(0, 2**16), cw=st.booleans())
def test_a_cleaned_loop_is_counter_clockwise_with_the_same_area(n, r0, seed, cw):
    from racingline.job.contours import clean_loop

    rng = np.random.default_rng(seed)
    angles = np.sort(rng.uniform(0, 2 * math.pi, n))
    hypothesis.assume(np.min(np.diff(np.r_[angles, angles[0] + 2 * math.pi])) > 1e-2)
    radii = r0 * rng.uniform(0.5, 1.0, n)
    v = np.c_[radii * np.cos(angles), radii * np.sin(angles)]  # a star-shaped, simple polygon
    v = v[::-1] if cw else v
    # Repeated vertices and a closing vertex are dropped.
    noisy = [tuple(x) for x in np.repeat(v, 2, axis=0)] + [tuple(v[0])]
    out = np.array(clean_loop(noisy, 1e-12))
    assert shoelace(out) == pytest.approx(abs(shoelace(v)), rel=1e-9) and shoelace(out) > 0
    assert len(out) <= n
