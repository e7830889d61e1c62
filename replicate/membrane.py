"""The membrane problem as the continuation core sees it, and the robust cold solve.

:class:`Family` is the one-parameter family of membrane equilibria along a registered
parameter (lambda0, kappa, D0 or coat area) at fixed others: it implements the protocol of
:class:`replicate.continuation.Problem` with the solver's natural and tip-height-controlled
solves (height = tube length l in nm, potential = grand potential G in pN nm).
:func:`equilibrium` is :func:`replicate.solver.solve` that reaches long tubes too: when the
cold solve from the flat membrane fails it follows a tip-height homotopy from a higher tension.
:func:`curve` and :func:`natural_sweep` are the continuation core applied to it (the cusp, a
two-parameter question, is :func:`replicate.foldcurve.find_cusp`).
"""

from __future__ import annotations

import functools
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace

import numpy as np

from . import continuation, progress
from .bvp import moved_nodes
from .continuation import MIN_STEP_FRACTION, CurveAnalysis, StepSize, SweepPoint, march
from .continuation.analysis import refine_fold
from .energy import grand_potential_pN_nm, min_second_variation
from .foldsystem.refine import fold_of_trace, tightened
from .model import ParameterError, Params
from .parameters import Parameter, parameter
from .solver import (
    Guess,
    Solution,
    SolveError,
    SolverSettings,
    TimeLimit,
    solve,
    solve_controlled,
)

#: Mesh cap of one tip-height-controlled step of a trace: converged states need 500-2000
#: nodes, and a step that is too long fails by refining up to max_nodes, which at 20,000
#: costs 1.5-3 s per failure (D0 traces fail every few steps). On the D0 trace at kappa 42 the
#: folds are the same to 1e-8 with 5,000 and 20,000 nodes, 3x faster.
TRACE_MAX_NODES = 5000

#: Wall-time cap (s) of one solve_bvp call in sweeps: a safety net only, far above any
#: converging solve even on a loaded machine (a cap that converging solves can hit would make
#: the figures depend on the machine load).
SOLVE_SECONDS_CAP = 30.0

#: Natural steps of a sweep may refine their guess to at most this many times its nodes, so
#: that a step past a fold fails fast instead of refining to ``max_nodes``.
STEP_NODE_FACTOR = 4


def warm_start(sol: Solution) -> Guess:
    """``sol`` as a warm start, thinned once it has more than 3x the initial node count
    (:meth:`Solution.thinned`): without it a long continuation accumulates the refinements of
    every state it passed, and each solve gets slower. (The far field is not thinned further:
    at tol 1e-3 solve_bvp then keeps a mesh too coarse there for the energy quadrature, 4e-4
    relative on the long tubes of Fig 3 against 4e-7 with it.)"""
    return sol.thinned(3 * sol.settings.n_initial)


