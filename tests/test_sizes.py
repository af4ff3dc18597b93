"""Size rule of the house style (issue 15): no source file over 500 lines outside tests, no function over 120.

A file may be longer only with a reason stated at its top: one comment line among its first 15 lines of the
form ``//! size: <reason>`` (Rust) or ``# size: <reason>`` (Python), the reason at least 20 characters. Files
and functions owned by another part of the tree that are still over size are listed in ``ALLOWED`` below, each
with a TODO reason; an entry that no longer matches anything over size fails too, so the list only shrinks.

Counted: every ``.rs`` and ``.py`` file of the repository except test code (files under a ``tests/`` folder,
``tests.rs``, ``*_tests.rs``, ``tests_*.rs``, ``test_*.py``, ``conftest.py``), build output (``target/``) and
virtualenvs. A Rust function runs from its ``fn`` line to its closing brace (found by a scanner that skips
comments, strings and character literals), a Python function from its ``def`` line to its last line (``ast``);
Rust functions marked ``#[test]`` and those inside ``#[cfg(test)]`` modules are test code and not counted.

Run alone: ``python3 -m pytest -q tests/test_sizes.py`` (no build needed).
"""

from __future__ import annotations

import ast
import re
from pathlib import Path
from typing import Dict, Iterator, List, Optional, Tuple

REPO = Path(__file__).resolve().parents[1]
MAX_FILE_LINES = 500
MAX_FUNCTION_LINES = 120
REASON = re.compile(r"^\s*(?://!?|#)\s*size:\s*(?P<reason>\S.*)$", re.IGNORECASE)
MIN_REASON = 20
SKIP_DIRS = {"target", ".git", ".venv", "venv", "node_modules", "__pycache__", "build", "dist", ".hypothesis"}

#: Over-size files and functions in parts of the tree this checker's author did not own, keyed by path (file)
#: or "path::function" (function). Each is a TODO for the part's owner: split it, then delete the entry.
ALLOWED: Dict[str, str] = {}


def is_test_file(rel: Path) -> bool:
    """True for test code: a file under a tests/ folder or named like a test module."""
    name = rel.name
    if "tests" in rel.parts[:-1]:
        return True
    if name in ("tests.rs", "conftest.py"):
        return True
    if name.endswith(".rs") and (name.endswith("_tests.rs") or name.startswith("tests_")):
        return True
    return name.endswith(".py") and name.startswith("test_")


def source_files(root: Path = REPO) -> Iterator[Path]:
    """Every counted .rs/.py file under root, as paths relative to root, in sorted order."""
    stack = [root]
    found: List[Path] = []
    while stack:
        d = stack.pop()
        for p in d.iterdir():
            if p.is_dir():
                if p.name not in SKIP_DIRS and not p.name.startswith(".venv"):
                    stack.append(p)
            elif p.suffix in (".rs", ".py"):
                rel = p.relative_to(root)
                if not is_test_file(rel):
                    found.append(rel)
    yield from sorted(found)


def stated_reason(lines: List[str]) -> Optional[str]:
    """The size reason stated among the first 15 lines, or None."""
    for line in lines[:15]:
        m = REASON.match(line)
        if m:
            return m.group("reason").strip()
    return None


