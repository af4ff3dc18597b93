"""racingline's UR closed-form IK against the PyPI package ur-analytic-ik (a test-only extra) on random
reachable poses: for each pose (FK of a random configuration in (-pi, pi]^6), both solution sets, each joint
wrapped to (-pi, pi], must be equal up to 1e-7 rad (every solution of one within 1e-7 of one of the other).

Run: ``python benchmarks/robots/ur_crosscheck.py [N]`` (default 10000 poses per model); prints per model the
poses, the mismatches and the largest distance between matched solutions. Not a timing.
"""

from __future__ import annotations

import sys

import numpy as np


def _wrap(q):
    return (np.asarray(q) + np.pi) % (2 * np.pi) - np.pi


def _covered(a, b, tol):
    """Whether every row of ``a`` is within ``tol`` (max-norm, on the circle) of a row of ``b``; the worst."""
    if len(a) == 0:
        return True, 0.0
    if len(b) == 0:
        return False, np.inf
    d = np.abs(_wrap(a[:, None, :] - b[None, :, :])).max(axis=2).min(axis=1)
    return bool((d < tol).all()), float(d.max())


def crosscheck(model: str, n: int, seed: int = 0, tol: float = 1e-7) -> dict:
    import ur_analytic_ik

    from racingline import Robot

    peer = getattr(ur_analytic_ik, model)
    robot = Robot.preset(model)
    rng = np.random.default_rng(seed)
    mismatches, worst = 0, 0.0
    for _ in range(n):
        q = rng.uniform(-np.pi, np.pi, 6)
        pose = robot.fk_flange(q)
        ours = robot.with_tool(np.eye(4)).ik(pose)
        ours = np.unique(np.round(_wrap(ours), 9), axis=0) if len(ours) else np.zeros((0, 6))
        theirs = np.array([_wrap(s) for s in peer.inverse_kinematics(np.ascontiguousarray(pose))]).reshape(-1, 6)
        ok1, w1 = _covered(ours, theirs, tol)
        ok2, w2 = _covered(theirs, ours, tol)
        if not (ok1 and ok2):
            mismatches += 1
        else:
            worst = max(worst, w1, w2)
    return {"model": model, "poses": n, "mismatches": mismatches, "worst_rad": worst}


if __name__ == "__main__":
    count = int(sys.argv[1]) if len(sys.argv) > 1 else 10_000
    for name in ("ur3e", "ur5e", "ur10e", "ur16e"):
        print(crosscheck(name, count, seed=14))
