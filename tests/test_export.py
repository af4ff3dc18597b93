"""racingline.export: the data files reproduce the plan's trajectory, the controller programs command every
configuration of the plan (home, each task's q_entry and q_exit, the effective motions' points) within the
joint limits and parse back, bad plans are refused with nothing written, and writes are atomic.

Tolerances: CSV and ROS 1e-12 (every float digit is written; ROS times have the message's 1 ns); KRL and
RAPID 1e-4 deg (the 4 decimals written); URScript 1e-10 rad.
"""

from __future__ import annotations

import copy
import functools
import math
import os
import re

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import racingline
from racingline import export
from racingline.export.krl import ptp_law_time, ptp_override
from racingline.export.rapid import is_identifier

from plan_fixture import synthetic_plan

DEG_TOL = 1e-4 + 1e-9
READERS = {"krl": (export.read_krl, DEG_TOL), "rapid": (export.read_rapid, DEG_TOL),
           "urscript": (export.read_urscript, math.degrees(1e-10) + 1e-9)}
WRITERS = {"csv": export.write_csv, "ros": export.write_ros, "krl": export.write_krl, "rapid": export.write_rapid,
           # The synthetic plan is a KUKA's: URScript only as a simulation-only program.
           "urscript": functools.partial(export.write_urscript, simulation=True)}
#: Decimation period of each controller writer's default (s).
PERIOD = {"krl": 0.012, "rapid": 0.024, "urscript": 0.008}


@pytest.fixture(scope="module")
def plan():
    return synthetic_plan()


@pytest.fixture(scope="module")
def resting_plan():
    """dt = 4 ms, and every effective motion stands still for its first and last 6 samples, as a motion law that
    starts and ends at rest nearly does: programs must neither repeat a configuration nor lose the timing."""
    p = synthetic_plan(dt=0.004)
    q = p["trajectory"]["q"]
    for s in p["segments"]:
        if s["kind"] == "effective":
            for i in range(s["start"], s["start"] + 6):
                q[i] = list(q[s["start"] - 1])
            for i in range(s["end"] - 6, s["end"]):
                q[i] = list(q[s["end"]])
    return p


@pytest.fixture(scope="module")
def fine_plan():
    """dt = 4 ms: every controller decimates (KRL k = 3, RAPID k = 6, URScript k = 2)."""
    return synthetic_plan(dt=0.004)


def _q(plan):
    return np.asarray(plan["trajectory"]["q"])


def _musts(plan):
    """(label, configuration) the programs must command and stop at, in order (a point task's q_exit is its
    q_entry: one stop)."""
    out = [("home", plan["robot"]["home"])]
    for task in plan["tasks"]:
        out.append((f"{task['name']} q_entry", task["q_entry"]))
        if task["q_exit"] != task["q_entry"]:
            out.append((f"{task['name']} q_exit", task["q_exit"]))
    return out + [("home at the end", plan["robot"]["home"])]


def point_task_plan(plan, i):
    """``plan`` with task ``i`` made a point task without dwell: its effective segment and samples removed."""
    p = copy.deepcopy(plan)
    j = next(j for j, s in enumerate(p["segments"]) if s["kind"] == "effective" and s["task"] == i)
    seg = p["segments"].pop(j)
    lo, hi = seg["start"], seg["end"] + 1
    tr, dt = p["trajectory"], p["trajectory"]["dt"]
    for key in ("q", "qd", "qdd", "jerk", "segment"):
        del tr[key][lo:hi]
    tr["t"] = [k * dt for k in range(len(tr["q"]))]
    tr["segment"] = [s if s < j else s - 1 for s in tr["segment"]]
    for s in p["segments"][j:]:
        s["start"], s["end"] = s["start"] - (hi - lo), s["end"] - (hi - lo)
        s["t_start"], s["t_end"] = s["start"] * dt, s["end"] * dt
    p["tasks"][i].update(q_exit=p["tasks"][i]["q_entry"], effective=None)
    return p


def _segment_time(plan, s):
    t = plan["trajectory"]["t"]
    return t[s["end"]] - t[max(s["start"] - 1, 0)]


