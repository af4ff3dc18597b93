"""Plots of the Smoothed RBA (Component3): joint angles, velocities and jerks before and after (Figures
9.3/9.4 of the dissertation), initial and optimised tool path (Figure 7.11), convergence (Figure 7.10).
matplotlib is imported lazily (``pip install 'racingline[plot]'``)."""

from __future__ import annotations

import os
from typing import Any, Dict, List

import numpy as np


def _plt() -> Any:
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:  # pragma: no cover - depends on the environment
        raise ImportError("plotting needs matplotlib: pip install 'racingline[plot]'") from None
    return plt


def save_smooth_plots(result: Any, directory: "os.PathLike[str] | str", label: str = "") -> List[str]:
    """Writes ``joints.png`` (Figures 9.3/9.4), ``path.png`` (7.11) and ``convergence.png`` (7.10) into
    ``directory``; returns the paths. ``result`` is a :class:`racingline.smooth.SmoothResult`."""
    plt = _plt()
    os.makedirs(directory, exist_ok=True)
    out = []
    t = result.t
    fig, axes = plt.subplots(3, 2, figsize=(11, 9), sharex=True)
    rows: Dict[str, Any] = {"angle (rad)": ("initial_q", "q"), "velocity (rad/s)": ("initial_qd", "qd"),
                            "jerk (rad/s³)": ("initial_qddd", "qddd")}
    for r, (ylabel, (a, b)) in enumerate(rows.items()):
        for c, (name, title) in enumerate(((a, "initial path"), (b, "Smoothed RBA"))):
            ax = axes[r][c]
            data = getattr(result, name)
            for j in range(6):
                ax.plot(t, data[:, j], lw=0.8, label=f"A{j + 1}")
            ax.set_ylabel(ylabel)
            if r == 0:
                ax.set_title(title)
            if r == 2:
                ax.set_xlabel("t (s)")
    axes[0][1].legend(fontsize=7, ncol=3)
    fig.suptitle(f"{label or result.scenario} ({result.law}): max jerk {result.initial_max_jerk:.3g} → "
                 f"{result.final_max_jerk:.3g} rad/s³")
    fig.tight_layout()
    p = os.path.join(directory, "joints.png")
    fig.savefig(p, dpi=110)
    plt.close(fig)
    out.append(p)

    fig = plt.figure(figsize=(7, 6))
    ax = fig.add_subplot(projection="3d")
    a, b = result.initial_tool_path, result.tool_path
    ax.plot(a[:, 0], a[:, 1], a[:, 2], color="purple", lw=1.0, label="initial")
    ax.plot(b[:, 0], b[:, 1], b[:, 2], color="tab:blue", lw=1.0, label="optimised")
    v = result.via_points
    ax.scatter(v[:, 0], v[:, 1], v[:, 2], s=6, color="tab:blue")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.legend()
    ax.set_title(f"tool path, max deviation beyond the relaxation {result.max_deviation_m:.2g} m")
    p = os.path.join(directory, "path.png")
    fig.savefig(p, dpi=110)
    plt.close(fig)
    out.append(p)

    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(np.arange(len(result.history)), result.history, marker="o", ms=3)
    ax.set_xlabel("iteration")
    ax.set_ylabel("max jerk (rad/s³)")
    ax.set_title(f"convergence ({result.law})")
    ax.grid(alpha=0.3)
    p = os.path.join(directory, "convergence.png")
    fig.tight_layout()
    fig.savefig(p, dpi=110)
    plt.close(fig)
    out.append(p)
    return out
