"""The verdict rules: one per kind of check, each turning extracted values into a verdict.

Several items (curves, lines, panels, conditions) are aggregated by one rule, :func:`share`:
every item agrees -> ``reproduced``, at least half -> ``partly``, fewer -> ``contradicted``
(a trend that runs the other way on every curve agrees on none); nothing to judge ->
``not_testable``. :data:`THRESHOLDS` are the numbers the rules are given, each with why (the
sidecar lists them).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

REPRODUCED, PARTLY, CONTRADICTED, NOT_TESTABLE = (
    "reproduced", "partly", "contradicted", "not_testable")
VERDICTS: tuple[str, ...] = (REPRODUCED, PARTLY, CONTRADICTED, NOT_TESTABLE)

#: Steps of a trend smaller than this fraction of max |y| count as flat (solver noise).
TREND_NOISE = 1e-3
THRESHOLDS: dict[str, tuple[float, str]] = {
    "radius_theory": (0.10, "|R/R_theory - 1| <= 10 %: the paper's 'very close' has no number"),
    "radius_constant": (0.01, "within-curve std of R/R_theory - 1 <= 0.01: constant along a "
                              "tube curve (what cap and edge effects would give)"),
    "radius_fall": (0.5, "a tube's radius must fall by at least half the fall of "
                         "sqrt(kappa / 2 lambda_eff) over the same lambda0 span"),
    "radius_flat": (0.10, "a radius 'hardly depends' on a parameter: spread max/min - 1 <= 10 %"),
    "radius_changes": (0.01, "a radius 'changes' across a transition: by more than 1 %"),
    "collapse_curves": (0.10, "l at equal x differs by <= 10 % (max/min - 1) across curves"),
    "collapse_exact": (1e-3, "the transitions' lambda-tilde differ by <= 1e-3 (an exact "
                             "scaling; steepest points are good to ~1e-3)"),
    "collapse_transition": (0.05, "the transitions' x spread (max - min) / mean <= 5 %"),
    "first_variation": (1e-3, "relative first variation <= 1e-3 (10x the default solver "
                              "tolerance): an equilibrium of the energy"),
    "domain_size": (0.01, "tube length changes by <= 1 % per doubling of the domain"),
    "two_solutions_nm": (10.0, "forward and backward sweeps on different branches at one "
                               "tension: lengths >= 10 nm apart (branches differ by 40+ nm)"),
    "energy_jump": (10.0, "|dE| at the length jump >= 10x the median |dE| between neighbours"),
    "profile": (1e-3, "coat profile within 1e-3 of the stated value (relative to D0)"),
    "round_number": (0.25, "a round number the paper gives with 'about', 'as high as': "
                           "within 25 %"),
    "approximately": (0.10, "a number the paper gives as 'roughly': within 10 %"),
    "algebra": (1e-6, "a closed-form result against its numerical evaluation: within 1e-6"),
}


def threshold(key: str) -> float:
    """The value of :data:`THRESHOLDS` ``key``."""
    return THRESHOLDS[key][0]


@dataclass(frozen=True)
class Judgement:
    """A rule's verdict and its one-line account."""

    verdict: str
    why: str


def share(ok: int, n: int, what: str) -> Judgement:
    """``ok`` of ``n`` items agree: all -> reproduced, at least half -> partly, fewer ->
    contradicted; no item -> not_testable."""
    if n == 0:
        return Judgement(NOT_TESTABLE, f"no {what} to judge")
    verdict = REPRODUCED if ok == n else PARTLY if 2 * ok >= n else CONTRADICTED
    return Judgement(verdict, f"{ok} of {n} {what}")


def bracket(value: float, lo: float, hi: float) -> Judgement:
    """The value lies in [lo, hi] or not."""
    if lo <= value <= hi:
        return Judgement(REPRODUCED, f"{value:.4g} in [{lo:g}, {hi:g}]")
    off = value / hi if value > hi else lo / value
    return Judgement(CONTRADICTED, f"{value:.4g} outside [{lo:g}, {hi:g}] (x{off:.2f} off)")


