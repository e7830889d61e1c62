"""Fold points: the pair of parameters of a fold curve, one point of the curve solved from a
guess, guesses combined from earlier points on edge-aligned nodes, and the fold at a given
value of either parameter (the folds of a traced curve to start from:
:mod:`replicate.foldcurve.start`).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace

import numpy as np

from ..bvp import moved_nodes
from ..continuation import Point
from ..model import N_STATE, Dimensionless, ParameterError, Params, R, Z
from ..parameters import Parameter, parameter
from ..solver import Solution, SolveError, SolverSettings
from .extended import (
    NULL_NORM,
    Arclength,
    ExtendedProblem,
    ExtendedResult,
    curve_coordinates,
    solve_extended,
)


@dataclass(frozen=True)
class FoldPoint:
    """One point of a fold curve.

    Attributes:
        value1, value2: the first and second parameter (physical units).
        solution: the membrane state there (the first six components of the extended solve,
            a :class:`replicate.solver.Solution` with the physical parameters filled in).
        null: the null vector on ``solution.a``, shape (6, m), normalised v_z(0) = 1.
        x: scaled curve coordinates (-z(0), log u1, log u2), see :class:`Arclength`.
        ext: the extended solve (its interpolant gives state and null vector anywhere).
    """

    value1: float
    value2: float
    solution: Solution
    null: np.ndarray = field(repr=False)
    x: np.ndarray = field(repr=False)
    ext: ExtendedResult = field(repr=False, compare=False)

    @property
    def length_nm(self) -> float:
        return self.solution.length_nm

    def on_mesh(self, a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """State and null vector at areas ``a``, each (6, len(a))."""
        yy = self.ext.interpolant(a)
        return yy[:N_STATE], yy[N_STATE:]


@dataclass(frozen=True)
class Pair:
    """The two parameters of a fold curve (registered, see :mod:`replicate.parameters`), the
    BVP unknowns that carry them and the fixed base parameters."""

    base: Params
    p1: str
    p2: str
    settings: SolverSettings
    #: guesses on meshes with more nodes than this are thinned (every other node) first
    #: (default :func:`thin_above`)
    thin_above: int = 0

    def __post_init__(self) -> None:
        if self.thin_above <= 0:
            object.__setattr__(self, "thin_above", thin_above(self.settings))

    @property
    def q1(self) -> Parameter:
        return parameter(self.p1)

    @property
    def q2(self) -> Parameter:
        return parameter(self.p2)

    @property
    def u1(self) -> str:
        return self.q1.unknown

    @property
    def u2(self) -> str:
        return self.q2.unknown

    def params_at2(self, value2: float) -> Params:
        return self.base.with_(**{self.p2: value2})

    def params(self, value1: float, value2: float) -> Params:
        try:
            return self.base.with_(**{self.p1: value1, self.p2: value2})
        except ParameterError as exc:
            raise SolveError(self.base, f"the fold curve left the parameter range: {exc}") from None

    def params_of(self, d: Dimensionless) -> Params:
        """The physical parameters of a dimensionless problem: the base with p1 and p2 set
        from d's two unknowns (they differ, so the base holds every other parameter)."""
        try:
            return self.q1.from_unknown(self.q2.from_unknown(self.base, getattr(d, self.u2)),
                                        getattr(d, self.u1))
        except ParameterError as exc:
            raise SolveError(self.base, f"the fold curve left the parameter range: {exc}") from None

    def point(self, res: ExtendedResult) -> FoldPoint:
        params = self.params_of(res.d)
        sol = Solution(params, self.settings, res.a, res.y, res.max_residual,
                       res.max_bc_residual, res.seconds, replace(res.interpolant, rows=N_STATE))
        x = curve_coordinates(res.y[:, 0], [getattr(res.d, self.u1), getattr(res.d, self.u2)])
        return FoldPoint(self.q1.value(params), self.q2.value(params), sol, res.v, x, res)


def thin_above(settings: SolverSettings) -> int:
    """Node count above which the guess of an extended solve is thinned (every other node):
    twice the initial mesh at tol 1e-4, growing like tol^(-1/4) (solve_bvp's collocation is of
    fourth order). solve_bvp only adds nodes, and the states of the start trace carry its
    refinements: on the coat-area folds (kappa 42, lambda0 0.01) they start with ~1000 nodes
    where ~500 suffice, and a mesh cap of 2x the start folds' nodes made the curve 3x slower
    (15.7 s CPU against 5.6 s, the folds the same to 2.6e-6, the tolerance's own level)."""
    return int(2 * settings.n_initial * max(1.0, (1e-4 / settings.tol) ** 0.25))


def solve_point(pair: Pair, d: Dimensionless, unknowns: tuple[str, ...],
                 a: np.ndarray, y: np.ndarray, v: np.ndarray, who: Params,
                 height: float | None = None, arc: Arclength | None = None) -> FoldPoint:
    problem = ExtendedProblem(d, unknowns, height, arc)
    # a step too long fails by refining: cap the mesh at 1.5x the guess's so it fails fast
    cap = max(int(1.5 * a.size), pair.thin_above)
    res = solve_extended(problem, a, y, v, pair.settings, who, cap)
    return pair.point(res)


def _aligned(states: Sequence[tuple[Callable[[np.ndarray], np.ndarray], Params]],
             base: Solution, target: Params, above: int) -> tuple[np.ndarray, list[np.ndarray]]:
    """The nodes of a guess for ``target`` (those of ``base``, thinned above ``above`` nodes
    (:meth:`Solution.thinned`) and moved with the coat and cap edges, :func:`moved_nodes`), and
    each state (an interpolant of area with the parameters it belongs to) read at the nodes
    that correspond to them on its own edges. Combinations of the read states then have their
    edge layers where ``target`` has them (see the module docstring)."""
    a = moved_nodes(base.thinned(above).a, base.params, target)
    return a, [f(moved_nodes(a, target, params)) for f, params in states]


