"""What the exporters share: atomic writes of one or several files, number and comment formatting, and the
:class:`Program` the controller-program readers return."""

from __future__ import annotations

import math
import os
import tempfile
import textwrap
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List, Optional, Sequence, Tuple, Union

import numpy as np

from .._files import file_mode

PathLike = Union[str, "os.PathLike[str]"]

#: Degrees are written with 4 decimals (1e-4 deg): KRL's REAL and RAPID's num are 32-bit floats, whose
#: spacing at 360 is 3e-5, so more digits would not be kept by the controller.
DEG_DECIMALS = 4
#: The smallest angle a degree-based program can tell apart, rad.
DEG_RESOLUTION = math.radians(10.0 ** -DEG_DECIMALS)


def target_path(path: PathLike, default_name: str) -> Path:
    """``path`` itself, or ``path / default_name`` when ``path`` is an existing directory."""
    p = Path(path)
    return p / default_name if p.is_dir() else p


def write_files(texts: Dict[Path, str], encoding: str = "utf-8") -> List[Path]:
    """Writes every ``path: text`` (in ``encoding``; a character it lacks becomes ``?``) atomically.

    All temporary files first (in the target's directory), then one ``os.replace`` each. If anything fails, no
    temporary file is left and the files this call created are removed again, so a reader sees either the old
    files or the new ones, never a half-written one.
    """
    temps: List[Tuple[str, Path]] = []
    created: List[Path] = []
    try:
        for path, text in texts.items():
            path.parent.mkdir(parents=True, exist_ok=True)
            fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
            temps.append((tmp, path))
            os.chmod(tmp, file_mode())  # mkstemp makes 0600; give the file the mode open() would
            with os.fdopen(fd, "w", encoding=encoding, errors="replace", newline="") as f:
                f.write(text)
        for tmp, path in temps:
            existed = path.exists()
            os.replace(tmp, path)
            if not existed:
                created.append(path)
    except BaseException:
        for tmp, _ in temps:
            _unlink(tmp)
        for path in created:
            _unlink(path)
        raise
    return list(texts)


def _unlink(path: PathLike) -> None:
    try:
        os.unlink(path)
    except OSError:
        pass


def ascii_text(text: object) -> str:
    """``text`` on one line of printable ASCII (other characters become ``?``), for comments in programs."""
    return "".join(c if " " <= c <= "~" else "?" for c in str(text))


def number(text: str, where: str) -> float:
    """``float(text)``, or ``ValueError("<where>: '<text>': not a number")`` for a reader's error."""
    try:
        return float(text)
    except ValueError:
        raise ValueError(f"{where}: {text.strip()!r}: not a number") from None


def fmt_fixed(x: float, decimals: int) -> str:
    """``x`` with ``decimals`` decimals, trailing zeros kept to one (``1.5``, ``0.012``), never ``-0``."""
    s = f"{x:.{decimals}f}".rstrip("0")
    s = s + "0" if s.endswith(".") else s
    return "0.0" if float(s) == 0.0 else s


def time_strings(durations: Sequence[float], decimals: int = 6, total: Optional[float] = None) -> List[str]:
    """``durations`` as strings of ``decimals`` decimals whose running sums stay within half a unit of the last
    decimal of the exact ones (differences of the rounded cumulative sums: rounding never adds up); with
    ``total``, the strings sum to exactly that."""
    cumulative = np.round(np.cumsum(durations), decimals)
    if total is not None:
        cumulative[-1] = total
    return [fmt_fixed(float(x), decimals) for x in np.diff(cumulative, prepend=0.0)]


def degrees_inward(q: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> List[str]:
    """Joint values ``q`` (rad, shape (6,)) as degree strings of :data:`DEG_DECIMALS` decimals, rounded toward
    the inside of the limits where plain rounding would leave them (a value on a limit stays on it)."""
    out = []
    scale = 10.0 ** DEG_DECIMALS
    for x, lo, hi in zip(np.degrees(q), np.degrees(lower), np.degrees(upper)):
        r = round(x * scale) / scale
        if r > hi:
            r = math.floor(hi * scale) / scale
        elif r < lo:
            r = math.ceil(lo * scale) / scale
        out.append(fmt_fixed(r, DEG_DECIMALS))
    return out


def header_lines(view, fmt: str, extra: Sequence[str] = (), width: int = 76) -> List[str]:
    """The comment lines every program starts with (format, job, robot, versions, the timing caveat), each at
    most ``width`` characters."""
    from .. import __version__

    lines = [
        f"racingline export: {fmt}",
        f"job: {ascii_text(view.job_name)}",
        f"robot: {ascii_text(view.robot_name)}; plan written by racingline {ascii_text(view.version)}, "
        f"exported by racingline {__version__}",
        f"{len(view.tasks)} tasks, cycle time {view.t[-1]:.3f} s in the plan",
        "TIMING: durations are the plan's (PTP-time law, motion laws); the controller's own planning (jerk "
        "limits, advance run, servo lag) changes the real cycle time. Check the program in the robot maker's "
        "simulator, at reduced override, before production.",
        *extra,
    ]
    return [part for line in lines for part in textwrap.wrap(line, width, subsequent_indent="  ")]


@dataclass
class Program:
    """The configurations a controller program commands, in program order, as its reader parses them back.

    Attributes
    ----------
    q : np.ndarray, shape (n, 6)
        Joint values, rad.
    durations : np.ndarray, shape (n,)
        s, the time the program gives the motion from the previous configuration to this one; NaN where the
        program states no time (the approach, a KRL PTP timed by overrides).
    instructions : list of str
        The motion instruction of each configuration (``PTP``, ``SPTP``, ``MoveAbsJ``, ``movej``, ``servoj``).
    stops : list of bool
        True where the robot comes to rest exactly on the configuration (KRL PTP or the end of a spline
        block, RAPID ``fine``, URScript ``movej`` with ``r=0`` or the end of a ``servoj`` stream).
    names : list of str
        The target's name in the program, ``""`` where it is a literal.
    waits : list of (int, float)
        ``(i, s)``: the program stands still ``s`` seconds after its ``i``-th configuration (0-based).
    overrides : list of (int, int) or None
        KRL: the ``($VEL_AXIS, $ACC_AXIS)`` percent in force for each configuration; None elsewhere.
    """

    q: np.ndarray
    durations: np.ndarray
    instructions: List[str] = field(default_factory=list)
    stops: List[bool] = field(default_factory=list)
    names: List[str] = field(default_factory=list)
    waits: List[Tuple[int, float]] = field(default_factory=list)
    overrides: List[Optional[Tuple[int, int]]] = field(default_factory=list)


class ProgramBuilder:
    """Collects a :class:`Program` while a reader walks a file."""

    def __init__(self) -> None:
        self.q: List[List[float]] = []
        self.durations: List[float] = []
        self.program = Program(np.zeros((0, 6)), np.zeros(0))

    def add(self, q_rad: Sequence[float], duration: float, instruction: str, stop: bool, name: str = "",
            override: Optional[Tuple[int, int]] = None) -> None:
        self.q.append([float(x) for x in q_rad])
        self.durations.append(duration)
        self.program.instructions.append(instruction)
        self.program.stops.append(stop)
        self.program.names.append(name)
        self.program.overrides.append(override)

    def wait(self, seconds: float) -> None:
        self.program.waits.append((len(self.q) - 1, seconds))

    def build(self) -> Program:
        self.program.q = np.asarray(self.q, dtype=float).reshape(-1, 6)
        self.program.durations = np.asarray(self.durations, dtype=float)
        return self.program
