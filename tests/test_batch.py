"""Batch runs and parameter studies (issue 8): grid expansion, validation naming the field, identical rows on
one worker, two and a Dask LocalCluster, kill and resume, failing runs recorded; the same for plan studies
(jobs x strategies) on two small jobs that plan in well under a second."""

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
    ({"jobs": ["x.yaml"]}, "s.yaml: instances: a key of TSPN studies, and this study has jobs (plan jobs)"),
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


# -- plan studies (jobs x strategies) -------------------------------------------------------------------------

EXAMPLE_JOBS = Path(__file__).resolve().parents[1] / "examples" / "jobs"


def plan_jobs(tmp_path: Path) -> Path:
    """Two fast jobs in ``tmp_path/jobs``: the camera inspection (eight points, nominal) and a 2-task plastic
    cover with one Smoothed RBA iteration at 50 Hz and no time budget (so every result is deterministic)."""
    jobs = tmp_path / "jobs"
    jobs.mkdir()
    shutil.copy(EXAMPLE_JOBS / "camera-inspection.yaml", jobs / "camera.yaml")
    cover = yaml.safe_load((EXAMPLE_JOBS / "plastic-cover.yaml").read_text(encoding="utf-8"))
    cover["name"] = "cover2"
    cover["tasks"] = cover["tasks"][1:3]
    cover["plan"].pop("time_limit")
    cover["plan"]["smooth"] = {"iterations": 1, "vias": 24, "frequency": 50}
    (jobs / "cover2.yaml").write_text(yaml.safe_dump(cover, sort_keys=False), encoding="utf-8")
    return jobs


def plan_study(**over) -> dict:
    data = {"name": "plans", "jobs": ["jobs/*.yaml"], "strategies": ["c1", "c1-c2", "c1+c2"],
            "params": {"metric": ["time", "cspace"]}, "seeds": [0]}
    data.update(over)
    return data


def _without_seconds(rows):
    return [{k: v for k, v in r.items() if k != "seconds"} for r in rows]


def test_plan_study_grid(tmp_path):
    plan_jobs(tmp_path)
    study = parse_study(plan_study(params={"metric": ["cspace"], "frequency": [25, None]}, seeds=[0, 3]),
                        tmp_path / "s.yaml")
    assert study.kind == "plan" and [n for n, _ in study.jobs] == ["camera", "cover2"]
    runs = study.runs()
    assert len(runs) == len(study) == 2 * 3 * 2 * 2
    assert runs[0].run_id == "camera/c1/metric=cspace/frequency=25/seed=0"
    assert runs[3].run_id == "camera/c1/metric=cspace/frequency=default/seed=3"
    assert runs[-1].run_id == "cover2/c1+c2/metric=cspace/frequency=default/seed=3"
    assert study.columns() == ["study", "run_id", "job", "strategy", "metric", "frequency", "seed", "cost", "c1",
                               "improvement", "tour", "cycle_time", "max_jerk", "seconds", "status", "error",
                               "racingline_version"]
    # without a metric in the grid each run plans with its job's plan.metric, which the metric column shows
    bare = parse_study({"jobs": "jobs/camera.yaml", "strategies": "C1"}, tmp_path / "bare.yaml")
    assert [(r.run_id, r.metric, r.time_limit) for r in bare.runs()] == [("camera/c1/seed=0", "time", None)]
    # the shipped example: the plastic cover x 3 strategies x 2 metrics, 30 s each
    example = load_study(Path(__file__).resolve().parents[1] / "benchmarks" / "studies" / "plan_strategies.yaml")
    assert (example.kind, [n for n, _ in example.jobs], example.strategies, example.time_limit, len(example)) == \
        ("plan", ["plastic-cover"], ["c1", "c1-c2", "c1+c2"], 30.0, 6)