def number(values: Sequence[float], target: float, tol: float, what: str,
           relative: bool = False) -> Judgement:
    """Each value equals ``target`` within ``tol`` (``relative``: within ``tol * |target|``);
    aggregated by :func:`share`."""
    allowed = tol * abs(target) if relative else tol
    ok = sum(abs(v - target) <= allowed for v in values)
    worst = max((abs(v - target) for v in values), default=math.nan)
    within = f"{tol:.0%} of" if relative else f"{tol:g} of"
    j = share(ok, len(values), f"{what} within {within} {target:g}")
    return Judgement(j.verdict, f"{j.why} (largest deviation {worst:.3g})")


@dataclass(frozen=True)
class Curve:
    """Y against X along one curve; ``min_change``: the relative change |y_end - y_start| /
    mean|y| the trend must reach (0: any change beyond noise)."""

    x: np.ndarray
    y: np.ndarray
    label: str = ""
    min_change: float = 0.0


def monotone(c: Curve, sign: int) -> str:
    """``agrees`` (monotone in ``sign``, changing by at least min_change), ``weak`` (monotone
    but less), ``opposite`` (monotone the other way) or ``mixed``."""
    order = np.argsort(c.x)
    y = np.asarray(c.y, float)[order]
    if y.size < 2:
        return "mixed"
    noise = TREND_NOISE * float(np.max(np.abs(y)))
    dy = np.diff(y)
    change = float(y[-1] - y[0])
    rel = abs(change) / max(float(np.mean(np.abs(y))), 1e-300)
    if np.all(sign * dy >= -noise) and sign * change > noise:
        return "agrees" if rel >= c.min_change else "weak"
    if np.all(-sign * dy >= -noise) and -sign * change > noise:
        return "opposite"
    return "mixed"


def trend(curves: Sequence[Curve], direction: str) -> Judgement:
    """Y is monotone in X in ``direction`` (``increasing`` / ``decreasing``) along each curve;
    aggregated by :func:`share`."""
    sign = 1 if direction == "increasing" else -1
    kinds = [monotone(c, sign) for c in curves]
    j = share(kinds.count("agrees"), len(kinds), f"curves {direction}")
    rest = {k: kinds.count(k) for k in ("weak", "opposite", "mixed") if kinds.count(k)}
    words = {"weak": "too weakly", "opposite": "the other way", "mixed": "not monotone"}
    tail = "; ".join(f"{n} {words[k]}" for k, n in rest.items())
    return Judgement(j.verdict, j.why + (f" ({tail})" if tail else ""))


def fold(has_fold: Sequence[bool], what: str) -> Judgement:
    """Each curve has a fold pair (a discontinuity of a natural sweep)."""
    return share(sum(map(bool, has_fold)), len(has_fold), f"{what} fold")


def continuous(has_fold: Sequence[bool], what: str) -> Judgement:
    """No curve folds (a smooth change, possibly steep)."""
    return share(sum(not f for f in has_fold), len(has_fold), f"{what} without a fold")


def collapse(spreads: Sequence[float], threshold: float, what: str) -> Judgement:
    """The spread across curves is at most ``threshold`` at each compared point."""
    ok = sum(s <= threshold for s in spreads)
    worst = max(spreads, default=math.nan)
    j = share(ok, len(spreads), f"{what} with spread <= {threshold:g}")
    return Judgement(j.verdict, f"{j.why} (largest {worst:.3g})")


def checks(named: Sequence[tuple[str, bool]]) -> Judgement:
    """The explicit conditions of a qualitative claim, each met or not."""
    failed = [name for name, ok in named if not ok]
    j = share(len(named) - len(failed), len(named), "conditions met")
    return Judgement(j.verdict, j.why + (f"; not: {', '.join(failed)}" if failed else ""))


def sides(statements: Sequence[tuple[str, bool]]) -> Judgement:
    """The statements of an inconsistency, each holding on the data or not (as :func:`checks`:
    both hold -> the contradiction is only apparent; one -> partly, the data take its side)."""
    j = checks(statements)
    held = [name for name, ok in statements if ok]
    side = ("the data take the side of: " + ", ".join(held)) if held and len(held) < len(
        statements) else "both hold" if held else "neither holds"
    return Judgement(j.verdict, f"{j.why}; {side}")


__all__ = ["REPRODUCED", "PARTLY", "CONTRADICTED", "NOT_TESTABLE", "VERDICTS", "TREND_NOISE",
           "THRESHOLDS", "threshold", "Judgement", "share", "bracket", "number", "Curve",
           "monotone", "trend", "fold", "continuous", "collapse", "checks", "sides"]