def _match(prog, plan, tol_deg):
    """The sample each commanded configuration is, in order. A configuration with a stated time is the sample
    that much later than the previous one, and must be within ``tol_deg`` of it; an untimed one is the first run
    of samples within ``tol_deg`` after the previous match (a robot at rest repeats its configuration), and for
    a stop the run's segment end (where programs stop)."""
    samples, t = np.degrees(_q(plan)), np.asarray(plan["trajectory"]["t"])
    ends = {0} | {s["end"] for s in plan["segments"]}
    j, out = 0, []
    for i, q in enumerate(np.degrees(prog.q)):
        def near(k):
            return np.max(np.abs(samples[k] - q)) <= tol_deg
        d = prog.durations[i]
        if out and np.isfinite(d):
            pick = int(np.argmin(np.abs(t - t[out[-1]] - d)))
            assert abs(t[pick] - t[out[-1]] - d) <= 1e-5, f"configuration {i}: {d} s after the previous one"
            assert near(pick), f"configuration {i} ({q}) is not sample {pick} ({samples[pick]})"
        else:
            while j < len(samples) and not near(j):
                j += 1
            assert j < len(samples), f"configuration {i} ({q}) is not a sample of the plan (in order)"
            run = [j]
            while run[-1] + 1 < len(samples) and near(run[-1] + 1):
                run.append(run[-1] + 1)
            pick = next((k for k in run if k in ends), run[0]) if prog.stops[i] else run[0]
        out.append(pick)
        j = pick + 1
    return out


def assert_commands_plan(prog, plan, tol_deg):
    """Every commanded configuration is a sample of the plan, in order, at the plan's time since the previous
    one where the program states it; every must is commanded and stopped at; nothing outside the joint limits."""
    qd = np.degrees(prog.q)
    lo, hi = np.degrees(plan["robot"]["lower"]), np.degrees(plan["robot"]["upper"])
    assert np.all(qd >= lo - 1e-9) and np.all(qd <= hi + 1e-9)
    _match(prog, plan, tol_deg)
    k = 0
    for label, q in _musts(plan):
        while k < len(qd) and not (prog.stops[k] and np.max(np.abs(qd[k] - np.degrees(q))) <= tol_deg):
            k += 1
        assert k < len(qd), f"{label} is not commanded as a stop (in order)"
        k += 1


def _motion_times(prog):
    """Sums of the durations between consecutive stops (the timed motions), skipping the untimed approach."""
    out, acc = [], 0.0
    for d, stop in zip(prog.durations[1:], prog.stops[1:]):
        acc += d
        if stop:
            out.append(acc)
            acc = 0.0
    return np.asarray(out)


# -- data files ---------------------------------------------------------------------------------------------
def test_csv_reproduces_the_trajectory(plan, tmp_path):
    path = export.write_csv(plan, tmp_path)
    assert path.name == "trajectory.csv"
    assert path.read_text().splitlines()[0] == "t,q1,q2,q3,q4,q5,q6,segment,task"
    back = export.read_csv(path)
    tr = plan["trajectory"]
    np.testing.assert_allclose(back["t"], tr["t"], rtol=0, atol=1e-12)
    np.testing.assert_allclose(back["q"], tr["q"], rtol=0, atol=1e-12)
    kinds = [plan["segments"][j]["kind"] for j in tr["segment"]]
    tasks = [plan["tasks"][plan["segments"][j]["task"]]["name"] if k == "effective" else ""
             for j, k in zip(tr["segment"], kinds)]
    assert back["segment"] == kinds and back["task"] == tasks
    assert set(kinds) == {"supporting", "effective"}


def test_ros_reproduces_the_trajectory(plan, tmp_path):
    path = export.write_ros(plan, tmp_path / "joint_trajectory.yaml", frame_id="cell")
    back = export.read_ros(path)
    tr = plan["trajectory"]
    assert back["joint_names"] == plan["robot"]["joint_names"] and back["frame_id"] == "cell"
    np.testing.assert_allclose(back["t"], tr["t"], rtol=0, atol=1e-12)
    for key in ("q", "qd", "qdd"):
        np.testing.assert_allclose(back[key], tr[key], rtol=0, atol=1e-12)
    text = path.read_text()
    assert "nanosec:" in text and "secs:" not in text and text.count("effort: []") == len(tr["t"])