@pytest.mark.parametrize("change, message", [
    ({"instances": ["x.dat"]}, "s.yaml: instances: a key of TSPN studies, and this study has jobs (plan jobs)"),
    ({"repeat": 2}, "s.yaml: repeat: a key of TSPN studies, and this study has jobs"),
    ({"strategies": ["c1", "c3"]}, "s.yaml: strategies[1] = 'c3': unknown strategy; valid: c1, c1-c2, c1+c2"),
    ({"strategies": []}, "s.yaml: strategies = []: empty"),
    ({"jobs": ["nowhere/*.yaml"]}, "s.yaml: jobs[0] = 'nowhere/*.yaml': matches no file"),
    ({"jobs": ["jobs/*.yaml", "bad/broken.yaml"]}, "s.yaml: jobs[1] = 'bad/broken.yaml': "),
    ({"jobs": ["jobs/*.txt"]}, "s.yaml: jobs[0] = 'jobs/*.txt': matches no job file (known suffixes: .yaml"),
    ({"params": {"metric": ["time", "length"]}}, "s.yaml: params.metric[1] = 'length': must be one of time, cspace"),
    ({"params": {"eps": [1]}}, "s.yaml: params.eps: unknown parameter; valid: metric, frequency, slow_down"),
    ({"params": {"slow_down": [0.5]}}, "s.yaml: params.slow_down[0] = 0.5: must be a factor in [1, 10] (or null"),
    ({"params": {"frequency": [0]}}, "s.yaml: params.frequency[0] = 0: must be in [10, 10000] Hz (or null"),
    # the core's range, which the planner applies: 1 Hz was once accepted by the study and refused by the run
    ({"params": {"frequency": [1]}}, "s.yaml: params.frequency[0] = 1: must be in [10, 10000] Hz (or null"),
    ({"params": {"frequency": [float("nan")]}}, "s.yaml: params.frequency[0] = nan: must be a finite number"),
    ({"time_limit": -1}, "s.yaml: time_limit = -1: must be a positive number"),
])
def test_plan_study_validation_names_the_field(tmp_path, change, message):
    jobs = plan_jobs(tmp_path)
    broken = yaml.safe_load((jobs / "camera.yaml").read_text(encoding="utf-8"))
    broken["tasks"][0]["point"]["at"] = [0, 0]
    (tmp_path / "bad").mkdir()
    (tmp_path / "bad" / "broken.yaml").write_text(yaml.safe_dump(broken), encoding="utf-8")
    (jobs / "notes.txt").write_text("not a job\n", encoding="utf-8")
    data = plan_study(**change)
    if "strategies" in change and not change["strategies"]:
        data["strategies"] = []
    with pytest.raises(InvalidInputError) as e:
        parse_study(data, tmp_path / "s.yaml")
    assert str(e.value).startswith(message), str(e.value)
    assert "\n" not in str(e.value)
    if "bad/broken.yaml" in message:  # the loader's own message follows, naming the job file and its field
        assert str(e.value).endswith("broken.yaml: tasks[0].point.at: [0, 0]: needs exactly 3 items"), str(e.value)


