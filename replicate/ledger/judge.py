"""Judging: each claim of the catalogue, for each model, by its one reading.

:func:`judge` runs a claim's reading for one model (an untestable claim has none: its verdict
is ``not_testable`` with the catalogue's reason; a value a reading cannot read makes it
``not_testable`` with what was missing); :func:`judge_all` makes the ledger table
(:data:`COLUMNS`, ``data/claims.csv``).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import pandas as pd

from ..model import ModelVariant
from .claim import Claim
from .evidence import Missing
from .readings import READINGS, ReadingFn
from .rules import NOT_TESTABLE, VERDICTS
from .sources import Reader, Sources

MODELS: tuple[ModelVariant, ...] = ("published", "variational")

#: The ledger's columns (data/claims.csv), in order.
COLUMNS = ("claim_id", "figure", "kind", "paper_lines", "claim", "paper_value", "project_choice",
           "quantity", "published_value", "variational_value", "verdict_published",
           "verdict_variational", "evidence", "note")

#: The claims whose verdicts most change the paper's conclusions, in order (README, sidecar).
HEADLINE = ("sig-energy-minimising-shapes", "title-snapthrough-governs",
            "abs-abrupt-dome-to-tube", "fig6-lambda0-bracket", "radius-falls-with-tension",
            "methods-domain-size")


class RegistryError(RuntimeError):
    """The catalogue and the readings do not match: a judged claim without a reading, a
    reading without a judged claim."""


def check_registry(claims: Sequence[Claim], readings: Mapping[str, ReadingFn]) -> None:
    """Every judged claim has exactly one reading (registration refuses a second) and every
    reading belongs to a judged claim; RegistryError naming the ones that do not."""
    judged = {c.claim_id for c in claims if c.judged}
    untestable = {c.claim_id for c in claims if not c.judged}
    problems = []
    if missing := sorted(judged - set(readings)):
        problems.append(f"judged claims without a reading: {', '.join(missing)}")
    if extra := sorted(set(readings) - judged - untestable):
        problems.append(f"readings of no claim: {', '.join(extra)}")
    if both := sorted(set(readings) & untestable):
        problems.append(f"readings of untestable claims: {', '.join(both)}")
    if problems:
        raise RegistryError("; ".join(problems))


@dataclass(frozen=True)
class Reading:
    """One model's reading of a claim: the value (short text, units), the verdict and its
    account, and the evidence it was read from."""

    value: str
    verdict: str
    why: str
    evidence: tuple[str, ...] = ()


def judge(claim: Claim, src: Sources, model: ModelVariant) -> Reading:
    """The reading of ``claim`` for ``model``."""
    if not claim.judged:
        return Reading("-", NOT_TESTABLE, claim.untestable)
    r = Reader(src, model)
    try:
        value, j = READINGS[claim.claim_id](r)
    except Missing as exc:
        return Reading("-", NOT_TESTABLE, str(exc), tuple(r.evidence))
    return Reading(value, j.verdict, j.why, tuple(r.evidence))


def judge_all(src: Sources, claims: Sequence[Claim]) -> pd.DataFrame:
    """One row per claim (:data:`COLUMNS`)."""
    rows = []
    for c in claims:
        got = {m: judge(c, src, m) for m in MODELS}
        evidence = list(dict.fromkeys(e for m in MODELS for e in got[m].evidence))
        why = (f"published: {got['published'].why} | variational: {got['variational'].why}"
               if c.judged else c.untestable)
        rows.append({
            "claim_id": c.claim_id, "figure": c.figure, "kind": c.kind,
            "paper_lines": c.paper_lines, "claim": c.claim,
            "paper_value": c.paper_value_text(), "project_choice": c.chosen or "-",
            "quantity": c.quantity or "-",
            "published_value": got["published"].value,
            "variational_value": got["variational"].value,
            "verdict_published": got["published"].verdict,
            "verdict_variational": got["variational"].verdict,
            "evidence": " ; ".join(evidence) or "-",
            "note": " ".join(t for t in (why, c.note) if t),
        })
    return pd.DataFrame(rows, columns=list(COLUMNS))


def counts(table: pd.DataFrame) -> dict[str, dict[str, int]]:
    """Per model, the number of claims with each verdict."""
    return {m: {v: int((table[f"verdict_{m}"] == v).sum()) for v in VERDICTS} for m in MODELS}


__all__ = ["MODELS", "COLUMNS", "HEADLINE", "RegistryError", "check_registry", "Reading",
           "judge", "judge_all", "counts"]