def test_ros_keeps_floats_yaml_1_1_would_misread(plan, tmp_path):
    odd = copy.deepcopy(plan)  # repr(1e-05) has no dot: YAML 1.1 would read a string
    odd["trajectory"]["q"][3][0], odd["trajectory"]["qd"][3][1], odd["trajectory"]["qdd"][3][2] = 1e-05, 1e-300, -2e17
    back = export.read_ros(export.write_ros(odd, tmp_path))
    assert (back["q"][3][0], back["qd"][3][1], back["qdd"][3][2]) == (1e-05, 1e-300, -2e17)


def test_ros1_names_and_nanosecond_times(tmp_path):
    plan = synthetic_plan(dt=1.0 / 300.0, effective_duration=0.5)
    back = export.read_ros(export.write_ros(plan, tmp_path, ros=1, joint_names=[f"joint_a{i}" for i in range(1, 7)]))
    text = (tmp_path / "joint_trajectory.yaml").read_text()
    assert "secs:" in text and "nsecs:" in text and "seq: 0" in text
    assert back["joint_names"][0] == "joint_a1"
    err = np.max(np.abs(back["t"] - np.asarray(plan["trajectory"]["t"])))
    assert 0 < err <= 0.5e-9 + 1e-12  # 1/300 s is not a whole number of ns: rounded to the nearest
    with pytest.raises(ValueError, match="ros = 3"):
        export.write_ros(plan, tmp_path, ros=3)


# -- controller programs ------------------------------------------------------------------------------------
@pytest.mark.parametrize("fmt", ["krl", "rapid", "urscript"])
@pytest.mark.parametrize("which", ["plan", "fine_plan", "resting_plan"])
def test_programs_command_every_configuration(fmt, which, request, tmp_path):
    plan = request.getfixturevalue(which)
    WRITERS[fmt](plan, tmp_path)
    read, tol = READERS[fmt]
    prog = read(tmp_path)
    assert_commands_plan(prog, plan, tol)
    assert math.isnan(prog.durations[0])  # the approach to home is untimed
    effective = [s for s in plan["segments"] if s["kind"] == "effective"]
    n_path = len(prog.q) - 1 - (len(plan["segments"]) - len(effective))
    dt = plan["trajectory"]["dt"]
    k = max(1, math.ceil(PERIOD[fmt] / dt - 1e-9))
    per_motion = [math.floor((s["end"] - s["start"] + 1) / k) for s in effective]
    path_dt = [d for d, ins in zip(prog.durations, prog.instructions) if ins in ("SPTP", "servoj")] or \
        list(prog.durations[[not s for s in prog.stops]])
    if which == "resting_plan":  # the points at rest are merged into the next: no configuration twice in a row
        merged = 2 * len(effective) * (6 // k)
        assert sum(per_motion) - merged - len(effective) <= n_path <= sum(per_motion) - merged + len(effective)
        assert np.all(np.max(np.abs(np.diff(np.degrees(prog.q[1:]), axis=0)), axis=1) > tol / 2)
    else:
        assert sum(per_motion) - len(effective) <= n_path <= sum(per_motion) + len(effective)
        assert min(path_dt) >= k * dt / 2 - 1e-6 and max(path_dt) <= 1.5 * k * dt + 1e-6
    got, want = _motion_times(prog), np.array([_segment_time(plan, s) for s in plan["segments"]])
    timed = np.isfinite(got)  # KRL's PTPs are timed by overrides, not by a stated time
    assert timed.sum() == (len(effective) if fmt == "krl" else len(want))
    np.testing.assert_allclose(got[timed], want[timed], rtol=0, atol=1e-5 * len(prog.q))


def test_krl_structure(plan, tmp_path):
    src_path, dat_path = export.write_krl(plan, tmp_path)
    src, dat = src_path.read_bytes().decode("ascii"), dat_path.read_bytes().decode("ascii")
    assert "\r\n" in src and "\n" not in src.replace("\r\n", "")
    lines = [ln.split(";", 1)[0].strip() for ln in src.splitlines()]
    words = [ln.split("(")[0].split()[0] if ln else "" for ln in lines]
    assert words.count("DEF") == words.count("END") == 2
    n_eff = sum(s["kind"] == "effective" for s in plan["segments"])
    assert words.count("PTP_SPLINE") == words.count("ENDSPLINE") == n_eff
    assert lines.count("TIME_BLOCK START") == sum(ln.startswith("TIME_BLOCK END = ") for ln in lines) == n_eff
    assert sum(ln.startswith("TIME_BLOCK PART = ") for ln in lines) == words.count("SPTP")
    assert "BAS(#INITMOV,0)" in src and "$VEL_AXIS[I] = VEL" in src and "$ACC_AXIS[I] = ACC" in src
    assert plan["job"]["name"] in src and f"racingline {racingline.__version__}" in src
    assert "TIMING" in src
    declared = re.findall(r"^DECL E6AXIS (\w+)=", dat, re.M)
    used = set(re.findall(r"^\s*S?PTP (\w+)", src, re.M))
    assert set(declared) == used and len(declared) == len(set(declared))
    assert all(len(name) <= 24 and re.match(r"^[A-Za-z_]", name) for name in declared)
    assert "XHOME" not in used  # $config.dat's global XHOME is never shadowed
    prog = export.read_krl(tmp_path)
    assert all(o is not None and 1 <= min(o) and max(o) <= 100 for o in prog.overrides)


def test_krl_overrides_follow_the_ptp_time_law(plan, tmp_path):
    robot = racingline.Robot.from_yaml(plan["robot"]["yaml"])
    vmax, amax = plan["robot"]["max_velocity"], plan["robot"]["max_acceleration"]
    prog = export.read_krl(export.write_krl(plan, tmp_path)[0])
    q, t = _q(plan), plan["trajectory"]["t"]
    ptps = [i for i, ins in enumerate(prog.instructions) if ins == "PTP"][1:]
    supporting = [s for s in plan["segments"] if s["kind"] == "supporting"]
    assert len(ptps) == len(supporting)
    for i, s in zip(ptps, supporting):
        q0, q1 = q[max(s["start"] - 1, 0)], q[s["end"]]
        assert ptp_law_time(q0, q1, vmax, amax) == pytest.approx(robot.ptp_time(q0, q1, synchronised=True), 1e-12)
        vel, acc = prog.overrides[i]
        law = ptp_law_time(q0, q1, vmax, amax, vel / 100, acc / 100)
        assert law == pytest.approx(_segment_time(plan, s), rel=0.01)  # the fixture's PTPs are 1.5x the fastest


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(-3, 3), min_size=12, max_size=12), st.floats(0.05, 1.0))
def test_ptp_law_scales_time_uniformly(qs, s):
    """Velocity override s with acceleration override s^2 stretches the law's time by exactly 1/s."""
    vmax, amax = [1.74, 1.39, 1.39, 4.01, 2.87, 4.34], [4.36, 4.36, 4.36, 8.72, 8.72, 17.45]
    t0 = ptp_law_time(qs[:6], qs[6:], vmax, amax)
    assert ptp_law_time(qs[:6], qs[6:], vmax, amax, s, s * s) == pytest.approx(t0 / s, rel=1e-12, abs=1e-15)


