"""Reading the documents users give (job, study, scenario, CSV and plan files) without tracebacks.

Every reader decodes its file here, so that a file in Latin-1, UTF-16 or binary gives one line naming the
file and the first bad byte (never a ``UnicodeDecodeError``), and walks the parsed document here, so that
what a careless or hostile file can do is bounded before anything else looks at it (issue 15 item 8):

- nesting deeper than :data:`MAX_DEPTH` levels (a ``RecursionError`` in the parser or any later walk);
- YAML aliases that expand to more than :data:`MAX_NODES` values (a 1 KB "billion laughs" file hung
  ``plan --check``): sizes are counted once per node, shared nodes by their expanded size;
- numbers that are not finite, or integers too large for a float (a 401-digit integer gave an
  ``OverflowError`` in ``float()``).
"""

from __future__ import annotations

import math
import os
import re
from pathlib import Path
from typing import Any, Dict, Optional, Tuple, Union

import yaml

__all__ = ["MAX_DEPTH", "MAX_NODES", "read_text", "load_yaml", "document_problem", "YamlLoader"]

#: Deepest nesting of lists and mappings accepted in a document.
MAX_DEPTH = 64
#: Most values a document may hold with every YAML alias expanded.
MAX_NODES = 1_000_000

_Path = Tuple[Any, ...]


def read_text(path: Union[str, "os.PathLike[str]"], label: Optional[str] = None) -> str:
    """The text of ``path`` as UTF-8 (a byte-order mark is dropped).

    Raises
    ------
    ValueError
        ``LABEL: not UTF-8 text (byte 0xE9 at offset 12); save the file as UTF-8``.
    OSError
        When the file cannot be read.
    """
    data = Path(path).read_bytes()
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as e:
        name = label if label is not None else os.fspath(path)
        raise ValueError(f"{name}: not UTF-8 text (byte 0x{data[e.start]:02X} at offset {e.start}); "
                         "save the file as UTF-8") from None


class YamlLoader(yaml.SafeLoader):
    """PyYAML's safe loader, reading ``1e-3`` as a number as YAML 1.2 does (YAML 1.1 wants ``1.0e-3``)."""


YamlLoader.add_implicit_resolver("tag:yaml.org,2002:float",
                                 re.compile(r"^[-+]?[0-9][0-9_]*(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"), list("-+0123456789"))


def load_yaml(text: str) -> Any:
    """``text`` parsed with :class:`YamlLoader`; nesting beyond the parser's recursion is a ``yaml.YAMLError``."""
    try:
        return yaml.load(text, Loader=YamlLoader)  # noqa: S506 - a SafeLoader subclass
    except RecursionError:
        raise yaml.YAMLError(f"nested more than {MAX_DEPTH} levels deep") from None


def document_problem(doc: Any) -> Optional[Tuple[_Path, str]]:
    """The first value a reader must not see, as (path of keys, reason), or None.

    Refuses nesting deeper than :data:`MAX_DEPTH`, more than :data:`MAX_NODES` values with aliases expanded,
    non-finite floats and integers beyond the float range. Each shared node is walked once.
    """
    sizes: Dict[int, int] = {}
    found: list = []

    def walk(v: Any, path: _Path) -> int:
        if isinstance(v, bool) or v is None or isinstance(v, str):
            return 1
        if isinstance(v, float):
            if not math.isfinite(v):
                found.append((path, f"{v}: must be a finite number"))
            return 1
        if isinstance(v, int):
            if abs(v) > 1e300:
                found.append((path, f"{str(v)[:20]}... ({len(str(abs(v)))} digits): out of range"))
            return 1
        if not isinstance(v, (dict, list)):
            return 1
        if sizes.get(id(v)) == 0:
            found.append((path, "refers to itself (a YAML alias inside its own anchor)"))
            return 1
        if id(v) in sizes:
            return sizes[id(v)]
        if len(path) >= MAX_DEPTH:
            found.append((path, f"nested more than {MAX_DEPTH} levels deep"))
            return 1
        sizes[id(v)] = 0  # being walked: met again below it, the node contains itself
        items = v.items() if isinstance(v, dict) else enumerate(v)
        n = 1
        for k, x in items:
            n += walk(x, path + (k,))
            if found or n > MAX_NODES:
                break
        sizes[id(v)] = n
        return n

    total = walk(doc, ())
    if found:
        return found[0]
    if total > MAX_NODES:
        return (), f"the document expands to more than {MAX_NODES} values (YAML aliases?)"
    return None