def _rust_code_mask(text: str) -> str:
    """text with comments, string and character literals blanked (newlines kept), so braces can be counted."""
    out = list(text)
    i, n = 0, len(text)

    def blank(a: int, b: int) -> None:
        for k in range(a, min(b, n)):
            if out[k] != "\n":
                out[k] = " "

    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            blank(i, j)
            i = j
        elif text.startswith("/*", i):
            depth, j = 1, i + 2
            while j < n and depth:
                if text.startswith("/*", j):
                    depth, j = depth + 1, j + 2
                elif text.startswith("*/", j):
                    depth, j = depth - 1, j + 2
                else:
                    j += 1
            blank(i, j)
            i = j
        elif c == "r" and re.match(r'r#*"', text[i:i + 10]) and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            m = re.match(r'r(#*)"', text[i:])
            assert m is not None
            end = text.find('"' + m.group(1), i + len(m.group(0)))
            j = n if end < 0 else end + 1 + len(m.group(1))
            blank(i, j)
            i = j
        elif c == '"':
            j = i + 1
            while j < n and text[j] != '"':
                j += 2 if text[j] == "\\" else 1
            blank(i, j + 1)
            i = j + 1
        elif c == "'":
            # A character literal ('x', '\n', '\u{..}', '{') or a lifetime ('a): only literals are blanked.
            m = re.match(r"'(\\(u\{[0-9a-fA-F]+\}|x[0-9a-fA-F]{2}|.)|[^\\'\n])'", text[i:])
            if m:
                blank(i, i + len(m.group(0)))
                i += len(m.group(0))
            else:
                i += 1
        else:
            i += 1
    return "".join(out)


RUST_FN = re.compile(r"^\s*(?:pub(?:\([^)]*\))?\s+)?(?:default\s+)?(?:const\s+)?(?:async\s+)?(?:unsafe\s+)?"
                     r"(?:extern\s+\"[^\"]*\"\s+)?fn\s+(?P<name>\w+)")


def rust_functions(text: str) -> List[Tuple[str, int, int]]:
    """(name, first line, line count) of every non-test function with a body in Rust source text."""
    code = _rust_code_mask(text)
    lines = code.split("\n")
    starts = [0]
    for line in lines:
        starts.append(starts[-1] + len(line) + 1)
    # Line ranges of #[cfg(test)] items (their brace block) are test code.
    test_ranges: List[Tuple[int, int]] = []
    for idx, line in enumerate(lines):
        if re.match(r"^\s*#\[cfg\(test\)\]", line):
            end = _block_end(code, starts[idx], lines)
            if end is not None:
                test_ranges.append((idx, end))
    found = []
    for idx, line in enumerate(lines):
        m = RUST_FN.match(line)
        if not m or any(a <= idx <= b for a, b in test_ranges):
            continue
        if any(re.match(r"^\s*#\[(?:\w+::)*test\b", lines[k]) for k in range(max(0, idx - 3), idx)):
            continue
        end = _block_end(code, starts[idx], lines)
        if end is not None:
            found.append((m.group("name"), idx + 1, end - idx + 1))
    return found


def _block_end(code: str, pos: int, lines: List[str]) -> Optional[int]:
    """0-based line of the brace closing the first block opened at or after pos, or None if a ';' comes first
    (a declaration without body). Brackets and parentheses are skipped so a ';' inside `[T; N]` does not count."""
    depth_round = 0
    i = pos
    n = len(code)
    while i < n:
        c = code[i]
        if c in "([":
            depth_round += 1
        elif c in ")]":
            depth_round -= 1
        elif c == ";" and depth_round == 0:
            return None
        elif c == "{" and depth_round == 0:
            break
        i += 1
    else:
        return None
    depth = 0
    while i < n:
        c = code[i]
        if c == "{":
            depth += 1
        elif c == "}":
            depth -= 1
            if depth == 0:
                return code.count("\n", 0, i)
        i += 1
    return None


def python_functions(text: str) -> List[Tuple[str, int, int]]:
    """(qualified name, first line, line count) of every function and method in Python source text."""
    tree = ast.parse(text)
    found = []

    def walk(node: ast.AST, prefix: str) -> None:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef)):
                first = min([child.lineno] + [d.lineno for d in child.decorator_list])
                end = child.end_lineno or child.lineno
                found.append((prefix + child.name, first, end - first + 1))
                walk(child, prefix + child.name + ".")
            elif isinstance(child, ast.ClassDef):
                walk(child, prefix + child.name + ".")
            else:
                walk(child, prefix)

    walk(tree, "")
    return found


