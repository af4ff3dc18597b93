#!/usr/bin/env python3
"""Evaluation families of issue 16, written from the bundled Mennell instances by a seeded recipe.

``python3 benchmarks/tspn/make_variants.py [--out DIR]`` writes ``DIR/<family>/<instance>.cetsp`` (2-D
families, Mennell's format: ``x y z radius demand`` and the depot comment) and ``DIR/spheres/<instance>.json``
(the 3-D family, racingline's instance format), default ``DIR = benchmarks/instances/variants``. The same
command always writes the same bytes (``tests/test_tspn_variants.py`` regenerates and compares).

Families (r: the target's radius in the source file; overlap ratios in the sense of Coutinho et al. 2016,
"A branch-and-bound algorithm for the close-enough traveling salesman problem", INFORMS J. Computing —
scaling every radius by one factor):

- ``r0.1``, ``r0.5``, ``r1.5``: every radius × 0.1, × 0.5, × 1.5 (low to high overlap);
- ``rand``: every radius drawn uniformly from [0.2 r, 1.8 r], and 10 % of the targets (at random) radius 0
  (point targets, as Mennell's random-radius families and the depot);
- ``mixed``: each radius × 0.1, × 1 or × 3 at random (small and large targets side by side);
- ``spheres``: 3-D — every target a sphere of radius r around (x, y, z) with z from the file (only the
  ``team*`` files carry a z), the depot a 3-D point.

Random draws use numpy's PCG64 seeded by ``SEED`` and the CRC-32 of the instance name, so each file depends
only on its source file. Source instances: :data:`BASE` (2-D families) and :data:`BASE_3D`, a spread of
Mennell's four families and of sizes 130–1000 targets (see benchmarks/tspn/README.md).
"""

from __future__ import annotations

import argparse
import json
import os
import re
import sys
import tempfile
import zlib
from pathlib import Path
from typing import List, Optional, Tuple

import numpy as np

SEED = 20160
ROOT = Path(__file__).resolve().parents[2]
SOURCE = ROOT / "benchmarks" / "instances" / "mennell"
DEFAULT_OUT = ROOT / "benchmarks" / "instances" / "variants"

#: Source instances of the 2-D families.
BASE = ("bubbles3", "bubbles6", "concentricCircles4", "rotatingDiamonds3", "chaoSingleDep", "team2_200",
        "team4_400", "bonus1000")
#: Source instances of the 3-D family (the files that carry z).
BASE_3D = ("team1_100", "team2_200", "team3_300")
FAMILIES = ("r0.1", "r0.5", "r1.5", "rand", "mixed")
#: Share of point targets (radius 0) in the ``rand`` family.
ZERO_SHARE = 0.1

Target = Tuple[float, float, float, float, str]
DEPOT = re.compile(r"^//\s*depot\s*(?:is|:)\s*(.+)$", re.IGNORECASE)


def read_cetsp(path: Path) -> Tuple[List[Target], Optional[Tuple[float, float, float]]]:
    """Targets ``(x, y, z, r, demand-token)`` and the depot of a Mennell file (LF or CRLF)."""
    targets: List[Target] = []
    depot = None
    for line in path.read_text().splitlines():
        line = line.strip()
        if not line:
            continue
        m = DEPOT.match(line)
        if m:
            x, y, z = (float(t) for t in m.group(1).split(","))
            depot = (x, y, z)
            continue
        if line.startswith("//"):
            continue
        x, y, z, r, demand = line.split()
        targets.append((float(x), float(y), float(z), float(r), demand))
    return targets, depot


def rng_for(name: str, family: str) -> np.random.Generator:
    return np.random.default_rng([SEED, zlib.crc32(f"{family}/{name}".encode())])


def radii(family: str, name: str, r: np.ndarray) -> np.ndarray:
    """The radii of ``family`` for source radii ``r``."""
    if family.startswith("r") and family[1:].replace(".", "", 1).isdigit():
        return r * float(family[1:])
    rng = rng_for(name, family)
    if family == "rand":
        out = rng.uniform(0.2 * r, 1.8 * r)
        zero = rng.permutation(len(r))[: int(round(ZERO_SHARE * len(r)))]
        out[zero] = 0.0
        return out
    if family == "mixed":
        return r * rng.choice([0.1, 1.0, 3.0], size=len(r))
    raise ValueError(f"unknown family {family!r}")


def cetsp_text(name: str, family: str, targets: List[Target], depot, rr: np.ndarray) -> str:
    lines = [f"//{name} variant {family}: radii by benchmarks/tspn/make_variants.py (seed {SEED})",
             f"//Depot: {depot[0]:g}, {depot[1]:g}, {depot[2]:g}"]
    lines += [f"{x:.6f} {y:.6f} {z:.6f} {r:.6f} {d}" for (x, y, z, _, d), r in zip(targets, rr)]
    return "\n".join(lines) + "\n"


def spheres_json(name: str, targets: List[Target], depot) -> str:
    regions = [{"kind": "sphere", "center": [x, y, z], "radius": r} for x, y, z, r, _ in targets]
    regions.append({"kind": "point", "at": list(depot), "dim": 3})
    body = ",\n    ".join(json.dumps(r, separators=(",", ":")) for r in regions)
    return (f'{{\n  "name": "{name}-spheres",\n  "dim": 3,\n  "depot": {len(targets)},\n'
            f'  "regions": [\n    {body}\n  ]\n}}\n')


def write_atomic(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.")
    with os.fdopen(fd, "w", newline="\n") as f:
        f.write(text)
    os.replace(tmp, path)


def generate(out: Path) -> List[Path]:
    """Writes every variant under ``out``; returns the files written."""
    written = []
    for name in BASE:
        targets, depot = read_cetsp(SOURCE / f"{name}.cetsp")
        r = np.array([t[3] for t in targets])
        for family in FAMILIES:
            path = out / family / f"{name}.cetsp"
            write_atomic(path, cetsp_text(name, family, targets, depot, radii(family, name, r)))
            written.append(path)
    for name in BASE_3D:
        targets, depot = read_cetsp(SOURCE / f"{name}.cetsp")
        path = out / "spheres" / f"{name}.json"
        write_atomic(path, spheres_json(name, targets, depot))
        written.append(path)
    return written


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", type=Path, default=DEFAULT_OUT, help="output directory (default: %(default)s)")
    a = p.parse_args(argv)
    files = generate(a.out)
    print(f"wrote {len(files)} instances under {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
