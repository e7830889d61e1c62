"""What a traced curve shows: folds, the transition, the bistable window, the Maxwell point and
stability. (The cusp where a fold pair is born is a point of the two-parameter fold curve:
:func:`replicate.foldcurve.find_cusp`.)
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from scipy.interpolate import CubicSpline
from scipy.optimize import minimize_scalar

from .trace import Branch, Point, point


@dataclass(frozen=True)
class Fold:
    """A turning point of the parameter along the curve (a saddle-node fold).

    Attributes:
        value: the parameter there; height: the height there; kind: ``"min"`` or ``"max"`` of
        the parameter along the curve; state: the refined state at the fold.
    """

    value: float
    height: float
    kind: str
    state: Any


@dataclass(frozen=True)
class Transition:
    """Where a state coming from the small-height side changes most: the first fold inside the
    range (``kind="fold"``, with that ``fold``) or, on a curve that does not fold, the point of
    steepest change, largest |d height / d parameter| (``kind="steepest"``)."""

    value: float
    kind: str
    height: float
    fold: Fold | None = None


@dataclass(frozen=True)
class CurveAnalysis:
    """A traced curve with its folds, transition, bistable window, Maxwell point and stability.

    Attributes:
        branch: the traced curve, with the refined fold states merged in.
        folds: refined folds in order along the curve (empty if it does not fold).
        transition: see :class:`Transition`; ``None`` when there is none in the range.
        bistable: (low, high) parameter window between the first two folds, or ``None``.
        maxwell: parameter at which the first and last stable branches have equal potential.
        segment: per point, index of the branch segment between folds (0: smallest heights).
        stable: per point, stable by the fold rule (segment 0 stable, each fold flips it).
        second_variation: per point, smallest eigenvalue of the second variation where it
            was computed (:func:`segment_stability`: the ends of each segment), NaN elsewhere.
        n_solves: solves spent in all; seconds: wall time in all.
    """

    branch: Branch
    folds: tuple[Fold, ...]
    transition: Transition | None
    bistable: tuple[float, float] | None
    maxwell: float | None
    segment: np.ndarray
    stable: np.ndarray
    second_variation: np.ndarray
    n_solves: int
    seconds: float

    @property
    def problem(self) -> Any:
        return self.branch.problem


def segment_at(folds: tuple[Fold, ...], height: float) -> int:
    """The segment a state of this height is on: the number of folds below it."""
    return sum(height > f.height for f in folds)


def value_at_height(branch: Branch, i: int, height: float) -> Point:
    """The point of prescribed ``height``, predicted from the traced points ``i-1``, ``i``."""
    pts, problem = branch.points, branch.problem
    j = max(1, min(i, len(pts) - 1))
    guess = problem.predict(pts[j - 1].state, pts[j].state, height)
    return point(problem, problem.solve_at_height(height, guess))


def refine_fold(branch: Branch, i: int, xatol: float = 1e-3) -> tuple[Fold, int]:
    """Refine the fold next to point ``i`` (an interior extremum of the parameter) by Brent's
    bounded search for the extremum of parameter(height) on [h_{i-1}, h_{i+1}]; the parameter
    is stationary there, so its error is quadratic in the height tolerance ``xatol``. Returns
    the fold (with its state) and the number of solves."""
    pts = branch.points
    sign = 1.0 if pts[i].value < pts[i - 1].value else -1.0  # +1: a minimum of the parameter
    calls = {"n": 0}

    def objective(height: float) -> float:
        calls["n"] += 1
        return sign * value_at_height(branch, i, height).value

    lo, hi = pts[i - 1].height, pts[i + 1].height
    res = minimize_scalar(objective, bounds=(lo, hi), method="bounded", options={"xatol": xatol})
    p = value_at_height(branch, i, float(res.x))
    return Fold(p.value, p.height, "min" if sign > 0 else "max", p.state), calls["n"] + 1


def fold_near(branch: Branch, i: int, xatol: float = 1e-3) -> tuple[Fold, int]:
    """The fold next to point ``i`` (an interior extremum of the parameter): the problem's own
    exact fold solve from the three points around it (:meth:`Problem.fold`, optional) when it
    has one, else :func:`refine_fold`. Returns the fold and the number of solves."""
    pts = branch.points
    kind = "min" if pts[i].value < pts[i - 1].value else "max"
    exact = getattr(branch.problem, "fold", None)
    if exact is None:
        return refine_fold(branch, i, xatol)
    state, n = exact(pts[i - 1:i + 2])
    p = point(branch.problem, state)
    return Fold(p.value, p.height, kind, state), n


def extrema(values: np.ndarray) -> list[int]:
    """Indices of the interior extrema of a sequence (where its differences change sign)."""
    dv = np.diff(values)
    return [i + 1 for i in range(len(dv) - 1) if dv[i] * dv[i + 1] < 0]


def steepest_point(branch: Branch) -> Transition | None:
    """Largest |d height / d parameter| on a curve without folds, from a cubic spline of the
    parameter against height; ``None`` if it lies at an end of the traced range."""
    v, h = branch.values, branch.heights
    if len(v) < 4:
        return None
    spline = CubicSpline(h, v)
    fine = np.linspace(h[0], h[-1], 4000)
    slope = np.abs(spline(fine, 1))
    k = int(np.argmin(slope))
    if k <= 2 or k >= fine.size - 3:
        return None
    value = float(spline(fine[k]))
    if not branch.lo <= value <= branch.hi:
        return None
    return Transition(value, "steepest", float(fine[k]))


def dense(h: np.ndarray, f: np.ndarray, n: int = 400) -> tuple[np.ndarray, np.ndarray]:
    """Samples of a smooth function of height on a segment (cubic spline if >= 4 points)."""
    fine = np.linspace(h[0], h[-1], n)
    if h.size >= 4:
        return fine, CubicSpline(h, f)(fine)
    return fine, np.interp(fine, h, f)


def maxwell_point(branch: Branch, folds: tuple[Fold, ...]) -> float | None:
    """Parameter in the bistable window at which the branch before the first fold and the
    branch after the second have equal potential (Maxwell construction). Both are splines in
    height through the points of each segment, the refined fold points included."""
    h, v = branch.heights, branch.values
    g = np.array([branch.problem.potential(p.state) for p in branch.points])
    first, last = h <= folds[0].height + 1e-9, h >= folds[1].height - 1e-9
    if first.sum() < 2 or last.sum() < 2:
        return None
    _, vd = dense(h[first], v[first])
    _, gd = dense(h[first], g[first])
    _, vt = dense(h[last], v[last])
    _, gt = dense(h[last], g[last])
    lo, hi = sorted((folds[0].value, folds[1].value))
    grid = np.linspace(lo, hi, 2001)
    od, ot = np.argsort(vd), np.argsort(vt)
    ok = (grid >= max(vd.min(), vt.min())) & (grid <= min(vd.max(), vt.max()))
    if ok.sum() < 2:
        return None
    grid = grid[ok]
    diff = np.interp(grid, vd[od], gd[od]) - np.interp(grid, vt[ot], gt[ot])
    change = np.where(np.diff(np.sign(diff)) != 0)[0]
    if not change.size:
        return None
    k = change[0]
    return float(grid[k] - diff[k] * (grid[k + 1] - grid[k]) / (diff[k + 1] - diff[k]))


def analyse(branch: Branch, stability: bool = False, xatol: float = 1e-3) -> CurveAnalysis:
    """Folds (:func:`fold_near`: the problem's exact fold solve, else refined to ``xatol`` in
    height), transition, bistable window, Maxwell point and stability of a traced curve.

    Stability by the fold rule: the small-height end is stable and each saddle-node fold flips
    it (``stable``). With ``stability=True`` the smallest eigenvalue of the second variation
    (:meth:`Problem.stability`, given the neighbouring points) is the independent check, at the
    ends of every segment between folds (:func:`segment_stability`).
    """
    t0 = time.perf_counter()
    n_solves = branch.n_solves
    folds = []
    for i in extrema(branch.values):
        fold, n = fold_near(branch, i, xatol)
        folds.append(fold)
        n_solves += n
    if folds:  # the refined fold states join the curve
        fold_points = tuple(Point(f.value, f.height, f.state) for f in folds)
        merged = sorted(branch.points + fold_points, key=lambda p: p.height)
        branch = replace(branch, points=tuple(merged))
    heights = branch.heights
    segment = np.zeros(heights.size, dtype=int)
    for f in folds:
        segment += heights > f.height + 1e-9
    stable = segment % 2 == 0
    bistable = maxwell = None
    in_range = [f for f in folds if branch.lo <= f.value <= branch.hi]
    if len(folds) >= 2:
        pair = sorted([folds[0].value, folds[1].value])
        bistable = (pair[0], pair[1])
        maxwell = maxwell_point(branch, tuple(folds)) if len(folds) == 2 else None
    if in_range:
        transition = Transition(in_range[0].value, "fold", in_range[0].height, in_range[0])
    elif folds:
        transition = None
    else:
        transition = steepest_point(branch)
    second = segment_stability(branch, segment, folds) if stability else \
        np.full(heights.size, np.nan)
    return CurveAnalysis(branch, tuple(folds), transition, bistable, maxwell, segment, stable,
                         second, n_solves, branch.seconds + time.perf_counter() - t0)


def segment_stability(branch: Branch, segment: np.ndarray, folds: list[Fold]) -> np.ndarray:
    """The smallest eigenvalue of the second variation (:meth:`Problem.stability`) where it
    decides each segment's stability, NaN elsewhere. The second variation can change sign only
    where it is singular: at a fold, which ends the segment, or at a bifurcation inside it.
    So it is computed at the first and the last point of every segment (the fold states
    themselves left out: it vanishes there); where the two ends differ in sign (a bifurcation
    inside, or a model whose states are not equilibria of the energy), the change is bracketed
    between two neighbouring points by bisection. Every point then has the sign of the computed
    points either side of it in its segment."""
    pts = branch.points
    second = np.full(len(pts), np.nan)
    at_fold = {id(f.state) for f in folds}

    def at(i: int) -> float:
        nb = (pts[max(i - 1, 0)].state, pts[min(i + 1, len(pts) - 1)].state)
        second[i] = branch.problem.stability(pts[i].state, nb)
        return second[i]

    for s in np.unique(segment):
        inside = [i for i in np.flatnonzero(segment == s) if id(pts[i].state) not in at_fold]
        if not inside:
            continue
        lo, hi = 0, len(inside) - 1
        first = np.sign(at(inside[lo]))
        if hi == lo or np.sign(at(inside[hi])) == first:
            continue
        while hi - lo > 1:
            mid = (lo + hi) // 2
            if np.sign(at(inside[mid])) == first:
                lo = mid
            else:
                hi = mid
    return second


def known_folds(problem: Any, folds: tuple[Fold, ...], lo: float, hi: float) -> CurveAnalysis:
    """What is known of a curve over [lo, hi] when only its folds are (e.g. from two-parameter
    fold continuation): an analysis without traced points, enough for sweeps to jump at the
    folds and to check which branch they are on (:func:`replicate.continuation.sweep`)."""
    folds = tuple(sorted(folds, key=lambda f: f.height))
    branch = Branch(problem, lo, hi, (), 0, 0.0, "only the folds are known")
    in_range = [f for f in folds if lo <= f.value <= hi]
    transition = Transition(in_range[0].value, "fold", in_range[0].height, in_range[0]) \
        if in_range else None
    bistable = tuple(sorted((folds[0].value, folds[1].value))) if len(folds) >= 2 else None
    empty = np.zeros(0)
    return CurveAnalysis(branch, folds, transition, bistable, None, empty.astype(int),
                         empty.astype(bool), empty, 0, 0.0)
