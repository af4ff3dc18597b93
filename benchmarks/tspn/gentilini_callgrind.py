#!/usr/bin/env python3
"""Issue 16's Gentilini figures that do not depend on the machine's load.

1. Max / mean deviation of ``racingline`` from the 24 optima over ``--seeds`` (untimed, deterministic).
2. Instructions per solve with ``valgrind --tool=callgrind --separate-threads=yes``, one solve per process
   (seed 0, the default settings of ``bench_families.py --table gentilini``): the total over all threads,
   and the critical path — the main thread without its own search thread, plus the part of the
   neighbour lists longer than CIH (they run beside it), plus the longest search thread. Both include the
   process start-up, the file read and the independent check (``--startup`` prints that part alone).

    python3 benchmarks/tspn/gentilini_callgrind.py --seeds 0,1,2,3,4,5,6,7,8,9 [--exe COPY] [--tune K=V,...]

Needs valgrind; runs the ``tspn_work`` example (built unless ``--exe`` is given). No time is measured.
"""

from __future__ import annotations

import argparse
import csv
import glob
import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import List, Tuple

ROOT = Path(__file__).resolve().parents[2]
GENT = ROOT / "benchmarks" / "instances" / "gentilini"
CIH = "racingline::tspn::construct::cih "
LISTS = "racingline::tspn::neighbours::ListContext<R>::lists "
SEARCH_ON_CALLER = "racingline::tspn::ils::ils::{{closure}} "


def inclusive(path: str, name: str) -> Tuple[int, int]:
    """(program total, inclusive count of the first function whose line contains `name`) of one file."""
    out = subprocess.run(["callgrind_annotate", "--inclusive=yes", "--threshold=100", path],
                         capture_output=True, text=True, check=True).stdout
    total = found = 0
    for line in out.splitlines():
        m = re.match(r"\s*([\d,]+) .*PROGRAM TOTALS", line)
        if m:
            total = int(m.group(1).replace(",", ""))
        elif name in line and not found:
            found = int(line.split()[0].replace(",", ""))
    return total, found


def one_solve(exe: str, tune: List[str], path: Path) -> Tuple[int, int]:
    """(total, critical path) instructions of one solve of `path`."""
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "cg")
        subprocess.run(["valgrind", "--tool=callgrind", "--separate-threads=yes", f"--callgrind-out-file={out}",
                        exe, "--work", "none", *tune, str(path)], capture_output=True, check=True)
        parts = sorted(glob.glob(out + "-*"))
        main_total, cih = inclusive(parts[0], CIH)
        _, search_main = inclusive(parts[0], SEARCH_ON_CALLER)
        lists, searches, total = 0, [search_main], main_total
        # Valgrind reuses a thread number once its thread ended: the list thread's file may also hold a
        # search thread (what is not the lists).
        for p in parts[1:]:
            t, l = inclusive(p, LISTS)
            total += t
            lists += l
            if t - l > 0.1 * t:
                searches.append(t - l)
        return total, main_total - search_main + max(0, lists - cih) + max(searches)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--exe", help="a tspn_work binary (default: build the example)")
    ap.add_argument("--seeds", default="0", help="seeds of the deviation check (comma-separated)")
    ap.add_argument("--tune", help="tuning knobs key=value,... (racingline::tspn::IlsTuning)")
    ap.add_argument("--startup", action="store_true", help="also count a process that solves nothing")
    a = ap.parse_args()
    exe = a.exe
    if not exe:
        subprocess.run(["cargo", "build", "--release", "-q", "-p", "racingline", "--example", "tspn_work"],
                       cwd=ROOT, check=True)
        exe = str(ROOT / "target" / "release" / "examples" / "tspn_work")
    tune = ["--tune", a.tune] if a.tune else []
    with open(GENT / "optima.csv") as fh:
        optima = {r["instance"]: float(r["optimal_length"]) for r in csv.DictReader(fh)}
    files = [GENT / f"{name}.dat" for name in optima]
    out = subprocess.run([exe, "--work", "none", "--seeds", a.seeds, *tune, *map(str, files)],
                         capture_output=True, text=True, check=True).stdout
    devs = []
    for line in out.splitlines():
        f = line.split("\t")
        if f[6] != "true":
            raise SystemExit(f"{f[0]}: the tour fails the independent check")
        opt = optima[Path(f[0]).stem]
        devs.append(100 * (float(f[4]) - opt) / opt)
    print(f"deviation over {len(devs)} solves (seeds {a.seeds}): max {max(devs):.4f} %, "
          f"mean {sum(devs) / len(devs):.5f} %")
    counts = [one_solve(exe, tune, p) for p in files]
    print(f"instructions per solve (seed 0, mean of {len(files)}): total {sum(c[0] for c in counts) / len(counts) / 1e6:.3f} M, "
          f"critical path {sum(c[1] for c in counts) / len(counts) / 1e6:.3f} M")
    if a.startup:
        with tempfile.TemporaryDirectory() as d:
            r = subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={d}/cg", exe],
                               capture_output=True, text=True, check=True).stderr
            print("start-up alone:", re.search(r"refs:\s+([\d,]+)", r).group(1), "instructions")
    return 0


if __name__ == "__main__":
    sys.exit(main())
