"""The racingline CLI: the JSON schema, the human output, one-line errors with exit code 2, bench and demo."""

from __future__ import annotations

import csv
import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

from racingline.cli import main
from racingline.tspn import read_instance

from conftest import GENTILINI, INSTANCES, MENNELL, assert_feasible

DAT = GENTILINI / "tspn2DE5_1.dat"


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def check_solution_json(obj, path):
    assert set(obj) == {"instance", "algorithm", "length", "seconds", "order", "points"}
    inst = read_instance(path)
    assert obj["instance"] == inst.name
    assert isinstance(obj["length"], float) and isinstance(obj["seconds"], float)
    assert all(isinstance(i, int) for i in obj["order"])
    assert all(len(p) == inst.dim for p in obj["points"])
    assert_feasible([r.to_dict() for r in inst.regions], obj["order"], obj["points"], obj["length"])


@pytest.mark.parametrize("path", [DAT, MENNELL / "bubbles1.cetsp", INSTANCES / "examples" / "mixed.yaml"])
def test_json_output_schema(capsys, path):
    code, out, err = run(capsys, "tspn", "solve", path, "--json")
    assert code == 0, err
    lines = out.splitlines()
    assert len(lines) == 1
    obj = json.loads(lines[0])
    check_solution_json(obj, path)
    assert obj["algorithm"] == "racingline"  # the default (issue 7)


def test_json_output_through_the_installed_script():
    script = Path(sys.executable).with_name("racingline")
    cmd = [str(script)] if script.exists() else [sys.executable, "-m", "racingline"]
    p = subprocess.run(cmd + ["tspn", "solve", str(DAT), "--json", "--algorithm", "CIH+3Impr"],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    assert p.stderr == ""
    obj = json.loads(p.stdout)
    check_solution_json(obj, DAT)
    assert obj["algorithm"] == "cih+3impr"


def test_human_output(capsys):
    code, out, err = run(capsys, "tspn", "solve", DAT, "--algorithm", "cih", "--seed", "1", "--eps", "0.01")
    assert code == 0 and err == ""
    assert "tspn2DE5_1 (5 regions, 2-D, gentilini)" in out
    for word in ("known optimum 191.255: deviation", "time", "status     converged", "feasible   yes"):
        assert word in out


def write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text)
    return p


BAD_FILES = {
    "empty.dat": ("", r"empty\.dat:\d+: "),
    "columns.dat": ("ellipse\n1 2 3 4\n1 2 3\n", r"columns\.dat:3: "),
    "nan.dat": ("ellipse\n1 2 3 4\n1 nan 3 4\n", r"nan\.dat:3: .*nan"),
    "negative.dat": ("ellipse\n1 2 3 4\n5 6 7 -1\n", r"negative\.dat:3: b = -1: must not be negative"),
    "kind.json": ('{"name": "k", "dim": 2, "regions": [\n {"kind": "disk", "center": [0, 0], "radius": 1},\n'
                  ' {"kind": "blob", "center": [1, 1]}\n]}\n', r"kind\.json:\d+: .*blob"),
    "radius.cetsp": ("//Depot is 0, 0, 0\n1 2 0 10 1\n3 4 0 -2 1\n", r"radius\.cetsp:3: .*-2"),
    "format.txt": ("ellipse\n", r"format\.txt:0: extension = \.txt: unknown instance format"),
}


@pytest.mark.parametrize("name", sorted(BAD_FILES))
def test_bad_file_is_one_line_naming_file_and_line(capsys, tmp_path, name):
    text, pattern = BAD_FILES[name]
    code, out, err = run(capsys, "tspn", "solve", write(tmp_path, name, text))
    assert code == 2 and out == ""
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("racingline: error: ")
    assert re.search(pattern, lines[0]), lines[0]


