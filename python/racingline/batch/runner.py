"""Running a study's runs: in this process, on a local pool of processes, or on a Dask distributed cluster.

A run is a TSPN solve (:class:`~racingline.batch.study.Run`) or a whole plan (:class:`~.study.PlanRun`:
:func:`racingline.plan` of a job file with the run's overrides); both go through the same machinery.

The grid is cut into chunks of consecutive runs (same instance, mostly), each chunk one task: a
``concurrent.futures.ProcessPoolExecutor`` of N processes (spawned, so no thread is forked) or, with a scheduler
address, ``dask.distributed.Client(address)``. Rows come back per chunk and go to the caller's ``emit`` as they
arrive; nothing else is shared, so the rows are the same whatever runs them. A Dask cluster's workers read the
instances and job files from the same paths (a shared file system) and need racingline installed.

A run that raises records ``status = "error"`` and its one-line message; the study goes on. A solve stopped by
Ctrl-C (``status = "interrupted"``) is not a finished run: its row is dropped and the study stops.
"""

from __future__ import annotations

import dataclasses
import json
import logging
import math
import multiprocessing
import os
import signal
import statistics
import time
from collections import OrderedDict
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple, Union

from .._core import InvalidInputError
from ..cli._common import atomic_write
from .results import RESULTS_FILE, ResultsWriter, finished_ids, read_results, rewrite_in_order, write_rows
from .study import AnyRun, PlanRun, Study, format_value

__all__ = ["run_study", "StudyOutcome", "run_one", "run_plan", "run_chunk", "chunks", "run_inline", "run_local",
           "run_dask", "WorkerLost"]

log = logging.getLogger("racingline")

Emit = Callable[[Dict[str, Any]], None]

#: Instances and jobs kept per worker process (runs arrive grouped by instance or job), keyed by the file's
#: path and modification time (a file changed between two studies of one process is read again).
_CACHE_SIZE = 8
_cache: "OrderedDict[Tuple[str, str, int, int], Any]" = OrderedDict()


class WorkerLost(RuntimeError):
    """A worker process or a Dask worker died; the rows finished so far are in the table."""


def _cached(kind: str, path: str, make: Callable[[], Any]) -> Any:
    try:
        st = os.stat(path)
    except OSError:
        return make()  # the reader's own error names the file
    key = (kind, path, st.st_mtime_ns, st.st_size)
    hit = _cache.get(key)
    if hit is not None:
        _cache.move_to_end(key)
        return hit
    entry = make()
    _cache[key] = entry
    while len(_cache) > _CACHE_SIZE:
        _cache.popitem(last=False)
    return entry


def _load(path: str) -> Tuple[Any, str]:
    from ..tspn import read_instance

    def make() -> Tuple[Any, str]:
        inst = read_instance(path)
        return inst, json.dumps([r.to_dict() for r in inst.regions])

    return _cached("instance", path, make)


def _load_job(path: str) -> Any:
    from ..job import load_job

    return _cached("job", path, lambda: load_job(path))


def _one_line(e: BaseException) -> str:
    msg = " ".join(str(e).split())
    return msg or type(e).__name__


def _failed(row: Dict[str, Any], run_id: str, e: Exception, status: str = "error") -> Dict[str, Any]:
    row["status"] = status
    row["error"] = _one_line(e)
    log.debug("run %s failed", run_id, exc_info=True)
    return row


def run_one(run: AnyRun) -> Dict[str, Any]:
    """Solves one run and returns its row (the columns of :mod:`racingline.batch.results`, without ``study``);
    a :class:`PlanRun` goes to :func:`run_plan`.

    Never raises for a failing run: the row has ``status = "error"`` and the message in ``error``.
    """
    if isinstance(run, PlanRun):
        return run_plan(run)
    from .. import __version__
    from ..tspn import solve

    row: Dict[str, Any] = {"run_id": run.run_id, "instance": run.instance, "algorithm": run.algorithm,
                           "seed": run.seed, "racingline_version": __version__, "error": ""}
    for k, v in run.params:
        row[k] = format_value(v)
    try:
        inst, regions = _load(run.path)
        row["n_regions"] = len(inst.regions)
        kwargs = {k: v for k, v in run.params if v is not None}
        first = None
        times: List[float] = []
        for _ in range(run.repeat):
            r = solve(regions, run.algorithm, seed=run.seed, time_limit=run.time_limit, **kwargs)
            if r.status == "interrupted":
                row["status"] = "interrupted"
                return row
            first = first or r
            times.append(r.seconds)
        assert first is not None
        problem = first.verify(regions)
        reference = inst.reference if inst.reference is not None else run.reference
        row["length"] = repr(float(first.length))
        if reference:
            row["reference"] = repr(float(reference))
            row["deviation_pct"] = repr(100.0 * (first.length - reference) / reference)
        row["seconds"] = repr(statistics.median(times))
        row["status"] = "infeasible" if problem else first.status
        row["error"] = problem or ""
    except Exception as e:  # a failing run is data: record it, the study goes on
        return _failed(row, run.run_id, e)
    return row


