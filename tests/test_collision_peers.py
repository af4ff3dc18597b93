"""Collision core at small sizes (the full-size figures: benchmarks/collision/README.md): zero misses of the certified motion check
against 1 mm sampling, planner paths re-checked and repeated per seed."""
import sys
from pathlib import Path

import numpy as np
import pytest

BENCH = Path(__file__).resolve().parents[1] / "benchmarks" / "collision"
sys.path.insert(0, str(BENCH))

cell = pytest.importorskip("cell")


def test_certified_motion_check_misses_nothing_near_the_torus():
    model, robot = cell.load(BENCH / "kr30_boxes_mesh.json")
    lo, hi = cell.limits(robot)
    rng = np.random.default_rng(8)
    hits = 0
    for _ in range(60):
        q0 = rng.uniform(np.maximum(lo, -np.pi), np.minimum(hi, np.pi))
        if model.check(q0) is not None:
            continue
        q1 = np.clip(q0 + rng.uniform(-0.4, 0.4, 6), lo, hi)
        k = int(np.ceil(model.displacement_bound(q0, q1) / 0.001)) + 1
        dense = model.check_batch(q0 + np.linspace(0, 1, k)[:, None] * (q1 - q0)).any()
        verdict = model.check_motion(q0, q1)
        hits += bool(dense)
        assert not (dense and verdict["free"]), (q0, q1)
    assert hits > 3


def test_planner_paths_recheck_and_repeat_per_seed():
    model, robot = cell.load(BENCH / "kr30_shelf.json")
    lo, hi = cell.limits(robot)
    import bench_planner

    for a, b in bench_planner.pairs(model, lo, hi, 3, np.random.default_rng(4)):
        r = model.plan(a, b, seed=3)
        assert r["found"], r
        assert bench_planner.recheck(model, r["waypoints"], None)
        assert np.array_equal(model.plan(a, b, seed=3)["waypoints"], r["waypoints"])
