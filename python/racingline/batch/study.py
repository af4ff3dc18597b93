"""The study file: a YAML description of a parameter study, validated before any run starts.

A study is the grid ``instances × algorithms × params × seeds``::

    name: precision_7_1_5            # optional; default: the file's stem
    instances:                       # paths or globs, relative to the study file
      - ../instances/gentilini/*.dat
    algorithms: [cih, rand+c3opt]    # names of racingline.tspn.ALGORITHM_NAMES (any CONSTRUCTION[+IMPROVEMENT])
    params:                          # a grid: name -> list of values; every combination runs
      eps: [0.01, 1, 10, 20, 30]     # absolute, in the instance's length unit (null: the default)
      mu: [0.01, 1, 10, 20, 30]
    seeds: [0]                       # default [0]
    time_limit: 60                   # seconds per run; optional
    repeat: 1                        # solves per run; `seconds` is their median (for sub-millisecond runs)

``params`` names: ``eps``, ``mu``, ``trial_eps`` (positive numbers or null) and ``random_pick`` (true, false or
null), the keyword arguments of :func:`racingline.tspn.solve`. The deviation column of the results uses the
instance's own reference length, else Gentilini's ``optima.csv`` or Mennell's ``best_known.csv``
(``best_known_value``) in the instance's directory.

``jobs:`` (plan jobs, issue 6) and ``strategies:`` are reserved: they arrive with the ``racingline plan``
command and are rejected until then.

Every error names the file, the field path and the value:
``precision.yaml: params.eps = []: empty grid: give at least one value``.
"""

from __future__ import annotations

import glob
import itertools
import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

from .._core import InvalidInputError

__all__ = ["Study", "Run", "load_study", "parse_study", "PARAM_NAMES", "INSTANCE_SUFFIXES", "format_value"]

#: Grid parameters and the values each takes: keyword arguments of :func:`racingline.tspn.solve`.
PARAM_NAMES: Tuple[str, ...] = ("eps", "mu", "trial_eps", "random_pick")
_POSITIVE = ("eps", "mu", "trial_eps")
#: Top-level keys of a study file.
STUDY_KEYS: Tuple[str, ...] = ("name", "instances", "algorithms", "params", "seeds", "time_limit", "repeat")
#: Reserved for plan jobs (issue 6).
PLAN_KEYS: Tuple[str, ...] = ("jobs", "strategies")
#: Instance files the readers know.
INSTANCE_SUFFIXES: Tuple[str, ...] = (".dat", ".cetsp", ".json", ".yaml", ".yml")

ParamValue = Union[None, bool, float]


def format_value(v: ParamValue) -> str:
    """A parameter value as it appears in the results table and run ids: ``""`` for the default (null),
    ``true``/``false``, integral floats without ``.0`` (``30``), others with ``repr`` (``0.01``)."""
    if v is None:
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    if float(v).is_integer() and abs(v) < 1e15:
        return str(int(v))
    return repr(float(v))


@dataclass(frozen=True)
class Run:
    """One solve of the grid.

    Attributes
    ----------
    run_id : str
        ``instance/algorithm/name=value/.../seed=S``: unique in the study, stable across runs of it.
    index : int
        Position in grid order (instance, algorithm, params, seed; the last varies fastest).
    """

    run_id: str
    index: int
    instance: str
    path: str
    algorithm: str
    params: Tuple[Tuple[str, ParamValue], ...]
    seed: int
    time_limit: Optional[float]
    repeat: int
    reference: Optional[float]


