"""The branch vocabulary of every output and the one labeller of states.

A state of a traced curve is on the ``dome`` side (below the first fold), on an ``unstable``
middle branch, on an ``intermediate`` stable branch between two unstable ones (curves with four
folds) or on the ``tube`` side (above the last fold), by the number of folds below its tip
height; on a curve without folds by its shape (a tube is at least :data:`TUBE_ASPECT` radii
long). Fold rows are ``fold``; a point that is not a state (a curve's steepest point) or did
not converge has no branch ('').
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from .continuation import CurveAnalysis, Fold, segment_at

if TYPE_CHECKING:
    from .solver import Solution

#: A state counts as a tube when its length is at least this many radii (l >= 2 diameters).
TUBE_ASPECT = 4.0

#: The branch labels of every output: states on the dome side, the unstable middle branch, a
#: stable branch between two unstable ones (curves with four folds), the tube side; fold rows.
BRANCHES = ("dome", "unstable", "intermediate", "tube", "fold")


def is_tube(length_nm: float, radius_nm: float | None) -> bool:
    """Whether a shape of tip height ``length_nm`` and radius ``radius_nm`` (nm; ``None`` or
    NaN: a shape without a radius) is a tube: at least ``TUBE_ASPECT`` radii long."""
    return radius_nm is not None and length_nm >= TUBE_ASPECT * radius_nm


def branch(length_nm: float, radius_nm: float | None, folds: Sequence[Fold] = ()) -> str:
    """The branch of a state of tip height ``length_nm`` (nm) on a curve with ``folds``: by the
    number of folds below it (first segment dome, last tube, odd ones unstable, even inner ones
    intermediate); without folds by its shape (:func:`is_tube`)."""
    if not folds:
        return "tube" if is_tube(length_nm, radius_nm) else "dome"
    segment = segment_at(tuple(folds), length_nm)
    if segment == 0:
        return "dome"
    if segment == len(folds):
        return "tube"
    return "unstable" if segment % 2 else "intermediate"


def branch_of(an: CurveAnalysis, state: Solution) -> str:
    """The branch of ``state`` on the traced curve ``an`` (:func:`branch`)."""
    return branch(state.length_nm, state.radius_nm, an.folds)


def unstable_length(curve: CurveAnalysis, length_nm: float) -> bool:
    """Whether a state of this length lies on an unstable part of the curve (fold rule)."""
    return segment_at(curve.folds, length_nm) % 2 == 1


def behaviour(an: CurveAnalysis) -> str:
    """What the curve does over its range: ``snapthrough`` (a fold in range), ``continuous``
    (no fold, domes and tubes in range and an interior steepest point), ``tubes throughout`` /
    ``domes throughout`` (every traced point in range is / is not a tube, :func:`is_tube`; a
    steepest point there is only a bend of the curve), or ``gradual`` (dome to tube with the
    steepest change at an end of the range)."""
    t = an.transition
    if t is not None and t.kind == "fold":
        return "snapthrough"
    if an.folds:
        return "folds outside the range"
    br = an.branch
    pts = [p.state for p in br.points if br.lo <= p.value <= br.hi] \
        or [p.state for p in br.points]
    tube = [is_tube(s.length_nm, s.radius_nm) for s in pts]
    if all(tube):
        return "tubes throughout"
    if not any(tube):
        return "domes throughout"
    return "continuous" if t is not None else "gradual"
