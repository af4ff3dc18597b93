"""Batch runs and parameter studies (issue 8): grid expansion, validation naming the field, identical rows on
one worker, two and a Dask LocalCluster, kill and resume, failing runs recorded."""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from racingline import InvalidInputError
from racingline.batch import columns, load_study, parse_study, read_results, run_study
from racingline.cli import main

from conftest import GENTILINI

yaml = pytest.importorskip("yaml")


def write_study(tmp_path: Path, data: dict, name: str = "study.yaml") -> Path:
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    return path


def small(**over) -> dict:
    data = {"name": "small", "instances": [str(GENTILINI / "tspn2DE5_*.dat"), str(GENTILINI / "tspn2DE9_1.dat")],
            "algorithms": ["cih", "rand+c3opt"], "params": {"eps": [0.01, 10], "mu": [1]}, "seeds": [0, 1]}
    data.update(over)
    return data


def test_grid_expansion(tmp_path):
    study = parse_study(small(), tmp_path / "s.yaml")
    assert [n for n, _ in study.instances] == ["tspn2DE5_1", "tspn2DE5_2", "tspn2DE9_1"]
    runs = study.runs()
    assert len(runs) == len(study) == 3 * 2 * 2 * 1 * 2
    assert len({r.run_id for r in runs}) == len(runs)
    assert [r.index for r in runs] == list(range(len(runs)))
    assert runs[0].run_id == "tspn2DE5_1/cih/eps=0.01/mu=1/seed=0"
    assert runs[1].run_id == "tspn2DE5_1/cih/eps=0.01/mu=1/seed=1"  # seeds vary fastest, then params
    assert runs[2].params == (("eps", 10.0), ("mu", 1.0))
    assert runs[-1].run_id == "tspn2DE9_1/rand+c3opt/eps=10/mu=1/seed=1"
    assert runs[0].reference == pytest.approx(191.255)  # optima.csv beside the instances
    assert columns(study.param_names)[4:8] == ["algorithm", "eps", "mu", "seed"]
    # defaults: no params, seeds [0], relative globs from the study file's directory
    local = tmp_path / "inst"
    local.mkdir()
    shutil.copy(GENTILINI / "tspn2DE6_1.dat", local)
    bare = parse_study({"instances": "inst/*.dat", "algorithms": "CIH"}, tmp_path / "bare.yaml")
    assert bare.name == "bare" and bare.algorithms == ["cih"] and bare.seeds == [0]
    assert [r.run_id for r in bare.runs()] == ["tspn2DE6_1/cih/seed=0"]


@pytest.mark.parametrize("change, message", [
    ({"algorithms": ["cih", "cih+foo"]}, "s.yaml: algorithms[1] = 'cih+foo': unknown algorithm"),
    ({"algorithms": []}, "s.yaml: algorithms = []: empty"),
    ({"params": {"eps": []}}, "s.yaml: params.eps = []: empty grid"),
    ({"params": {"epsilon": [1]}}, "s.yaml: params.epsilon: unknown parameter; valid: eps, mu"),
    ({"params": {"mu": [1, -2]}}, "s.yaml: params.mu[1] = -2: must be a positive number"),
    ({"params": {"random_pick": [1]}}, "s.yaml: params.random_pick[0] = 1: must be true, false or null"),
    ({"instances": ["nowhere/*.dat"]}, "s.yaml: instances[0] = 'nowhere/*.dat': matches no file"),
    ({"instances": []}, "s.yaml: instances = []: empty"),
    ({"seeds": 3}, "s.yaml: seeds = 3: must be a list"),
    ({"seeds": [0, -1]}, "s.yaml: seeds[1] = -1: must be a non-negative integer"),
    ({"time_limit": 0}, "s.yaml: time_limit = 0: must be a positive number"),
    ({"repeat": 0}, "s.yaml: repeat = 0: must be a positive integer"),
    ({"alogrithms": ["cih"]}, "s.yaml: alogrithms: unknown key"),
    ({"jobs": [{"cell": "x.yaml"}]}, "s.yaml: jobs: plan jobs arrive with the `racingline plan` command"),
])
def test_validation_names_the_field(tmp_path, change, message):
    with pytest.raises(InvalidInputError) as e:
        parse_study(small(**change), tmp_path / "s.yaml")
    assert str(e.value).startswith(message), str(e.value)


def test_bad_study_rejected_before_any_run(tmp_path, capsys):
    path = write_study(tmp_path, small(params={"eps": [0.01], "mu": []}))
    code = main(["batch", str(path), "--out", str(tmp_path / "out")])
    _, err = capsys.readouterr()
    assert code == 2
    assert err.strip().splitlines() == ["racingline: error: study.yaml: params.mu = []: empty grid: give at least "
                                        "one value"]
    assert not (tmp_path / "out").exists()
    (tmp_path / "bad.yaml").write_text("instances: [a\n", encoding="utf-8")
    assert main(["batch", str(tmp_path / "bad.yaml"), "--out", str(tmp_path / "out")]) == 2
    assert "bad.yaml:2: not valid YAML" in capsys.readouterr().err