@dataclass(frozen=True)
class Family:
    """Membrane equilibria along ``param`` at the other parameters of ``base``.

    Attributes:
        base: the fixed parameters (its value of ``param`` is not used).
        param: a registered parameter name (see :mod:`replicate.parameters`).
        settings: solver settings of every solve.
        trace_max_nodes: mesh cap of a controlled step (None: ``settings.max_nodes``).
    """

    base: Params
    param: str
    settings: SolverSettings = SolverSettings()
    trace_max_nodes: int | None = TRACE_MAX_NODES

    errors = (SolveError,)

    @property
    def parameter(self) -> Parameter:
        return parameter(self.param)

    @property
    def dome_side(self) -> int:
        return self.parameter.dome_side

    def at(self, value: float) -> Params:
        """The parameters of the state at ``value``."""
        return self.base.with_(**{self.param: value})

    def solve_settings(self) -> SolverSettings:
        return self.settings

    # ---- the continuation protocol
    def solve(self, value: float, guess: Solution | Guess | None = None) -> Solution:
        return equilibrium(self.at(value), guess, self.solve_settings())

    def step(self, state: Solution, value: float) -> Solution:
        warm = warm_start(state)
        s = self.solve_settings()
        cap = min(s.max_nodes, max(STEP_NODE_FACTOR * warm.n_nodes, 3 * s.n_initial))
        try:  # nodes move with the edges (bvp.moved_nodes)
            return solve(state.params.with_(**{self.param: value}), guess=warm,
                         settings=replace(s, max_nodes=cap))
        except SolveError as exc:
            progress.note(f"warm step {self.describe(exc)}")
            raise

    def solve_at_height(self, height: float, guess: Solution | Guess) -> Solution:
        s = self.solve_settings()
        if self.trace_max_nodes is not None:
            s = replace(s, max_nodes=min(s.max_nodes, max(self.trace_max_nodes,
                                                          STEP_NODE_FACTOR * guess.n_nodes)))
        try:
            return solve_controlled(guess, height, self.param, s)
        except SolveError as exc:
            progress.note(f"tip-height step to l = {height:.3f} nm {self.describe(exc)}")
            raise

    def predict(self, previous: Solution | None, last: Solution, height: float
                ) -> Solution | Guess:
        """Secant predictor (:meth:`predict_from` the two states); ``last`` itself at the first
        step."""
        return self.predict_from(([] if previous is None else [previous]) + [last], height)

    def predict_from(self, states: Sequence[Solution], height: float) -> Solution | Guess:
        """The state and parameter at ``height`` extrapolated from the last (up to three, last
        one last) states of a curve, a polynomial in height through them, on the thinned mesh
        of the last one (:func:`warm_start`); the state itself when there is one."""
        *older, last = states[-3:]
        if not older:
            return last
        a = warm_start(last).a
        heights = [s.length_nm for s in (*older, last)]
        weights = [float(np.prod([(height - hj) / (hi - hj) for j, hj in enumerate(heights)
                                  if j != i])) for i, hi in enumerate(heights)]
        y1 = last(a)
        # the older states at the corresponding nodes (their edge layers where they had them)
        y = weights[-1] * y1 + sum(w * s(moved_nodes(a, last.params, s.params))
                                   for w, s in zip(weights, older, strict=False))
        value = sum(w * self.value(s) for w, s in zip(weights, (*older, last), strict=True))
        if not value > 0:
            value = self.value(last)
        y[0] = np.maximum(y[0], y1[0])  # keep r > 0
        try:
            params = self.at(value)
        except ParameterError:
            params = last.params
        return Guess(params, moved_nodes(a, last.params, params), y)

    def value(self, state: Solution) -> float:
        return self.parameter.value(state.params)

    def effort(self, last: Solution, state: Solution) -> float:
        """The nodes of ``state`` over those of ``last``, the state its step started from (the
        predictor's thinned mesh re-refined to as many nodes is no effort)."""
        return state.n_nodes / last.n_nodes

    def height(self, state: Solution) -> float:
        return state.length_nm

    def potential(self, state: Solution) -> float:
        return grand_potential_pN_nm(state)

    def fold(self, points: Sequence[continuation.Point]) -> tuple[Solution, int]:
        """The fold next to the middle one of three traced points, to 1e-8
        (:func:`replicate.foldsystem.refine.fold_of_trace`: the extended BVP, then a tight solve
        at its tip height); where the extended solve fails, located by the core's bounded
        search in height instead and then solved tight the same way."""
        try:
            return fold_of_trace(self.base, self.param, self.settings, points), 2
        except SolveError:
            values = [p.value for p in points]
            near = continuation.Branch(self, min(values), max(values), tuple(points), 0, 0.0,
                                       "three points around a fold")
            fold, n = refine_fold(near, 1)
            return tightened(fold.state, self.param, self.settings), n + 1

    def stability(self, state: Solution, neighbours: Sequence[Solution]) -> float:
        return min_second_variation(state, 24, tuple(neighbours))

    def failure(self, state: Solution, reason: str) -> SolveError:
        return SolveError(state.params, reason)

    def describe(self, error: Exception) -> str:
        if isinstance(error, SolveError):
            value = getattr(error.params, self.param)
            return f"failed at {self.param}={value:g}: {error.reason}"
        return f"failed: {error}"


