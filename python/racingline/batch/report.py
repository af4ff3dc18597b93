"""Summaries and figures from a study's ``results.csv`` (``racingline batch report DIR``).

The summary groups the rows by algorithm and parameter combination: runs, failures, mean and median time,
mean and maximum deviation from the reference. The figures are those of Figures 7.1 and 7.2 of the
dissertation: per algorithm, mean time (left) and mean deviation (right) against the first grid parameter,
one line per value of the second (ε and μ in the Section 7.1.5 study). matplotlib is imported only to draw
(``pip install 'racingline[plot]'``); the object API only, no pyplot.

A plan study's table (:func:`~racingline.batch.results.is_plan_table`) is summarised per job × strategy ×
metric (× the other grid parameters): runs, failures, mean cost, mean improvement over ``c1``, mean time
(:func:`summarise_plans`); it has no figures.
"""

from __future__ import annotations

import csv
import io
import math
import statistics
from dataclasses import dataclass
from pathlib import Path
from typing import Dict, List, Optional, Sequence, Tuple, Union

from .._files import csv_text
from .results import RESULTS_FILE, is_plan_table, param_columns, read_results, to_float

__all__ = ["GroupSummary", "PlanSummary", "summarise", "summarise_plans", "markdown", "plan_markdown",
           "summary_csv", "plan_summary_csv", "tables", "figures", "load"]

_FAILED = ("error", "infeasible")


@dataclass
class GroupSummary:
    """The rows of one algorithm and parameter combination.

    Attributes
    ----------
    mean_seconds, median_seconds : float or None
        Over the runs that finished (status other than error / infeasible); seconds.
    mean_deviation, max_deviation : float or None
        Percent, over the finished runs with a reference.
    """

    algorithm: str
    params: Tuple[Tuple[str, str], ...]
    runs: int
    failed: int
    mean_seconds: Optional[float]
    median_seconds: Optional[float]
    mean_deviation: Optional[float]
    max_deviation: Optional[float]


def load(directory: Union[str, Path]) -> Tuple[List[str], List[Dict[str, str]]]:
    """The header and rows of ``directory/results.csv`` (or of a CSV file given directly)."""
    path = Path(directory)
    if path.is_dir():
        path = path / RESULTS_FILE
    if not path.is_file():
        raise FileNotFoundError(2, "no results table (run `racingline batch STUDY --out DIR` first)", str(path))
    return read_results(path)


def summarise(header: Sequence[str], rows: Sequence[Dict[str, str]],
              by_params: bool = True) -> List[GroupSummary]:
    """One summary per algorithm and (with ``by_params``) parameter combination, in order of appearance."""
    params = param_columns(header) if by_params else []
    groups: Dict[Tuple[str, Tuple[Tuple[str, str], ...]], List[Dict[str, str]]] = {}
    for r in rows:
        key = (r["algorithm"], tuple((p, r.get(p, "")) for p in params))
        groups.setdefault(key, []).append(r)
    out = []
    for (alg, combo), members in groups.items():
        ok = [r for r in members if r["status"] not in _FAILED]
        secs = [float(r["seconds"]) for r in ok if r.get("seconds")]
        devs = [d for d in (to_float(r.get("deviation_pct")) for r in ok) if d is not None]
        out.append(GroupSummary(
            algorithm=alg, params=combo, runs=len(members), failed=len(members) - len(ok),
            mean_seconds=statistics.fmean(secs) if secs else None,
            median_seconds=statistics.median(secs) if secs else None,
            mean_deviation=statistics.fmean(devs) if devs else None,
            max_deviation=max(devs) if devs else None))
    return out


@dataclass
class PlanSummary:
    """The rows of one job, strategy, metric and combination of the other grid parameters.

    Attributes
    ----------
    mean_cost, mean_c1 : float or None
        Over the runs that finished: the plan's and the ``c1`` baseline's supporting cost, in the metric's unit
        (s for ``time``, rad for ``cspace``).
    mean_improvement : float or None
        Mean of ``1 - cost / c1`` over the finished runs (a fraction).
    mean_seconds, mean_cycle_time : float or None
        Seconds.
    """

    job: str
    strategy: str
    metric: str
    params: Tuple[Tuple[str, str], ...]
    runs: int
    failed: int
    mean_cost: Optional[float]
    mean_c1: Optional[float]
    mean_improvement: Optional[float]
    mean_cycle_time: Optional[float]
    mean_seconds: Optional[float]