def test_ptp_override_limits():
    vmax, amax = [1.0] * 6, [2.0] * 6
    q0, q1 = [0.0] * 6, [1.0, 0.5, 0, 0, 0, 0]
    fastest = ptp_law_time(q0, q1, vmax, amax)
    assert ptp_override(q0, q1, vmax, amax, 0.5 * fastest) == (100, 100, pytest.approx(fastest))
    vel, acc, law = ptp_override(q0, q1, vmax, amax, 1000 * fastest)
    assert (vel, acc) == (1, 1) and law < 1000 * fastest
    assert ptp_override(q0, q0, vmax, amax, 1.0) == (100, 100, 0.0)


def test_krl_waits_where_one_percent_is_too_fast(plan, tmp_path):
    slow = copy.deepcopy(plan)  # the same motions, 100 times slower
    slow["trajectory"]["dt"] *= 100
    slow["trajectory"]["t"] = [100 * x for x in plan["trajectory"]["t"]]
    export.write_krl(slow, tmp_path)
    prog = export.read_krl(tmp_path)
    ptps = [i for i, ins in enumerate(prog.instructions) if ins == "PTP"][1:]
    assert [prog.overrides[i] for i in ptps] == [(1, 1)] * len(ptps)
    waits = dict(prog.waits)
    vmax, amax = plan["robot"]["max_velocity"], plan["robot"]["max_acceleration"]
    q = _q(plan)
    for i, s in zip(ptps, [s for s in slow["segments"] if s["kind"] == "supporting"]):
        law = ptp_law_time(q[max(s["start"] - 1, 0)], q[s["end"]], vmax, amax, 0.01, 0.01)
        assert law + waits[i] == pytest.approx(_segment_time(slow, s), abs=1e-5)


