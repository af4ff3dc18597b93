"""``racingline tspn bench gentilini|mennell``: Tables 7.1 and 7.3 of the dissertation, reproduced.

Per instance and algorithm: the tour length, its deviation from the reference (Gentilini: the optimum;
Mennell: the dissertation's reference value and today's best known value), the time, and the independent
feasibility check, which every tour passes before it is reported. Printed as Markdown tables and written as
``<set>.csv`` + ``<set>.md`` under ``benchmarks/results/`` (atomic writes).
"""

from __future__ import annotations

import argparse
import logging
import os
import re
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Dict, Iterable, List, Optional, Sequence, Tuple

from ..tspn import ALGORITHM_NAMES, algorithm_name, read_gentilini_optima, read_instance, read_mennell_best_known
from ..tspn import solve
from .. import bench_peers
from ._common import EXIT_FAILED, EXIT_INTERRUPTED, EXIT_OK, CliError, add_solver_options, atomic_write, deviation_pct
from ._common import positive_float
from .report import BenchRow, markdown_report, print_tables, rows_csv

log = logging.getLogger("racingline")

#: Environment variable naming a directory of benchmark instances.
DATA_ENV = "RACINGLINE_DATA"


@dataclass(frozen=True)
class BenchSet:
    """A benchmark set: where its files are, how its references read, which algorithms run by default."""

    name: str
    subdirs: Tuple[str, ...]  # relative to an instances root, first match wins
    suffix: str
    reference_file: str
    algorithms: Tuple[str, ...]
    table: str
    time_unit: str  # "ms" or "s" in the Markdown tables

    def references(self, directory: Path) -> Tuple[List[str], Dict[str, Dict[str, float]]]:
        """The reference labels and, per instance, the reference values."""
        path = directory / self.reference_file
        if self.name == "gentilini":
            return ["optimum"], {k: {"optimum": v} for k, v in read_gentilini_optima(path).items()}
        table = read_mennell_best_known(path)
        refs = {k: {"thesis": r["thesis_reference_value"], "best_known": r["best_known_value"]}
                for k, r in table.items()}
        return ["thesis", "best_known"], refs


SETS: Dict[str, BenchSet] = {
    "gentilini": BenchSet("gentilini", ("gentilini", "tspn/gentilini"), ".dat", "optima.csv",
                          tuple(ALGORITHM_NAMES), "Table 7.1", "ms"),
    "mennell": BenchSet("mennell", ("mennell", "cetsp/mennell"), ".cetsp", "best_known.csv",
                        ("cih", "cih+2impr"), "Table 7.3", "s"),
}


def add_parser(sub: Any) -> None:
    p = sub.add_parser("bench", help="reproduce Table 7.1 (gentilini) or Table 7.3 (mennell)",
                       description=__doc__.split("\n\n")[0] if __doc__ else None)
    p.add_argument("set", choices=sorted(SETS), help="benchmark set")
    p.add_argument("--algorithms", metavar="A,B,...",
                   help="comma-separated algorithm names (gentilini default: all of Table 7.1; "
                        "mennell default: cih,cih+2impr as in Table 7.3)")
    add_solver_options(p)
    p.add_argument("--trial-eps", type=positive_float, metavar="E", help="CIH's ε for trial insertions (Section 7.1.4)")
    p.add_argument("--instances", metavar="DIR",
                   help=f"instances directory (default: ${DATA_ENV}, else benchmarks/instances of the repository)")
    p.add_argument("--only", metavar="NAME,...", help="run only these instances (file stems)")
    p.add_argument("--out", metavar="DIR", help="where to write <set>.csv and <set>.md (default benchmarks/results)")
    p.set_defaults(func=run_bench)


def _walk_up(start: Path) -> Iterable[Path]:
    start = start.resolve()
    yield start
    yield from start.parents


def find_benchmarks_dir() -> Optional[Path]:
    """The repository's ``benchmarks/`` directory, searched upward from the cwd and from this package."""
    for start in (Path.cwd(), Path(__file__).parent):
        for d in _walk_up(start):
            if (d / "benchmarks" / "instances").is_dir():
                return d / "benchmarks"
    return None


def find_set_dir(bench: BenchSet, explicit: Optional[str]) -> Path:
    """The directory of a set's instances: --instances, else $RACINGLINE_DATA, else the repository's."""
    roots: List[Tuple[str, Path]] = []
    if explicit:
        roots.append(("--instances", Path(explicit)))
    elif os.environ.get(DATA_ENV):
        roots.append((DATA_ENV, Path(os.environ[DATA_ENV])))
    else:
        found = find_benchmarks_dir()
        if found is not None:
            roots.append(("the repository", found / "instances"))
    for _, root in roots:
        for cand in [root / s for s in bench.subdirs] + [root]:
            if (cand / bench.reference_file).is_file() and any(cand.glob(f"*{bench.suffix}")):
                return cand
    where = ", ".join(f"{src}: {root}" for src, root in roots)
    where = f"looked in {where}" if where else "no benchmarks/instances above the current directory"
    raise CliError(f"no {bench.name} instances found ({where}); pass --instances DIR or set {DATA_ENV}")


def _natural(name: str) -> List[Any]:
    return [int(t) if t.isdigit() else t for t in re.split(r"(\d+)", name)]


