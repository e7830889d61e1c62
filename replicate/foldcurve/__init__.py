"""Phase boundaries by two-parameter fold continuation; the cusp as a point of the fold curve.

A fold of the one-parameter curves in ``p1`` solves the *extended BVP* (the membrane BVP,
its linearisation along a null vector v with v_z(0) = 1, ``p1`` unknown:
:mod:`replicate.foldsystem`, below the membrane family). With ``p2`` unknown too and a
pseudo-arclength condition in (tip height, log u1, log u2), the folds of a pair are one
regular curve through the cusp, started from a traced membrane curve's folds (:mod:`.start`)
and continued point by point (:mod:`replicate.foldsystem.points`, :mod:`.trace`); the cusp,
where ``p2`` is extremal along it, is refined by parabolic interpolation in the tip height
(:mod:`.cusp`). :func:`fold_curve` and :func:`find_cusp` are the entry points
(:mod:`.curve`); in the (lambda0, kappa) plane the folds are straight lines lambda0 / kappa =
const (:func:`fold_lines`). :mod:`.queries` answers what Fig 8 asks: the folds at given
values of ``p2``, solved exactly; :mod:`.check` holds the Jacobians against finite
differences. Every BVP here rides on the solver's plumbing (:mod:`replicate.bvp`: the mesh
map a = A t^4, the interpolant, the unknowns and their derivative) and its one checked solve
(:func:`replicate.solver.collocate`).

The derivation, the choice of the 14th condition, the predictor, the Jacobians and the
measured accuracy: docs/foldcurve.md.
"""

from ..foldsystem.extended import Arclength, ExtendedProblem, ExtendedResult, solve_extended
from ..foldsystem.points import FoldPoint, fold_at_value
from .check import extended_jacobian_check
from .curve import TABLE_COLUMNS, FoldCurve, find_cusp, fold_curve, fold_lines
from .cusp import CuspPoint
from .queries import beside_fold, fold_kind, folds_along, folds_at, folds_on
from .trace import TraceSettings

__all__ = [
    "TABLE_COLUMNS", "Arclength", "CuspPoint", "ExtendedProblem", "ExtendedResult", "FoldCurve",
    "FoldPoint", "TraceSettings", "beside_fold", "extended_jacobian_check", "find_cusp",
    "fold_at_value", "fold_curve", "fold_kind", "fold_lines", "folds_along", "folds_at",
    "folds_on", "solve_extended",
]