def test_krl_long_motions_are_decimated_to_fit_a_block(plan, tmp_path):
    export.write_krl(plan, tmp_path, max_block_points=30)
    prog = export.read_krl(tmp_path)
    assert_commands_plan(prog, plan, DEG_TOL)
    blocks, n = [], 0
    for ins, stop in zip(prog.instructions, prog.stops):
        n = n + 1 if ins == "SPTP" else 0
        if ins == "SPTP" and stop:
            blocks.append(n)
    assert len(blocks) == len(plan["tasks"]) and max(blocks) <= 30 and min(blocks) >= 20  # 100 samples, k = 4


def test_krl_long_motion_keeps_its_timing(tmp_path):
    """900 spline points in a 27 s motion: the shares of TIME_BLOCK PART must not drift from the plan's times."""
    long = synthetic_plan(dt=0.01, effective_duration=27.0)
    prog = export.read_krl(export.write_krl(long, tmp_path)[0])
    assert_commands_plan(prog, long, DEG_TOL)
    assert prog.instructions.count("SPTP") == len(long["tasks"]) * 900  # 2700 samples, k = 3 to fit 1000


def test_rapid_structure(plan, tmp_path):
    path = export.write_rapid(plan, tmp_path)
    text = path.read_text()
    assert all(len(line) <= 80 for line in text.splitlines())
    assert re.findall(r"^\s*(MODULE|ENDMODULE|PROC|ENDPROC)\b", text, re.M) == ["MODULE", "PROC", "ENDPROC",
                                                                               "ENDMODULE"]
    declared = re.findall(r"CONST jointtarget (\w+):=", text)
    used = set(re.findall(r"MoveAbsJ (\w+)\\NoEOffs", text))
    assert set(declared) == used and len(declared) == len(set(declared)) and all(map(is_identifier, declared))
    assert text.count("[9E9,9E9,9E9,9E9,9E9,9E9]") == len(declared)
    prog = export.read_rapid(path)
    moves = re.findall(r"MoveAbsJ \w+\\NoEOffs, (v\w+)(?:\\T:=[\d.]+)?, (\w+), tool0;", text)
    assert len(moves) == len(prog.q) and {z for _, z in moves} == {"fine", "z0"}
    assert sum(z == "fine" for _, z in moves) == len(_musts(plan))  # fine exactly at home, entries, exits
    assert not is_identifier("9lives") and not is_identifier("MODULE") and not is_identifier("a" * 33)
    with pytest.raises(ValueError, match="module = 'my-module'"):
        export.write_rapid(plan, tmp_path / "x.mod", module="my-module")


def test_urscript_structure(plan, tmp_path):
    with pytest.raises(ValueError, match="is not a Universal Robots arm"):
        export.write_urscript(plan, tmp_path)
    path = export.write_urscript(plan, tmp_path, simulation=True)
    lines = [ln.split("#", 1)[0].strip() for ln in path.read_text().splitlines()]
    lines = [ln for ln in lines if ln]
    assert lines[0] == "def racingline_program():" and lines[-2:] == ["end", "racingline_program()"]
    assert sum(ln.startswith("def ") for ln in lines) == sum(ln == "end" for ln in lines) == 1
    n_eff = sum(s["kind"] == "effective" for s in plan["segments"])
    assert sum(ln.startswith("stopj(") for ln in lines) == n_eff
    assert all("lookahead_time=0.1" in ln and "gain=300.0" in ln for ln in lines if ln.startswith("servoj("))
    assert "SIMULATION ONLY: the plan is for" in re.sub(r"\s*\n\s*#\s*", " ", path.read_text())
    with pytest.raises(ValueError, match="lookahead_time = 0.5"):
        export.write_urscript(plan, tmp_path, lookahead_time=0.5, simulation=True)


def test_dwell_is_a_wait(plan, tmp_path):
    dwell = copy.deepcopy(plan)
    seg = next(s for s in dwell["segments"] if s["kind"] == "effective")
    seg["motion"] = "dwell"
    seconds = _segment_time(plan, seg)
    for fmt in ("krl", "rapid", "urscript"):
        WRITERS[fmt](dwell, tmp_path)
        prog = READERS[fmt][0](tmp_path)
        assert [w for _, w in prog.waits] == [pytest.approx(seconds, abs=1e-6)]


