#!/usr/bin/env python3
"""Issue 16/17 benchmark tables for Component1, printed as Markdown (run on an idle machine).

Tables (``--table``):

- ``mennell``: the 27 Mennell instances, ``racingline`` at ``--limit`` s (default 60): gap to the best known
  value per instance, mean and max (target: mean ≤ 0.25 %, max ≤ 1.5 %).
- ``variants``: the families of ``benchmarks/instances/variants`` (``make_variants.py``): ``racingline`` at
  ``--limit`` s against ``cih+2impr`` and ``lkh+socp``, and against the best tour any configuration found
  (``racingline`` at ``--reference-limit`` s, default 600, seeds 0 and 1, and the two peers): per instance
  the gap of each to that best (target: racingline never worse than either peer, mean gap ≤ 0.5 %).
- ``gentilini``: mean ms per ``racingline`` solve and max deviation from the optima (target ≤ 1 ms,
  ≤ 0.01 %), ``--repeat`` solves per instance.
- ``stretched``: Table 7.2's algorithms on the instances of ``make_stretched.py``, deviation from the best
  obtained value among them.
- ``scale``: ``racingline`` on usa13509 at 10 s and ``--reference-limit`` s, against ``lkh+socp``.

``--only NAME[,NAME]`` restricts to instances whose name contains one of the strings (a reduced run).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path
from typing import Dict, List, Optional

from racingline import bench_peers
from racingline.tspn import read_gentilini_optima, read_instance, read_mennell_best_known, solve

ROOT = Path(__file__).resolve().parents[2]
INST = ROOT / "benchmarks" / "instances"
SCALE = ROOT.parent / "shared" / "bench-data" / "cetsp" / "scale" / "usa13509.cetsp"
TABLE_7_2 = ("tsp-tpp", "tsp-tpp+3impr", "cih", "cih+3impr", "nn+c3opt", "rand+c3opt", "cih+c3opt", "racingline")


def pct(x: float, ref: float) -> float:
    return 100.0 * (x - ref) / ref


def run(inst, algorithm: str, limit: Optional[float] = None, seed: int = 0):
    if bench_peers.is_peer(algorithm):
        r = bench_peers.solve_peer(algorithm, inst_regions(inst))
    else:
        r = solve(inst, algorithm, seed=seed, time_limit=limit)
    err = r.verify(inst)
    if err is not None:
        raise RuntimeError(f"{inst.name} {algorithm}: infeasible tour: {err}")
    return r


def inst_regions(inst):
    from racingline.geometry import to_dict
    return [to_dict(x) for x in inst.regions]


def selected(paths: List[Path], only: Optional[str]) -> List[Path]:
    if not only:
        return paths
    keys = only.split(",")
    return [p for p in paths if any(k in str(p) for k in keys)]


def table_mennell(a) -> None:
    best = read_mennell_best_known(INST / "mennell" / "best_known.csv")
    gaps = []
    print(f"| instance | best known | racingline {a.limit:g} s | gap % |\n|---|---|---|---|")
    for p in selected(sorted((INST / "mennell").glob("*.cetsp")), a.only):
        inst = read_instance(p)
        r = run(inst, "racingline", a.limit)
        ref = best[p.stem]["best_known_value"]
        gaps.append(pct(r.length, ref))
        print(f"| {p.stem} | {ref:.3f} | {r.length:.3f} | {gaps[-1]:.3f} |", flush=True)
    print(f"\nmean gap {statistics.mean(gaps):.3f} %, max {max(gaps):.3f} % ({len(gaps)} instances)")


def table_variants(a) -> None:
    files = sorted((INST / "variants").glob("*/*.cetsp")) + sorted((INST / "variants").glob("*/*.json"))
    print(f"| family/instance | best | racingline {a.limit:g} s | cih+2impr | lkh+socp |\n|---|---|---|---|---|")
    gaps, worse = [], 0
    for p in selected(files, a.only):
        inst = read_instance(p)
        rl = run(inst, "racingline", a.limit).length
        peers = {name: run(inst, name).length for name in ("cih+2impr", "lkh+socp")}
        refs = [run(inst, "racingline", a.reference_limit, seed).length for seed in (0, 1)]
        best = min([rl, *peers.values(), *refs])
        gaps.append(pct(rl, best))
        worse += any(rl > v * (1 + 1e-9) for v in peers.values())
        label = f"{p.parent.name}/{p.stem}"
        print(f"| {label} | {best:.3f} | {gaps[-1]:.3f} % | {pct(peers['cih+2impr'], best):.3f} % | "
              f"{pct(peers['lkh+socp'], best):.3f} % |", flush=True)
    print(f"\nracingline mean gap to the best {statistics.mean(gaps):.3f} %, max {max(gaps):.3f} %; "
          f"worse than a peer on {worse} of {len(gaps)} instances")


def table_gentilini(a) -> None:
    optima = read_gentilini_optima(INST / "gentilini" / "optima.csv")
    times, devs = [], []
    for name, opt in optima.items():
        if a.only and not any(k in name for k in a.only.split(",")):
            continue
        inst = read_instance(INST / "gentilini" / f"{name}.dat")
        for _ in range(a.repeat):
            t0 = time.perf_counter()
            r = solve(inst, "racingline")
            times.append(time.perf_counter() - t0)
        devs.append(pct(r.length, opt))
    print(f"Gentilini {len(devs)} instances × {a.repeat}: mean {1e3 * statistics.mean(times):.3f} ms per solve, "
          f"max deviation {max(devs):.4f} %, mean {statistics.mean(devs):.4f} %")


def table_stretched(a) -> None:
    algs = a.algorithms.split(",") if a.algorithms else TABLE_7_2
    print("| instance | best | " + " | ".join(algs) + " |\n|---|---|" + "---|" * len(algs))
    mean: Dict[str, List[float]] = {x: [] for x in algs}
    for p in selected(sorted((INST / "stretched").glob("*.dat"), key=lambda q: [int(t) for t in q.stem.split("_")]),
                      a.only):
        inst = read_instance(p)
        res = {x: run(inst, x, a.limit if x == "racingline" and a.limit > 0 else None) for x in algs}
        best = min(r.length for r in res.values())
        for x in algs:
            mean[x].append(pct(res[x].length, best))
        cells = " | ".join(f"{pct(res[x].length, best):.2f} % ({res[x].seconds:.2f} s)" for x in algs)
        print(f"| {p.stem} | {best:.3f} | {cells} |", flush=True)
    print("| mean | | " + " | ".join(f"{statistics.mean(v):.2f} %" for v in mean.values()) + " |")


def table_scale(a) -> None:
    inst = read_instance(SCALE)
    lkh = run(inst, "lkh+socp")
    print(f"usa13509: lkh+socp {lkh.length:.1f} ({lkh.seconds:.1f} s)")
    for limit in (10.0, a.reference_limit):
        r = run(inst, "racingline", limit)
        print(f"racingline {limit:g} s: {r.length:.1f} ({pct(r.length, lkh.length):+.3f} % vs lkh+socp), "
              f"wall {r.seconds:.1f} s, {r.status}")


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--table", required=True, choices=("mennell", "variants", "gentilini", "stretched", "scale"))
    p.add_argument("--limit", type=float, default=60.0, help="racingline's time limit, s (default 60)")
    p.add_argument("--reference-limit", type=float, default=600.0, help="reference runs' limit, s (default 600)")
    p.add_argument("--repeat", type=int, default=20, help="solves per Gentilini instance (default 20)")
    p.add_argument("--only", help="comma-separated name parts: a reduced run")
    p.add_argument("--algorithms", help="stretched: comma-separated algorithms (default: Table 7.2's + racingline)")
    a = p.parse_args(argv)
    globals()[f"table_{a.table}"](a)
    return 0


if __name__ == "__main__":
    sys.exit(main())
