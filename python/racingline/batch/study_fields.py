"""The checks of a study file's fields (:mod:`racingline.batch.study`): instance and job files or globs,
algorithm and strategy names, the parameter grids, seeds, and the reference lengths beside the instances. Every
failure is an :class:`~racingline.InvalidInputError` naming the file, the field path and the value."""

from __future__ import annotations

import glob
import json
import math
import os
from pathlib import Path
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple, Union

from .. import _core
from .._core import InvalidInputError

#: Metrics of :func:`racingline.plan`.
PLAN_METRICS: Tuple[str, ...] = ("time", "cspace")

ParamValue = Union[None, bool, float, str]

class _Checker:
    def __init__(self, path: str) -> None:
        self.file = os.path.basename(path)

    def fail(self, where: str, value: Any, reason: str) -> InvalidInputError:
        shown = "" if value is _NO_VALUE else f" = {_show(value)}"
        return InvalidInputError(f"{self.file}: {where}{shown}: {reason}")


_NO_VALUE = object()


def _show(v: Any) -> str:
    if isinstance(v, str):
        return repr(v)
    if v is None:
        return "null"
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_show(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k}: {_show(x)}" for k, x in v.items()) + "}"
    return str(v)


def _natural(name: str) -> List[Any]:
    import re

    return [int(t) if t.isdigit() else t for t in re.split(r"(\d+)", name)]


def _as_list(value: Any) -> List[Any]:
    return list(value) if isinstance(value, (list, tuple)) else [value]


def _positive_number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) and v > 0


def _files(c: _Checker, key: str, value: Any, base: Path, suffixes: Sequence[str], noun: str,
           on_file: Optional[Callable[[str], Optional[str]]] = None, skip: str = "") -> List[Tuple[str, str]]:
    """The files of ``key`` (paths or globs relative to ``base``) as (stem, real path), sorted naturally.
    ``on_file(real path)`` checks each file and returns an error message or None; ``skip`` is a real path a
    glob passes over (the study file itself)."""
    a = "an" if noun[0] in "aeiou" else "a"
    if value is _NO_VALUE:
        raise c.fail(key, _NO_VALUE, f"missing: list {noun} files or globs (relative to the study file)")
    entries = _as_list(value)
    if not entries:
        raise c.fail(key, value, f"empty: list at least one {noun} file or glob")
    known = f"known suffixes: {', '.join(suffixes)}"
    found: Dict[str, str] = {}
    by_name: Dict[str, str] = {}
    for i, entry in enumerate(entries):
        where = f"{key}[{i}]" if isinstance(value, (list, tuple)) else key
        if not isinstance(entry, str) or not entry.strip():
            raise c.fail(where, entry, "must be a file path or glob")
        pattern = os.path.expanduser(entry)
        if not os.path.isabs(pattern):
            pattern = str(base / pattern)
        matches = sorted(glob.glob(pattern, recursive=True))
        files = [m for m in matches if os.path.isfile(m)
                 and not (glob.has_magic(entry) and os.path.realpath(m) == skip)]
        if not files:
            raise c.fail(where, entry, f"matches no file (relative to {base})")
        for f in files:
            if Path(f).suffix.lower() not in suffixes:
                if glob.has_magic(entry):
                    continue  # a glob may sweep up optima.csv and the like
                raise c.fail(where, entry, f"not {a} {noun} file ({known})")
            real = os.path.realpath(f)
            if real in found:
                continue
            stem = Path(f).stem
            if stem in by_name:
                raise c.fail(where, entry, f"two {noun}s are named {stem!r} ({by_name[stem]} and {f}); "
                             f"{noun} names must be unique in a study")
            problem = on_file(real) if on_file is not None else None
            if problem:
                raise c.fail(where, entry, problem)
            found[real] = stem
            by_name[stem] = f
        if not any(Path(f).suffix.lower() in suffixes for f in files):
            raise c.fail(where, entry, f"matches no {noun} file ({known})")
    return sorted(((stem, real) for real, stem in found.items()), key=lambda t: _natural(t[0]))


def _job_loader(metrics: Dict[str, str]) -> Callable[[str], Optional[str]]:
    """Loads a job file (so that a bad job rejects the study) and records its ``plan.metric``."""
    from ..job import JobError, load_job

    def check(path: str) -> Optional[str]:
        try:
            metrics[path] = str(load_job(path).settings["metric"])
        except JobError as e:
            return " ".join(str(e).split())
        return None

    return check


def _names(c: _Checker, key: str, value: Any, noun: str, canonical: Callable[[str], str], valid: str,
           example: str = "") -> List[str]:
    """A list of names of ``key``, each made canonical (``canonical`` raises InvalidInputError when unknown)."""
    if value is _NO_VALUE:
        raise c.fail(key, _NO_VALUE, f"missing: list {noun} names{example}")
    entries = _as_list(value)
    if not entries:
        raise c.fail(key, value, f"empty: list at least one {noun}")
    out: List[str] = []
    for i, entry in enumerate(entries):
        where = f"{key}[{i}]" if isinstance(value, (list, tuple)) else key
        if not isinstance(entry, str):
            raise c.fail(where, entry, f"must be {'an' if noun[0] in 'aeiou' else 'a'} {noun} name")
        try:
            canon = canonical(entry.strip())
        except InvalidInputError:
            raise c.fail(where, entry, f"unknown {noun}; {valid}") from None
        if canon in out:
            raise c.fail(where, entry, f"{canon} is listed twice")
        out.append(canon)
    return out


