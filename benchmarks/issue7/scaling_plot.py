"""Plot of `racingline`'s local-search scaling (issue 7) from the CSV of the ils_scaling example.

    cargo run --release --example ils_scaling > benchmarks/issue7/ils_scaling.csv
    python benchmarks/issue7/scaling_plot.py benchmarks/issue7/ils_scaling.csv benchmarks/issue7/ils_scaling.png

Fits time = c * n^k (least squares in log-log) for the improvement pass and for one kick, on the random
instances, and prints the exponents.
"""

from __future__ import annotations

import csv
import sys

import numpy as np


def fit(n, t):
    k, logc = np.polyfit(np.log(n), np.log(t), 1)
    return k, np.exp(logc)


def main(src: str, dst: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = list(csv.DictReader(open(src)))
    rnd = [r for r in rows if r["instance"].startswith("random")]
    bun = [r for r in rows if not r["instance"].startswith("random")]
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for key, label, colour in (("pass_s", "improvement pass", "tab:blue"), ("kick_s", "one kick + repair", "tab:red")):
        n = np.array([float(r["n"]) for r in rnd])
        t = np.array([float(r[key]) for r in rnd])
        k, c = fit(n, t)
        print(f"{label}: time ~ n^{k:.2f} on the random instances (c = {c:.3g} s)")
        ax.loglog(n, t, "o", color=colour, label=f"{label}, random (fit n^{k:.2f})")
        xs = np.linspace(n.min(), n.max(), 50)
        ax.loglog(xs, c * xs ** k, "-", color=colour, lw=0.8)
        nb = np.array([float(r["n"]) for r in bun])
        tb = np.array([float(r[key]) for r in bun])
        ax.loglog(nb, tb, "x", color=colour, label=f"{label}, Mennell instances")
    ax.set_xlabel("regions n")
    ax.set_ylabel("seconds (one thread)")
    ax.set_title("racingline local search: time against n")
    ax.legend(fontsize=7)
    ax.grid(True, which="both", lw=0.3)
    fig.tight_layout()
    fig.savefig(dst, dpi=120)
    print(f"wrote {dst}")


if __name__ == "__main__":
    main(*sys.argv[1:])
