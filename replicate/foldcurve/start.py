"""The folds of a one-parameter membrane curve as fold points: where a fold curve starts.

Here the fold-curve package meets the membrane family it is built under: the curve is traced by
:class:`replicate.membrane.Family`, whose own folds are refined by :mod:`.refine` (below this
module), so nothing under :mod:`.points` imports the membrane.
"""

from __future__ import annotations

from .. import continuation
from ..continuation.analysis import extrema, refine_fold
from ..foldsystem.extended import NULL_NORM
from ..foldsystem.points import FoldPoint, Pair, fold_from_points, solve_point
from ..membrane import Family
from ..model import Z
from ..solver import SolveError, solve_controlled

#: Points of the one-parameter start trace before it is searched for two folds; the whole
#: range is traced only if they are not there (the tube-side tail costs more than the folds).
START_POINTS = 24


def start_folds(pair: Pair, value2: float, p1_range: tuple[float, float]
                 ) -> tuple[list[FoldPoint], int, str]:
    """The folds of the curve in ``p1`` over ``p1_range`` at ``p2 = value2`` as extended-BVP
    fold points, ordered by tip height, the number of solves and the trace's stop reason.

    The curve is traced by :func:`replicate.continuation.trace` of the membrane family
    (:class:`replicate.membrane.Family`: tip-height control, from the dome end), first for
    START_POINTS points, over the whole range only if those do not show two folds. Each fold
    is solved directly from the three traced points around it (:func:`fold_from_points`);
    should that fail, it is refined as the one-parameter analysis does
    (:func:`replicate.continuation.analysis.refine_fold`) and its null vector taken from two
    controlled states 0.5 nm either side."""
    family = Family(pair.params_at2(value2), pair.p1, pair.settings)
    branch = continuation.trace(family, *p1_range, max_points=START_POINTS)
    n = branch.n_solves
    if len(extrema(branch.values)) < 2 and branch.stop_reason.startswith("stopped after"):
        branch = continuation.trace(family, *p1_range)
        n += branch.n_solves
    out = []
    for i in extrema(branch.values):
        n += 1
        try:
            out.append(fold_from_points(pair, branch.points[i - 1:i + 2]))
            continue
        except SolveError:
            pass
        fold, k = refine_fold(branch, i)
        s = fold.state
        up = solve_controlled(s, fold.height + 0.5, pair.p1, pair.settings)
        down = solve_controlled(s, fold.height - 0.5, pair.p1, pair.settings)
        yu, yd = up(s.a), down(s.a)
        v = NULL_NORM * (yu - yd) / (yu[Z, 0] - yd[Z, 0])
        out.append(solve_point(pair, s.dimensionless, (pair.u1,), s.a, s.y, v, s.params))
        n += k + 3
    return sorted(out, key=lambda p: p.length_nm), n, branch.stop_reason