def run_plan(run: PlanRun) -> Dict[str, Any]:
    """Plans one run's job with its strategy, metric, seed, time limit and overrides (``frequency``,
    ``slow_down``: the job's ``plan`` settings for this run only) and returns its row (the plan columns of
    :mod:`racingline.batch.results`, without ``study``).

    Never raises for a failing run: the row has ``status = "infeasible"`` (:class:`racingline.InfeasibleError`)
    or ``"error"`` and the message in ``error``.
    """
    from .. import InfeasibleError, __version__
    from ..plan import plan

    row: Dict[str, Any] = {"run_id": run.run_id, "job": run.job, "strategy": run.strategy, "metric": run.metric,
                           "seed": run.seed, "racingline_version": __version__, "error": ""}
    overrides = {k: v for k, v in run.params if k != "metric"}
    row.update({k: format_value(v) for k, v in overrides.items()})
    try:
        job = _load_job(run.path)
        settings = dict(job.settings, seed=run.seed)
        settings.update({k: v for k, v in overrides.items() if v is not None})
        p = plan(dataclasses.replace(job, settings=settings), time_limit=run.time_limit, strategy=run.strategy,
                 metric=run.metric)
        if p.status == "interrupted":  # Ctrl-C: not a finished run
            row["status"] = "interrupted"
            return row
        cost = p.data["cost"]
        row.update(cost=repr(float(cost["supporting"]["plan"])), c1=repr(float(cost["supporting"]["c1"])),
                   improvement=repr(float(cost["supporting"]["improvement"])),
                   tour=repr(float(cost["tour"]["plan"])), cycle_time=repr(float(cost["cycle_time"])),
                   max_jerk=repr(float(cost["max_jerk"]["plan"])), seconds=repr(float(p.data["seconds"])),
                   status=p.status)
    except InfeasibleError as e:
        return _failed(row, run.run_id, e, "infeasible")
    except Exception as e:  # a failing run is data: record it, the study goes on
        return _failed(row, run.run_id, e)
    return row


def run_chunk(runs: Sequence[AnyRun]) -> List[Dict[str, Any]]:
    """The rows of consecutive runs (one task of a pool or a cluster)."""
    rows = []
    for run in runs:
        row = run_one(run)
        rows.append(row)
        if row["status"] == "interrupted":
            break
    return rows


def chunks(runs: Sequence[AnyRun], workers: int, max_size: int = 8) -> List[List[AnyRun]]:
    """Consecutive runs in chunks of at most ``max_size``, at least 8 chunks per worker when there are enough."""
    if not runs:
        return []
    size = max(1, min(max_size, math.ceil(len(runs) / (8 * max(1, workers)))))
    return [list(runs[i:i + size]) for i in range(0, len(runs), size)]


def _deliver(rows: Sequence[Dict[str, Any]], emit: Emit) -> None:
    for row in rows:
        emit(row)


def run_inline(runs: Sequence[AnyRun], emit: Emit) -> None:
    """Runs in this process, one after another (``--workers 1``)."""
    for run in runs:
        emit(run_one(run))


def _worker_init(parent: int = 0) -> None:
    # The parent handles Ctrl-C (it cancels the pool and ends the workers); a worker must not die of it on its
    # own with a traceback.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if parent:
        _die_with(parent)


