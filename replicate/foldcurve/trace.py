"""Pseudo-arclength continuation along a fold curve in (tip height, log u1, log u2): the step
control, the predictor and the loop that traces one piece of the curve.
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass

import numpy as np

from .. import progress
from ..continuation import StepSize
from ..foldsystem.extended import Arclength
from ..foldsystem.points import FoldPoint, Pair, combine, d_at, fold_at_value, lagrange, solve_point
from ..model import Dimensionless
from ..parameters import parameter
from ..solver import SolveError


@dataclass(frozen=True)
class TraceSettings:
    """Step control of the pseudo-arclength continuation along a fold curve.

    Distances are measured in the weighted coordinates (l / length_scale_nm, log u1, log u2):
    tip height, logarithms of the two dimensionless parameters.

    Attributes:
        length_scale_nm: tip-height change (nm) that counts as much as a factor e in a parameter.
        first_fraction: first step, a fold solve at p2 moved by this fraction of the p2 range.
        target: aimed-at predictor error |x - x_predicted| per step (sets the step length).
        max_ds, min_ds: largest step; smallest step before the trace gives up.
        max_points: points per traced piece at most.
        predictor: ``"quadratic"`` (through the last three points) or ``"secant"``.
        cusp_xatol_nm: the cusp is refined until its tip height moves by less than this (nm);
            p2 is stationary there, so its error is quadratic in it.
    """

    length_scale_nm: float = 20.0
    first_fraction: float = 0.02
    target: float = 3e-3
    max_ds: float = 0.3
    min_ds: float = 1e-3
    max_points: int = 300
    predictor: str = "quadratic"
    cusp_xatol_nm: float = 0.01

    def weights(self, r0: float) -> np.ndarray:
        return np.array([r0 / self.length_scale_nm, 1.0, 1.0])


def _predict(pair: Pair, points: Sequence[FoldPoint], ds: float, weights: np.ndarray,
             ctl: TraceSettings) -> tuple[np.ndarray, Arclength, np.ndarray, np.ndarray,
                                          np.ndarray, Dimensionless]:
    """Predictor for the next point a (weighted) distance ``ds`` on: polynomial extrapolation in
    the chord length through the last two (secant) or three (quadratic) points. Returns the
    predicted x, the arclength condition (tangent of the polynomial at the last point), and the
    guess (a, y, v, d) on the last point's mesh.

    Raises:
        SolveError: the predicted parameters leave their allowed range."""
    use = list(points[-3:] if ctl.predictor == "quadratic" and len(points) >= 3 else points[-2:])
    xs = np.array([p.x for p in use])
    chords = np.linalg.norm(np.diff(xs * weights, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(chords)])
    s -= s[-1]
    w, _ = lagrange(s, ds)
    _, dw = lagrange(s, 0.0)
    x_pred = w @ xs
    tangent = (dw @ xs) * weights
    tangent /= np.linalg.norm(tangent)
    last = use[-1]
    d = d_at(pair, last, x_pred)
    a, y, v = combine(use, w, pair.params_of(d), pair.thin_above)
    return x_pred, Arclength(tangent, last.x, ds, weights), a, y, v, d


#: Stop reason of a trace that passed a cusp (``until_cusp``).
PASSED_CUSP = "passed the cusp"


def _passes(stop: FoldPoint, a: FoldPoint, b: FoldPoint, weights: np.ndarray) -> bool:
    """Whether the fold point ``stop`` lies on the step from a to b (within a quarter step)."""
    chord = (b.x - a.x) * weights
    rel = (stop.x - a.x) * weights
    length = float(np.linalg.norm(chord))
    t = float(rel @ chord) / length**2
    off = float(np.linalg.norm(rel - t * chord))
    return 0.0 <= t <= 1.0 and off < 0.25 * length + 1e-6


def trace_piece(pair: Pair, start: FoldPoint, direction: int, lo: float, hi: float,
                 ctl: TraceSettings, until_cusp: bool = False,
                 stops: Sequence[FoldPoint] = (),
                 p1_box: tuple[float, float] = (-math.inf, math.inf),
                 on_point: Callable[[FoldPoint], None] | None = None
                 ) -> tuple[list[FoldPoint], int, str]:
    """Continue the fold curve from ``start``, first moving p2 in ``direction`` (+1 / -1), until
    p2 leaves [lo, hi] or p1 leaves ``p1_box`` (the last point is then the fold at that bound,
    solved exactly), the curve comes back to ``start`` (a closed curve) or, with
    ``until_cusp``, once p2 has turned. The fold points ``stops`` (the other start folds) that
    the curve passes are inserted as points; ``on_point`` sees each new point. Returns the
    points after ``start``, the number of solves and why the trace stopped."""
    n = 0
    weights = ctl.weights(pair.base.r0)
    frac = StepSize(ctl.first_fraction, ctl.first_fraction / 8)
    while True:
        value2 = min(max(start.value2 + direction * frac.size * (hi - lo), lo), hi)
        n += 1
        try:
            first = fold_at_value(pair, value2, start)
            break
        except SolveError as exc:
            if not frac.failed():
                return [], n, f"no fold at {pair.p2} = {value2:g} near the start: {exc.reason}"
    points = [start, first]
    step = StepSize(float(np.linalg.norm((first.x - start.x) * weights)), ctl.min_ds, ctl.max_ds)
    while True:
        if len(points) > ctl.max_points:
            return points[1:], n, f"stopped after {ctl.max_points} points"
        last = points[-1]
        ds = step.size
        try:
            x_pred, arc, a, y, v, d = _predict(pair, points, ds, weights, ctl)
            n += 1
            nxt = solve_point(pair, d, (pair.u1, pair.u2), a, y, v, last.solution.params,
                               arc=arc)
            err = float(np.linalg.norm((nxt.x - x_pred) * weights))
            if err > 0.5 * ds:
                raise SolveError(nxt.solution.params, "the corrector moved by more than half "
                                                      "the step (another branch?)")
        except SolveError as exc:
            if not step.failed():
                return points[1:], n, f"stalled at l = {last.length_nm:.3f} nm: {exc.reason}"
            continue
        for which, value, (b_lo, b_hi), name in ((2, nxt.value2, (lo, hi), pair.p2),
                                                 (1, nxt.value1, p1_box, pair.p1)):
            if b_lo <= value <= b_hi:
                continue
            bound = b_lo if value < b_lo else b_hi
            n += 1
            try:
                points.append(fold_at_value(pair, bound, last, nxt, fixed_param=which))
                return points[1:], n, f"reached {name} = {bound:g}"
            except SolveError as exc:
                return points[1:], n, f"no fold at the bound {name} = {bound:g}: {exc.reason}"
        if len(points) > 3 and _passes(start, last, nxt, weights):
            points.append(start)
            return points[1:], n, "closed the curve"
        # another start fold on the way: keep it (exact) as a point of the curve and go on
        points += [f for f in stops if f is not start and _passes(f, last, nxt, weights)]
        points.append(nxt)
        if on_point is not None:
            on_point(nxt)
        if until_cusp and len(points) >= 3 and p2_turns(points[-3:]):
            return points[1:], n, PASSED_CUSP
        order = 3 if ctl.predictor == "quadratic" and len(points) >= 4 else 2
        step.grow = 1.5 if err == 0 else min(1.5, max(0.5, (ctl.target / err) ** (1 / order)))
        step.succeeded()


@contextlib.contextmanager
def progress_line(p1: str, p2: str, towards: float) -> Iterator[Callable[[FoldPoint], None]]:
    """A progress line for one piece of a fold curve; yields the callback of its points."""
    s1, s2 = parameter(p1).symbol, parameter(p2).symbol
    with progress.stage(f"fold curve ({s1}, {s2}) towards {s2} = {towards:g}") as line:
        yield lambda q: line.advance(now=f"{s2} = {q.value2:.6g}, {s1} = {q.value1:.6g}, "
                                         f"l = {q.length_nm:.0f} nm")


def p2_turns(pts: Sequence[FoldPoint]) -> bool:
    q = [p.value2 for p in pts]
    return (q[1] - q[0]) * (q[2] - q[1]) < 0