def _mean(rows: Sequence[Dict[str, str]], column: str) -> Optional[float]:
    values = [v for v in (to_float(r.get(column)) for r in rows) if v is not None]
    return statistics.fmean(values) if values else None


def summarise_plans(header: Sequence[str], rows: Sequence[Dict[str, str]], by_params: bool = True) -> List[PlanSummary]:
    """One summary per job, strategy, metric and (with ``by_params``) combination of the other parameters, in
    order of appearance."""
    params = param_columns(header) if by_params else []
    groups: Dict[Tuple[str, str, str, Tuple[Tuple[str, str], ...]], List[Dict[str, str]]] = {}
    for r in rows:
        key = (r["job"], r["strategy"], r["metric"], tuple((p, r.get(p, "")) for p in params))
        groups.setdefault(key, []).append(r)
    out = []
    for (job, strategy, metric, combo), members in groups.items():
        ok = [r for r in members if r["status"] not in _FAILED]
        out.append(PlanSummary(
            job=job, strategy=strategy, metric=metric, params=combo, runs=len(members), failed=len(members) - len(ok),
            mean_cost=_mean(ok, "cost"), mean_c1=_mean(ok, "c1"), mean_improvement=_mean(ok, "improvement"),
            mean_cycle_time=_mean(ok, "cycle_time"), mean_seconds=_mean(ok, "seconds")))
    return out


def plan_markdown(summaries: Sequence[PlanSummary]) -> str:
    """The plan summary as a Markdown table (improvement in %, times in s)."""
    names = [k for k, _ in summaries[0].params] if summaries else []
    head = ["job", "strategy", "metric"] + names + ["runs", "failed", "mean cost", "mean c1", "mean improvement %",
                                                    "mean cycle s", "mean s"]
    body = []
    for s in summaries:
        imp = None if s.mean_improvement is None else 100.0 * s.mean_improvement
        body.append([s.job, s.strategy, s.metric] + [v or "job's" for _, v in s.params] + [
            str(s.runs), str(s.failed), _f(s.mean_cost, ".4g"), _f(s.mean_c1, ".4g"), _f(imp, ".1f"),
            _f(s.mean_cycle_time, ".3f"), _f(s.mean_seconds, ".3g")])
    return _markdown_table(head, body)


def plan_summary_csv(summaries: Sequence[PlanSummary]) -> str:
    """The plan summary as CSV (full precision; improvement a fraction)."""
    names = [k for k, _ in summaries[0].params] if summaries else []
    head = ["job", "strategy", "metric"] + names + ["runs", "failed", "mean_cost", "mean_c1", "mean_improvement",
                                                    "mean_cycle_time", "mean_seconds"]
    return _csv_table(head, [[s.job, s.strategy, s.metric] + [v for _, v in s.params] + [s.runs, s.failed] + _reprs(
        s.mean_cost, s.mean_c1, s.mean_improvement, s.mean_cycle_time, s.mean_seconds) for s in summaries])


def tables(header: Sequence[str], rows: Sequence[Dict[str, str]], by_params: bool = True) -> Tuple[str, str, list]:
    """``(markdown, csv, summaries)`` of a table of either kind (TSPN or plan study)."""
    if is_plan_table(header):
        plans = summarise_plans(header, rows, by_params)
        return plan_markdown(plans), plan_summary_csv(plans), plans
    groups = summarise(header, rows, by_params)
    return markdown(groups), summary_csv(groups), groups


def _f(x: Optional[float], fmt: str) -> str:
    return "" if x is None else format(x, fmt)


def _reprs(*values: Optional[float]) -> List[str]:
    return ["" if v is None else repr(v) for v in values]


def _markdown_table(head: Sequence[str], body: Sequence[Sequence[str]]) -> str:
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    lines += ["| " + " | ".join(cells) + " |" for cells in body]
    return "\n".join(lines) + "\n"


def _csv_table(head: Sequence[str], body: Sequence[Sequence[object]]) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(head)
    w.writerows([[csv_text(c) if isinstance(c, str) else c for c in row] for row in body])
    return buf.getvalue()