def _die_with(parent: int) -> None:
    """Ends this worker when the batch process ``parent`` ends, however it ends: a ``kill -9`` of the batch
    left its workers running their chunks as orphans. Linux: the kernel's parent-death signal; elsewhere (and
    as a second line) a thread that checks the parent every second (the core releases the GIL while it solves)."""
    import threading

    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(1, signal.SIGKILL, 0, 0, 0)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):  # not Linux
        pass
    if os.getppid() != parent:  # the parent died before the signal was armed
        os._exit(1)

    def watch() -> None:
        while True:
            time.sleep(1.0)
            if os.getppid() != parent:
                os._exit(1)

    threading.Thread(target=watch, name="racingline-parent-watch", daemon=True).start()


def run_local(runs: Sequence[AnyRun], workers: int, emit: Emit) -> None:
    """Runs on a local pool of ``workers`` processes (``--workers N``); ``workers == 1`` runs in this process."""
    if workers <= 1:
        run_inline(runs, emit)
        return
    from concurrent.futures import ProcessPoolExecutor, as_completed
    from concurrent.futures.process import BrokenProcessPool

    ex = ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn"),
                             initializer=_worker_init, initargs=(os.getpid(),))
    futures = [ex.submit(run_chunk, c) for c in chunks(runs, workers)]
    ok = False
    try:
        for fut in as_completed(futures):
            try:
                rows = fut.result()
            except BrokenProcessPool as e:
                raise WorkerLost(f"a worker process died ({e}); the finished rows are saved: rerun with --resume") \
                    from None
            _deliver(rows, emit)
        ok = True
    finally:
        if ok:
            ex.shutdown(wait=True)
        else:  # Ctrl-C, a lost worker or an error in emit: stop now, do not wait for the queue
            for f in futures:
                f.cancel()
            processes = list(getattr(ex, "_processes", {}).values())
            ex.shutdown(wait=False, cancel_futures=True)
            for p in processes:
                if p.is_alive():
                    p.terminate()
            for p in processes:
                p.join(timeout=5)


def run_dask(runs: Sequence[AnyRun], address: str, emit: Emit, timeout: float = 10.0) -> None:
    """Runs on the Dask distributed cluster whose scheduler is at ``address`` (``--scheduler``).

    Raises
    ------
    ImportError
        Without ``dask.distributed`` (``pip install 'racingline[batch]'``).
    OSError
        When no scheduler answers at ``address`` within ``timeout`` seconds.
    """
    try:
        from dask.distributed import Client, as_completed
    except ImportError:
        raise ImportError("--scheduler needs dask.distributed: pip install 'racingline[batch]'") from None
    try:
        client = Client(address, timeout=f"{timeout}s")
    except (OSError, TimeoutError, ValueError) as e:
        raise OSError(f"--scheduler {address}: cannot connect: {_one_line(e)}") from None
    futures: List[Any] = []
    try:
        n = sum(client.ncores().values()) or 1
        futures = [client.submit(run_chunk, c, pure=False) for c in chunks(runs, n)]
        for fut in as_completed(futures):
            try:
                rows = fut.result()
            except Exception as e:  # KilledWorker, a lost connection, a worker without racingline, ...
                raise WorkerLost(f"--scheduler {address}: a task failed on the cluster ({_one_line(e)}); the "
                                 "finished rows are saved: rerun with --resume") from None
            _deliver(rows, emit)
    except BaseException:
        if futures:
            client.cancel(futures)
        raise
    finally:
        client.close()


def run(runs: Sequence[AnyRun], emit: Emit, workers: int = 1, scheduler: Optional[str] = None) -> None:
    """Runs on a Dask cluster when ``scheduler`` is given, else on ``workers`` local processes."""
    if scheduler:
        run_dask(runs, scheduler, emit)
    else:
        run_local(runs, workers, emit)


#: The study's settings beside its table, checked by ``--resume``.
SETTINGS_FILE = "study.json"


@dataclass
class StudyOutcome:
    """What :func:`run_study` did.

    Attributes
    ----------
    total : int
        Runs in the grid.
    skipped : int
        Runs already in the table (``resume``).
    finished : int
        Runs finished now (rows written).
    errors : int
        Rows written now with status ``error`` or ``infeasible``.
    complete : bool
        Every run of the grid has its row (the table was then rewritten in grid order).
    seconds : float
        Wall-clock time of this call.
    """

    total: int
    skipped: int
    finished: int
    errors: int
    complete: bool
    seconds: float
    results: Path