def curve(base: Params, param: str, lo: float, hi: float,
          settings: SolverSettings | None = None, stability: bool = False,
          on_point: Callable[[continuation.Point], None] | None = None) -> CurveAnalysis:
    """The solution curve in ``param`` over [lo, hi], traced through its folds by tip-height
    control and analysed (folds, transition, bistable window, Maxwell point; the second
    variation at the ends of each segment between folds with ``stability``). See
    :func:`replicate.continuation.trace`."""
    family = Family(base, param, settings or SolverSettings())
    q = parameter(param)
    with progress.stage(f"trace in {q.symbol}", unit="pt") as line:

        def seen(p: continuation.Point) -> None:
            line.advance(now=f"{q.symbol} = {p.value:.5g} {q.unit}, l = {p.height:.0f} nm")
            if on_point is not None:
                on_point(p)

        branch = continuation.trace(family, lo, hi, on_point=seen)
        line.show(f"folds{' and stability' if stability else ''}")
        return continuation.analyse(branch, stability)


@functools.lru_cache(maxsize=8)
def traced(base: Params, param: str, lo: float, hi: float,
           settings: SolverSettings | None = None) -> CurveAnalysis:
    """:func:`curve` (no stability), kept for the process: a curve is a frozen record nobody
    changes, and figures and the ledger trace some twice (Fig 6's kappa 168 lambda0 curve is
    models' too, the variational grid's kappa 42 curve Fig 6's variational one; in
    ``replicate all`` those run in one process, :data:`replicate.batch.PLAN`)."""
    return curve(base, param, lo, hi, settings)


def natural_sweep(base: Params, param: str, values: Sequence[float],
                  settings: SolverSettings | None = None, guess: Solution | None = None,
                  curve: CurveAnalysis | None = None, *, stop_on_failure: bool = False,
                  min_step_fraction: float = MIN_STEP_FRACTION,
                  on_point: Callable[[SweepPoint], None] | None = None) -> list[SweepPoint]:
    """The natural sweep of ``param`` through ``values`` in order, each solve warm-started from
    the previous state (the paper's protocol, :func:`replicate.continuation.sweep`): past a
    fold it jumps (to the other stable branch of ``curve`` when given) and a landing on the
    unstable branch of ``curve`` is corrected; a failed warm step is bisected down to
    ``min_step_fraction`` of the gap before the sweep jumps. A value that cannot be solved
    keeps its failed point with the reason and the sweep goes on cold (``stop_on_failure``:
    it stops there). Unless ``settings`` caps it, one solve may take at most
    :data:`SOLVE_SECONDS_CAP` s. The one sweep entry point of the package."""
    settings = settings or SolverSettings()
    if settings.max_seconds is None:
        settings = replace(settings, max_seconds=SOLVE_SECONDS_CAP)
    family = Family(base, param, settings)
    q = parameter(param)
    with progress.stage(f"sweep in {q.symbol}", total=len(values), unit="pt") as line:

        def seen(p: SweepPoint) -> None:
            line.advance(now=f"{q.symbol} = {p.value:.5g} {q.unit}")
            if p.reason:
                progress.note(f"sweep point {q.symbol} = {p.value:g} {q.unit} {p.reason}")
            elif p.restarted:
                progress.note(f"sweep point {q.symbol} = {p.value:g} {q.unit}: restarted "
                              "(jumped past a fold or moved off the unstable branch)")
            if on_point is not None:
                on_point(p)

        return continuation.sweep(family, values, guess, curve, stop_on_failure=stop_on_failure,
                                  min_step_fraction=min_step_fraction, on_point=seen)


# ---------------------------------------------------------------- the robust cold solve

#: Homotopy guesses with more nodes than this are thinned to every other node first.
THIN_ABOVE = 2500

#: Tolerance of the homotopy path (the final solve uses the requested one).
HOMOTOPY_TOL = 1e-3

#: The homotopy gives up after this many points of its path.
HOMOTOPY_MAX_POINTS = 60


