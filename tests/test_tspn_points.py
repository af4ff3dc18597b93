"""Issue 16: point targets (radius 0) and the committed variant families.

An instance of points is a TSP: racingline's tour length equals LKH's (elkai) on a small one. The variant
script writes the committed files byte for byte, and every variant reads and solves feasibly.
"""

from __future__ import annotations

import importlib.util
import math
from pathlib import Path

import numpy as np
import pytest

from racingline.geometry import Disk, to_dict
from racingline.tspn import read_instance, solve

from conftest import assert_feasible

ROOT = Path(__file__).resolve().parents[1]
VARIANTS = ROOT / "benchmarks" / "instances" / "variants"


def _make_variants():
    spec = importlib.util.spec_from_file_location("make_variants", ROOT / "benchmarks" / "tspn" / "make_variants.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.mark.parametrize("seed", [7, 8, 9])
def test_points_only_is_a_tsp_near_lkh(seed):
    """40 points: racingline's tour is a TSP tour through the centres, within 1 % of LKH's (elkai).

    Measured (untimed default): seeds 8 and 9 equal or shorter than LKH's tour (elkai works on a rounded
    matrix), seed 7 0.91 % longer — the untimed stagnation rule (n kicks without improvement) stops
    early; with ``time_limit=1`` it ends 0.06 % below LKH. The exact optimum on small instances is checked
    by enumeration in crates/racingline/tests/tspn_points.rs.
    """
    elkai = pytest.importorskip("elkai")
    rng = np.random.default_rng(seed)
    xy = rng.uniform(0, 100, size=(40, 2))
    regions = [Disk((float(x), float(y)), 0.0) for x, y in xy]
    r = solve(regions, "racingline", seed=1)
    assert r.status == "converged"
    assert_feasible([to_dict(x) for x in regions], r.order, r.points, r.length)
    np.testing.assert_array_equal(r.points, xy[r.order])
    dist = np.sqrt(((xy[:, None, :] - xy[None, :, :]) ** 2).sum(axis=2))
    tour = [int(i) for i in elkai.DistanceMatrix(dist.tolist()).solve_tsp(runs=10)]
    tour = tour[:-1] if tour[0] == tour[-1] else tour
    lkh = sum(dist[tour[i], tour[(i + 1) % len(tour)]] for i in range(len(tour)))
    own = sum(dist[r.order[i], r.order[(i + 1) % len(r.order)]] for i in range(len(r.order)))
    assert math.isclose(r.length, own, rel_tol=1e-12)
    assert r.length <= 1.01 * lkh, (r.length, lkh)


def test_mixed_zero_and_positive_radii_and_crlf(tmp_path):
    text = "//Depot: 0, 0, 0\n10 0 0 0 1\n10 10 0 2 1\n0 10 0 0 1\n5 5 0 1 1\n"
    lf, crlf = tmp_path / "lf.cetsp", tmp_path / "crlf.cetsp"
    lf.write_bytes(text.encode())
    crlf.write_bytes(text.replace("\n", "\r\n").encode())
    a, b = read_instance(lf), read_instance(crlf)
    assert [to_dict(x) for x in a.regions] == [to_dict(x) for x in b.regions]
    for algorithm in ("cih", "cih+c3opt", "racingline"):
        r = solve(a, algorithm)
        assert r.verify(a) is None
        at = dict(zip(r.order.tolist(), r.points.tolist()))
        assert at[0] == [10.0, 0.0] and at[2] == [0.0, 10.0]


def test_variant_script_reproduces_the_committed_files(tmp_path):
    mod = _make_variants()
    files = mod.generate(tmp_path)
    assert len(files) == len(mod.BASE) * len(mod.FAMILIES) + len(mod.BASE_3D)
    for f in files:
        committed = VARIANTS / f.relative_to(tmp_path)
        assert committed.read_bytes() == f.read_bytes(), committed
    # Point targets are there, and the families differ from one another.
    rand = (VARIANTS / "rand" / "bubbles3.cetsp").read_text().splitlines()
    radii = [float(line.split()[3]) for line in rand if not line.startswith("//")]
    assert radii.count(0.0) == round(mod.ZERO_SHARE * len(radii))
    assert (VARIANTS / "r0.1" / "bubbles3.cetsp").read_text() != (VARIANTS / "r0.5" / "bubbles3.cetsp").read_text()


@pytest.mark.parametrize("path", [VARIANTS / "rand" / "bubbles3.cetsp", VARIANTS / "mixed" / "bubbles3.cetsp",
                                  VARIANTS / "spheres" / "team1_100.json"])
def test_variants_solve_feasibly(path):
    inst = read_instance(path)
    r = solve(inst, "cih")
    assert r.verify(inst) is None
