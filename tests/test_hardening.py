"""Issue 15 item 8: what a careless or hostile user found, one test per finding (the process dies, panics,
tracebacks, hangs, outputs, batch, messages, accepted nonsense). Every case checks the one-line message
that names the file and the field, not only that something failed."""

from __future__ import annotations

import os
import signal
import stat
import subprocess
import sys
import time
from pathlib import Path
from typing import Any, Dict

import numpy as np
import pytest
import yaml

import racingline
from racingline.cli import main
from racingline.job import JobError, load_job
from racingline.plan import FORMATS, Plan

REPO = Path(__file__).resolve().parents[1]
EXAMPLES = REPO / "examples" / "jobs"


def cover() -> Dict[str, Any]:
    return yaml.safe_load((EXAMPLES / "plastic-cover.yaml").read_text())


def check(capsys, tmp_path: Path, doc: Any, name: str = "job.yaml") -> str:
    """``racingline plan JOB --check`` on ``doc`` (a mapping, or bytes written as they are): its stderr."""
    p = tmp_path / name
    p.write_bytes(doc if isinstance(doc, bytes) else yaml.safe_dump(doc).encode())
    code = main(["plan", str(p), "--check"])
    err = capsys.readouterr().err
    assert code == 2, err
    assert err.count("\n") == 1 and "Traceback" not in err, err
    return err


# -- the process dies: sizes from user numbers are bounded before anything is allocated ------------------

@pytest.mark.parametrize("edit, field", [
    (lambda d: d["plan"]["smooth"].update(vias=10**9), "plan.smooth.vias: 1000000000: must be 3 to 1000"),
    (lambda d: d["plan"]["smooth"].update(vias=10**6), "plan.smooth.vias: 1000000:"),
    (lambda d: d["tasks"][1].update(duration=1e5), "tasks[1].duration: 100000: task hole-d100 would take"),
    (lambda d: d["tasks"][1].update(speed=1e-6), "tasks[1].speed: 1e-6: task hole-d100 would take"),
    (lambda d: d["tasks"][1].update(speed=1e-300), "tasks[1].speed: 1e-300:"),
    (lambda d: d["defaults"].update(speed=1e-6), "defaults.speed: 1e-6:"),
    (lambda d: d["plan"]["smooth"].update(frequency=1e-300), "plan.smooth.frequency: 1e-300: must be in [10, 10000]"),
    (lambda d: d["plan"]["smooth"].update(frequency=0.01), "plan.smooth.frequency: 0.01: must be in [10, 10000]"),
    (lambda d: d["plan"]["smooth"].update(frequency=1e308), "plan.smooth.frequency: 1e308:"),
])
def test_check_refuses_what_plan_would_in_the_jobs_fields(capsys, tmp_path, edit, field):
    d = cover()
    edit(d)
    err = check(capsys, tmp_path, d)
    assert f"job.yaml: {field}" in err, err
    # plan() refuses the same job at once, with the same message, before any stage runs
    t0 = time.perf_counter()
    with pytest.raises(JobError) as e:
        racingline.plan(str(tmp_path / "job.yaml"))
    assert field in str(e.value) and time.perf_counter() - t0 < 60


def test_a_huge_dwell_is_refused_not_a_slice_panic(capsys, tmp_path):
    d = cover()
    d["tasks"].append({"name": "shot", "point": {"at": [0.0, 0.0, 0.0]}, "dwell": 1e308})
    assert "job.yaml: tasks[6].dwell: 1e308: task shot would take" in check(capsys, tmp_path, d)


def test_fk_batch_on_a_huge_broadcast_is_a_memory_error_not_an_abort():
    robot = racingline.Robot.preset("kr30l16")
    with pytest.raises(MemoryError):
        robot.fk_batch(np.broadcast_to(np.zeros(6), (10**15, 6)))
    q = np.zeros((3, 6))
    assert robot.fk_batch(q).shape == (3, 4, 4)


def test_nan_joints_are_refused_instead_of_a_zero_ptp_time():
    robot = racingline.Robot.preset("kr30l16")
    q = np.zeros(6)
    with pytest.raises(racingline.InvalidInputError, match="q1: value 2 .* is NaN: joint values must be finite"):
        robot.ptp_time(q, np.array([0, 0, np.nan, 0, 0, 0]))