def equilibrium(params: Params, guess: Solution | Guess | None = None,
                settings: SolverSettings | None = None) -> Solution:
    """One equilibrium shape at ``params``, reached even where the flat guess is too far.

    With ``guess`` this is :func:`replicate.solver.solve` warm-started from it. Without, the
    flat membrane is tried first; if that cold solve fails (typical of long tubes at low
    tension), a homotopy gets there: starting from a converged state at a higher tension, the
    tip height is raised step by step with the tension solved for (tip-height control passes
    the folds of the dome-to-tube S-curve), until the tension crosses the requested value; that
    bracketing state warm-starts the final solve. The state reached is the first one on the
    branch coming from the dome side, i.e. the one a sweep of decreasing tension arrives at.

    Raises:
        SolveError: when no checked solution is found (TimeLimit when ``max_seconds`` was hit).
    """
    settings = settings or SolverSettings()
    if guess is not None:
        return solve(params, guess, settings)
    cold_start = time.perf_counter()
    try:
        return solve(params, settings=settings)
    except TimeLimit:
        raise
    except SolveError as cold_failure:
        try:
            return _homotopy(params, settings, time.perf_counter() - cold_start)
        except _Deadline:
            raise TimeLimit(params, f"the time limit of {settings.max_seconds:g} s was exceeded "
                                    f"(cold solve: {cold_failure.reason}; then homotopy)") from None
        except SolveError as exc:
            raise SolveError(params, f"{cold_failure.reason}; homotopy: {exc.reason}") from None


class _Deadline(Exception):
    """The homotopy ran out of its share of ``max_seconds`` (not a failure to retry)."""


def _budget(settings: SolverSettings, deadline: float) -> SolverSettings:
    """``settings`` with ``max_seconds`` = the time left before ``deadline`` (perf_counter)."""
    if settings.max_seconds is None:
        return settings
    left = deadline - time.perf_counter()
    if left <= 0:
        raise _Deadline
    return replace(settings, max_seconds=left)


@dataclass(frozen=True)
class _HomotopyPath(Family):
    """The tension family followed by the homotopy: no node cap, no secant predictor (only the
    branch matters), every solve within the deadline."""

    deadline: float = 0.0
    trace_max_nodes: int | None = None

    def solve_settings(self) -> SolverSettings:
        return _budget(self.settings, self.deadline)

    def solve_at_height(self, height: float, guess: Solution | Guess) -> Solution:
        try:
            return super().solve_at_height(height, guess)
        except TimeLimit:
            raise _Deadline from None

    def predict_from(self, states: Sequence[Solution], height: float) -> Guess:
        return states[-1].thinned(THIN_ABOVE)


def _homotopy(params: Params, settings: SolverSettings, spent: float = 0.0) -> Solution:
    """See :func:`equilibrium`; ``spent`` seconds of its ``max_seconds`` are already used."""
    deadline = time.perf_counter() - spent + (settings.max_seconds or 0.0)
    # The path only has to stay on the branch: it is followed at a loose tolerance, which keeps
    # the inherited meshes small (solve_bvp only adds nodes); the last solve uses ``settings``.
    loose = max(settings.tol, HOMOTOPY_TOL)
    path = replace(settings, tol=loose, bc_tol=max(settings.boundary_tol, loose), verify=False)
    target = params.lambda_tilde
    start = None
    lam = max(target, 1e-3)
    for _ in range(12):  # find a tension at which the cold solve converges
        lam *= 2.0
        try:
            higher = params.with_(lambda0=params.tension_pN_per_nm(lam))
        except ParameterError:  # above the allowed tensions: no start there
            break
        try:
            start = solve(higher, settings=_budget(path, deadline))
            break
        except TimeLimit:
            raise _Deadline from None
        except SolveError:
            continue
    if start is None:
        raise SolveError(params, "no converged starting state at higher tension")
    family = _HomotopyPath(params, "lambda0", path, deadline=deadline)

    def crossed(p: continuation.Point) -> bool:
        return p.state.params.lambda_tilde <= target

    run = march(family, start, StepSize(max(2.0, 0.2 * start.length_nm), 1e-3), crossed,
                HOMOTOPY_MAX_POINTS)
    if not run.reached:
        raise SolveError(params, f"tip-height homotopy did not reach the requested tension "
                                 f"({run.reason})")
    try:
        return solve(params, run.points[-1].state, _budget(settings, deadline))
    except TimeLimit:
        raise _Deadline from None