def _settings_text(study: Study) -> str:
    return json.dumps({**study.settings(), "study_file": study.path, "runs": len(study)}, indent=2) + "\n"


def _check_resume(out: Path, study: Study) -> None:
    path = out / SETTINGS_FILE
    if not path.is_file():
        return
    try:
        old = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return
    for key, value in study.settings().items():
        if key in old and old[key] != value:
            raise InvalidInputError(f"--resume {out}: the study's {key} was {old[key]!r} and is now {value!r}; "
                                    "results of different settings do not belong in one table: use another --out")


def run_study(study: Study, out: Union[str, "os.PathLike[str]"], *, workers: int = 1,
              scheduler: Optional[str] = None, resume: bool = False, retry_errors: bool = False,
              on_row: Optional[Callable[[Dict[str, Any]], None]] = None,
              on_start: Optional[Callable[[int, int], None]] = None) -> StudyOutcome:
    """Runs a study into ``out/results.csv`` (schema: :mod:`racingline.batch.results`).

    Parameters
    ----------
    study : Study
        From :func:`racingline.batch.load_study`.
    out : path-like
        The output directory; holds ``results.csv`` and ``study.json``.
    workers : int
        Local processes (1: this process); ignored with ``scheduler``.
    scheduler : str, optional
        Address of a Dask distributed scheduler (``tcp://host:8786``).
    resume : bool
        Continue the table in ``out``: runs whose ``run_id`` it holds are skipped. Without it an existing
        non-empty table is an error.
    retry_errors : bool
        With ``resume``: rows with status ``error`` are dropped from the table and their runs run again.
    on_row : callable, optional
        Called with each row written (for a progress bar).
    on_start : callable, optional
        Called with ``(runs in the grid, runs already done)`` once the output directory is checked, before the
        first run.

    With ``workers > 1`` the pool's processes are spawned: a script that calls this needs the usual
    ``if __name__ == "__main__":`` guard of :mod:`multiprocessing`.

    Raises
    ------
    racingline.InvalidInputError
        When ``out`` holds a table and ``resume`` is off, or a table of another study.
    WorkerLost
        When a worker died; the rows finished so far are in the table.
    KeyboardInterrupt
        On Ctrl-C; the rows finished so far are in the table.
    """
    start = time.perf_counter()
    out = Path(out)
    table = out / RESULTS_FILE
    runs = study.runs()
    header = study.columns()
    done: Dict[str, int] = {}
    if table.exists() and table.stat().st_size > 0 and (resume or read_results(table)[1]):
        if not resume:
            raise InvalidInputError(f"{table}: exists; pass --resume to continue that study, or choose another --out")
        _check_resume(out, study)
        existing, rows = read_results(table)
        if existing and existing != header:
            raise InvalidInputError(f"--resume {out}: the table's columns ({','.join(existing)}) are not this "
                                    f"study's ({','.join(header)}); use another --out")
        if retry_errors and any(r["status"] == "error" for r in rows):
            rows = [r for r in rows if r["status"] != "error"]
            write_rows(table, header, rows)
        done = finished_ids(rows)
    out.mkdir(parents=True, exist_ok=True)
    atomic_write(out / SETTINGS_FILE, _settings_text(study))
    todo = [r for r in runs if r.run_id not in done]
    skipped = len(runs) - len(todo)
    counts = {"finished": 0, "errors": 0}
    if on_start is not None:
        on_start(len(runs), skipped)

    with ResultsWriter(table, header) as writer:
        def emit(row: Dict[str, Any]) -> None:
            if row.get("status") == "interrupted":
                raise KeyboardInterrupt
            row["study"] = study.name
            writer.append(row)
            counts["finished"] += 1
            if row.get("status") in ("error", "infeasible"):
                counts["errors"] += 1
                log.warning("%s: %s: %s", row["run_id"], row["status"], row.get("error", ""))
            if on_row is not None:
                on_row(row)

        run(todo, emit, workers=workers, scheduler=scheduler)

    _, rows = read_results(table)
    ids = finished_ids(rows)
    complete = all(r.run_id in ids for r in runs)
    if complete:
        rewrite_in_order(table, header, {r.run_id: r.index for r in runs})
    return StudyOutcome(total=len(runs), skipped=skipped, finished=counts["finished"], errors=counts["errors"],
                        complete=complete, seconds=time.perf_counter() - start, results=table)