def _algorithms(c: _Checker, value: Any) -> List[str]:
    from ..tspn import ALGORITHM_NAMES, algorithm_name

    return _names(c, "algorithms", value, "algorithm", algorithm_name,
                  f"valid: {', '.join(ALGORITHM_NAMES)} (or any CONSTRUCTION[+IMPROVEMENT])",
                  f", e.g. [{', '.join(ALGORITHM_NAMES[:3])}]")


def _strategy_names() -> Tuple[str, ...]:
    from ..sequence import STRATEGY_NAMES

    return STRATEGY_NAMES


def _strategy_name(name: str) -> str:
    if name.lower() not in _strategy_names():
        raise InvalidInputError(f"unknown strategy {name!r}")
    return name.lower()


def _positive_or_null(null: str) -> Callable[[Any], ParamValue]:
    def check(v: Any) -> ParamValue:
        if v is None:
            return None
        if not _positive_number(v):
            raise ValueError(f"must be a positive number (or null: {null})")
        return float(v)

    return check


def _flag(v: Any) -> ParamValue:
    if v is None or isinstance(v, bool):
        return v
    raise ValueError("must be true, false or null")


def _plan_setting(key: str, null: str) -> Callable[[Any], ParamValue]:
    """A numeric plan setting, checked by the core's own settings check (``_core.check_plan_settings``, the
    check ``racingline plan`` makes), so a study refuses exactly what its runs would."""
    def check(v: Any) -> ParamValue:
        if v is None:
            return None
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise ValueError(f"must be a finite number (or null: {null})")
        try:
            _core.check_plan_settings(json.dumps({key: float(v)}))
        except _core.InvalidInputError as e:
            raise ValueError(f"{getattr(e, 'reason', e)} (or null: {null})") from None
        return float(v)

    return check


def _metric(v: Any) -> ParamValue:
    if isinstance(v, str) and v in PLAN_METRICS:
        return v
    raise ValueError(f"must be one of {', '.join(PLAN_METRICS)}")


#: Grid parameters of TSPN studies: keyword arguments of :func:`racingline.tspn.solve`.
_TSPN_PARAMS: Dict[str, Callable[[Any], ParamValue]] = {
    "eps": _positive_or_null("the default"), "mu": _positive_or_null("the default"),
    "trial_eps": _positive_or_null("the default"), "random_pick": _flag}
#: Grid parameters of plan studies: overrides of the job's ``plan`` settings.
_PLAN_PARAMS: Dict[str, Callable[[Any], ParamValue]] = {
    "metric": _metric,
    "frequency": _plan_setting("frequency", "the job's plan.smooth.frequency"),
    "slow_down": _plan_setting("slow_down", "the job's plan.slow_down")}


def _params(c: _Checker, value: Any, spec: Mapping[str, Callable[[Any], ParamValue]],
            example: str) -> Dict[str, List[ParamValue]]:
    if value is None:
        return {}
    if not isinstance(value, Mapping):
        raise c.fail("params", value, f"must be a mapping name -> list of values, e.g. {example}")
    out: Dict[str, List[ParamValue]] = {}
    for name, values in value.items():
        where = f"params.{name}"
        if name not in spec:
            raise c.fail(where, _NO_VALUE, f"unknown parameter; valid: {', '.join(spec)}")
        entries = _as_list(values)
        if not entries:
            raise c.fail(where, values, "empty grid: give at least one value")
        checked: List[ParamValue] = []
        for i, v in enumerate(entries):
            w = f"{where}[{i}]" if isinstance(values, (list, tuple)) else where
            try:
                x = spec[name](v)
            except ValueError as e:
                raise c.fail(w, v, str(e)) from None
            if x in checked:
                raise c.fail(w, v, "listed twice")
            checked.append(x)
        out[name] = checked
    return out


def _seeds(c: _Checker, value: Any) -> List[int]:
    if not isinstance(value, (list, tuple)):
        raise c.fail("seeds", value, "must be a list of non-negative integers, e.g. [0] or [0, 1, 2]")
    if not value:
        raise c.fail("seeds", value, "empty: give at least one seed")
    out: List[int] = []
    for i, s in enumerate(value):
        if isinstance(s, bool) or not isinstance(s, int) or s < 0:
            raise c.fail(f"seeds[{i}]", s, "must be a non-negative integer")
        if s in out:
            raise c.fail(f"seeds[{i}]", s, "listed twice")
        out.append(s)
    return out


def _references(instances: Sequence[Tuple[str, str]]) -> Dict[str, float]:
    """Reference lengths from the tables beside the instances: Gentilini's ``optima.csv``, Mennell's
    ``best_known.csv`` (``best_known_value``)."""
    from ..tspn import read_gentilini_optima, read_mennell_best_known

    tables: Dict[str, Dict[str, float]] = {}
    refs: Dict[str, float] = {}
    for name, path in instances:
        d = os.path.dirname(path)
        if d not in tables:
            table: Dict[str, float] = {}
            best = os.path.join(d, "best_known.csv")
            if os.path.isfile(best):
                for k, row in read_mennell_best_known(best).items():
                    if row.get("best_known_value"):
                        table[k] = float(row["best_known_value"])
            optima = os.path.join(d, "optima.csv")
            if os.path.isfile(optima):
                table.update({k: float(v) for k, v in read_gentilini_optima(optima).items()})
            tables[d] = table
        if name in tables[d]:
            refs[name] = tables[d][name]
    return refs
