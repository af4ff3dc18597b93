"""Component2 from Python: racingline.sequence on the built-in scenarios, Python-built scenarios, the
independent checks (written here with racingline.robot, not the core's verify), the CLI JSON schema and the
one-line errors of bad scenario files."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import racingline
from racingline.cli import main
from racingline.robot import Robot
from racingline.sequence import Scenario, Task, Tolerance, Window, scenario_info, sequence, verify_sequence

SCHEMA = {"strategy", "metric", "seconds", "order", "entries", "cartesian_m", "time_s", "cspace_rad"}
ENTRY = {"task", "k", "point", "angles_deg", "direction", "q", "q_exit"}


@pytest.fixture(scope="module")
def cover_c1():
    return sequence("plastic-cover", strategy="c1", metric="cspace")


@pytest.fixture(scope="module")
def cover_c2():
    return sequence("plastic-cover", strategy="c1-c2", metric="cspace", iterations=3)


def independent_check(r, tool_length=0.25):
    """Limits, FK(q_exit) = FK(q), tip at the reported point, and the three costs, with racingline.robot."""
    robot = Robot.preset("kr30l16")
    lo, hi = robot.lower_limits, robot.upper_limits
    q, qx = r.q, r.q_exit
    assert np.all(q >= lo - 1e-12) and np.all(q <= hi + 1e-12)
    assert np.all(qx >= lo - 1e-12) and np.all(qx <= hi + 1e-12)
    # tool0 (z out of the flange) = KUKA flange frame x Ry(+90 deg).
    to_tool0 = np.array([[0, 0, 1, 0], [0, 1, 0, 0], [-1, 0, 0, 0], [0, 0, 0, 1]], float)
    flange = np.array([robot.fk(row) @ to_tool0 for row in q])
    flange_x = np.array([robot.fk(row) @ to_tool0 for row in qx])
    assert np.allclose(flange, flange_x, atol=1e-9)
    tips = flange[:, :3, 3] + tool_length * flange[:, :3, 2]
    assert np.allclose(tips, r.points, atol=1e-6)
    pos = flange[:, :3, 3]
    cart = float(np.sum(np.linalg.norm(pos - np.roll(pos, -1, axis=0), axis=1)))
    nxt = np.roll(q, -1, axis=0)
    cspace = float(np.sum(np.linalg.norm(nxt - qx, axis=1)))
    time = float(sum(robot.ptp_time(a, b) for a, b in zip(qx, nxt)))
    assert math.isclose(cart, r.cartesian_m, rel_tol=1e-9)
    assert math.isclose(cspace, r.cspace_rad, rel_tol=1e-9)
    assert math.isclose(time, r.time_s, rel_tol=1e-9)


def test_builtins_and_info():
    assert racingline.SCENARIO_NAMES == ("plastic-cover", "dashboard-casing")
    info = scenario_info("dashboard-casing")
    assert len(info["tasks"]) == 15 and info["robot"] == "kr30l16" and info["tool_length"] == 0.25
    assert {t["kind"] for t in info["tasks"]} == {"contour"}


def test_c1_and_c1_c2_are_feasible_and_c2_is_better(cover_c1, cover_c2):
    for r in (cover_c1, cover_c2):
        assert sorted(r.order) == list(range(6))
        assert verify_sequence("plastic-cover", r) is None
        independent_check(r)
        # Closed contours: the knife turns once, so A6 differs by a full turn and nothing else does.
        d = r.q_exit - r.q
        assert np.allclose(np.abs(d[:, 5]), 2 * np.pi) and np.allclose(d[:, :5], 0)
    assert cover_c2.cspace_rad < 0.5 * cover_c1.cspace_rad
    assert cover_c2.c1_layered["cspace_rad"] <= cover_c1.cspace_rad
    h = cover_c2.history
    assert all(b <= a for a, b in zip(h, h[1:])) and math.isclose(h[-1], cover_c2.cspace_rad)


def test_tampered_result_fails_the_check(cover_c2):
    d = cover_c2.to_dict()
    d["entries"][2]["q"][0] += 0.01
    assert verify_sequence("plastic-cover", d) is not None


def test_python_built_scenario_round_trips():
    sc = Scenario(
        name="two-holes",
        origin=(1.9, 0.0, 0.5),
        tolerance=Tolerance("disk", radius=0.002),
        tasks=[
            Task("a", curve={"type": "circle", "center": [-0.2, 0.0], "radius": 0.04}, direction="ccw"),
            Task("b", curve={"type": "circle", "center": [0.2, 0.1], "radius": 0.03}),
            Task("c", curve={"type": "rounded_rectangle", "center": [0.0, -0.1], "width": 0.1, "height": 0.05}),
        ],
    )
    r = sequence(sc, strategy="c1-c2", metric="time", iterations=2)
    assert verify_sequence(sc, r) is None
    independent_check(r)
    assert r.entries[r.order.index(0)].direction == "ccw"
    with pytest.raises(racingline.InvalidInputError, match=r"tasks\[1\] \(b\)\.window_deg\.b = \[10, -10\]"):
        bad = Scenario(name="bad", origin=(1.9, 0, 0.5),
                       tasks=[sc.tasks[0], Task("b", curve={"type": "circle", "center": [0, 0], "radius": 0.05},
                                                window=Window(b=(10, -10)))])
        sequence(bad, strategy="c1")


def test_bad_parameters():
    with pytest.raises(racingline.InvalidInputError, match="unknown strategy"):
        sequence("plastic-cover", strategy="c3")
    with pytest.raises(racingline.InvalidInputError, match="unknown metric"):
        sequence("plastic-cover", metric="energy")
    with pytest.raises(racingline.InvalidInputError, match="unknown built-in scenario"):
        sequence("plastic-lid")


def test_cli_json_schema(capsys):
    code = main(["sequence", "plastic-cover", "--strategy", "c1-c2", "--metric", "time", "--iterations", "2", "--json"])
    out, err = capsys.readouterr()
    assert code == 0 and err == ""
    obj = json.loads(out)
    assert SCHEMA <= set(obj)
    assert obj["strategy"] == "c1-c2" and obj["metric"] == "time"
    assert sorted(obj["order"]) == list(range(6)) and [e["task"] for e in obj["entries"]] == obj["order"]
    for e in obj["entries"]:
        assert ENTRY <= set(e) and e["direction"] in ("ccw", "cw")
        assert len(e["point"]) == 3 and len(e["angles_deg"]) == 3 and len(e["q"]) == 6 and len(e["q_exit"]) == 6
        assert 30 - 1e-6 <= e["angles_deg"][0] <= 150 + 1e-6 and abs(e["angles_deg"][1]) <= 15 + 1e-6
    assert all(isinstance(obj[k], float) for k in ("seconds", "cartesian_m", "time_s", "cspace_rad"))
    assert verify_sequence("plastic-cover", obj) is None


def test_cli_text(capsys):
    code = main(["sequence", "plastic-cover", "--strategy", "c1"])
    out, _ = capsys.readouterr()
    assert code == 0 and "border" in out and "C-space distance" in out


@pytest.mark.parametrize("case,body,message", [
    ("window", "  - name: h\n    kind: contour\n    curve: {type: circle, center: [0, 0], radius: 0.05}\n"
               "    window_deg: {a: [150, 30], b: [-15, 15], c: [-5, 5]}\n",
     ":6: tasks[0] (h).window_deg.a = [150, 30]: lower bound must not exceed upper bound"),
    ("unreachable", "  - name: far\n    kind: contour\n    curve: {type: circle, center: [3, 0], radius: 0.05}\n",
     ":6: tasks[0] (far) = contour: the robot cannot reach this task anywhere inside its window and joint limits"),
    ("self-intersecting", "  - name: z\n    kind: contour\n"
                          "    curve: {type: polyline, vertices: [[0, 0], [0.1, 0.1], [0.1, 0], [0, 0.1]]}\n",
     ":6: tasks[0] (z).curve.vertices[2] = [0.1, 0]: the edge from here crosses the edge from curve.vertices[0] "
     "(self-intersecting)"),
    ("kind", "  - name: b\n    kind: blob\n", ":6: tasks[0] (b).kind = blob: unknown kind; use contour, segment or point"),
])
def test_bad_scenario_files_give_one_line(tmp_path, capsys, case, body, message):
    path = tmp_path / "bad.yaml"
    path.write_text("name: bad\nrobot: kr30l16\ntool_length: 0.25\nworkpiece: {origin: [1.9, 0, 0.5]}\ntasks:\n" + body)
    code = main(["sequence", str(path), "--strategy", "c1"])
    out, err = capsys.readouterr()
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and "Traceback" not in err
    assert err == f"racingline: error: {path}{message}\n"
