"""Planner benchmark on the shelf cell (issue 13, "Planner"): racingline's RRT-Connect side by side with
OMPL's RRTConnect (PyPI ompl) given racingline's configuration check as its validity checker.

    python benchmarks/collision/bench_planner.py [--pairs 100] [--time-limit 1.0] [--no-ompl] [--no-timing]

--pairs random start/goal pairs, both free by at least 1 mm beyond the margin, whose straight PTP collides (so every pair needs a detour).
racingline: success within --time-limit s each, median and max time, path length (sum of joint-space
segment lengths, rad) after its smoothing, zero paths failing an independent re-check (every segment
sampled at 0.5 mrad of the largest joint step with the configuration check, and with FCL when installed),
identical output when re-run with the same seed; paths failing the certified re-check (racingline's motion
check on every segment); checks per plan (configuration checks, certified motion checks and the
configurations these queried — speed-independent cost). OMPL: RRTConnect + simplifySolution at the same time
limit, state validity = racingline's check, motion validation = OMPL's discrete checker at its default
resolution (1 % of the space extent) — OMPL's paths are re-checked the same ways, failures counted, and its
validity-checker calls per plan counted.
"""
import argparse
import statistics
import time
from pathlib import Path

import numpy as np

from cell import FclScene, limits, load

HERE = Path(__file__).parent


def pairs(model, lo, hi, n, rng):
    lo_, hi_ = np.maximum(lo, -np.pi), np.minimum(hi, np.pi)
    def free():
        while True:
            q = rng.uniform(lo_, hi_)
            # At least 1 mm beyond the 5 mm margin: the certified motion check refuses motions whose
            # slack is below its 0.1 mm tolerance, so a configuration grazing the margin cannot be left.
            if model.clearance(q)["distance"] >= 0.006:
                return q

    out = []
    while len(out) < n:
        a, b = free(), free()
        if not model.check_motion(a, b)["free"]:
            out.append((a, b))
    return out


def length(path):
    return float(sum(np.linalg.norm(np.asarray(b) - np.asarray(a)) for a, b in zip(path[:-1], path[1:])))


