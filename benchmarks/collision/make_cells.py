"""Generate the collision benchmark cells (committed outputs; re-run to reproduce them bit for bit).

- ``kr30_boxes_mesh.json`` + ``torus_10k.stl``: a KR 30 L16 with a 0.25 m tool among 20 boxes (seeded) and a
  curved part, a closed torus of 10 000 triangles (major radius 0.35 m, minor 0.12 m) in front of it.
- ``kr30_shelf.json``: the dense-fixture planner cell, a shelf of three boards, two dividers and a back wall
  in front of the robot, with a post beside it.

Cell files: ``robot`` (preset), ``tool`` {length, radius}, ``obstacles``: list of {name, box: [sx, sy, sz] |
stl: file (relative to the cell file), xyz: [x, y, z]} (axis-aligned, m, robot base frame = cell frame).
"""
import json
import math
import struct
from pathlib import Path

import numpy as np

HERE = Path(__file__).parent


def torus(major=0.35, minor=0.12, nu=100, nv=50):
    """Vertices and outward triangles of a torus around z (nu * nv * 2 triangles)."""
    u = np.linspace(0, 2 * np.pi, nu, endpoint=False)
    v = np.linspace(0, 2 * np.pi, nv, endpoint=False)
    uu, vv = np.meshgrid(u, v, indexing="ij")
    x = (major + minor * np.cos(vv)) * np.cos(uu)
    y = (major + minor * np.cos(vv)) * np.sin(uu)
    z = minor * np.sin(vv)
    verts = np.stack([x, y, z], axis=-1).reshape(-1, 3)
    tris = []
    for i in range(nu):
        for j in range(nv):
            a, b = i * nv + j, ((i + 1) % nu) * nv + j
            c, d = ((i + 1) % nu) * nv + (j + 1) % nv, i * nv + (j + 1) % nv
            tris += [(a, b, c), (a, c, d)]
    return verts, np.array(tris)


def write_stl(path, verts, tris):
    with open(path, "wb") as f:
        f.write(b"racingline benchmark torus".ljust(80, b" "))
        f.write(struct.pack("<I", len(tris)))
        for t in tris:
            p = verts[t].astype(np.float32)
            n = np.cross(p[1] - p[0], p[2] - p[0])
            f.write(struct.pack("<3f", *(n / (np.linalg.norm(n) or 1.0))))
            f.write(p.tobytes())
            f.write(b"\0\0")


def boxes_cell():
    rng = np.random.default_rng(20261216)
    obstacles = []
    while len(obstacles) < 20:
        r, a, z = rng.uniform(1.1, 2.3), rng.uniform(-math.pi, math.pi), rng.uniform(0.15, 1.9)
        s = rng.uniform(0.08, 0.35, size=3)
        if abs(a) < 0.5 and 1.3 < r < 2.0:
            continue  # keep the torus's place free
        obstacles.append({"name": f"box{len(obstacles)}", "box": [round(x, 3) for x in s],
                          "xyz": [round(r * math.cos(a), 3), round(r * math.sin(a), 3), round(z, 3)]})
    obstacles.append({"name": "torus", "stl": "torus_10k.stl", "xyz": [1.6, 0.0, 0.9]})
    return {"robot": "kr30l16", "tool": {"length": 0.25, "radius": 0.012}, "obstacles": obstacles}


def shelf_cell():
    x0, depth, width = 1.55, 0.4, 1.4
    obs = []
    for k, z in enumerate([0.45, 0.95, 1.45]):
        obs.append({"name": f"board{k}", "box": [depth, width, 0.03], "xyz": [x0 + depth / 2, 0.0, z]})
    for k, y in enumerate([-0.25, 0.25]):
        obs.append({"name": f"divider{k}", "box": [depth, 0.03, 1.0], "xyz": [x0 + depth / 2, y, 0.95]})
    for k, y in enumerate([-0.7, 0.7]):
        obs.append({"name": f"side{k}", "box": [depth, 0.03, 1.5], "xyz": [x0 + depth / 2, y, 0.75]})
    obs.append({"name": "back", "box": [0.03, width, 1.5], "xyz": [x0 + depth, 0.0, 0.75]})
    obs.append({"name": "post", "box": [0.15, 0.15, 1.8], "xyz": [0.9, -1.1, 0.9]})
    return {"robot": "kr30l16", "tool": {"length": 0.25, "radius": 0.012}, "obstacles": obs}


if __name__ == "__main__":
    v, t = torus()
    write_stl(HERE / "torus_10k.stl", v, t)
    for name, cell in [("kr30_boxes_mesh.json", boxes_cell()), ("kr30_shelf.json", shelf_cell())]:
        (HERE / name).write_text(json.dumps(cell, indent=1) + "\n")
    print(f"torus: {len(v)} vertices, {len(t)} triangles; cells written")