def test_bad_plan_study_rejected_before_any_run(tmp_path, capsys):
    jobs = plan_jobs(tmp_path)
    (jobs / "cover2.yaml").write_text("name: cover2\nrobot: kr30l16\n", encoding="utf-8")
    path = write_study(tmp_path, plan_study())
    assert main(["batch", str(path), "--out", str(tmp_path / "out"), "--no-progress"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("racingline: error: study.yaml: jobs[0] = 'jobs/*.yaml': "), err
    assert "cover2.yaml: " in err[0], err
    assert not (tmp_path / "out").exists()


def test_plan_rows_identical_on_one_two_workers_and_a_local_cluster(tmp_path):
    import racingline

    plan_jobs(tmp_path)
    study = parse_study(plan_study(), tmp_path / "s.yaml")
    tables = {}
    for label, kw in (("w1", {"workers": 1}), ("w2", {"workers": 2})):
        outcome = run_study(study, tmp_path / label, **kw)
        assert outcome.complete and outcome.finished == len(study) == 12 and outcome.errors == 0
        tables[label] = read_results(tmp_path / label / "results.csv")
    distributed = pytest.importorskip("dask.distributed")
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=False,
                                  dashboard_address=None) as cluster:
        assert run_study(study, tmp_path / "dask", scheduler=cluster.scheduler_address).complete
    tables["dask"] = read_results(tmp_path / "dask" / "results.csv")
    header, rows = tables["w1"]
    assert header == study.columns()
    assert [r["run_id"] for r in rows] == [r.run_id for r in study.runs()]
    assert {r["status"] for r in rows} <= {"converged", "iteration_limit"}
    for r in rows:  # the documented promise of a plan, and the improvement's definition
        cost, c1 = float(r["cost"]), float(r["c1"])
        assert 0 < cost <= c1 * (1 + 1e-12), r["run_id"]
        assert float(r["improvement"]) == pytest.approx(1 - cost / c1, abs=1e-12)
    for label in ("w2", "dask"):
        assert tables[label][0] == header
        assert _without_seconds(tables[label][1]) == _without_seconds(rows), label
    # a row is the plan of its job with its strategy and metric, as racingline.plan gives it directly
    row = next(r for r in rows if r["run_id"] == "cover2/c1-c2/metric=cspace/seed=0")
    direct = racingline.plan(str(tmp_path / "jobs" / "cover2.yaml"), strategy="c1-c2", metric="cspace").data["cost"]
    assert [float(row[k]) for k in ("cost", "c1", "tour", "cycle_time", "max_jerk")] == \
        [direct["supporting"]["plan"], direct["supporting"]["c1"], direct["tour"]["plan"], direct["cycle_time"],
         direct["max_jerk"]["plan"]]


def test_plan_overrides_reach_the_planner(tmp_path):
    import racingline

    jobs = plan_jobs(tmp_path)
    study = parse_study(plan_study(jobs=["jobs/camera.yaml"], strategies=["c1+c2"],
                                   params={"metric": ["time"], "frequency": [25, None]}, seeds=[5]),
                        tmp_path / "s.yaml")
    run_study(study, tmp_path / "out", workers=1)
    _, rows = read_results(tmp_path / "out" / "results.csv")
    by_freq = {r["frequency"]: r for r in rows}
    assert set(by_freq) == {"25", ""}
    # the same job with the override written into its file (and the seed), planned directly
    doc = yaml.safe_load((jobs / "camera.yaml").read_text(encoding="utf-8"))
    doc["plan"].update(seed=5, smooth={"frequency": 25})
    (jobs / "camera25.yaml").write_text(yaml.safe_dump(doc), encoding="utf-8")
    at25 = racingline.plan(str(jobs / "camera25.yaml"), strategy="c1+c2", metric="time").data["cost"]
    assert float(by_freq["25"]["cycle_time"]) == at25["cycle_time"]
    assert float(by_freq["25"]["cost"]) == at25["supporting"]["plan"]
    assert by_freq["25"]["cycle_time"] != by_freq[""]["cycle_time"]  # 25 Hz rounds the segments up to 40 ms


def test_plan_resume_after_a_partial_table_and_a_failing_run(tmp_path):
    jobs = plan_jobs(tmp_path)
    study = parse_study(plan_study(), tmp_path / "s.yaml")
    full = run_study(study, tmp_path / "full", workers=1)
    header, rows = read_results(full.results)
    out = tmp_path / "out"
    out.mkdir()
    table = out / "results.csv"
    text = full.results.read_text(encoding="utf-8").splitlines(keepends=True)
    table.write_text("".join(text[:6]) + text[6][:25], encoding="utf-8")  # 5 rows and a partial 6th
    outcome = run_study(study, out, workers=2, resume=True)
    assert (outcome.skipped, outcome.finished, outcome.complete) == (5, len(study) - 5, True)
    _, after = read_results(table)
    assert after[:5] == rows[:5]  # the finished rows are kept as they were, seconds and all
    assert _without_seconds(after) == _without_seconds(rows)
    # a run that fails records its error and the study goes on
    (jobs / "cover2.yaml").unlink()
    failing = run_study(study, tmp_path / "failing", workers=1)
    assert failing.complete and failing.errors == 6
    _, rows = read_results(failing.results)
    assert all(r["status"] in ("converged", "iteration_limit") for r in rows[:6])
    assert [r["status"] for r in rows[6:]] == ["error"] * 6
    assert all("cover2.yaml: no such job file" in r["error"] and r["cost"] == "" for r in rows[6:])


def test_plan_report(tmp_path, capsys):
    plan_jobs(tmp_path)
    path = write_study(tmp_path, plan_study(jobs=["jobs/camera.yaml"]))
    out = tmp_path / "out"
    assert main(["batch", str(path), "--out", str(out), "--workers", "1", "--no-progress"]) == 0
    assert "| job | strategy | metric | runs | failed | mean cost |" in capsys.readouterr().out
    assert main(["batch", "report", str(out)]) == 0
    text = capsys.readouterr().out
    assert text.count("| camera | ") == 6
    _, rows = read_results(out / "results.csv")
    _, summary = read_results(out / "summary.csv")
    for s in summary:
        mine = [r for r in rows if (r["strategy"], r["metric"]) == (s["strategy"], s["metric"])]
        assert int(s["runs"]) == len(mine) == 1
        assert float(s["mean_cost"]) == float(mine[0]["cost"])
        assert float(s["mean_improvement"]) == float(mine[0]["improvement"])
    assert not (out / "figures").exists()