@dataclass
class Study:
    """A validated study (see the module docs for the file format)."""

    name: str
    path: str
    instances: List[Tuple[str, str]]  # (name, absolute path), sorted naturally
    algorithms: List[str]
    params: Dict[str, List[ParamValue]]
    seeds: List[int]
    time_limit: Optional[float] = None
    repeat: int = 1
    references: Dict[str, float] = field(default_factory=dict)

    @property
    def param_names(self) -> List[str]:
        """The grid's parameter names, in file order (one results column each)."""
        return list(self.params)

    def __len__(self) -> int:
        n = len(self.instances) * len(self.algorithms) * len(self.seeds)
        for values in self.params.values():
            n *= len(values)
        return n

    def runs(self) -> List[Run]:
        """The grid expanded in order: instance, algorithm, params (file order), seed."""
        names = self.param_names
        combos = list(itertools.product(*(self.params[k] for k in names)))
        out: List[Run] = []
        for inst, path in self.instances:
            for alg in self.algorithms:
                for combo in combos:
                    params = tuple(zip(names, combo))
                    for seed in self.seeds:
                        pid = [f"{k}={format_value(v) or 'default'}" for k, v in params]
                        rid = "/".join([inst, alg] + pid + [f"seed={seed}"])
                        out.append(Run(rid, len(out), inst, path, alg, params, seed, self.time_limit, self.repeat,
                                       self.references.get(inst)))
        return out

    def settings(self) -> Dict[str, Any]:
        """What a resumed study must share with the one it continues (written to ``DIR/study.json``)."""
        return {"name": self.name, "param_names": self.param_names, "time_limit": self.time_limit,
                "repeat": self.repeat}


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


def load_study(path: Union[str, "os.PathLike[str]"]) -> Study:
    """Reads and validates a study file.

    Raises
    ------
    racingline.InvalidInputError
        For a malformed file, an unknown key, algorithm or parameter, an empty grid, a glob matching no file,
        a bad value; the message names the file and the field (``study.yaml: algorithms[1] = 'cih+foo': ...``).
    FileNotFoundError
        When the file does not exist.
    """
    try:
        import yaml
    except ImportError:  # pragma: no cover - depends on the installation
        raise InvalidInputError("study files need PyYAML: pip install 'racingline[batch]'") from None
    path = os.fspath(path)
    with open(path, encoding="utf-8") as f:
        text = f.read()
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        line = f":{mark.line + 1}" if mark is not None else ""
        problem = getattr(e, "problem", None) or str(e)
        raise InvalidInputError(f"{os.path.basename(path)}{line}: not valid YAML: {problem}") from None
    return parse_study(data, path)


def parse_study(data: Any, path: Union[str, "os.PathLike[str]"]) -> Study:
    """Validates a study given as a mapping (the parsed YAML); relative instance paths are relative to ``path``'s
    directory. See :func:`load_study`."""
    path = os.fspath(path)
    c = _Checker(path)
    if not isinstance(data, Mapping):
        raise c.fail("study", _NO_VALUE, "the file must be a mapping with the keys instances, algorithms, params, seeds")
    for key in data:
        if key in PLAN_KEYS:
            raise c.fail(str(key), _NO_VALUE, "plan jobs arrive with the `racingline plan` command (issue 6); "
                         "this version runs TSPN studies: list instance files under `instances:`")
        if key not in STUDY_KEYS:
            raise c.fail(str(key), _NO_VALUE, f"unknown key; valid keys: {', '.join(STUDY_KEYS)}")

    name = data.get("name", Path(path).stem)
    if not isinstance(name, str) or not name.strip() or any(ch in name for ch in "\n\r,"):
        raise c.fail("name", name, "must be a one-line string without commas")

    instances = _instances(c, data.get("instances", _NO_VALUE), Path(path).resolve().parent)
    algorithms = _algorithms(c, data.get("algorithms", _NO_VALUE))
    params = _params(c, data.get("params", {}))
    seeds = _seeds(c, data.get("seeds", [0]))
    time_limit = data.get("time_limit")
    if time_limit is not None and not _positive_number(time_limit):
        raise c.fail("time_limit", time_limit, "must be a positive number of seconds (or null: no limit)")
    repeat = data.get("repeat", 1)
    if isinstance(repeat, bool) or not isinstance(repeat, int) or repeat < 1:
        raise c.fail("repeat", repeat, "must be a positive integer")
    study = Study(name=name.strip(), path=os.path.abspath(path), instances=instances, algorithms=algorithms,
                  params=params, seeds=seeds, time_limit=None if time_limit is None else float(time_limit),
                  repeat=repeat)
    study.references = _references(instances)
    return study


def _positive_number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) and v > 0