# -- panics ----------------------------------------------------------------------------------------------

def test_tspn_coordinates_beyond_1e100_are_refused():
    regions = [{"kind": "disk", "center": [0.0, 0.0], "radius": 1.0}, {"kind": "disk", "center": [1e308, 1.0], "radius": 1.0},
               {"kind": "disk", "center": [-1e308, 2.0], "radius": 1.0}]
    with pytest.raises(racingline.InvalidInputError, match="at most 1e100 in magnitude"):
        racingline.solve(regions)
    with pytest.raises(racingline.InvalidInputError, match=r"seed: 18446744073709551616: must be below 2\^64"):
        racingline.solve(regions[:1], seed=2**64)


# -- tracebacks ------------------------------------------------------------------------------------------

@pytest.mark.parametrize("data, what", [
    ("name: café\n".encode("latin-1"), "not UTF-8 text (byte 0xE9 at offset 9)"),
    ("name: x\n".encode("utf-16"), "not UTF-8 text (byte 0xFF at offset 0)"),
    (bytes(range(256)), "not UTF-8 text"),
    (b"a: " + b"[" * 1000 + b"]" * 1000 + b"\n", "nested more than 64 levels deep"),
    (b'{"a": ' + b"[" * 1000 + b"]" * 1000 + b"}", "nested more than 64 levels deep"),
])
def test_unreadable_job_files_give_one_line(capsys, tmp_path, data, what):
    name = "job.json" if data.startswith(b"{") else "job.yaml"
    assert what in check(capsys, tmp_path, data, name)


def test_a_401_digit_integer_in_a_float_field(capsys, tmp_path):
    d = cover()
    d["tasks"][1]["speed"] = 10**400
    assert "job.yaml: tasks[1].speed: 10000000000000000000... (401 digits): out of range" in check(capsys, tmp_path, d)


def test_a_yaml_alias_bomb_is_refused_at_once(capsys, tmp_path):
    lines = ["a0: &a0 [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]"]
    lines += [f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 10) + "]" for i in range(1, 12)]
    bomb = ("\n".join(lines) + "\nname: bomb\n").encode()
    assert len(bomb) < 2000
    t0 = time.perf_counter()
    err = check(capsys, tmp_path, bomb)
    assert "expands to more than 1000000 values" in err and time.perf_counter() - t0 < 30, err


def test_a_self_referencing_alias_is_refused(capsys, tmp_path):
    assert "refers to itself" in check(capsys, tmp_path, b"name: &a [*a]\n")


def test_csv_in_latin1_and_csv_cells_are_not_echoed(capsys, tmp_path):
    d = cover()
    d["tasks"] = [{"name": "c", "csv": {"file": "pts.csv"}}]
    (tmp_path / "pts.csv").write_bytes("x,y\n0,0\n1,0\n0,1\n# é\n".encode("latin-1"))
    assert "pts.csv: not UTF-8 text (byte 0xE9" in check(capsys, tmp_path, d)
    (tmp_path / "pts.csv").write_text("x,y\n0,0\n1,0\n" + "A" * 5000 + ",1\n")
    err = check(capsys, tmp_path, d)
    assert "pts.csv:4: 'AAAAAAAAAAAAAAAAAAAAA...' is not a finite number" in err and len(err) < 300, err