@pytest.mark.parametrize("fmt", ["krl", "rapid", "urscript"])
def test_point_task_is_one_stop(fmt, plan, tmp_path):
    point = point_task_plan(plan, 2)
    WRITERS[fmt](point, tmp_path)
    prog = READERS[fmt][0](tmp_path)
    assert_commands_plan(prog, point, READERS[fmt][1])
    here = [k for k, q in enumerate(prog.q) if np.max(np.abs(q - point["tasks"][2]["q_entry"])) < 1e-5]
    assert len(here) == 1 and prog.stops[here[0]]  # one PTP into the point task, then on to the next task
    np.testing.assert_allclose(prog.q[here[0] + 1], point["tasks"][3]["q_entry"], atol=1e-5)


def test_odd_task_names_stay_in_comments(plan, tmp_path):
    odd = copy.deepcopy(plan)
    odd["tasks"][0]["name"] = "hole\nEND ; ! # ümlaut"
    for s in odd["segments"]:
        s["from"] = odd["tasks"][0]["name"] if s["from"] == plan["tasks"][0]["name"] else s["from"]
    for fmt in ("krl", "rapid", "urscript"):
        WRITERS[fmt](odd, tmp_path)
        assert len(READERS[fmt][0](tmp_path).q) == len(READERS[fmt][0](tmp_path).names)
    export.write_krl(plan, tmp_path / "ref")
    assert len(export.read_krl(tmp_path).q) == len(export.read_krl(tmp_path / "ref").q)


# -- bad plans and atomic writes ----------------------------------------------------------------------------
@pytest.mark.parametrize("fmt", sorted(WRITERS))
def test_out_of_limit_plan_is_refused_and_nothing_written(fmt, plan, tmp_path):
    bad = copy.deepcopy(plan)
    j = next(j for j, s in enumerate(bad["segments"]) if s["kind"] == "effective" and s["task"] == 3)
    i = (bad["segments"][j]["start"] + bad["segments"][j]["end"]) // 2
    bad["trajectory"]["q"][i][3] = bad["robot"]["upper"][3] + 0.01
    with pytest.raises(ValueError, match=rf"segment {j} \(effective, task 'border'\) sample {i} .*a4 = "):
        WRITERS[fmt](bad, tmp_path)
    with pytest.raises(ValueError, match=f"sample {i}"):
        export.write_all(bad, tmp_path)
    assert os.listdir(tmp_path) == []


@pytest.mark.parametrize("change, message", [
    (lambda p: p["trajectory"].pop("q"), "plan: missing field 'trajectory.q'"),
    (lambda p: p["trajectory"]["qd"].pop(), r"plan: trajectory.qd: shape 1041 x 6, expected 1042 x 6"),
    (lambda p: p["tasks"][2]["q_entry"].__setitem__(0, 1.0), r"plan: tasks\[2\].q_entry: differs from trajectory"),
    (lambda p: p["segments"][1].__setitem__("start", 90), r"plan: segments\[1\]: start = 90"),
    (lambda p: p["trajectory"]["q"][5].__setitem__(2, float("nan")), r"plan: trajectory.q\[5\]: not a finite"),
])
def test_malformed_plans_are_named(change, message, plan, tmp_path):
    bad = copy.deepcopy(plan)
    change(bad)
    with pytest.raises(ValueError, match=message):
        export.write_all(bad, tmp_path)
    assert os.listdir(tmp_path) == []


def test_write_all_writes_exactly_the_listed_files(plan, tmp_path):
    written = export.write_all(plan, tmp_path)
    assert sorted(os.listdir(tmp_path)) == sorted(n for names in export.FILES.values() for n in names)
    assert {f: [p.name for p in ps] for f, ps in written.items()} == {f: list(n) for f, n in export.FILES.items()}
    mask = os.umask(0)
    os.umask(mask)
    assert all((tmp_path / n).stat().st_mode & 0o777 == 0o666 & ~mask for n in os.listdir(tmp_path))
    export.write_all(plan, tmp_path, formats=["csv"])  # replacing an existing file leaves no temporary behind
    assert len(os.listdir(tmp_path)) == 6
    with pytest.raises(ValueError, match="'pdf': unknown; known are csv, ros, krl, rapid, urscript"):
        export.write_all(plan, tmp_path, formats=["csv", "pdf"])


