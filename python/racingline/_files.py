"""Atomic file writes shared by the library and the CLI: a temporary file in the target's directory, then
``os.replace``, so a reader sees the old file or the new one, never a half-written one."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Union

__all__ = ["atomic_write", "atomic_write_bytes", "file_mode", "csv_text", "csv_text_read"]

#: First characters that make a spreadsheet read a cell as a formula (CSV injection).
_FORMULA = ("=", "+", "-", "@", "\t", "\r")


def _formula(text: str) -> bool:
    if not text.startswith(_FORMULA):
        return False
    try:
        float(text)
    except ValueError:
        return True
    return False  # a number such as -0.5 stays a number


def csv_text(text: str) -> str:
    """A text cell for a CSV file that spreadsheets may open: a cell that would start a formula
    (``=HYPERLINK(...)``, ``+``, ``-``, ``@``; numbers excepted) gets a leading ``'``, as spreadsheets
    themselves write it (and so does a text that already starts with ``'`` and such a character);
    :func:`csv_text_read` undoes it."""
    return "'" + text if _formula(text) or (text.startswith("'") and _formula(text[1:].lstrip("'"))) else text


def csv_text_read(cell: str) -> str:
    """The text :func:`csv_text` wrote."""
    return cell[1:] if cell.startswith("'") and _formula(cell[1:].lstrip("'")) else cell


def file_mode() -> int:
    """The permissions ``open()`` gives a new file under the current umask (0644 under the usual 022)."""
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


def atomic_write(path: Union[str, "os.PathLike[str]"], text: str) -> Path:
    """Writes ``text`` (UTF-8) to ``path`` atomically, with the permissions ``open()`` would give it."""
    return atomic_write_bytes(path, text.encode("utf-8"))


def atomic_write_bytes(path: Union[str, "os.PathLike[str]"], data: bytes) -> Path:
    """Writes ``data`` to ``path`` atomically, with the permissions ``open()`` would give it."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        os.chmod(tmp, file_mode())  # mkstemp creates 0600
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise
    return path
