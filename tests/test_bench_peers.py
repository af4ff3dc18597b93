"""Issue 7: the bench peers (lkh+socp), exact placement through the bindings, and the bench summary line."""

from __future__ import annotations

import json

import numpy as np
import pytest

from racingline import _core
from racingline import bench_peers
from racingline.cli.report import BenchRow
from racingline.tspn import read_instance, solve

from conftest import GENTILINI, MENNELL, assert_feasible


def row(instance, algorithm, length, dev, seconds):
    return BenchRow(instance=instance, n_regions=10, algorithm=algorithm, length=length,
                    references={"best_known": 100.0}, deviations={"best_known": dev}, seconds=seconds,
                    status="converged", feasible=True)


def test_summary_lines_on_a_tiny_set():
    rows = [
        row("a", "racingline", 101.0, 1.0, 2.0), row("a", "lkh+socp", 104.0, 4.0, 0.5),
        row("b", "racingline", 100.0, 0.0, 8.0), row("b", "lkh+socp", 101.0, 1.0, 0.5),
    ]
    lines = bench_peers.summary_lines(rows, ["racingline", "lkh+socp"], "best_known", {"a": 0.02, "b": 0.0})
    assert lines[0] == "summary racingline: mean gap to best_known 0.500 %, max 1.000 %, mean time 5.000 s over 2 instances"
    assert lines[1] == "summary lkh+socp: mean gap to best_known 2.500 %, max 4.000 %, mean time 0.500 s over 2 instances"
    # Geometric means of the per-instance ratios: sqrt(101/104 * 100/101), sqrt(2/0.5 * 8/0.5).
    ratio = (101.0 / 104.0 * 100.0 / 101.0) ** 0.5
    assert f"vs lkh+socp: length x{ratio:.4f}, time x8" in lines[2]
    assert lines[3].startswith("summary RBA gap to exact placement (racingline tours): mean 0.0100 %, max 0.0200 %")


def test_lkh_socp_peer_is_feasible_and_exact():
    inst = read_instance(GENTILINI / "tspn2DE8_1.dat")
    regions = [r.to_dict() for r in inst.regions]
    r = bench_peers.solve_peer("lkh+socp", regions)
    assert r.verify(regions) is None
    assert_feasible(regions, r.order, r.points, r.length)
    # Exact placement is never longer than RBA's for the same order.
    rba = _core.rba_placement(regions, [int(i) for i in r.order])
    assert r.length <= rba["length"] * (1 + 1e-6)
    assert bench_peers.rba_gap_pct(regions, r.order) >= -1e-6


def test_socp_placement_of_a_non_convex_region_is_none():
    contour = {"kind": "contour", "curve": {"type": "circle", "center": [0.0, 0.0], "radius": 1.0}}
    disk = {"kind": "disk", "center": [5.0, 0.0], "radius": 1.0}
    point = {"kind": "point", "at": [0.0, 5.0, 0.0]}
    assert _core.socp_placement([contour, disk, point], [0, 1, 2]) is None
    with pytest.raises(_core.InvalidInputError):
        _core.socp_placement([disk, point], [0, 0])


def test_a_beaten_record_is_written_after_the_check(tmp_path):
    inst = read_instance(MENNELL / "concentricCircles1.cetsp")
    r = solve(inst, "racingline")
    regions = [x.to_dict() for x in inst.regions]
    assert bench_peers.save_if_record(tmp_path, inst, r, r.length * 0.9, None) is None
    assert bench_peers.save_if_record(tmp_path, inst, r, r.length * 1.01, "point 3 outside") is None
    path = bench_peers.save_if_record(tmp_path, inst, r, r.length * 1.01, r.verify(regions))
    obj = json.loads(open(path).read())
    assert obj["instance"] == inst.name and obj["best_known_value"] == pytest.approx(r.length * 1.01)
    assert_feasible(regions, obj["order"], obj["points"], obj["length"])
    assert np.isclose(obj["length"], r.length)
