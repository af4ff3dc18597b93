"""Structure-aware fuzzing of the Python loaders (issue 15 item 9): job files, study files, robot files and
raw bytes, with Hypothesis.

Each input starts from a valid document (the example jobs, the benchmark studies, a robot file) and is mutated
in its structure — a value replaced by a wrong type or an extreme number (±1e308, 1e-300, NaN, ±inf, a
400-digit integer, 2**64, −1, 0), a key removed, renamed or added, a list emptied or repeated, a file name
pointing at a missing or a binary file — or written as bytes and damaged. Property: the loader returns, or it
raises racingline's input error with one line that names the file; never another exception (a traceback in
the CLI).

``pytest tests/test_fuzz_loaders.py`` runs 40 examples per loader; ``RACINGLINE_FUZZ_EXAMPLES=N`` runs N (the
recorded run in benchmarks/RESULTS.md: ``benchmarks/fuzz/run_python.sh``).
"""

from __future__ import annotations

import copy
import math
import os
from pathlib import Path
from typing import Any, List

import pytest
import yaml

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

import racingline  # noqa: E402
from racingline.batch.study import load_study, parse_study  # noqa: E402
from racingline.job import load_job  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
JOBS = [yaml.safe_load((REPO / "examples" / "jobs" / f"{n}.yaml").read_text())
        for n in ("plastic-cover", "dashboard-casing", "camera-inspection")]
STUDIES = [yaml.safe_load(p.read_text()) for p in sorted((REPO / "benchmarks" / "studies").glob("*.yaml"))]
ROBOT = (REPO / "crates" / "racingline" / "tests" / "data" / "kr30l16.yaml").read_text()
EXAMPLES = int(os.environ.get("RACINGLINE_FUZZ_EXAMPLES", "40"))

FUZZ = settings(max_examples=EXAMPLES, deadline=None, derandomize=EXAMPLES <= 40, database=None,
                suppress_health_check=list(HealthCheck))

KEYS = ["name", "robot", "tool", "length", "mount", "home_deg", "workpiece", "origin", "rpy_deg", "defaults",
        "tasks", "plan", "smooth", "vias", "frequency", "speed", "duration", "dwell", "law", "type", "circle",
        "radius", "center", "polyline", "vertices", "csv", "dxf", "file", "scale", "chord_tolerance", "slot",
        "length", "width", "point", "at", "segment", "orientation", "tolerance", "seed", "time_limit",
        "instances", "algorithms", "params", "seeds", "jobs", "strategies", "metric", "output", "formats"]

extreme = st.one_of(
    st.sampled_from([1e308, -1e308, 1e-300, -0.0, 0, -1, 2**64, 2**63, 10**400, -(10**400), math.nan, math.inf,
                     -math.inf, True, None, "", "1e-3", "=cmd", "é", [], {}, [[[[[[[[1]]]]]]]], "nope.csv",
                     "data/missing.dxf", "/dev/null", "../../../../etc/passwd"]),
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(min_value=-(2**70), max_value=2**70),
    st.text(max_size=20),
    st.lists(st.floats(-1e3, 1e3), max_size=8),
)


def mutate(doc: Any, data: Any, depth: int = 0) -> Any:
    """``doc`` with one structural edit at a node chosen by ``data``."""
    if isinstance(doc, dict) and doc and depth < 8 and data.draw(st.booleans()):
        k = data.draw(st.sampled_from(sorted(doc, key=str)))
        doc[k] = mutate(doc[k], data, depth + 1)
        return doc
    if isinstance(doc, list) and doc and depth < 8 and data.draw(st.booleans()):
        i = data.draw(st.integers(0, len(doc) - 1))
        doc[i] = mutate(doc[i], data, depth + 1)
        return doc
    op = data.draw(st.integers(0, 4))
    if isinstance(doc, dict) and doc and op == 0:
        del doc[data.draw(st.sampled_from(sorted(doc, key=str)))]
        return doc
    if isinstance(doc, dict) and op == 1:
        doc[data.draw(st.sampled_from(KEYS))] = copy.deepcopy(data.draw(extreme))
        return doc
    if isinstance(doc, list) and doc and op == 2:
        return doc * data.draw(st.integers(0, 30))
    # a copy: the strategy's constants ([], {}, nests) must not be edited by later mutations
    return copy.deepcopy(data.draw(extreme))