@pytest.mark.parametrize(
    "argv, message",
    [
        (["tspn", "solve", DAT, "--algorithm", "cih+4opt"], "racingline: error: algorithm: cih+4opt: unknown algorithm"),
        (["tspn", "solve", "no-such-file.dat"], "racingline: error: no-such-file.dat: no such file"),
        (["tspn", "solve", DAT, "--plot", "tour.gif"], "racingline: error: --plot tour.gif: unknown picture format"),
        (["tspn", "bench", "gentilini", "--algorithms", "cih,nope"], "racingline: error: algorithm: nope:"),
        (["tspn", "bench", "gentilini", "--instances", "/nonexistent"], "racingline: error: no gentilini instances"),
    ],
)
def test_bad_arguments_are_one_line(capsys, argv, message):
    code, out, err = run(capsys, *argv)
    assert code == 2 and out == ""
    assert len(err.splitlines()) == 1 and err.startswith(message), err


@pytest.mark.parametrize("argv", [["tspn", "solve", DAT, "--eps", "-1"], ["tspn", "solve"], ["nope"], []])
def test_usage_errors_exit_2(capsys, argv):
    code, out, err = run(capsys, *argv)
    assert code == 2 and "Traceback" not in err


def test_help_and_version_exit_0(capsys):
    assert run(capsys, "--help")[0] == 0
    code, out, _ = run(capsys, "--version")
    assert code == 0 and out.startswith("racingline ")


@pytest.mark.parametrize("suffix", [".png", ".svg"])
def test_plot_option_writes_a_picture(capsys, tmp_path, suffix):
    pytest.importorskip("matplotlib")
    pic = tmp_path / f"tour{suffix}"
    code, out, err = run(capsys, "tspn", "solve", DAT, "--plot", pic)
    assert code == 0, err
    data = pic.read_bytes()
    assert len(data) > 1000
    assert data.startswith(b"\x89PNG") if suffix == ".png" else b"<svg" in data[:1000]


def test_bench_gentilini_writes_csv_and_markdown(capsys, tmp_path):
    code, out, err = run(capsys, "tspn", "bench", "gentilini", "--only", "tspn2DE5_1,tspn2DE6_1",
                         "--algorithms", "cih,cih+c3opt", "--out", tmp_path)
    assert code == 0, err
    rows = list(csv.DictReader((tmp_path / "gentilini.csv").open()))
    assert [(r["instance"], r["algorithm"]) for r in rows] == [
        ("tspn2DE5_1", "cih"), ("tspn2DE5_1", "cih+c3opt"), ("tspn2DE6_1", "cih"), ("tspn2DE6_1", "cih+c3opt")]
    assert all(r["feasible"] == "yes" and float(r["dev_optimum_pct"]) > -1e-3 for r in rows)
    md = (tmp_path / "gentilini.md").read_text()
    assert "Table 7.1" in md and "racingline tspn bench gentilini" in md and "| cih+c3opt |" in md
    assert "mean dev optimum (%)" in out and "tspn2DE6_1" in out
    assert sorted(p.name for p in tmp_path.iterdir()) == ["gentilini.csv", "gentilini.md"]  # no temp files


def test_bench_mennell_reports_both_references(capsys, tmp_path, monkeypatch):
    monkeypatch.setenv("RACINGLINE_DATA", str(INSTANCES))
    code, out, err = run(capsys, "tspn", "bench", "mennell", "--only", "bubbles1", "--algorithms", "cih",
                         "--out", tmp_path)
    assert code == 0, err
    (row,) = list(csv.DictReader((tmp_path / "mennell.csv").open()))
    assert float(row["ref_thesis"]) == pytest.approx(349.134774047349)
    assert float(row["ref_best_known"]) == pytest.approx(349.1349)
    assert row["feasible"] == "yes" and row["n_regions"] == "37"


def test_tspn_demo_writes_the_picture(capsys, tmp_path):
    pytest.importorskip("matplotlib")
    code, out, err = run(capsys, "demo", "--tspn", "--out", tmp_path / "demo")
    assert code == 0, err
    assert "known optimum 312.493" in out and "feasible   yes" in out
    png = tmp_path / "demo" / "tour.png"
    assert png.read_bytes().startswith(b"\x89PNG") and str(png.resolve()) in out