def test_identical_rows_on_one_two_workers_and_a_local_cluster(tmp_path):
    distributed = pytest.importorskip("dask.distributed")
    study = parse_study(small(), tmp_path / "s.yaml")
    tables = {}
    for label, kw in (("w1", {"workers": 1}), ("w2", {"workers": 2})):
        outcome = run_study(study, tmp_path / label, **kw)
        assert outcome.complete and outcome.finished == len(study) and outcome.errors == 0
        tables[label] = read_results(tmp_path / label / "results.csv")
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=False,
                                  dashboard_address=None) as cluster:
        outcome = run_study(study, tmp_path / "dask", scheduler=cluster.scheduler_address)
        assert outcome.complete and outcome.finished == len(study)
    tables["dask"] = read_results(tmp_path / "dask" / "results.csv")
    header, rows = tables["w1"]
    assert header == columns(["eps", "mu"])
    assert [r["run_id"] for r in rows] == [r.run_id for r in study.runs()]  # rewritten in grid order
    assert {r["status"] for r in rows} == {"converged"}
    assert all(float(r["deviation_pct"]) > -1e-3 for r in rows)
    for label in ("w2", "dask"):
        assert tables[label][0] == header
        assert [{k: v for k, v in r.items() if k != "seconds"} for r in tables[label][1]] == \
            [{k: v for k, v in r.items() if k != "seconds"} for r in rows], label


def test_failing_run_records_its_error_and_the_study_goes_on(tmp_path, capsys):
    inst = tmp_path / "inst"
    inst.mkdir()
    shutil.copy(GENTILINI / "tspn2DE5_1.dat", inst)
    (inst / "broken.dat").write_text("ellipse\n1 2 3 -4\n", encoding="utf-8")
    path = write_study(tmp_path, {"instances": ["inst/*.dat"], "algorithms": ["cih"], "params": {"eps": [1, 2]}})
    out = tmp_path / "out"
    code = main(["batch", str(path), "--out", str(out), "--workers", "1", "--no-progress"])
    _, err = capsys.readouterr()
    assert code == 1 and "2 of 4 runs failed" in err
    _, rows = read_results(out / "results.csv")
    assert len(rows) == 4
    broken = [r for r in rows if r["instance"] == "broken"]
    good = [r for r in rows if r["instance"] == "tspn2DE5_1"]
    assert [r["status"] for r in broken] == ["error", "error"]
    assert all("broken.dat:2" in r["error"] and r["length"] == "" for r in broken)
    assert [r["status"] for r in good] == ["converged", "converged"] and all(r["error"] == "" for r in good)
    # a finished error row counts as done: --resume has nothing left to run
    assert main(["batch", str(path), "--out", str(out), "--resume", "--no-progress"]) == 1
    assert len(read_results(out / "results.csv")[1]) == 4
    # --retry-errors runs the failed runs again once the file is fixed; their rows are replaced
    shutil.copy(GENTILINI / "tspn2DE5_2.dat", inst / "broken.dat")
    assert main(["batch", str(path), "--out", str(out), "--resume", "--retry-errors", "--no-progress"]) == 0
    _, rows = read_results(out / "results.csv")
    assert [(r["instance"], r["status"]) for r in rows] == [("broken", "converged")] * 2 + \
        [("tspn2DE5_1", "converged")] * 2
    # without --resume an existing table is not overwritten
    capsys.readouterr()
    assert main(["batch", str(path), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "results.csv: exists; pass --resume" in err[0], err


def _rows_on_disk(path: Path) -> int:
    try:
        return max(0, path.read_text(encoding="utf-8").count("\n") - 1)
    except OSError:
        return 0


def test_kill_and_resume_loses_and_repeats_nothing(tmp_path):
    files = [str(GENTILINI / f"tspn2DE{n}_{k}.dat") for n in (14, 15, 16) for k in (1, 2)]
    path = write_study(tmp_path, {"name": "killed", "instances": files, "algorithms": ["rand+c3opt"],
                                  "params": {"eps": [0.001, 0.01, 0.1, 1]}, "seeds": [0, 1, 2, 3, 4],
                                  "repeat": 2})
    study = load_study(path)
    total = len(study)
    out = tmp_path / "out"
    table = out / "results.csv"
    cmd = [sys.executable, "-m", "racingline", "batch", str(path), "--out", str(out), "--workers", "2",
           "--no-progress"]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, start_new_session=True)
    try:
        deadline = time.monotonic() + 30
        while _rows_on_disk(table) < 4 and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.01)
    finally:
        os.killpg(proc.pid, signal.SIGKILL)  # the whole group: the CLI and its worker processes
        proc.wait()
    before = read_results(table)[1]
    assert 4 <= len(before) < total, f"killed after {len(before)} of {total} rows"
    with open(table, "a", encoding="utf-8") as f:  # as if killed in the middle of writing a row
        f.write("killed,tspn2DE14_1/rand+c3opt/eps=0.001/seed=9,tspn2DE1")

    resumed = subprocess.run(cmd + ["--resume"], capture_output=True, text=True, timeout=60)
    assert resumed.returncode == 0, resumed.stderr
    assert f"{total - len(before)} runs in" in resumed.stdout
    header, after = read_results(table)
    ids = [r["run_id"] for r in after]
    assert len(ids) == len(set(ids)) == total
    assert ids == [r.run_id for r in study.runs()]
    assert not table.read_text(encoding="utf-8").count("seed=9")
    by_id = {r["run_id"]: r for r in after}
    assert all(by_id[r["run_id"]] == r for r in before)  # finished rows kept as they were


def test_report_summary_and_figures(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    path = write_study(tmp_path, small(algorithms=["cih"], seeds=[0], params={"eps": [0.01, 10], "mu": [0.01, 10]}))
    out = tmp_path / "out"
    assert main(["batch", str(path), "--out", str(out), "--workers", "1", "--no-progress"]) == 0
    capsys.readouterr()
    assert main(["batch", "report", str(out)]) == 0
    text = capsys.readouterr().out
    assert "| algorithm | eps | mu | runs | failed | mean ms |" in text
    assert text.count("| cih | ") == 4
    assert (out / "summary.md").is_file() and (out / "summary.csv").is_file()
    assert (out / "figures" / "cih.png").stat().st_size > 1000
    assert main(["batch", "report", str(tmp_path / "nothing")]) == 2
