"""Markdown tables, once: the ledger's documents and the AUTO cross-check's table use them."""

from __future__ import annotations

from collections.abc import Iterable, Sequence


def cell(text: object) -> str:
    """Text for a Markdown table cell (no pipes, no line breaks)."""
    return str(text).replace("|", "/").replace("\n", " ")


def table(header: Sequence[str], rows: Iterable[Sequence[object]]) -> list[str]:
    """A Markdown table, one line per row."""
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(cell(c) for c in row) + " |" for row in rows]
    return out


__all__ = ["cell", "table"]
