"""Component3 from Python: racingline.smooth and ``racingline smooth`` (short runs at a low frequency)."""

import json
import subprocess
import sys

import numpy as np
import pytest

import racingline
from racingline.smooth import SCENARIOS


def test_smooth_returns_arrays_and_lowers_the_jerk():
    r = racingline.smooth("c-arm", iterations=1, frequency=100.0)
    n = len(r.q)
    assert r.q.shape == (n, 6) and r.qddd.shape == (n, 6) and r.tool_path.shape == (n, 3)
    # One iteration lowers the c-arm's peak jerk by 6.6 % (1.320 -> 1.233 rad/s^3): a smoother that returned
    # its start path would pass `<=`, not this.
    assert r.final_max_jerk < 0.98 * r.initial_max_jerk
    # The jerk recomputed from q alone (third differences over dt) agrees with the reported one.
    fd = np.abs(np.diff(r.q, 3, axis=0)).max() / 0.01**3
    assert fd == pytest.approx(r.final_max_jerk, rel=0.02) and fd < 0.98 * r.initial_max_jerk
    assert r.final_max_jerk == pytest.approx(np.abs(r.qddd).max())
    assert r.max_deviation_m == 0.0 and r.feasible
    assert r.history[0] == pytest.approx(r.initial_max_jerk)
    robot = racingline.Robot.preset("kr30l16")
    vmax = np.asarray(robot.max_velocity)
    assert np.all(np.abs(r.qd) <= vmax + 1e-12)


def test_scenarios_and_bad_input():
    assert set(SCENARIOS) == {"plastic-cover/rectangle", "plastic-cover/circle", "c-arm"}
    with pytest.raises(racingline.InvalidInputError, match="no such built-in scenario"):
        racingline.smooth("nope")
    with pytest.raises(racingline.InvalidInputError, match="must be one of"):
        racingline.smooth("c-arm", law="bang-bang")


def test_cli_json():
    out = subprocess.run([sys.executable, "-m", "racingline", "smooth", "c-arm", "--iterations", "0",
                          "--frequency", "50", "--json"], capture_output=True, text=True, check=True).stdout
    d = json.loads(out)
    assert d["feasible"] and len(d["q"][0]) == 6 and d["iterations"] == 0
    assert d["final_max_jerk"] == d["initial_max_jerk"]
    assert len(d["via_points"]) == 17 and len(d["via_points"][0]["angles_deg"]) == 3


def test_progress_reports_every_iteration():
    calls = []
    r = racingline.smooth("c-arm", iterations=2, frequency=100.0, progress=lambda i, c: calls.append((i, c)))
    # One call per step of the search: a pattern sweep counts one iteration, the late CMA-ES stage the
    # sweeps' worth of evaluations it spent (under the cap it comes after `global_after` of the cap's
    # iterations), so the index may jump; it starts at 0, rises, and ends at the result's count.
    idx = [i for i, _ in calls]
    assert idx[0] == 0 and idx[-1] == r.iterations and r.iterations == 2
    assert all(a < b for a, b in zip(idx, idx[1:]))
    assert [c for _, c in calls] == pytest.approx(list(r.history))