def test_failed_pair_write_leaves_nothing(plan, tmp_path, monkeypatch):
    from racingline.export import _common

    calls = []

    def failing_replace(src, dst):
        calls.append(dst)
        if len(calls) == 2:
            raise OSError("disk full")
        os.rename(src, dst)

    monkeypatch.setattr(_common.os, "replace", failing_replace)
    with pytest.raises(OSError, match="disk full"):
        export.write_krl(plan, tmp_path)
    assert len(calls) == 2 and os.listdir(tmp_path) == []


# -- decimation and readers' errors -------------------------------------------------------------------------
@given(st.integers(0, 1000), st.integers(1, 500), st.integers(1, 50))
def test_decimation_keeps_the_ends_and_the_spacing(first, length, k):
    idx = export.decimate(first, first + length, k)
    gaps = np.diff([first] + idx)
    assert idx[-1] == first + length and np.all(gaps > 0)
    assert gaps.max() <= 1.5 * k and gaps.min() >= min(length, k / 2)
    assert np.all(gaps[:-1] == k)


def test_decimation_example():
    assert export.decimate(10, 20, 3) == [13, 16, 20]
    assert export.decimate(10, 21, 3) == [13, 16, 19, 21]
    assert export.decimate(10, 13, 1) == [11, 12, 13]


def test_readers_name_the_file_and_line(plan, tmp_path):
    export.write_krl(plan, tmp_path)
    src = tmp_path / "program.src"
    src.write_bytes(src.read_bytes().replace(b"PTP XRL_T1_IN", b"PTP XRL_NOWHERE", 1))
    with pytest.raises(ValueError, match=r"program.src:\d+: target XRL_NOWHERE is not declared in program.dat"):
        export.read_krl(tmp_path)
    mod = export.write_rapid(plan, tmp_path)
    mod.write_text(mod.read_text().replace("ENDMODULE", ""))
    with pytest.raises(ValueError, match="MODULE without ENDMODULE"):
        export.read_rapid(mod)
    script = export.write_urscript(plan, tmp_path, simulation=True)
    script.write_text(script.read_text().replace("\nracingline_program()\n", "\n"))
    with pytest.raises(ValueError, match="defined but never called"):
        export.read_urscript(script)
    csv_path = export.write_csv(plan, tmp_path)
    csv_path.write_text(csv_path.read_text().replace("t,q1", "time,q1"))
    with pytest.raises(ValueError, match=r"trajectory.csv:1: header"):
        export.read_csv(csv_path)


@pytest.mark.parametrize("old, new, message", [
    (b"  TIME_BLOCK START\r\n", b"", r"TIME_BLOCK PART = [\d.]+: TIME_BLOCK START, then PART"),
    (b"TIME_BLOCK END = 2.0", b"TIME_BLOCK END = two", r"program.src:\d+: 'two': not a number"),
    (b"RL_OVR(100,100)", b"RL_OVR(100,150)", r"RL_OVR\(100,150\): overrides must be two whole percentages"),
    (b"ENDSPLINE\r\n", b"", r"program.src:\d+: PTP inside a PTP_SPLINE block"),
])
def test_krl_reader_checks_the_time_blocks(old, new, message, plan, tmp_path):
    export.write_krl(plan, tmp_path)
    src = tmp_path / "program.src"
    assert old in src.read_bytes()
    src.write_bytes(src.read_bytes().replace(old, new, 1))
    with pytest.raises(ValueError, match=message):
        export.read_krl(tmp_path)


def test_written_times_do_not_drift():
    from racingline.export._common import time_strings

    d = [1.0 / 300.0] * 3000  # rounded one by one to 6 decimals, these would lose 1e-3 s over 10 s
    written = np.array([float(x) for x in time_strings(d)])
    assert np.max(np.abs(np.cumsum(written) - np.cumsum(d))) <= 0.5e-6 + 1e-12
    assert sum(float(x) for x in time_strings([0.3, 0.3, 0.4001], 2, total=1.0)) == pytest.approx(1.0, abs=1e-12)
