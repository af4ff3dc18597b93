"""Component3: the Smoothed RBA (Algorithm 6.1 of the dissertation) — the jerk-optimal tool path inside a
relaxed effective task under a motion law — and motion-law optimisation (case "B" of Section 7.3).

The computation is in Rust (``racingline::smoothed``); this module converts the result to numpy arrays.
Units: m, rad, s; jerk in rad/s³.

>>> import racingline
>>> r = racingline.smooth("c-arm", iterations=1)            # doctest: +SKIP
>>> r.q.shape[1], r.final_max_jerk <= r.initial_max_jerk    # doctest: +SKIP
(6, True)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Optional

import numpy as np

from . import _core

__all__ = ["SCENARIOS", "LAWS", "SmoothResult", "smooth"]

#: Built-in Component3 scenarios.
SCENARIOS = tuple(_core.SMOOTH_SCENARIOS)
#: Motion laws ``smooth`` accepts.
LAWS = ("trapezoidal", "min-jerk", "optimised")


@dataclass(frozen=True)
class SmoothResult:
    """What :func:`smooth` returns.

    Attributes
    ----------
    q, qd, qdd, qddd : np.ndarray, shape (n, 6)
        The returned trajectory sampled every ``dt`` s: joint angles (rad), velocities (rad/s),
        accelerations (rad/s²), jerks (rad/s³).
    initial_q, initial_qd, initial_qdd, initial_qddd : np.ndarray, shape (n, 6)
        The same for the nominal (initial) path under the same law.
    dt : float
        Sampling period, s.
    initial_max_jerk, final_max_jerk : float
        Equation 7.1 (max over joints and samples of |jerk|) before and after, rad/s³.
    unoptimised_initial_max_jerk : float
        The initial path under the scenario's unoptimised trapezoidal law, rad/s³.
    final_max_jerk_double_frequency : float
        The returned path resampled at twice the frequency, rad/s³ (no hidden impulses).
    history : np.ndarray, shape (iterations + 1,)
        Cost after each iteration (Figure 7.10).
    via_points, via_nominal_points : np.ndarray, shape (m + 1, 3)
        Optimised and nominal task points of the via points (m); ``via_angles`` (rad), shape (m + 1, 3);
        ``via_tool_length`` (m), shape (m + 1,).
    tool_path, initial_tool_path : np.ndarray, shape (n, 3)
        Tool tip (knife) or source (C-arm) positions from FK of the returned and initial q.
    max_deviation_m, max_deviation_rad : float
        Largest excess of the sampled tool path over the relaxation (0: inside everywhere).
    interrupted : bool
        Ctrl-C stopped the search (``status`` is then ``"interrupted"``): the best path found so far, as
        feasible and as checked as a finished one.
    """

    scenario: str
    law: str
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    qddd: np.ndarray
    initial_q: np.ndarray
    initial_qd: np.ndarray
    initial_qdd: np.ndarray
    initial_qddd: np.ndarray
    dt: float
    initial_max_jerk: float
    final_max_jerk: float
    unoptimised_initial_max_jerk: float
    final_max_jerk_double_frequency: float
    law_optimisation_seconds: Optional[float]
    history: np.ndarray
    iterations: int
    evaluations: int
    seconds: float
    status: str
    feasible: bool
    via_points: np.ndarray
    via_nominal_points: np.ndarray
    via_angles: np.ndarray
    via_tool_length: np.ndarray
    tool_path: np.ndarray
    initial_tool_path: np.ndarray
    max_deviation_m: float
    max_deviation_rad: float
    interrupted: bool = False

    @property
    def t(self) -> np.ndarray:
        """Sample times, s, shape (n,)."""
        return np.arange(len(self.q)) * self.dt

    @property
    def reduction(self) -> float:
        """Max-jerk reduction against the initial path under the unoptimised law, in percent."""
        return 100.0 * (1.0 - self.final_max_jerk / self.unoptimised_initial_max_jerk)


#: The default time budget of :func:`smooth`, s (the search is anytime: it returns its best path when the time
#: is up; an iteration cap applies only when given).
DEFAULT_TIME_LIMIT = 30.0


def smooth(task: str, robot: Optional[str] = None, law: str = "trapezoidal", *, iterations: Optional[int] = None,
           time_limit: float = DEFAULT_TIME_LIMIT, frequency: Optional[float] = None, vias: Optional[int] = None,
           threads: int = 2, progress: Optional[Callable[[int, float], None]] = None) -> SmoothResult:
    """Runs the Smoothed RBA on a relaxed task.

    Parameters
    ----------
    task : str
        A built-in scenario (:data:`SCENARIOS`: ``plastic-cover/rectangle``, ``plastic-cover/circle``,
        ``c-arm``) or a scenario file (YAML, see ``crates/racingline/data/smooth/``).
    robot : str, optional
        The robot preset; must be the scenario's (the scenario file names its robot).
    law : str
        ``trapezoidal`` (the scenario's unoptimised law, case "A"), ``min-jerk``, or ``optimised`` (the
        scenario's law optimised for the initial path first, case "B").
    iterations : int, optional
        A cap on the sweeps over the via points; by default none: the time budget decides.
    time_limit : float
        The time budget, wall-clock seconds (default :data:`DEFAULT_TIME_LIMIT`, 30 s).
    frequency : float, optional
        Output frequency in Hz (default: the scenario's).
    vias : int, optional
        Via intervals m (default: the scenario's).
    threads : int
        Threads evaluating the polls of one via point.
    progress : callable, optional
        Called as ``progress(iteration, max_jerk)`` after the start (iteration 0) and every iteration.

    Raises
    ------
    InvalidInputError
        Bad parameters, an unknown scenario, or a duration too short for the joint limits.
    InfeasibleError
        No IK branch follows the nominal path within the limits.
    """
    if law not in LAWS:
        raise _core.InvalidInputError(f"law: {law}: must be one of {', '.join(LAWS)}")
    d = _core.smooth_scenario(task, law, iterations, time_limit, frequency, vias, threads, progress)
    scenario_robot = d.pop("robot")
    if robot is not None:
        from .robot import Robot

        if Robot.preset(robot).name != scenario_robot:
            raise _core.InvalidInputError(f"robot: {robot}: the scenario {task} uses the {scenario_robot}")
    return SmoothResult(**d)
