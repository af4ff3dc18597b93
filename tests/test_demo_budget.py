"""``racingline demo``'s time budget (issue 17): the planner gets what is left of the demo's wall time after
the start-up and the outputs' reserve."""

from __future__ import annotations

import sys
import time

import pytest

from racingline.cli import demo


def test_the_planning_budget_is_the_wall_time_less_the_start_up_and_the_reserve():
    assert demo.planning_budget(0.0) == pytest.approx(demo.DEMO_WALL - demo.OUTPUT_RESERVE)
    assert demo.planning_budget(1.25) == pytest.approx(demo.DEMO_WALL - demo.OUTPUT_RESERVE - 1.25)
    # A start-up that ate the whole budget still leaves the planner its minimum.
    assert demo.planning_budget(demo.DEMO_WALL) == demo.MIN_PLANNING


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
def test_seconds_since_start_counts_this_process_s_age():
    first = demo.seconds_since_start()
    time.sleep(0.05)
    second = demo.seconds_since_start()
    # The test process has been running (imports, collection) and is older on the second reading
    # (clock ticks: 10 ms resolution).
    assert 0.0 < first <= second < 24 * 3600
    assert second - first >= 0.03
