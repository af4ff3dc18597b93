#!/usr/bin/env python3
"""Issue 16's quality study: variants of ``racingline`` at equal, deterministic work (load-independent).

Each configuration is a tuning string ``key=value,...`` (empty = the defaults; the knobs of
``racingline::tspn::IlsTuning``, passed as ``--tune`` to the example, never through the environment);
every run is ``racingline`` with ``--work`` point constrictions per search thread, a fixed seed and no time
limit, through the ``tspn_work`` example, so its length depends only on the instance, the seed and the
configuration. Results are cached in ``--cache`` (JSON, keyed by configuration, work, seed, file), so
configurations can be added one at a time.

The gap of an instance is taken to the best known value (Mennell instances) or, on a variant instance, to
the shortest tour of any cached racingline run of that instance; ``cih+2impr`` (deterministic, work does
not apply) is printed beside it.

    python3 benchmarks/tspn/bench_work.py --config base= --config k10=kick_segment=10 --work 2000000
"""

from __future__ import annotations

import argparse
import csv
import json
import statistics
import subprocess
import sys
from pathlib import Path
from typing import Dict, List, Tuple

ROOT = Path(__file__).resolve().parents[2]
INST = ROOT / "benchmarks" / "instances"
MENNELL = ["bubbles7", "bubbles9", "bonus1000", "team4_400", "team5_499", "concentricCircles5"]
VARIANT_FAMILIES = ["r0.1", "r0.5", "r1.5", "rand", "mixed"]
VARIANT_NAMES = ["bubbles6", "team2_200"]
PEER = "cih+2impr"


def subset() -> List[Tuple[str, Path]]:
    """(family, file) of the study subset: the worst Mennell instances of the 60 s table, two instances of
    each planar variant family, one sphere instance."""
    out = [("mennell", INST / "mennell" / f"{n}.cetsp") for n in MENNELL]
    for fam in VARIANT_FAMILIES:
        out += [(fam, INST / "variants" / fam / f"{n}.cetsp") for n in VARIANT_NAMES]
    out.append(("spheres", INST / "variants" / "spheres" / "team2_200.json"))
    return out


def binary() -> Path:
    subprocess.run(["cargo", "build", "--release", "-q", "-p", "racingline", "--example", "tspn_work"],
                   cwd=ROOT, check=True)
    return ROOT / "target" / "release" / "examples" / "tspn_work"


def run_one(exe: Path, path: Path, tune: str, work: int, seed: int, algorithm: str) -> Dict:
    cmd = [str(exe), "--work", str(work), "--seeds", str(seed), "--algorithm", algorithm, str(path)]
    if tune:
        cmd[1:1] = ["--tune", tune]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        raise SystemExit(f"{path}: {proc.stderr.strip()}")
    out = proc.stdout
    f = out.strip().split("\t")
    if f[6] != "true":
        raise RuntimeError(f"{path}: infeasible tour ({tune!r})")
    return {"length": float(f[4]), "constrictions": int(f[5])}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--config", action="append", default=[], metavar="NAME=TUNE",
                    help="a configuration (repeatable); TUNE is a tuning string key=value,...")
    ap.add_argument("--work", type=int, default=2_000_000, help="constrictions per search thread")
    ap.add_argument("--seeds", default="0", help="comma-separated seeds")
    ap.add_argument("--only", help="comma-separated substrings of the files to run")
    ap.add_argument("--exe", type=Path, help="a copy of the tspn_work binary to run (default: build it)")
    ap.add_argument("--cache", type=Path, default=ROOT / "benchmarks" / "tspn" / "work_results.json")
    a = ap.parse_args()
    configs = [c.split("=", 1) for c in a.config] or [["base", ""]]
    seeds = [int(s) for s in a.seeds.split(",")]
    cache: Dict[str, Dict] = json.loads(a.cache.read_text()) if a.cache.exists() else {}
    exe = a.exe or binary()
    files = [(fam, p) for fam, p in subset() if not a.only or any(k in str(p) for k in a.only.split(","))]
    rel = lambda p: str(p.relative_to(ROOT))
    for fam, p in files:
        key = f"{PEER}|-|0|{rel(p)}"
        if key not in cache:
            cache[key] = run_one(exe, p, "", 0, 0, PEER)
        for name, tune in configs:
            for seed in seeds:
                key = f"{tune}|{a.work}|{seed}|{rel(p)}"
                if key not in cache:
                    cache[key] = run_one(exe, p, tune, a.work, seed, "racingline")
                    a.cache.write_text(json.dumps(cache, indent=1, sort_keys=True))
                    print(f"{name:>12} seed {seed} {rel(p)}: {cache[key]['length']:.4f}", file=sys.stderr, flush=True)
    a.cache.write_text(json.dumps(cache, indent=1, sort_keys=True))
    with open(INST / "mennell" / "best_known.csv") as fh:
        best_known = {r["instance"]: float(r["best_known_value"]) for r in csv.DictReader(fh)}

    def reference(fam: str, p: Path) -> float:
        if fam == "mennell":
            return best_known[p.stem]
        runs = [v["length"] for k, v in cache.items() if k.endswith("|" + rel(p)) and not k.startswith(PEER)]
        return min(runs)

    head = "| family | instance | ref | " + " | ".join(n for n, _ in configs) + f" | {PEER} |"
    print(f"work {a.work} constrictions per thread, seeds {a.seeds}; gap % to the reference (mean over seeds)\n")
    print(head + "\n|" + "---|" * (4 + len(configs)))
    per_fam: Dict[Tuple[str, str], List[float]] = {}
    for fam, p in files:
        ref = reference(fam, p)
        cells = []
        for name, tune in configs:
            g = statistics.mean(100 * (cache[f"{tune}|{a.work}|{s}|{rel(p)}"]["length"] - ref) / ref for s in seeds)
            per_fam.setdefault((fam, name), []).append(g)
            per_fam.setdefault(("all", name), []).append(g)
            cells.append(f"{g:.3f}")
        peer = 100 * (cache[f"{PEER}|-|0|{rel(p)}"]["length"] - ref) / ref
        print(f"| {fam} | {p.stem} | {ref:.3f} | " + " | ".join(cells) + f" | {peer:.3f} |")
    print("\n| family | " + " | ".join(n for n, _ in configs) + " |\n|" + "---|" * (1 + len(configs)))
    for fam in ["mennell", *VARIANT_FAMILIES, "spheres", "all"]:
        if (fam, configs[0][0]) in per_fam:
            row = [f"{statistics.mean(per_fam[(fam, n)]):.3f} / {max(per_fam[(fam, n)]):.3f}" for n, _ in configs]
            print(f"| {fam} (mean / max) | " + " | ".join(row) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
