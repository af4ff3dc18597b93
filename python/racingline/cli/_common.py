"""Helpers shared by the sub-commands: the one-line error, atomic file writes, number formats."""

from __future__ import annotations

import argparse
import math
from typing import Callable

from .._files import atomic_write

__all__ = ["EXIT_OK", "EXIT_FAILED", "EXIT_BAD_INPUT", "EXIT_INTERRUPTED", "CliError", "atomic_write", "fmt_seconds",
           "deviation_pct", "positive_float", "non_negative_int", "int_in", "MAX_INT", "add_solver_options"]

#: Exit codes of the CLI.
EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT, EXIT_INTERRUPTED = 0, 1, 2, 130


class CliError(Exception):
    """An error the CLI reports as one line ``racingline: error: <message>`` with exit code ``code``."""

    def __init__(self, message: str, code: int = EXIT_BAD_INPUT) -> None:
        super().__init__(message)
        self.code = code


def fmt_seconds(s: float) -> str:
    """A duration for people: ``0.84 ms``, ``12.3 s``."""
    return f"{s * 1e3:.3g} ms" if s < 1.0 else f"{s:.3g} s"


def deviation_pct(length: float, reference: float) -> float:
    """Deviation of a tour length from a reference length, in percent."""
    return 100.0 * (length - reference) / reference


def positive_float(text: str) -> float:
    """argparse type: a finite number > 0."""
    try:
        x = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not (math.isfinite(x) and x > 0):
        raise argparse.ArgumentTypeError(f"{text} must be a positive number")
    return x


#: The largest count or seed the core takes (its 64-bit integers; Python's are unbounded).
MAX_INT = 2**63 - 1


def non_negative_int(text: str) -> int:
    """argparse type: an integer in [0, :data:`MAX_INT`]."""
    return int_in(0, MAX_INT)(text)


def int_in(lo: int, hi: int) -> "Callable[[str], int]":
    """argparse type: an integer in [lo, hi]."""

    def parse(text: str) -> int:
        try:
            i = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
        if not lo <= i <= hi:
            raise argparse.ArgumentTypeError(f"{text if len(text) < 30 else text[:27] + '...'} must be an "
                                             f"integer in [{lo}, {hi}]")
        return i

    return parse


def add_solver_options(p: argparse.ArgumentParser) -> None:
    """The accuracy, seed and time options shared by ``solve`` and ``bench``."""
    p.add_argument("--eps", type=positive_float, metavar="E",
                   help="accuracy on tour length, absolute (default 1e-4 x bounding-box diagonal)")
    p.add_argument("--mu", type=positive_float, metavar="M",
                   help="accuracy of point placement, absolute (default 1e-4 x bounding-box diagonal)")
    p.add_argument("--seed", type=non_negative_int, default=0, metavar="S", help="random seed (default 0)")
    p.add_argument("--time-limit", type=positive_float, metavar="SEC",
                   help="wall-clock limit per solve; the best tour so far is returned")