def combine(points: Sequence[FoldPoint], w: np.ndarray, target: Params,
             thin_above: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Guess (a, y, v) = sum_i w_i (y_i, v_i) of fold points for the parameters ``target``, on
    the mesh of the last point with the edges aligned (:func:`_aligned`)."""
    last = points[-1].solution
    a, read = _aligned([(p.ext.interpolant, p.solution.params) for p in points], last, target,
                       thin_above)
    yy = sum(wi * f for wi, f in zip(w, read, strict=True))
    y, v = yy[:N_STATE], yy[N_STATE:]
    y[R] = np.maximum(y[R], 0.5 * last(a)[R])
    return a, y, v


def _d_between(pair: Pair, p0: FoldPoint, p1: FoldPoint, w: float) -> Dimensionless:
    """Dimensionless problem of ``p1`` with both unknowns extrapolated (interpolated) by w in
    the curve coordinates (logarithms): x = x1 + w (x1 - x0)."""
    return d_at(pair, p1, p1.x + w * (p1.x - p0.x))


def d_at(pair: Pair, point: FoldPoint, x: np.ndarray) -> Dimensionless:
    """Dimensionless problem of ``point`` with the unknowns of the curve coordinates ``x``."""
    return replace(point.solution.dimensionless,
                   **{pair.u1: float(np.exp(x[1])), pair.u2: float(np.exp(x[2]))})


def fold_at_value(pair: Pair, value2: float, near: FoldPoint,
                  other: FoldPoint | None = None, fixed_param: int = 2) -> FoldPoint:
    """The fold at ``p2 = value2`` of the curve in ``p1`` (extended BVP, 13 BCs, ``p1``
    unknown), started from the fold point ``near``, or from the interpolation (extrapolation)
    between ``other`` and ``near`` when given. With ``fixed_param=1`` the roles swap: the
    fold at ``p1 = value2`` of the curve in ``p2``."""
    first = fixed_param == 1
    u_fixed, u_free = (pair.u1, pair.u2) if first else (pair.u2, pair.u1)
    fixed = pair.params(value2, near.value2) if first else pair.params(near.value1, value2)
    u = getattr(fixed.dimensionless(), u_fixed)
    at = (lambda p: p.value1) if first else (lambda p: p.value2)
    if other is not None and at(other) != at(near):
        w = (value2 - at(near)) / (at(near) - at(other))
        d = replace(_d_between(pair, other, near, w), **{u_fixed: u})
        a, y, v = combine([other, near], np.array([-w, 1 + w]), pair.params_of(d),
                           pair.thin_above)
    else:
        d = replace(near.solution.dimensionless, **{u_fixed: u})
        a, y, v = combine([near], np.ones(1), pair.params_of(d), pair.thin_above)
    return solve_point(pair, d, (u_free,), a, y, v, fixed)


def at_height(pair: Pair, height_nm: float, near: FoldPoint, other: FoldPoint) -> FoldPoint:
    """The fold point at tip height ``height_nm`` (14 BCs, p1 and p2 unknown), started from
    the interpolation (extrapolation) in tip height between ``other`` and ``near``."""
    w = (height_nm - near.length_nm) / (near.length_nm - other.length_nm)
    d = _d_between(pair, other, near, w)
    a, y, v = combine([other, near], np.array([-w, 1 + w]), pair.params_of(d), pair.thin_above)
    return solve_point(pair, d, (pair.u1, pair.u2), a, y, v, near.solution.params,
                        height=height_nm / pair.base.r0)


def lagrange(s: np.ndarray, at: float) -> tuple[np.ndarray, np.ndarray]:
    """Weights of the Lagrange interpolant through nodes ``s`` and of its derivative, at ``at``."""
    k = s.size
    w, dw = np.ones(k), np.zeros(k)
    for i in range(k):
        others = [s[j] for j in range(k) if j != i]
        den = np.prod([s[i] - o for o in others])
        w[i] = np.prod([at - o for o in others]) / den
        dw[i] = sum(np.prod([at - o for o in others if o is not skip]) for skip in others) / den
    return w, dw


def fold_from_points(pair: Pair, pts: Sequence[Point]) -> FoldPoint:
    """The fold next to the middle of three traced points (a local extremum of p1 along the
    curve in tip height): the parabola through p1(l) gives its height l*, the quadratic
    interpolant of the three states its state and, differentiated in l, its null vector
    (normalised to v_z(0) = NULL_NORM); then the 13-BC extended solve."""
    sols = [p.state for p in pts]
    h = np.array([p.height for p in pts])
    u = np.array([pair.q1.to_unknown(s.params) for s in sols])
    c2, c1, c0 = np.polyfit(h - h[1], u, 2)
    at = -c1 / (2 * c2) if c2 != 0 else 0.0
    if not h[0] - h[1] < at < h[2] - h[1]:
        at = 0.0
    w, dw = lagrange(h - h[1], at)
    target = replace(sols[1].dimensionless, **{pair.u1: float(c0 + c1 * at + c2 * at**2)})
    a, read = _aligned([(s, s.params) for s in sols], sols[1], pair.params_of(target),
                       pair.thin_above)
    y = sum(wi * f for wi, f in zip(w, read, strict=True))
    dy = sum(wi * f for wi, f in zip(dw, read, strict=True))
    y[R] = np.maximum(y[R], 0.5 * sols[1](a)[R])
    v = NULL_NORM * dy / dy[Z, 0]
    return solve_point(pair, target, (pair.u1,), a, y, v, sols[1].params)
