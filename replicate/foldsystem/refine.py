"""Folds to 1e-8: a fold located at the solver's tolerance, solved again at a tight one.

A fold of the curve in p1 is first solved exactly, at the run's tolerance, on the extended
BVP (:func:`~replicate.foldsystem.points.fold_from_points`, from three traced points around
it): that fixes its tip height to ~1e-5 nm. The parameter is stationary in the tip height
there, so one tip-height-controlled solve at that height, at the fold tolerance
:data:`FOLD_TOL` on the state's mesh refined :data:`FOLD_REFINE` times, gives p1 at the fold
with an error of the tight solve's own size plus a term quadratic in the height's error: the
value of the tight fold (docs/foldcurve.md, "Accuracy of the folds"). The same solve makes a
point of a fold curve (p2 fixed at the point's) as accurate.

Measured on the lambda0 folds of kappa 168 / D0 0.017 (published) and kappa 42 / D0 0.015
(variational): within 5e-9 (relative) of the extended solve at tol 1e-8, from traces at tol
1e-4 and 1e-3 alike; 0.06 s a fold against 0.6 s for an extended solve at tol 1e-7.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

from ..bvp import refined_mesh
from ..continuation import Point
from ..model import Params
from ..parameters import NAMES, parameter
from ..solver import Guess, Solution, SolverSettings, solve_controlled
from .points import FoldPoint, Pair, fold_from_points, solve_point

#: Collocation tolerance of the tight solve at a fold (the run's own, if tighter).
FOLD_TOL = 1e-6
#: The tight solve starts on the fold state's mesh with this many intervals per interval
#: (solve_bvp then refines only where the state needs it: one or two meshes instead of four).
FOLD_REFINE = 2


def fold_settings(settings: SolverSettings) -> SolverSettings:
    """``settings`` at the fold tolerance: tol and bc_tol at most :data:`FOLD_TOL`, no
    verification re-solve (the tight solve is itself the check of the loose one)."""
    tol = min(settings.tol, FOLD_TOL)
    return replace(settings, tol=tol, bc_tol=min(settings.boundary_tol, tol), verify=False)


def tightened(state: Solution, param: str, settings: SolverSettings) -> Solution:
    """The fold of the curve in ``param`` next to ``state`` (a fold at the run's tolerance,
    or a point of a fold curve), solved again at its tip height with ``param`` unknown, at
    :func:`fold_settings` on its mesh refined :data:`FOLD_REFINE` times. Raises SolveError."""
    a = refined_mesh(state.a, FOLD_REFINE)
    guess = Guess(state.params, a, state(a))
    return solve_controlled(guess, state.length_nm, param, fold_settings(settings))


def single_pair(base: Params, param: str, settings: SolverSettings) -> Pair:
    """A :class:`~replicate.foldsystem.points.Pair` for the folds of the one curve in ``param``
    at ``base`` (its second parameter, which never varies, is the first registered one
    carried by another BVP unknown)."""
    unknown = parameter(param).unknown
    other = next(p for p in NAMES if parameter(p).unknown != unknown)
    return Pair(base, param, other, settings)


def fold_of_trace(base: Params, param: str, settings: SolverSettings,
                  points: Sequence[Point]) -> Solution:
    """The fold next to the middle one of three consecutive points of a traced curve in
    ``param`` (an extremum of ``param``), solved on the extended BVP at ``settings`` and
    :func:`tightened`. Raises SolveError."""
    loose = fold_from_points(single_pair(base, param, settings), points)
    return tightened(loose.solution, param, settings)


def tightened_point(pair: Pair, point: FoldPoint) -> FoldPoint:
    """A point of a fold curve with its state and p1 solved tight (:func:`tightened`, p2 held
    at the point's value; the point itself if it is already); its curve coordinates,
    extended solve and null vector (read on the new mesh) stay those it was continued with."""
    if point.solution.settings == fold_settings(pair.settings):
        return point
    sol = tightened(point.solution, pair.p1, pair.settings)
    return replace(point, value1=pair.q1.value(sol.params), solution=sol,
                   null=point.on_mesh(sol.a)[1])


def tightened_at_height(pair: Pair, point: FoldPoint, height_nm: float) -> FoldPoint:
    """The point of the fold curve at tip height ``height_nm`` (p1 and p2 unknown, the
    extended BVP with 14 conditions) solved tight (:func:`fold_settings`), from ``point`` on
    its mesh refined :data:`FOLD_REFINE` times (a point of the curve within a few tenths of
    a nm). Raises SolveError."""
    a = refined_mesh(point.solution.a, FOLD_REFINE)
    y, v = point.on_mesh(a)
    tight = replace(pair, settings=fold_settings(pair.settings), thin_above=0)
    return solve_point(tight, point.solution.dimensionless, (pair.u1, pair.u2), a, y, v,
                       point.solution.params, height=height_nm / pair.base.r0)
