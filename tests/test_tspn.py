"""racingline.tspn: every algorithm gives a feasible tour, the input forms agree, bad input is an error."""

from __future__ import annotations

import json
import threading
import time

import numpy as np
import pytest

import racingline
from racingline import InvalidInputError, RacinglineError
from racingline.geometry import Disk, Ellipse, Point, to_dict
from racingline.tspn import ALGORITHM_NAMES, TspnResult, read_instance, solve, verify_tour

from conftest import GENTILINI, MENNELL, assert_feasible


@pytest.mark.parametrize("name", ["tspn2DE7_1", "tspn2DE12_2", "tspn2DE16_1"])
@pytest.mark.parametrize("algorithm", ALGORITHM_NAMES)
def test_every_algorithm_gives_a_feasible_tour(name, algorithm, optima):
    inst = read_instance(GENTILINI / f"{name}.dat")
    r = solve(inst, algorithm)
    assert isinstance(r, TspnResult)
    assert r.algorithm == algorithm and r.status == "converged"
    assert r.points.shape == (len(inst), 2) and r.order.dtype.kind == "i"
    assert_feasible([to_dict(x) for x in inst.regions], r.order, r.points, r.length)
    assert r.verify(inst) is None
    # No feasible tour is shorter than the optimum (published to 3 decimals).
    assert r.length >= optima[name] - 5e-4
    assert r.seconds > 0 and r.counts["constrictions"] > 0


def test_default_algorithm_is_near_the_optimum(optima):
    r = solve(read_instance(GENTILINI / "tspn2DE12_2.dat"))
    assert r.algorithm == racingline.DEFAULT_ALGORITHM == "racingline"
    assert r.length <= optima["tspn2DE12_2"] * 1.01


def test_region_forms_agree():
    regions = [Ellipse((0, 0), 2, 1), Ellipse((10, 1), 1, 3, angle=0.5), Disk((6, 8), 1.5), Point((-3, 6))]
    dicts = [to_dict(r) for r in regions]
    results = [solve(x, seed=3) for x in (regions, dicts, json.dumps(dicts), tuple(regions))]
    for r in results[1:]:
        assert np.array_equal(r.order, results[0].order)
        assert np.array_equal(r.points, results[0].points)
        assert r.length == results[0].length


def test_same_seed_same_tour():
    inst = read_instance(MENNELL / "bubbles1.cetsp")
    a, b = solve(inst, "cih", seed=7, random_pick=True), solve(inst, "cih", seed=7, random_pick=True)
    assert np.array_equal(a.order, b.order) and a.length == b.length


def test_mennell_instance_has_its_depot_last():
    inst = read_instance(MENNELL / "bubbles1.cetsp")
    assert inst.format == "mennell" and inst.dim == 2
    assert inst.depot == len(inst) - 1 and isinstance(inst.regions[inst.depot], Point)
    r = solve(inst, "cih+2impr")
    assert r.points.shape == (len(inst), 2)
    assert_feasible([to_dict(x) for x in inst.regions], r.order, r.points, r.length)


def test_time_limit_returns_a_complete_feasible_tour():
    inst = read_instance(MENNELL / "bonus1000.cetsp")
    r = solve(inst, "cih", time_limit=0.2)
    assert r.status == "time_limit"
    assert r.seconds < 10
    assert_feasible([to_dict(x) for x in inst.regions], r.order, r.points, r.length)


def test_gil_is_released_during_a_solve():
    inst = read_instance(MENNELL / "bonus1000.cetsp")
    regions = [to_dict(x) for x in inst.regions]
    done = threading.Event()
    t = threading.Thread(target=lambda: (solve(regions, "cih", time_limit=0.5), done.set()))
    t.start()
    ticks, t0 = 0, time.perf_counter()
    while not done.is_set() and time.perf_counter() - t0 < 30:
        ticks += 1  # runs only while the solving thread does not hold the GIL
    t.join()
    assert ticks > 10_000


@pytest.mark.parametrize(
    "regions, message",
    [
        ([{"kind": "disk", "center": [0, 0], "radius": -1}], "radius of item 0: -1: must not be negative"),
        ([{"kind": "ellipse", "center": [0, 0], "a": 1, "b": -0.5}], "b of item 0: -0.5: must not be negative"),
        ([{"kind": "disk", "center": [0, float("nan")], "radius": 1}], "must be a finite number"),
        ([{"kind": "blob", "center": [0, 0]}], "regions[0]: unknown variant `blob`"),
        ([{"kind": "disk", "centre": [0, 0], "radius": 1}], "regions[0]: unknown field `centre`"),
        ([], "regions"),
        ("[{", "regions: "),
    ],
)
def test_invalid_regions_raise_invalid_input(regions, message):
    with pytest.raises(InvalidInputError) as e:
        solve(regions)
    assert message in str(e.value)
    assert isinstance(e.value, RacinglineError) and "\n" not in str(e.value)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"algorithm": "cih+4opt"}, "algorithm: cih+4opt: unknown algorithm"),
        ({"eps": 0.0}, "eps: 0: must be a positive number"),
        ({"mu": float("inf")}, "mu: inf: must be a positive number"),
        ({"time_limit": -1.0}, "time_limit: -1: must be a positive number of seconds"),
        ({"seed": -1}, "seed: -1: must be a non-negative integer"),
    ],
)
def test_invalid_parameters_raise_invalid_input(kwargs, message):
    with pytest.raises(InvalidInputError, match=message.replace("+", r"\+")):
        solve([Disk((0, 0), 1), Disk((3, 0), 1)], **kwargs)


def test_verify_tour_finds_each_violation():
    regions = [Disk((0, 0), 1), Disk((10, 0), 1), Disk((5, 5), 1)]
    r = solve(regions)
    assert verify_tour(regions, r.order, r.points, r.length) is None
    moved = r.points.copy()
    moved[0] += 0.5
    assert "outside region" in verify_tour(regions, r.order, moved, r.length)
    assert "differs from recomputed" in verify_tour(regions, r.order, r.points, r.length + 1e-3)
    assert "not a permutation" in verify_tour(regions, [0, 0, 1], r.points, r.length)
    assert "order has 2 entries" in verify_tour(regions, [0, 1], r.points[:2], r.length)


def test_read_instance_errors_name_file_and_line(tmp_path):
    bad = tmp_path / "bad.dat"
    bad.write_text("ellipse\n1 2 3 4\n1 2 3 -1\n")
    with pytest.raises(InvalidInputError, match=r"bad\.dat:3: b = -1: must not be negative"):
        read_instance(bad)
