"""The published JSON Schema of job files (``docs/job-schema.json``, a copy of ``job-schema.json`` beside
this module) and the translation of its validation errors into the loader's one-line messages.

The schema carries three annotation keys of its own, ignored by validators: ``x-message`` (the message of a
failing ``oneOf`` / ``anyOf`` / ``not`` whose alternatives say nothing useful alone), and ``x-not-allowed``
(the message for a key a ``false`` sub-schema forbids; ``{type}`` is replaced by the mapping's ``type``).
"""

from __future__ import annotations

import json
from functools import lru_cache
from pathlib import Path
from typing import Any, Dict, Iterable, List, Optional, Tuple

from .errors import field_path, show

__all__ = ["SCHEMA_PATH", "schema", "schema_error"]

#: The JSON Schema file shipped with the package.
SCHEMA_PATH = Path(__file__).with_name("job-schema.json")

_TYPE_WORDS = {"number": "a number", "integer": "a whole number", "string": "a string", "array": "a list",
               "object": "a mapping", "boolean": "true or false", "null": "null"}


@lru_cache(maxsize=1)
def schema() -> Dict[str, Any]:
    """The job-file JSON Schema (draft 2020-12) as a dict."""
    return json.loads(SCHEMA_PATH.read_text(encoding="utf-8"))


@lru_cache(maxsize=1)
def _validator() -> Any:
    try:
        import jsonschema
    except ImportError as e:  # pragma: no cover - a dependency of the package
        raise ImportError("reading job files needs jsonschema: pip install jsonschema") from e
    return jsonschema.Draft202012Validator(schema())


def _order(doc: Any, path: Iterable[Any]) -> Tuple[int, ...]:
    """Position of ``path`` in document order (keys in their written order, list items by index)."""
    out = []
    node = doc
    for k in path:
        if isinstance(node, dict):
            keys = list(node)
            out.append(keys.index(k) if k in keys else len(keys))
            node = node.get(k)
        elif isinstance(node, list) and isinstance(k, int):
            out.append(k)
            node = node[k] if k < len(node) else None
        else:
            out.append(0)
    return tuple(out)


def _schema_chain(path: Iterable[Any]) -> List[Any]:
    """The sub-schemas along an absolute schema path, following ``$ref``s."""
    root = schema()
    node: Any = root
    chain = [node]
    for k in path:
        while isinstance(node, dict) and "$ref" in node and k not in node:
            node = _resolve(node["$ref"])
        if k == "$ref" and isinstance(node, dict):
            node = _resolve(node["$ref"])
            chain.append(node)
            continue
        node = node[k] if isinstance(node, (dict, list)) else None
        chain.append(node)
    return chain


def _resolve(ref: str) -> Any:
    node: Any = schema()
    for part in ref.lstrip("#/").split("/"):
        node = node[part]
    return node


def _pick(errors: Iterable[Any], doc: Any) -> Optional[Any]:
    """The first error in document order; at one place an unknown key or a wrong type first."""
    errs = list(errors)
    if not errs:
        return None
    rank = {"additionalProperties": 0, "type": 1, "anyOf": 3, "oneOf": 3, "not": 3}
    return min(errs, key=lambda e: (_order(doc, e.absolute_path), rank.get(e.validator, 2)))


def _json_type(v: Any) -> str:
    if isinstance(v, bool):
        return "boolean"
    if isinstance(v, (int, float)):
        return "number"
    return {str: "string", list: "array", dict: "object", type(None): "null"}.get(type(v), "other")


def _wrong_kind(c: Any, depth: int) -> bool:
    """Whether the alternative error ``c`` says the value is of another kind than the alternative takes."""
    if len(c.absolute_path) != depth:
        return False
    if c.validator == "type":
        return True
    if c.validator in ("const", "enum"):
        allowed = [c.validator_value] if c.validator == "const" else c.validator_value
        return _json_type(c.instance) not in {_json_type(a) for a in allowed}
    return False


def _choice(e: Any, doc: Any) -> Optional[Any]:
    """For a failed ``anyOf``/``oneOf``: the first error of the alternatives that take the value's kind
    (a mapping for a mapping, a string for a string), or None when no alternative does."""
    depth = len(e.absolute_path)
    wrong = {c.relative_schema_path[0] for c in e.context if _wrong_kind(c, depth)}
    return _pick([c for c in e.context if c.relative_schema_path[0] not in wrong], doc)


