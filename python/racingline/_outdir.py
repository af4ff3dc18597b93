"""Writing a plan's set of outputs into its folder as one unit.

Decisions (issue 15 item 8, "outputs"):

- The folder holds one plan's outputs. Writing a plan replaces the whole set: the files this write makes
  replace their old versions, and every other file any output format writes
  (``racingline.plan.FORMATS``; a ``program.src`` of an older
  plan when this one writes no KRL) is removed, so no program of an older plan stays beside a new
  ``plan.json``. Files racingline does not write are never touched.
- Everything is first written into a staging folder on the target's filesystem — inside the folder when it
  exists (it may be a mount point), else beside it — and moved into place only when every writer has
  succeeded (``os.replace``, atomic per file): a failure leaves the folder as it was.
- Staging folders are named ``.NAME.staging.PID.*``; one whose process is gone (a SIGKILL) is removed by the
  next write into the same folder.
- Every output gets the mode ``open()`` would give it (0644 under umask 022).
"""

from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path
from typing import Callable, Dict, Iterable, List, Tuple

from ._files import file_mode

__all__ = ["write_output_set"]

def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:  # another user's process
        return True
    return True


def _clean_stale_staging(folder: Path, name: str) -> None:
    """Removes ``.NAME.staging.PID.*`` folders in ``folder`` whose process no longer runs."""
    try:
        entries = list(folder.iterdir())
    except OSError:
        return
    prefix = f".{name}.staging."
    for e in entries:
        if not e.name.startswith(prefix) or not e.is_dir():
            continue
        pid = e.name[len(prefix):].split(".", 1)[0]
        if pid.isdigit() and int(pid) != os.getpid() and not _alive(int(pid)):
            shutil.rmtree(e, ignore_errors=True)


def write_output_set(directory: "os.PathLike[str] | str", formats: Iterable[str],
                     writers: Dict[str, Callable[[Path], object]],
                     output_names: Iterable[str]) -> Tuple[List[Path], List[Path]]:
    """Runs ``writers[f](stage)`` for every format ``f`` into a staging folder, then moves the results into
    ``directory`` and removes the files of ``output_names`` (every file any format writes) that this write
    did not make: the outputs of an older plan.

    Returns
    -------
    (written, removed) : lists of Path
    """
    out = Path(directory)
    out.parent.mkdir(parents=True, exist_ok=True)
    home = out if out.is_dir() else out.parent
    name = "out" if home == out else out.name
    _clean_stale_staging(home, name)
    _clean_stale_staging(out.parent, out.name)
    stage = Path(tempfile.mkdtemp(dir=home, prefix=f".{name}.staging.{os.getpid()}."))
    try:
        for f in formats:
            writers[f](stage)
        out.mkdir(parents=True, exist_ok=True)
        mode = file_mode()
        written = []
        for item in sorted(stage.iterdir()):
            if item.name.startswith("."):
                continue
            os.chmod(item, mode)
            target = out / item.name
            os.replace(item, target)
            written.append(target)
        mine = {w.name for w in written}
        removed = []
        for stale in sorted(set(output_names) - mine):
            p = out / stale
            if p.is_file():
                p.unlink()
                removed.append(p)
        return written, removed
    finally:
        shutil.rmtree(stage, ignore_errors=True)
