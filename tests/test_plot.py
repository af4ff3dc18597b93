"""racingline.plot: pictures of tours (Figure 4.4 style) for every region kind."""

from __future__ import annotations

import numpy as np
import pytest

from racingline.geometry import (Box, Circle, Contour, Disk, Ellipse, Ellipsoid, Frame, Planar, Point, Polygon,
                                 Polyline, RoundedRectangle, Rotation, Sphere, Stadium, from_dict, to_dict)
from racingline.plot import region_outline, save_tour_plot
from racingline.tspn import read_instance, solve

from conftest import GENTILINI

pytest.importorskip("matplotlib")

PLANAR = [
    Ellipse((0, 0), 2, 1, angle=0.3), Disk((8, 0), 1), Polygon([(3, 5), (6, 5), (4, 8)]),
    Contour(Circle((-4, 6), 1)), Contour(RoundedRectangle((10, 8), 3, 2, corner_radius=0.5, angle=0.2)),
    Contour(Polyline([(0, 12), (2, 12), (1, 14)])), Contour(Stadium((-6, 0), 4, 1)), Point((5, -4)),
]
SPATIAL = [
    Sphere((0, 0, 0), 1), Box((5, 0, 0), (6, 1, 2)), Ellipsoid((0, 6, 3), (2, 1, 0.5), Rotation(rpy=(0.1, 0.2, 0.3))),
    Planar(Disk((0, 0), 1), Frame((6, 6, 1), Rotation(rpy=(0.5, 0, 0)))),
    Contour(Circle((0, 0), 1), Frame((-4, 3, 2), Rotation(rpy=(0, 0.4, 0)))), Point((3, -3, 1)),
]


def test_png_of_a_gentilini_tour(tmp_path):
    inst = read_instance(GENTILINI / "tspn2DE12_2.dat")
    out = save_tour_plot(tmp_path / "sub" / "tour.png", inst, solve(inst), title="tspn2DE12_2")
    data = open(out, "rb").read()
    assert data.startswith(b"\x89PNG") and len(data) > 5000


@pytest.mark.parametrize("regions", [PLANAR, SPATIAL], ids=["2-D", "3-D"])
def test_every_region_kind_is_drawn(tmp_path, regions):
    r = solve(regions)  # every region kind is known to the core: an error here is a failure, not a skip
    assert r.verify(regions) is None
    assert r.points.shape[1] == (2 if regions is PLANAR else 3)
    for x in regions:
        line = region_outline(x)
        assert line is not None and line.ndim == 2 and line.shape[1] == 2 and np.isfinite(line).all()
    save_tour_plot(tmp_path / "t.svg", regions, r)
    assert (tmp_path / "t.svg").stat().st_size > 1000


@pytest.mark.parametrize("region", PLANAR + SPATIAL, ids=lambda r: r.kind)
def test_regions_round_trip_through_their_dicts(region):
    assert from_dict(to_dict(region)) == region


def test_region_outline_of_an_ellipse_lies_on_its_boundary():
    e = Ellipse((1, 2), 3, 1, angle=0.7)
    p = region_outline(e, 64) - np.array([1, 2])
    c, s = np.cos(0.7), np.sin(0.7)
    u, v = c * p[:, 0] + s * p[:, 1], -s * p[:, 0] + c * p[:, 1]
    assert np.allclose((u / 3) ** 2 + v**2, 1)
