"""Readings of the paper's self-contradictions: each statement is judged by the reading of the
claim that states it, and the rule says how many hold and which side the data take
(:func:`replicate.ledger.rules.sides`).
"""

from __future__ import annotations

from ..rules import PARTLY, REPRODUCED, Curve, Judgement, sides, trend
from ..sources import Reader
from . import READINGS, reading
from .scaling import radius_tension_curves


def holds(r: Reader, claim_id: str) -> tuple[bool, str]:
    """Whether the claim's own reading finds it on this model's data (reproduced, or partly:
    on most of its items), and the reading's account."""
    _, j = READINGS[claim_id](r)
    return j.verdict in (REPRODUCED, PARTLY), j.why


@reading("inconsistency-energy-vs-tension")
def _energy_vs_tension(r: Reader) -> tuple[str, Judgement]:
    a, why_a = holds(r, "fig8a-energy-vs-tension")
    b, why_b = holds(r, "fig6c-energy-drop")
    return (f"E falls as lambda0 rises (413): {why_a}; E falls across the Fig 6 (c) "
            f"transitions (380): {why_b}",
            sides([("413", a), ("380, 385, 403, 405, 434", b)]))


@reading("inconsistency-fig6-vs-fig8b")
def _fig6_vs_fig8b(r: Reader) -> tuple[str, Judgement]:
    a, why_a = holds(r, "fig6b-discontinuity-every-kappa")
    b, why_b = holds(r, "fig8b-smooth-linear")
    return (f"Fig 6 (b): {why_a}; Fig 8 (b): {why_b}",
            sides([("323, 379 (discontinuous)", a), ("414 (smooth)", b)]))


@reading("inconsistency-radius-trends")
def _radius_trends(r: Reader) -> tuple[str, Judgement]:
    up, why_up = holds(r, "fig8c-radius-vs-tension")
    down, why_down = holds(r, "fig8c-radius-vs-kappa")
    curves, _ = radius_tension_curves(r)
    formula = trend([Curve(c.x, c.y, c.label) for c in curves], "decreasing")
    return (f"Fig 8 (c): R vs lambda0 {why_up}, R vs kappa {why_down}; tubes: R vs lambda0 "
            f"{formula.why}",
            sides([("415 on Fig 8 (c)", up and down),
                   ("347-351 on the tubes (R falls with lambda0)",
                    formula.verdict in (REPRODUCED, PARTLY))]))


__all__ = ["holds"]