def violations(root: Path = REPO) -> Tuple[List[str], List[str]]:
    """(problems, allow-list keys matched): every file and function over size without a reason or entry."""
    problems: List[str] = []
    matched: List[str] = []
    for rel in source_files(root):
        text = (root / rel).read_text(encoding="utf-8", errors="replace")
        lines = text.split("\n")
        count = len(lines) - (1 if text.endswith("\n") else 0)
        key = rel.as_posix()
        if count > MAX_FILE_LINES:
            reason = stated_reason(lines)
            if key in ALLOWED:
                matched.append(key)
            elif reason is None:
                problems.append(f"{key}: {count} lines (> {MAX_FILE_LINES}) and no 'size: <reason>' line at its top")
            elif len(reason) < MIN_REASON:
                problems.append(f"{key}: {count} lines; the size reason '{reason}' is shorter than {MIN_REASON} characters")
        funcs = rust_functions(text) if rel.suffix == ".rs" else python_functions(text)
        for name, first, length in funcs:
            if length > MAX_FUNCTION_LINES:
                fkey = f"{key}::{name}"
                if fkey in ALLOWED:
                    matched.append(fkey)
                else:
                    problems.append(f"{key}:{first}: function {name} has {length} lines (> {MAX_FUNCTION_LINES})")
    return problems, matched


def test_no_file_or_function_over_size() -> None:
    problems, _ = violations()
    assert not problems, "over size:\n" + "\n".join(problems)


def test_allow_list_has_no_stale_entry() -> None:
    _, matched = violations()
    stale = sorted(set(ALLOWED) - set(matched))
    assert not stale, "allow-list entries no longer over size (delete them from tests/test_sizes.py): " + ", ".join(stale)
    for key, reason in ALLOWED.items():
        assert reason.startswith("TODO") and len(reason) >= MIN_REASON, f"{key}: allow-list reason must be a TODO"


# The checker's own scanners, on inputs whose answers are known, so a scanner bug cannot pass everything.

def test_rust_scanner_counts_function_lines_and_skips_literals_and_tests() -> None:
    src = "\n".join([
        "/// doc with { brace",
        "pub(crate) fn a(x: [u8; 3]) -> usize {",   # line 2
        "    let s = \"}}}\"; let c = '}'; let r = r#\"{\"#;",
        "    // } in a comment",
        "    /* { nested /* } */ */",
        "    fn inner<'a>(y: &'a str) -> &'a str { y }",
        "    x.len()",
        "}",                                         # line 8
        "trait T { fn decl(&self); }",
        "#[test]",
        "fn t() {",
        "}",
        "#[cfg(test)]",
        "mod tests {",
        "    fn helper() {",
        "    }",
        "}",
    ])
    got = {name: (first, n) for name, first, n in rust_functions(src)}
    assert got["a"] == (2, 7)
    assert got["inner"] == (6, 1)
    assert "decl" not in got and "t" not in got and "helper" not in got


def test_python_scanner_counts_decorators_and_methods() -> None:
    src = "class C:\n    @staticmethod\n    def m():\n        return 1\n\n\ndef f():\n    def g():\n        pass\n    return g\n"
    got = {name: (first, n) for name, first, n in python_functions(src)}
    assert got == {"C.m": (2, 3), "f": (7, 4), "f.g": (8, 2)}


def test_checker_flags_a_long_file_and_function(tmp_path: Path) -> None:
    body = "\n".join(["    x += 1"] * 130)
    (tmp_path / "long.py").write_text("def f(x):\n" + body + "\n    return x\n" + "\n" * 400)
    (tmp_path / "ok.py").write_text("# size: a generated table that must stay one file\n" + "\n" * 600)
    (tmp_path / "tests").mkdir()
    (tmp_path / "tests" / "big.py").write_text("\n" * 900)
    problems, _ = violations(tmp_path)
    assert problems == ["long.py: 532 lines (> 500) and no 'size: <reason>' line at its top",
                        "long.py:1: function f has 132 lines (> 120)"]