def document(seeds: List[Any], data: Any) -> Any:
    doc = copy.deepcopy(data.draw(st.sampled_from(seeds)))
    for _ in range(data.draw(st.integers(1, 3))):
        doc = mutate(doc, data)
    return doc


def as_bytes(doc: Any, data: Any) -> bytes:
    """The document as YAML or JSON text, sometimes damaged byte-wise or re-encoded."""
    try:
        text = yaml.safe_dump(doc, allow_unicode=True)
    except (yaml.YAMLError, RecursionError, ValueError, OverflowError):
        text = repr(doc)
    raw = text.encode("utf-8")
    how = data.draw(st.integers(0, 5))
    if how == 1:
        raw = raw[: data.draw(st.integers(0, len(raw)))]
    elif how == 2 and raw:
        i = data.draw(st.integers(0, len(raw) - 1))
        raw = raw[:i] + data.draw(st.binary(min_size=1, max_size=8)) + raw[i + 1:]
    elif how == 3:
        raw = text.encode(data.draw(st.sampled_from(["utf-16", "latin-1", "utf-32"])), errors="replace")
    elif how == 4:
        raw = data.draw(st.binary(max_size=200))
    return raw


def one_line_error(e: BaseException, label: str) -> None:
    msg = str(e)
    assert "\n" not in msg and msg.strip(), repr(msg)
    assert label in msg, msg


def _job_folder(tmp_path_factory: Any) -> Path:
    d = tmp_path_factory.mktemp("fuzzjob")
    (d / "data").mkdir()
    for p in (REPO / "examples" / "jobs" / "data").glob("*"):
        (d / "data" / p.name).write_bytes(p.read_bytes())
    (d / "binary.csv").write_bytes(bytes(range(256)))
    return d


@pytest.fixture(scope="module")
def folder(tmp_path_factory) -> Path:
    return _job_folder(tmp_path_factory)


@FUZZ
@given(data=st.data())
def test_job_documents(folder, data):
    doc = document(JOBS, data)
    if not isinstance(doc, dict):  # load_job takes a str as a file name: keep the document a mapping
        doc = {"name": "x", "tasks": doc}
    try:
        load_job(doc, base_dir=folder)
    except racingline.InvalidInputError as e:
        one_line_error(e, "<job>")


@FUZZ
@given(data=st.data())
def test_job_files_as_bytes(folder, data):
    raw = as_bytes(document(JOBS, data), data)
    name = data.draw(st.sampled_from(["fuzz.yaml", "fuzz.json"]))
    (folder / name).write_bytes(raw)
    try:
        load_job(folder / name)
    except racingline.InvalidInputError as e:
        one_line_error(e, name)


@FUZZ
@given(data=st.data())
def test_study_documents_and_files(folder, data):
    doc = document(STUDIES, data)
    try:
        parse_study(doc, REPO / "benchmarks" / "studies" / "fuzz.yaml")
    except racingline.InvalidInputError as e:
        one_line_error(e, "fuzz.yaml")
    except FileNotFoundError:  # documented: an instance or job file that does not exist
        pass
    (folder / "study.yaml").write_bytes(as_bytes(doc, data))
    try:
        load_study(folder / "study.yaml")
    except racingline.InvalidInputError as e:
        one_line_error(e, "study.yaml")
    except FileNotFoundError:
        pass


@FUZZ
@given(data=st.data())
def test_robot_files(folder, data):
    raw = as_bytes(document([yaml.safe_load(ROBOT)], data), data)
    (folder / "robot.yaml").write_bytes(raw)
    try:
        racingline.Robot.from_file(folder / "robot.yaml")
    except racingline.InvalidInputError as e:
        one_line_error(e, "robot.yaml")