def instance_files(directory: Path, bench: BenchSet, order: Sequence[str], only: Optional[str]) -> List[Path]:
    """The set's files: those of the reference table in its order first, then the rest by natural order."""
    files = {p.stem: p for p in directory.glob(f"*{bench.suffix}")}
    names = [n for n in order if n in files] + sorted(set(files) - set(order), key=_natural)
    if bench.name == "gentilini":
        names = sorted(names, key=_natural)
    if only:
        wanted = [w.strip() for w in only.split(",") if w.strip()]
        missing = [w for w in wanted if w not in files]
        if missing:
            raise CliError(f"--only {missing[0]}: no such instance in {directory}")
        names = [n for n in names if n in wanted]
    return [files[n] for n in names]


def command_line(args: argparse.Namespace) -> str:
    """The bench command that reproduces this run (recorded in the Markdown report)."""
    parts = ["racingline tspn bench", args.set]
    for opt in ("algorithms", "eps", "mu", "trial_eps", "time_limit", "only"):
        value = getattr(args, opt)
        if value is not None:
            parts.append(f"--{opt.replace('_', '-')} {value}")
    if args.seed:
        parts.append(f"--seed {args.seed}")
    return " ".join(parts)


def _progress(total: int, desc: str) -> Any:
    try:
        from tqdm import tqdm
    except ImportError:
        log.info("install tqdm for a progress bar")
        return None
    return tqdm(total=total, desc=desc, unit="solve", file=sys.stderr, disable=None, leave=False)


def run_bench(args: argparse.Namespace) -> int:
    bench = SETS[args.set]
    names = args.algorithms.split(",") if args.algorithms else list(bench.algorithms)
    # Peers that are not core algorithms (issue 7: lkh+socp) run in racingline.bench_peers.
    algorithms = [a.strip().lower() if bench_peers.is_peer(a) else algorithm_name(a.strip()) for a in names if a.strip()]
    if not algorithms:
        raise CliError(f"--algorithms {args.algorithms!r}: names no algorithm")
    directory = find_set_dir(bench, args.instances)
    labels, refs = bench.references(directory)
    files = instance_files(directory, bench, list(refs), args.only)
    out = Path(args.out) if args.out else (find_benchmarks_dir() or Path.cwd() / "benchmarks") / "results"
    log.info("%s: %d instances x %d algorithms from %s", bench.name, len(files), len(algorithms), directory)

    rows: List[BenchRow] = []
    rba_gaps: Dict[str, float] = {}
    bar = _progress(len(files) * len(algorithms), bench.name)
    interrupted = False
    try:
        for path in files:
            inst = read_instance(path)
            regions = [r.to_dict() for r in inst.regions]
            for alg in algorithms:
                if bar is not None:
                    bar.set_postfix_str(f"{inst.name} {alg}")
                if bench_peers.is_peer(alg):
                    r = bench_peers.solve_peer(alg, regions)
                else:
                    r = solve(regions, alg, eps=args.eps, mu=args.mu, seed=args.seed, time_limit=args.time_limit,
                              trial_eps=args.trial_eps)
                    if alg == algorithms[0]:
                        gap = bench_peers.rba_gap_pct(regions, r.order)
                        if gap is not None:
                            rba_gaps[inst.name] = gap
                problem = r.verify(regions)
                if alg == algorithms[0]:
                    bench_peers.save_if_record((find_benchmarks_dir() or out.parent) / "tours", inst, r,
                                               refs.get(inst.name, {}).get("best_known"),
                                               problem)
                ref = refs.get(inst.name, {})
                rows.append(BenchRow(
                    instance=inst.name, n_regions=len(inst), algorithm=alg, length=r.length,
                    references={k: ref.get(k) for k in labels},
                    deviations={k: (deviation_pct(r.length, ref[k]) if ref.get(k) else None) for k in labels},
                    seconds=r.seconds, status=r.status, feasible=problem is None, problem=problem or ""))
                if problem is not None:
                    log.error("%s %s: infeasible tour: %s", inst.name, alg, problem)
                if bar is not None:
                    bar.update(1)
                if r.interrupted:
                    interrupted = True
                    break
            if interrupted:
                break
    finally:
        if bar is not None:
            bar.close()

    command = command_line(args)
    summary = bench_peers.summary_lines(rows, algorithms, "best_known" if "best_known" in labels else labels[0],
                                        rba_gaps)
    csv_path = atomic_write(out / f"{bench.name}.csv", rows_csv(rows, labels))
    md_path = atomic_write(out / f"{bench.name}.md",
                           markdown_report(bench, rows, labels, algorithms, command, interrupted)
                           + "\n## Summary line\n\n" + "\n".join(f"- {x}" for x in summary) + "\n")
    print_tables(bench, rows, labels, algorithms)
    print()
    print("\n".join(summary))
    print(f"\nwrote {csv_path} and {md_path}")
    if interrupted:
        print("racingline: interrupted (Ctrl-C): the tables hold the solves finished so far", file=sys.stderr)
        return EXIT_INTERRUPTED
    if not all(r.feasible for r in rows):
        print("racingline: error: some tours failed the independent feasibility check (see the feasible column)",
              file=sys.stderr)
        return EXIT_FAILED
    return EXIT_OK
