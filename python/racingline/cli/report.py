"""Benchmark tables: rows of (instance, algorithm) results as CSV, Markdown and a per-algorithm summary."""

from __future__ import annotations

import csv
import io
import os
import platform
import statistics
import time
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Sequence

from .. import __version__


@dataclass
class BenchRow:
    """One solve of a benchmark: ``references`` and ``deviations`` (percent) are keyed by reference label."""

    instance: str
    n_regions: int
    algorithm: str
    length: float
    references: Dict[str, Optional[float]]
    deviations: Dict[str, Optional[float]]
    seconds: float
    status: str
    feasible: bool
    problem: str = ""


@dataclass
class Summary:
    """Mean / max deviation per reference label and mean time of one algorithm."""

    algorithm: str
    mean_dev: Dict[str, Optional[float]] = field(default_factory=dict)
    max_dev: Dict[str, Optional[float]] = field(default_factory=dict)
    mean_seconds: float = 0.0
    solves: int = 0
    feasible: int = 0


def summarise(rows: Sequence[BenchRow], labels: Sequence[str], algorithms: Sequence[str]) -> List[Summary]:
    out = []
    for alg in algorithms:
        mine = [r for r in rows if r.algorithm == alg]
        if not mine:
            continue
        s = Summary(alg, solves=len(mine), feasible=sum(r.feasible for r in mine),
                    mean_seconds=statistics.fmean(r.seconds for r in mine))
        for k in labels:
            devs = [r.deviations[k] for r in mine if r.deviations.get(k) is not None]
            s.mean_dev[k] = statistics.fmean(devs) if devs else None
            s.max_dev[k] = max(devs) if devs else None
        out.append(s)
    return out


def rows_csv(rows: Sequence[BenchRow], labels: Sequence[str]) -> str:
    """One line per solve: instance, n_regions, algorithm, length, ref_<label>, dev_<label>_pct, seconds, ..."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    header = ["instance", "n_regions", "algorithm", "length"]
    for k in labels:
        header += [f"ref_{k}", f"dev_{k}_pct"]
    w.writerow(header + ["seconds", "status", "feasible", "problem"])
    for r in rows:
        line: List[Any] = [r.instance, r.n_regions, r.algorithm, repr(r.length)]
        for k in labels:
            ref, dev = r.references.get(k), r.deviations.get(k)
            line += ["" if ref is None else repr(ref), "" if dev is None else f"{dev:.6f}"]
        w.writerow(line + [f"{r.seconds:.6f}", r.status, "yes" if r.feasible else "no", r.problem])
    return buf.getvalue()


def _num(x: Optional[float], fmt: str) -> str:
    return "" if x is None else format(x, fmt)


def _time(seconds: float, unit: str) -> str:
    return f"{seconds * 1e3:.2f}" if unit == "ms" else f"{seconds:.2f}"


def _md(header: List[str], body: List[List[str]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(row) + " |" for row in body]
    return "\n".join(lines)


def instance_table(bench: Any, rows: Sequence[BenchRow], labels: Sequence[str], algorithms: Sequence[str]) -> str:
    """The per-instance table in the layout of Tables 7.1 / 7.3: deviation (%) and time per algorithm.

    An infeasible tour is flagged with ``INFEASIBLE`` instead of its deviation.
    """
    by = {(r.instance, r.algorithm): r for r in rows}
    names = list(dict.fromkeys(r.instance for r in rows))
    header = ["instance", "n"] + [f"ref {k}" for k in labels]
    for alg in algorithms:
        header += [f"{alg} dev {k} (%)" for k in labels] + [f"{alg} t ({bench.time_unit})"]
    body = []
    for name in names:
        first = next(r for r in rows if r.instance == name)
        line = [name, str(first.n_regions)] + [_num(first.references.get(k), ".3f") for k in labels]
        for alg in algorithms:
            r = by.get((name, alg))
            if r is None:
                line += [""] * (len(labels) + 1)
                continue
            devs = [_num(r.deviations.get(k), ".3f") if r.feasible else "INFEASIBLE" for k in labels]
            line += devs + [_time(r.seconds, bench.time_unit)]
        body.append(line)
    return _md(header, body)


def summary_table(bench: Any, rows: Sequence[BenchRow], labels: Sequence[str], algorithms: Sequence[str]) -> str:
    header = ["algorithm"]
    for k in labels:
        header += [f"mean dev {k} (%)", f"max dev {k} (%)"]
    header += [f"mean t ({bench.time_unit})", "feasible"]
    body = []
    for s in summarise(rows, labels, algorithms):
        line = [s.algorithm]
        for k in labels:
            line += [_num(s.mean_dev[k], ".4f"), _num(s.max_dev[k], ".4f")]
        body.append(line + [_time(s.mean_seconds, bench.time_unit), f"{s.feasible}/{s.solves}"])
    return _md(header, body)


def markdown_report(bench: Any, rows: Sequence[BenchRow], labels: Sequence[str], algorithms: Sequence[str],
                    command: str, interrupted: bool) -> str:
    """The Markdown file: how it was made, the per-instance table and the summary."""
    machine = f"{platform.system()} {platform.machine()}, {os.cpu_count()} CPUs, Python {platform.python_version()}"
    head = [
        f"# {bench.name}: {bench.table} of the dissertation, reproduced",
        "",
        f"- Command: `{command}`",
        f"- racingline {__version__}; {machine}; {time.strftime('%Y-%m-%d %H:%M:%S %Z')}",
        "- Deviation = 100 x (length - reference) / reference; every tour passed the independent feasibility "
        "check (points within 1e-9 relative of their regions, order a permutation, length recomputed) "
        "unless marked INFEASIBLE.",
    ]
    if interrupted:
        head.append("- **Interrupted (Ctrl-C): partial results.**")
    return "\n".join(head + ["", "## Per instance", "", instance_table(bench, rows, labels, algorithms),
                             "", "## Summary", "", summary_table(bench, rows, labels, algorithms), ""])


def print_tables(bench: Any, rows: Sequence[BenchRow], labels: Sequence[str], algorithms: Sequence[str]) -> None:
    print(instance_table(bench, rows, labels, algorithms))
    print()
    print(summary_table(bench, rows, labels, algorithms))
