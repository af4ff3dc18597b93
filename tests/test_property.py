"""Property test (house style §4): on random disk/ellipse instances every tour is a permutation and every point
lies in its region, for every algorithm. Seeded and derandomized, so CI runs the same examples every time."""

from __future__ import annotations

import math

from hypothesis import given, settings
from hypothesis import strategies as st

from racingline.tspn import ALGORITHM_NAMES, solve

from conftest import assert_feasible

coord = st.floats(-100, 100, allow_nan=False, allow_infinity=False)
size = st.floats(0.05, 20, allow_nan=False, allow_infinity=False)

disk = st.builds(lambda x, y, r: {"kind": "disk", "center": [x, y], "radius": r}, coord, coord, size)
ellipse = st.builds(
    lambda x, y, a, b, t: {"kind": "ellipse", "center": [x, y], "a": a, "b": b, "angle": t},
    coord, coord, size, size, st.floats(-math.pi, math.pi, allow_nan=False),
)
instances = st.lists(st.one_of(disk, ellipse), min_size=1, max_size=12)


@settings(max_examples=60, deadline=None, derandomize=True, database=None)
@given(regions=instances, algorithm=st.sampled_from(ALGORITHM_NAMES), seed=st.integers(0, 2**32))
def test_tours_are_feasible_permutations(regions, algorithm, seed):
    r = solve(regions, algorithm, seed=seed)
    assert r.status == "converged"
    assert_feasible(regions, r.order, r.points, r.length)
    assert r.verify(regions) is None