def _instances(c: _Checker, value: Any, base: Path) -> List[Tuple[str, str]]:
    if value is _NO_VALUE:
        raise c.fail("instances", _NO_VALUE, "missing: list instance files or globs (relative to the study file)")
    entries = _as_list(value)
    if not entries:
        raise c.fail("instances", value, "empty: list at least one instance file or glob")
    found: Dict[str, str] = {}
    by_name: Dict[str, str] = {}
    for i, entry in enumerate(entries):
        where = f"instances[{i}]" if isinstance(value, (list, tuple)) else "instances"
        if not isinstance(entry, str) or not entry.strip():
            raise c.fail(where, entry, "must be a file path or glob")
        pattern = os.path.expanduser(entry)
        if not os.path.isabs(pattern):
            pattern = str(base / pattern)
        matches = sorted(glob.glob(pattern, recursive=True))
        files = [m for m in matches if os.path.isfile(m)]
        if not files:
            raise c.fail(where, entry, f"matches no file (relative to {base})")
        for f in files:
            if Path(f).suffix.lower() not in INSTANCE_SUFFIXES:
                if glob.has_magic(entry):
                    continue  # a glob may sweep up optima.csv and the like
                raise c.fail(where, entry, f"not an instance file (known suffixes: {', '.join(INSTANCE_SUFFIXES)})")
            real = os.path.realpath(f)
            if real in found:
                continue
            stem = Path(f).stem
            if stem in by_name:
                raise c.fail(where, entry, f"two instances are named {stem!r} ({by_name[stem]} and {f}); "
                             "instance names must be unique in a study")
            found[real] = stem
            by_name[stem] = f
        if not any(Path(f).suffix.lower() in INSTANCE_SUFFIXES for f in files):
            raise c.fail(where, entry, f"matches no instance file (known suffixes: {', '.join(INSTANCE_SUFFIXES)})")
    return sorted(((stem, real) for real, stem in found.items()), key=lambda t: _natural(t[0]))


def _algorithms(c: _Checker, value: Any) -> List[str]:
    from ..tspn import ALGORITHM_NAMES, algorithm_name

    if value is _NO_VALUE:
        raise c.fail("algorithms", _NO_VALUE, f"missing: list algorithm names, e.g. [{', '.join(ALGORITHM_NAMES[:3])}]")
    entries = _as_list(value)
    if not entries:
        raise c.fail("algorithms", value, "empty: list at least one algorithm")
    out: List[str] = []
    for i, entry in enumerate(entries):
        where = f"algorithms[{i}]" if isinstance(value, (list, tuple)) else "algorithms"
        if not isinstance(entry, str):
            raise c.fail(where, entry, "must be an algorithm name")
        try:
            canon = algorithm_name(entry.strip())
        except InvalidInputError:
            raise c.fail(where, entry, f"unknown algorithm; valid: {', '.join(ALGORITHM_NAMES)} "
                         "(or any CONSTRUCTION[+IMPROVEMENT])") from None
        if canon in out:
            raise c.fail(where, entry, f"{canon} is listed twice")
        out.append(canon)
    return out


def _params(c: _Checker, value: Any) -> Dict[str, List[ParamValue]]:
    if value is None:
        return {}
    if not isinstance(value, Mapping):
        raise c.fail("params", value, "must be a mapping name -> list of values, e.g. {eps: [0.01, 1]}")
    out: Dict[str, List[ParamValue]] = {}
    for name, values in value.items():
        where = f"params.{name}"
        if name not in PARAM_NAMES:
            raise c.fail(where, _NO_VALUE, f"unknown parameter; valid: {', '.join(PARAM_NAMES)}")
        entries = _as_list(values)
        if not entries:
            raise c.fail(where, values, "empty grid: give at least one value")
        checked: List[ParamValue] = []
        for i, v in enumerate(entries):
            w = f"{where}[{i}]" if isinstance(values, (list, tuple)) else where
            if v is None:
                x: ParamValue = None
            elif name in _POSITIVE:
                if not _positive_number(v):
                    raise c.fail(w, v, "must be a positive number (or null: the default)")
                x = float(v)
            else:
                if not isinstance(v, bool):
                    raise c.fail(w, v, "must be true, false or null")
                x = v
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


def grid_size(params: Mapping[str, Sequence[Any]]) -> int:
    """Number of parameter combinations of a grid."""
    n = 1
    for v in params.values():
        n *= len(v)
    return n