def recheck(model, path, fcl_scene):
    for a, b in zip(path[:-1], path[1:]):
        a, b = np.asarray(a), np.asarray(b)
        k = int(np.ceil(np.abs(b - a).max() / 5e-4)) + 1
        qs = a + np.linspace(0, 1, k)[:, None] * (b - a)
        if model.check_batch(qs).any():
            return False
        if fcl_scene is not None and any(fcl_scene.collides(q) for q in qs[:: max(1, k // 200)]):
            return False
    return True


def certified(model, path):
    """Whether every segment of `path` passes racingline's certified motion check."""
    return all(model.check_motion(np.asarray(a), np.asarray(b))["free"] for a, b in zip(path[:-1], path[1:]))


def ompl_plan(model, lo, hi, a, b, limit, calls):
    from ompl import base as ob, geometric as og

    space = ob.RealVectorStateSpace(6)
    bounds = ob.RealVectorBounds(6)
    for j in range(6):
        bounds.setLow(j, float(lo[j]))
        bounds.setHigh(j, float(hi[j]))
    space.setBounds(bounds)
    ss = og.SimpleSetup(space)
    # OMPL 2 (nanobind): a Python callable is the validity checker; states come from allocState.
    def valid(s):
        calls[0] += 1
        return model.check(np.array([s[j] for j in range(6)])) is None

    ss.setStateValidityChecker(valid)
    start, goal = space.allocState(), space.allocState()
    for j in range(6):
        start[j], goal[j] = float(a[j]), float(b[j])
    ss.setStartAndGoalStates(start, goal)
    ss.setPlanner(og.RRTConnect(ss.getSpaceInformation()))
    t = time.perf_counter()
    solved = ss.solve(limit)
    if not solved or not ss.haveExactSolutionPath():
        return None, time.perf_counter() - t
    ss.simplifySolution()
    p = ss.getSolutionPath()
    path = [np.array([p.getState(i)[j] for j in range(6)]) for i in range(p.getStateCount())]
    return path, time.perf_counter() - t


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--pairs", type=int, default=100)
    ap.add_argument("--time-limit", type=float, default=1.0)
    ap.add_argument("--no-ompl", action="store_true")
    ap.add_argument("--no-timing", action="store_true")
    ap.add_argument("--fcl", action="store_true", help="also re-check paths with python-fcl")
    a = ap.parse_args()
    model, robot = load(HERE / "kr30_shelf.json")
    lo, hi = limits(robot)
    # python-fcl 0.7.0.11 segfaults in fcl.distance on these scenes (see README); opt in with --fcl.
    fcl_scene = FclScene(model, np.zeros(6), 0.005) if a.fcl else None
    ps = pairs(model, lo, hi, a.pairs, np.random.default_rng(3))
    ok, times, lens, bad, same, work, uncert, checks = 0, [], [], 0, 0, [], 0, []
    for i, (q0, q1) in enumerate(ps):
        t = time.perf_counter()
        r = model.plan(q0, q1, seed=i + 1, time_limit=a.time_limit)
        times.append(time.perf_counter() - t)
        if r["found"]:
            ok += 1
            lens.append(length(r["waypoints"]))
            work.append((r["iterations"], r["evaluations"]))
            bad += not recheck(model, r["waypoints"], fcl_scene)
            uncert += not certified(model, r["waypoints"])
            checks.append((r["configuration_checks"], r["certified_checks"], r["certified_samples"],
                           r["cut_edges"]))
            again = model.plan(q0, q1, seed=i + 1, time_limit=a.time_limit)
            same += again["found"] and np.array_equal(again["waypoints"], r["waypoints"])
    print(f"racingline RRT-Connect: {ok}/{len(ps)} found within {a.time_limit} s, {bad} failing the re-check, "
          f"{uncert} failing the certified re-check, "
          f"{same}/{ok} identical on re-run with the same seed; path length median {statistics.median(lens):.3f} rad")
    if work:
        print(f"  work per found path: median {statistics.median(w[0] for w in work):.0f} tree extensions, "
              f"{statistics.median(w[1] for w in work):.0f} edge screenings (max {max(w[1] for w in work)})")
        med = [statistics.median(c[k] for c in checks) for k in range(4)]
        print(f"  checks per found path: median {med[0]:.0f} configuration checks + {med[2]:.0f} configurations "
              f"queried by {med[1]:.0f} certified motion checks = {med[0] + med[2]:.0f} configuration queries "
              f"(mean {statistics.mean(c[0] + c[2] for c in checks):.0f}); {med[3]:.0f} tree edges cut by the "
              f"certified check (total {sum(c[3] for c in checks)})")
    if not a.no_timing:
        print(f"  time median {statistics.median(times) * 1e3:.1f} ms, max {max(times) * 1e3:.1f} ms")
    if a.no_ompl:
        return
    ok, times, lens, bad, uncert, calls_per = 0, [], [], 0, 0, []
    for q0, q1 in ps:
        calls = [0]
        path, dt = ompl_plan(model, lo, hi, q0, q1, a.time_limit, calls)
        times.append(dt)
        if path is not None:
            ok += 1
            lens.append(length(path))
            calls_per.append(calls[0])
            bad += not recheck(model, path, fcl_scene)
            uncert += not certified(model, path)
    med = statistics.median(lens) if lens else float("nan")
    print(f"OMPL RRTConnect (racingline's check as validity checker): {ok}/{len(ps)} found, {bad} failing the "
          f"re-check, {uncert} failing the certified re-check (OMPL validates edges at a fixed resolution); path "
          f"length median {med:.3f} rad")
    if calls_per:
        print(f"  checks per found path: median {statistics.median(calls_per):.0f} configuration checks "
              f"(validity-checker calls; mean {statistics.mean(calls_per):.0f})")
    if not a.no_timing:
        print(f"  time median {statistics.median(times) * 1e3:.1f} ms, max {max(times) * 1e3:.1f} ms")


if __name__ == "__main__":
    main()