def test_a_truncated_dxf_and_a_tiny_chord_tolerance(capsys, tmp_path):
    ezdxf = pytest.importorskip("ezdxf")
    doc = ezdxf.new()
    doc.header["$INSUNITS"] = 4
    doc.modelspace().add_lwpolyline([(0, 0, 0), (100, 0, 1), (100, 50, 0), (0, 50, 0)], format="xyb", close=True)
    doc.saveas(tmp_path / "part.dxf")
    d = cover()
    d["tasks"] = [{"name": "p", "dxf": {"file": "part.dxf", "offset": [-0.05, -0.02]}}]
    d2 = {**d, "tasks": [{"name": "p", "dxf": {"file": "part.dxf", "chord_tolerance": 1e-300}}]}
    err = check(capsys, tmp_path, d2)
    assert "tasks[0].dxf.chord_tolerance: 1e-300: part.dxf: an arc would need" in err, err
    data = (tmp_path / "part.dxf").read_bytes()
    (tmp_path / "part.dxf").write_bytes(data[: len(data) // 2])
    assert "tasks[0].dxf.file: part.dxf: not a readable DXF drawing" in check(capsys, tmp_path, d)


@pytest.mark.parametrize("argv, what", [
    (["smooth", "rectangle", "--vias", "-1"], "--vias: -1 must be an integer in [3, 1000]"),
    (["smooth", "rectangle", "--vias", "100000000"], "--vias: 100000000 must be an integer in [3, 1000]"),
    (["smooth", "rectangle", "--iterations", "1e23"], "--iterations: '1e23' is not an integer"),
    (["smooth", "rectangle", "--iterations", str(10**23)], "must be an integer in [0, 9223372036854775807]"),
    (["tspn", "solve", "x.dat", "--seed", str(2**64)], "--seed: 18446744073709551616 must be an integer in"),
])
def test_cli_numbers_beyond_the_cores_integers(capsys, argv, what):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert what in err and "Traceback" not in err, err


def test_study_files_read_1e_3_as_a_number_and_refuse_latin1(tmp_path):
    from racingline.batch.study import load_study

    p = tmp_path / "study.yaml"
    p.write_bytes("instances: [é.dat]\n".encode("latin-1"))
    with pytest.raises(racingline.InvalidInputError, match=r"^study\.yaml: not UTF-8 text \(byte 0xE9"):
        load_study(p)
    (tmp_path / "a.dat").write_text((REPO / "python/racingline/data/tspn2DE12_2.dat").read_text())
    p.write_text("instances: [a.dat]\nalgorithms: [cih]\nparams: {eps: [1e-3]}\nseeds: [0]\n")
    study = load_study(p)
    assert "1e-3" not in repr(study) and "0.001" in repr(study), study


# -- outputs ---------------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def small_plan() -> Plan:
    from plan_fixture import synthetic_plan

    return Plan(synthetic_plan())


def test_a_new_plan_replaces_the_whole_output_set(tmp_path, small_plan):
    out = tmp_path / "out"
    small_plan.write(out, ["json", "krl", "csv"])
    (out / "notes.txt").write_text("mine")
    written = small_plan.write(out, ["json", "rapid"])
    assert sorted(p.name for p in written) == ["plan.json", "program.mod"]
    assert sorted(p.name for p in out.iterdir()) == ["notes.txt", "plan.json", "program.mod"]
    assert sorted(p.name for p in small_plan.removed_outputs) == ["program.dat", "program.src", "trajectory.csv"]


def test_staging_is_inside_an_existing_output_folder_and_stale_staging_is_removed(tmp_path, small_plan):
    out = tmp_path / "out"
    out.mkdir()
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    stale = [out / f".out.staging.{dead.pid}.x1", tmp_path / f".out.staging.{dead.pid}.x2"]
    alive = tmp_path / f".out.staging.{os.getppid()}.x3"  # a running process's folder stays
    for s in stale + [alive]:
        s.mkdir()
        (s / "plan.json").write_text("{}")
    seen = []
    orig = small_plan.to_json

    def spy(path):
        seen.append(Path(path).parent.parent)
        return orig(path)

    small_plan.to_json = spy  # type: ignore[method-assign]
    try:
        small_plan.write(out, ["json"])
    finally:
        del small_plan.to_json
    assert seen == [out]  # the staging folder was on the target's filesystem: inside it
    assert not any(s.exists() for s in stale) and alive.exists()
    assert sorted(p.name for p in out.iterdir()) == ["plan.json"]


def test_every_output_gets_the_mode_open_would_give(tmp_path, small_plan):
    pytest.importorskip("plotly")
    pytest.importorskip("matplotlib")
    old = os.umask(0o022)
    try:
        written = small_plan.write(tmp_path / "out", list(FORMATS))
    finally:
        os.umask(old)
    modes = {p.name: stat.S_IMODE(p.stat().st_mode) for p in written}
    assert {"report.html", "joints.png", "cell.png"} <= set(modes)
    assert set(modes.values()) == {0o644}, modes


def test_ctrl_c_while_writing_does_not_lose_the_finished_plan():
    from racingline.cli.plan import _deferred_interrupt

    # The handler in place before is restored afterwards: Python's default, or SIG_IGN when the process
    # started with SIGINT ignored (a background job of a non-interactive shell, e.g. `nohup ... &`).
    before = signal.getsignal(signal.SIGINT)
    with _deferred_interrupt() as late:
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(0.05)
        done = True
    assert done and late == [signal.SIGINT]
    assert signal.getsignal(signal.SIGINT) is before


def test_formats_list_without_a_format_is_refused(capsys, tmp_path):
    assert main(["plan", "plastic-cover", "--out", str(tmp_path / "o"), "--formats", ",,"]) == 2
    assert "--formats: no output format given" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()


def test_task_names_that_start_a_formula_are_quoted_in_csv(tmp_path, small_plan):
    from racingline.export import read_csv

    data = dict(small_plan.data)
    data["tasks"] = [dict(t, name="=HYPERLINK(1)") for t in data["tasks"]]
    p = Plan(data).to_csv(tmp_path / "t.csv")
    text = p.read_text()
    assert ",'=HYPERLINK" in text and ",=HYPERLINK" not in text
    assert set(read_csv(p)["task"]) - {""} == {"=HYPERLINK(1)"}


# -- accepted nonsense -----------------------------------------------------------------------------------

def test_a_slot_shorter_than_its_width_is_refused(capsys, tmp_path):
    d = cover()
    d["tasks"][4]["slot"]["length"] = 0.01
    assert "tasks[4].slot.length: 0.01: must be at least the width (0.05)" in check(capsys, tmp_path, d)


# -- batch -----------------------------------------------------------------------------------------------

def test_a_worker_ends_when_its_batch_process_is_killed(tmp_path):
    code = ("import os, sys, time\n"
            "from racingline.batch.runner import _worker_init\n"
            "pid = os.fork()\n"
            "if pid == 0:\n"
            "    _worker_init(os.getppid())\n"
            "    print(os.getpid(), flush=True)\n"
            "    time.sleep(60)\n"
            "    os._exit(0)\n"
            "time.sleep(60)\n")
    parent = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    child = int(parent.stdout.readline())
    parent.kill()
    parent.wait()
    for _ in range(100):
        try:
            state = Path(f"/proc/{child}/stat").read_text().rsplit(")", 1)[1].split()[0]
        except OSError:
            break
        if state in ("Z", "X"):  # exited, not yet reaped by its new parent
            break
        time.sleep(0.05)
    else:
        os.kill(child, signal.SIGKILL)
        pytest.fail("the worker outlived its batch process")


# -- messages --------------------------------------------------------------------------------------------

def test_a_file_that_is_no_smooth_scenario_is_not_echoed(capsys, tmp_path):
    p = tmp_path / "passwd"
    p.write_text("root:x:0:0:root:/root:/bin/bash " * 20 + "\n")
    assert main(["smooth", str(p), "--iterations", "1"]) == 2
    err = capsys.readouterr().err
    line = err.splitlines()[-1]
    assert 'invalid type: string "root:x:0:0:root:/root:/bin/bash root:x:0..."' in line and len(line) < 250, err


def test_core_errors_carry_their_field_and_the_loader_names_the_jobs():
    from racingline import _core
    from racingline.job.plan_check import job_field

    with pytest.raises(racingline.InvalidInputError) as e:
        _core.plan_check(load_job("plastic-cover").scenario_yaml, '{"frequency": 1e5}')
    assert e.value.field == "settings.frequency"
    assert job_field(e.value.field, {}, []) == "plan.smooth.frequency"


def test_batch_results_quote_formula_names_and_read_them_back(tmp_path):
    from racingline.batch.results import read_results, write_rows

    rows = [{"instance": "=cmd|' /C calc'!A0", "length": -0.5}, {"instance": "plain", "length": 1.0}]
    write_rows(tmp_path / "results.csv", ["instance", "length"], rows)
    text = (tmp_path / "results.csv").read_text()
    assert "'=cmd" in text and ",-0.5" in text
    header, back = read_results(tmp_path / "results.csv")
    assert [r["instance"] for r in back] == ["=cmd|' /C calc'!A0", "plain"]
