"""PNG figures of a plan for documents (matplotlib, imported when called): joints.png and cell.png."""

from __future__ import annotations

import io
from typing import Any, Dict

import numpy as np

from . import _data, _figures, _solids
from .._optional import require_matplotlib


def _require_matplotlib() -> Any:
    return require_matplotlib("racingline.report.write_figures")


def _png(fig: Any, dpi: int) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    return buf.getvalue()


def joints_png(plan: Dict[str, Any], dpi: int = 110) -> bytes:
    """Rows: joints; columns: position (deg, joint limits dashed), velocity (deg/s, limits dashed), jerk
    (rad/s³); effective segments shaded, as in the report."""
    Figure = _require_matplotlib()
    t = np.asarray(plan["trajectory"]["t"], dtype=float)
    names = plan["robot"].get("joint_names") or [f"a{j + 1}" for j in range(6)]
    # Fixed margins rather than layout="constrained": the constrained layout measured every tick label of
    # the 18 axes and took ~40 % of this figure's time (cProfile of `racingline demo`, issue 17).
    fig = Figure(figsize=(12, 11))
    axes = fig.subplots(6, 3, sharex=True, squeeze=False,
                        gridspec_kw={"left": 0.06, "right": 0.99, "bottom": 0.05, "top": 0.93,
                                     "wspace": 0.2, "hspace": 0.1})
    for c, (heading, values, limits) in enumerate(_figures.columns(plan)):
        axes[0, c].set_title(heading)
        axes[5, c].set_xlabel("t [s]")
        for j in range(6):
            ax = axes[j, c]
            for s in plan["segments"]:
                if s["kind"] == "effective":
                    ax.axvspan(s["t_start"], s["t_end"], color=_figures.EFFECTIVE, alpha=0.10, lw=0)
            ax.plot(t, values[:, j], color=_figures.JOINT_COLOURS[j], lw=1.0)
            if limits is not None:
                for v in (limits[0][j], limits[1][j]):
                    ax.axhline(v, color="#888888", lw=0.8, ls="--")
            if c == 0:
                ax.set_ylabel(names[j])
    fig.suptitle(f"{(plan.get('job') or {}).get('name') or 'plan'}: joints (shaded: effective segments)")
    return _png(fig, dpi)


def _hull_2d(p: np.ndarray) -> np.ndarray:
    """The convex hull of points p (n, 2), counter-clockwise (Andrew's monotone chain)."""
    pts = sorted(set(map(tuple, np.round(p, 9))))
    if len(pts) < 3:
        return np.asarray(pts)

    def half(seq):
        out = []
        for q in seq:
            while len(out) >= 2 and ((out[-1][0] - out[-2][0]) * (q[1] - out[-2][1])
                                     - (out[-1][1] - out[-2][1]) * (q[0] - out[-2][0])) <= 0:
                out.pop()
            out.append(q)
        return out[:-1]

    return np.asarray(half(pts) + half(pts[::-1]))


def _draw_solids(ax3: Any, top: Any, collision: Any, q: np.ndarray) -> None:
    """The cell's solids at configuration ``q``: translucent triangles in the 3-D view, the outlines of the
    obstacles and the workpiece body in the top view."""
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    cs = _solids.cell_solids(collision, q[None, :], np.array([0]))
    for i, s in enumerate(cs.solids):
        world = _solids.transform(cs.first[i], s["vertices"])
        if s["triangles"] is not None:
            ax3.add_collection3d(Poly3DCollection(world[s["triangles"]], facecolor=s["colour"], edgecolor="none",
                                                  alpha=0.3 if s["role"] == "robot" else 0.55))
        else:
            ax3.scatter(*world.T, color=s["colour"], s=2)
        if s["role"] != "robot":
            hull = _hull_2d(world[:, :2])
            top.fill(hull[:, 0], hull[:, 1], color=s["colour"], alpha=0.45, lw=0, zorder=0)


def cell_png(plan: Dict[str, Any], dpi: int = 110, collision: Any = None) -> bytes:
    """A 3-D view and a top view (x-y) of the nominal paths, tolerance bands, tool path and entry points, and
    the robot's stick model at the first task's entry; with the cell's ``collision`` model also its solids
    (the robot's link solids at that entry)."""
    Figure = _require_matplotlib()
    tip = _data.tool_tip(plan)
    path = _data.tool_path(plan, tip)
    fig = Figure(figsize=(13, 6), layout="constrained")
    ax3 = fig.add_subplot(1, 2, 1, projection="3d")
    top = fig.add_subplot(1, 2, 2)
    tasks = plan["tasks"]
    q = np.asarray(plan["trajectory"]["q"], dtype=float)
    first = plan["segments"][0]["end"] if tasks else 0
    stick = tip.robot.link_points(q[first])

    def draw(ax: Any, pts: np.ndarray, **kw: Any) -> None:
        pts = np.asarray(pts, dtype=float).reshape(-1, 3)
        ax.plot(*(pts[:, :3].T if ax is ax3 else pts[:, :2].T), **kw)

    for ax in (ax3, top):
        for i, task in enumerate(tasks):
            draw(ax, task["nominal_path"], color=_figures.NOMINAL, lw=1.2, label="nominal paths" if i == 0 else None)
            for k, band in enumerate(_data.tolerance_band(task["nominal_path"], float(task["tolerance"]))):
                draw(ax, band, color=_figures.BAND, lw=0.6, ls=":",
                     label="tolerance bands" if i == 0 and k == 0 else None)
        for kind, colour in (("effective", _figures.EFFECTIVE), ("supporting", _figures.SUPPORTING),
                             ("detour", _figures.DETOUR)):
            for k, piece in enumerate(path[kind]):
                draw(ax, piece, color=colour, lw=1.4 if kind == "effective" else 0.9,
                     label=f"tool path: {kind}" if k == 0 else None)
        draw(ax, stick[:7], color=_figures.ARM, lw=3, marker="o", ms=3, label="robot at the first entry")
        draw(ax, stick[6:8], color=_figures.TOOL, lw=2.5)
    if collision is not None:
        _draw_solids(ax3, top, collision, q[first])
    for k, task in enumerate(tasks):
        x, y, z = task["entry_point"]
        ax3.scatter([x], [y], [z], color=_figures.ENTRY, s=12)
        top.scatter([x], [y], color=_figures.ENTRY, s=12, zorder=3)
        top.annotate(f"{k + 1} {task['name']}", (x, y), fontsize=7, xytext=(3, 3), textcoords="offset points")
    ax3.set_xlabel("x [m]")
    ax3.set_ylabel("y [m]")
    ax3.set_zlabel("z [m]")
    ax3.set_aspect("equal")
    top.set_xlabel("x [m]")
    top.set_ylabel("y [m]")
    top.set_aspect("equal", adjustable="datalim")
    top.set_title("top view (entry points in visiting order)")
    top.legend(fontsize=7, loc="best")
    return _png(fig, dpi)
