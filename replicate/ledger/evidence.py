"""Evidence paths: where a value was read, written so that anyone can find it again.

``data/<file>.json: a/b[field=value]/c`` for a JSON sidecar (keys separated by ``/``;
``name[field=value]`` keeps the elements of list ``name`` whose ``field`` equals ``value``,
``name[*]`` every element) and ``data/<file>.csv: col, col (rows: ...)`` for a table.
:func:`resolve` follows a key path, :func:`evidence_exists` checks an entry against the files.
"""

from __future__ import annotations

import io
import json
import math
import re
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import pandas as pd


class Missing(LookupError):
    """A value a reading needs is not in the outputs: that reading is ``not_testable``, with
    this as the reason."""


_SELECTOR = re.compile(r"^(?P<key>[^\[]*)(?:\[(?P<sel>[^\]]*)\])?$")


def resolve(record: Any, path: str) -> list[Any]:
    """The values at ``path`` in a JSON record (see the module docstring); Missing if nothing
    matches."""
    found = [record]
    for part in path.split("/"):
        m = _SELECTOR.match(part)
        if m is None:
            raise Missing(f"{path!r} is not a key path")
        key, sel = m["key"], m["sel"]
        nxt = []
        for item in found:
            if key:
                if not isinstance(item, dict) or key not in item:
                    continue
                item = item[key]
            if sel is None:
                nxt.append(item)
                continue
            if not isinstance(item, list):
                continue
            if sel == "*":
                nxt += item
                continue
            fld, _, want = sel.partition("=")
            nxt += [e for e in item if isinstance(e, dict) and fld in e and _same(e[fld], want)]
        found = nxt
        if not found:
            raise Missing(f"no {path!r}")
    return found


def _same(value: Any, text: str) -> bool:
    if str(value) == text:
        return True
    try:
        return math.isclose(float(value), float(text), rel_tol=1e-9)
    except (TypeError, ValueError):
        return False


def csv_evidence(path: str, columns: Sequence[str], rows: str = "") -> str:
    """``data/<file>.csv: col, col (rows: ...)``."""
    return f"{path}: {', '.join(columns)}" + (f" (rows: {rows})" if rows else "")


def evidence_exists(out: str | Path, entry: str) -> str:
    """'' if the evidence entry resolves under ``out`` (the file exists and so does the key
    path or every named column), else what is missing."""
    from ..output import MAX_RECORD_BYTES, MAX_TABLE_BYTES, OutputError, read_regular

    path, _, where = entry.partition(": ")
    file = Path(out) / path
    try:
        data = read_regular(file, MAX_RECORD_BYTES if path.endswith(".json") else
                            MAX_TABLE_BYTES)
    except FileNotFoundError:
        return f"{path} does not exist"
    except OutputError as exc:
        return str(exc)
    if path.endswith(".json"):
        try:
            resolve(json.loads(data), where)
        except Missing as exc:
            return f"{path}: {exc}"
        except ValueError:
            return f"{path} is not JSON"
        return ""
    cols, _, rows = where.partition(" (rows: ")
    try:
        header = set(pd.read_csv(io.BytesIO(data), nrows=0).columns)
    except (ValueError, pd.errors.ParserError):
        return f"{path} is not a table"
    named = [c.strip() for c in cols.split(",")]
    named += re.findall(r"(\w+) (?:==|!=|>=|<=|in) ", rows)
    missing = [c for c in named if c not in header]
    return f"{path}: no column {', '.join(missing)}" if missing else ""


__all__ = ["Missing", "resolve", "csv_evidence", "evidence_exists"]
