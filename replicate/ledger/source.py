"""The paper's LaTeX source, where it is at hand (it is not part of the repository).

``paper.tex`` lives in ``shared/paper/`` beside the project (``../shared/paper/paper.tex`` from
the repository, or further up for a worktree); ``REPLICATE_PAPER_TEX`` names another place.
Nothing the package computes needs it: the tests that check citations skip without it.
"""

from __future__ import annotations

import os
from pathlib import Path

from .claim import line_ranges

ENV = "REPLICATE_PAPER_TEX"


def paper_path(start: Path | None = None) -> Path | None:
    """The paper's source: ``$REPLICATE_PAPER_TEX``, else ``shared/paper/paper.tex`` in the
    first folder above ``start`` (default: this package) that has one; None if none does."""
    if os.environ.get(ENV):
        p = Path(os.environ[ENV])
        return p if p.is_file() else None
    here = (start or Path(__file__)).resolve()
    for folder in here.parents:
        p = folder / "shared" / "paper" / "paper.tex"
        if p.is_file():
            return p
    return None


def paper_lines(path: Path) -> list[str]:
    """The source's lines, numbered from 1 (index 0 is empty)."""
    return ["", *path.read_text(encoding="utf-8").splitlines()]


def cited(lines: list[str], ranges: str) -> list[str]:
    """The text of each range of a ``paper_lines`` string, one string per range."""
    return ["\n".join(lines[a:b + 1]) for a, b in line_ranges(ranges)]


__all__ = ["ENV", "paper_path", "paper_lines", "cited"]
