"""The readings: per claim, a function that extracts the values for one model from the outputs
and calls one rule of :mod:`replicate.ledger.rules`. No judgement lives in a reading.

A reading is registered for the claims it reads with :func:`reading`; registering a claim twice
is an error. The package's ``__init__`` checks, at import, that every judged claim of the
catalogue has exactly one reading and every reading a judged claim
(:func:`replicate.ledger.check_registry`).

Modules per figure group: :mod:`.shapes` (Figs 2-4), :mod:`.scaling` (Fig 5, the radius
theory), :mod:`.transitions` (Figs 6, 7, S1), :mod:`.phase` (Fig 8), :mod:`.overall` (title,
abstract, introduction, significance, methods), :mod:`.inconsistencies`.
"""

from __future__ import annotations

from collections.abc import Callable

from ..rules import Judgement
from ..sources import Reader

ReadingFn = Callable[[Reader], tuple[str, Judgement]]
READINGS: dict[str, ReadingFn] = {}


def reading(*claim_ids: str) -> Callable[[ReadingFn], ReadingFn]:
    """Register the reading function of one or more claims (each claim once)."""

    def register(fn: ReadingFn) -> ReadingFn:
        for cid in claim_ids:
            if cid in READINGS:
                raise ValueError(f"claim {cid!r} has two readings: {READINGS[cid].__name__} "
                                 f"and {fn.__name__}")
            READINGS[cid] = fn
        return fn

    return register


def register(claim_id: str, fn: ReadingFn) -> None:
    """Register ``fn`` (made by a factory) as the reading of ``claim_id``."""
    reading(claim_id)(fn)


from . import (  # noqa: E402  (the modules register their readings on import)
    inconsistencies,
    overall,
    phase,
    scaling,
    shapes,
    transitions,
)

__all__ = ["ReadingFn", "READINGS", "reading", "register", "inconsistencies", "overall",
           "phase", "scaling", "shapes", "transitions"]