def _at(doc: Any, path: Iterable[Any]) -> Any:
    for k in path:
        doc = doc[k]
    return doc


def _message(e: Any, doc: Any) -> str:
    path = list(e.absolute_path)
    where = field_path(path)
    v, kind, arg = e.instance, e.validator, e.validator_value
    sch = e.schema if isinstance(e.schema, dict) else {}
    if kind in ("anyOf", "oneOf"):
        # A oneOf of `required` alternatives (none given, or several): only its own message helps.
        alternatives = kind == "oneOf" and all(c.validator == "required" for c in e.context)
        inner = None if alternatives else _choice(e, doc)
        if inner is not None and not (inner.validator == "const" and len(inner.absolute_path) == len(path)):
            return _message(inner, doc)
        value = "" if isinstance(v, dict) else f"{show(v)}: "
        return f"{where}: {value}{sch.get('x-message', 'does not fit any allowed form')}"
    if kind == "not":
        return f"{where}: {sch.get('x-message', 'not allowed')}"
    if kind == "type":
        words = " or ".join(_TYPE_WORDS.get(t, t) for t in ([arg] if isinstance(arg, str) else arg))
        return f"{where}: {show(v)}: must be {words}"
    if kind in ("enum", "const"):
        allowed = arg if kind == "enum" else [arg]
        return f"{where}: {show(v)}: must be one of {', '.join(str(a) for a in allowed)}"
    if kind == "required":
        missing = [k for k in arg if k not in v]
        return f"{field_path(path + [missing[0]])}: missing (required)"
    if kind == "additionalProperties":
        known = sorted(sch.get("properties", {}))
        extra = [k for k in v if k not in sch.get("properties", {})]
        return f"{field_path(path + [str(extra[0])])}: unknown key; known: {', '.join(known)}"
    if e.schema is False:
        # jsonschema reports a key forbidden by `properties: {key: false}` at the mapping, not at the key.
        chain = _schema_chain(e.absolute_schema_path)
        text = next((s["x-not-allowed"] for s in reversed(chain) if isinstance(s, dict) and "x-not-allowed" in s),
                    "not allowed here")
        container = _at(doc, path)
        if isinstance(container, dict) and isinstance(chain[-1], dict):
            bad = [k for k in container if chain[-1].get(k) is False]
            where = field_path(path + bad[:1])
            text = text.replace("{type}", str(container.get("type")))
        return f"{where}: {text}"
    bounds = {"minimum": ">=", "exclusiveMinimum": ">", "maximum": "<=", "exclusiveMaximum": "<"}
    if kind in bounds:
        return f"{where}: {show(v)}: must be {bounds[kind]} {show(arg)}"
    if kind in ("minItems", "maxItems"):
        lo, hi = sch.get("minItems"), sch.get("maxItems")
        need = f"exactly {lo}" if lo == hi else (f"at least {lo}" if kind == "minItems" else f"at most {hi}")
        return f"{where}: {show(v)}: needs {need} item{'s' if (hi if lo == hi else arg) != 1 else ''}"
    if kind == "minLength":
        return f"{where}: must not be empty"
    if kind == "uniqueItems":
        seen = set()
        dup = next((x for x in v if (x in seen) or seen.add(x)), None)  # type: ignore[func-returns-value]
        return f"{where}: {show(dup)} is listed twice"
    return f"{where}: {show(v)}: {e.message}"


_TYPE_NAMES = {str: "text", list: "list", int: "number", float: "number", bool: "boolean", type(None): "empty document"}


def schema_error(doc: Any) -> Optional[str]:
    """``PATH: WHAT`` of the first violation of the schema in ``doc`` (document order), or None."""
    if not isinstance(doc, dict):
        # the type, not the text: a file that is not a job (/etc/passwd) must not be echoed
        return f"(job): a {_TYPE_NAMES.get(type(doc), type(doc).__name__)}: a job file must be a mapping"
    first = _pick(_validator().iter_errors(doc), doc)
    return None if first is None else _message(first, doc)