def markdown(summaries: Sequence[GroupSummary]) -> str:
    """The summary as a Markdown table (times in ms, deviations in %)."""
    names = [k for k, _ in summaries[0].params] if summaries else []
    head = ["algorithm"] + names + ["runs", "failed", "mean ms", "median ms", "mean dev %", "max dev %"]
    body = []
    for s in summaries:
        ms = [None if v is None else v * 1e3 for v in (s.mean_seconds, s.median_seconds)]
        body.append([s.algorithm] + [v or "default" for _, v in s.params] + [
            str(s.runs), str(s.failed), _f(ms[0], ".3g"), _f(ms[1], ".3g"),
            _f(s.mean_deviation, ".4f"), _f(s.max_deviation, ".4f")])
    return _markdown_table(head, body)


def summary_csv(summaries: Sequence[GroupSummary]) -> str:
    """The summary as CSV (seconds and percent, full precision)."""
    names = [k for k, _ in summaries[0].params] if summaries else []
    head = ["algorithm"] + names + ["runs", "failed", "mean_seconds", "median_seconds", "mean_deviation_pct",
                                    "max_deviation_pct"]
    return _csv_table(head, [[s.algorithm] + [v for _, v in s.params] + [s.runs, s.failed] + _reprs(
        s.mean_seconds, s.median_seconds, s.mean_deviation, s.max_deviation) for s in summaries])


_SYMBOLS = {"eps": "ε", "mu": "μ"}


def _numeric(values: Sequence[str]) -> bool:
    try:
        return all(v != "" and math.isfinite(float(v)) for v in values)
    except ValueError:
        return False


def _plot_axes(summaries: Sequence[GroupSummary]) -> Optional[Tuple[str, Optional[str]]]:
    """The x parameter (numeric, more than one value) and the series parameter of a figure."""
    if not summaries:
        return None
    names = [k for k, _ in summaries[0].params]
    values = {k: list(dict.fromkeys(dict(s.params)[k] for s in summaries)) for k in names}
    xs = [k for k in names if len(values[k]) > 1 and _numeric(values[k])]
    if not xs:
        return None
    x = xs[0]
    series = next((k for k in names if k != x and len(values[k]) > 1), None)
    return x, series


def figures(summaries: Sequence[GroupSummary], directory: Union[str, Path], study: str = "") -> List[Path]:
    """Draws one figure per algorithm (time and deviation against the grid parameters) as PNG files under
    ``directory``; returns their paths (none when the grid has no numeric parameter with several values).

    Raises
    ------
    ImportError
        Without matplotlib; the message says what to install.
    """
    axes = _plot_axes(summaries)
    if axes is None:
        return []
    try:
        from matplotlib.figure import Figure
    except ImportError:
        raise ImportError("figures need matplotlib; install it with: pip install 'racingline[plot]'") from None
    x, series = axes
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    out: List[Path] = []
    for alg in dict.fromkeys(s.algorithm for s in summaries):
        mine = [s for s in summaries if s.algorithm == alg]
        fig = Figure(figsize=(10, 4), layout="constrained")
        ax_t, ax_d = fig.subplots(1, 2)
        keys = list(dict.fromkeys(dict(s.params)[series] for s in mine)) if series else [None]
        xvals = sorted({float(dict(s.params)[x]) for s in mine})
        for key in keys:
            pts = {float(dict(s.params)[x]): s for s in mine if series is None or dict(s.params)[series] == key}
            xs = [v for v in xvals if v in pts]
            label = f"{_SYMBOLS.get(series, series)} = {key or 'default'}" if series else None
            t = [pts[v].mean_seconds * 1e3 if pts[v].mean_seconds is not None else math.nan for v in xs]
            d = [pts[v].mean_deviation if pts[v].mean_deviation is not None else math.nan for v in xs]
            ax_t.plot(xs, t, marker="o", label=label)
            ax_d.plot(xs, d, marker="o", label=label)
        xlabel = _SYMBOLS.get(x, x)
        for ax, ylabel in ((ax_t, "mean time (ms)"), (ax_d, "mean deviation from the reference (%)")):
            if min(xvals) > 0 and max(xvals) / min(xvals) > 50:
                ax.set_xscale("log")
            ax.set_xticks(xvals, [format(v, "g") for v in xvals])
            ax.set_xlabel(xlabel)
            ax.set_ylabel(ylabel)
            ax.grid(True, alpha=0.3)
        if series:
            ax_t.legend(fontsize="small")
        fig.suptitle(f"{study + ': ' if study else ''}{alg}: time and deviation against {xlabel}"
                     + (f" and {_SYMBOLS.get(series, series)}" if series else ""))
        path = directory / f"{alg.replace('+', '_')}.png"
        fig.savefig(path, dpi=110)
        out.append(path)
    return out
