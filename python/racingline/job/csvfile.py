"""A closed contour given as a CSV file of points (x, y in the workpiece plane).

Comma-, semicolon- or tab-separated; ``#`` starts a comment line; an optional first line of column names.
``columns`` picks the two columns by name (needs the header) or by 0-based number (default: the columns
named ``x`` and ``y``, else the first two). Values times ``scale`` (default 1: the file is in m) plus
``offset`` (m) are the vertices; the last point may repeat the first.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path
from typing import List, Optional, Sequence, Tuple, Union

from .._doc import read_text
from .contours import Vertex
from .errors import show

__all__ = ["CsvProblem", "read_csv_contour"]


class CsvProblem(ValueError):
    """A CSV file that gives no contour; ``field`` is the key of the ``csv`` mapping it concerns."""

    def __init__(self, field: str, message: str) -> None:
        super().__init__(message)
        self.field = field


def _number(text: str) -> Optional[float]:
    try:
        v = float(text)
    except ValueError:
        return None
    return v if math.isfinite(v) else None


def read_csv_contour(path: Path, columns: Optional[Sequence[Union[str, int]]] = None, scale: float = 1.0,
                     offset: Tuple[float, float] = (0.0, 0.0)) -> List[Vertex]:
    """The vertices (m) of the contour in the CSV file ``path`` (see the module documentation).

    Raises
    ------
    CsvProblem
        A row with a value that is not a finite number (the message names the 1-based line), an unknown
        column, or fewer than 3 points.
    """
    try:
        text = read_text(path, path.name)
    except ValueError as e:
        raise CsvProblem("file", str(e)) from None
    lines = [(i + 1, line) for i, line in enumerate(text.splitlines())
             if line.strip() and not line.lstrip().startswith("#")]
    if not lines:
        raise CsvProblem("file", f"{path.name}: no points")
    sample = lines[0][1]
    delim = max([",", ";", "\t"], key=sample.count) if any(d in sample for d in ",;\t") else None
    try:
        rows = [(n, [c.strip() for c in (next(csv.reader([line], delimiter=delim)) if delim else line.split())])
                for n, line in lines]
    except csv.Error as e:  # a field beyond the csv module's size limit
        raise CsvProblem("file", f"{path.name}: not a CSV file of coordinates ({e})") from None
    header: Optional[List[str]] = None
    if all(_number(c) is None for c in rows[0][1]):
        header = [c.lower() for c in rows[0][1]]
        rows = rows[1:]
    if columns is None:
        idx = [header.index("x"), header.index("y")] if header and "x" in header and "y" in header else [0, 1]
    else:
        idx = []
        for c in columns:
            if isinstance(c, int):
                idx.append(c)
            elif header is None:
                raise CsvProblem("columns", f"{c}: {path.name} has no header line to name columns")
            elif c.lower() not in header:
                raise CsvProblem("columns", f"{c}: no such column in {path.name}; columns: "
                                 f"{show(', '.join(header), 80)}")
            else:
                idx.append(header.index(c.lower()))
    out: List[Vertex] = []
    for n, cells in rows:
        if max(idx) >= len(cells):
            raise CsvProblem("file", f"{path.name}:{n}: {len(cells)} values, need column {max(idx)}")
        xy = [_number(cells[i]) for i in idx]
        for i, v in zip(idx, xy):
            if v is None:
                cell = cells[i] if len(cells[i]) <= 24 else cells[i][:21] + "..."  # never echo a whole file
                raise CsvProblem("file", f"{path.name}:{n}: {cell!r} is not a finite number")
        out.append((xy[0] * scale + offset[0], xy[1] * scale + offset[1]))  # type: ignore[operator]
    if len(out) < 3:
        raise CsvProblem("file", f"{path.name}: {len(out)} points; a closed contour needs at least 3")
    return out
