"""Tracing a solution curve through its folds by height control.

The height is prescribed and the parameter solved for, so each point is a regular problem
even at a fold of the parameter, where natural continuation meets a singular Jacobian. The
height grows monotonically along the curve, so it parametrises the whole curve, the unstable
middle branch included, without an arclength equation.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Generic

import numpy as np

from .problem import Problem, State
from .stepping import StepSize

#: The natural step that starts a trace, as a fraction of the parameter value at the dome end
#: (at most a tenth of the range).
FIRST_STEP = 0.01

#: A trace's step grows to at most this fraction of the last one that failed (the bound grows
#: with each success, :class:`StepSize`): where the predictor's reach is short, growing past it
#: again fails every third step (D0 traces of Fig 7 at tube lengths 80-130 nm).
RECALL = 0.8


@dataclass(frozen=True)
class Point(Generic[State]):
    """One point of a traced curve: parameter value, height and the state."""

    value: float
    height: float
    state: State


@dataclass(frozen=True)
class Branch(Generic[State]):
    """A traced curve, points ordered by increasing height.

    Attributes:
        problem: the family it belongs to.
        lo, hi: the parameter range it was traced over.
        points: the points; n_solves: solves spent; seconds: wall time.
        stop_reason: why the trace ended; complete: whether it reached the end of the range
            (``False``: it stalled or hit the point cap first).
    """

    problem: Any
    lo: float
    hi: float
    points: tuple[Point[State], ...]
    n_solves: int
    seconds: float
    stop_reason: str
    complete: bool = True

    @property
    def values(self) -> np.ndarray:
        return np.array([p.value for p in self.points])

    @property
    def heights(self) -> np.ndarray:
        return np.array([p.height for p in self.points])


def point(problem: Problem, state: State) -> Point:
    """``state`` as a curve point of ``problem``."""
    return Point(problem.value(state), problem.height(state), state)


@dataclass(frozen=True)
class Marched(Generic[State]):
    """Result of :func:`march`: the points, solves spent, why it ended and whether the stop
    condition was met (``False``: stalled or hit the point cap)."""

    points: list[Point[State]]
    n_solves: int
    reason: str
    reached: bool


def march(problem: Problem, start: State, step: StepSize, done: Callable[[Point], bool] | None,
          max_points: int, on_point: Callable[[Point], None] | None = None,
          until: float | None = None, before: State | None = None) -> Marched:
    """Points from ``start`` in steps of height until ``done(point)``: each step prescribes
    height + step.size (upwards for a positive step, downwards for a negative one), starts from
    :meth:`Problem.predict_from` the last three points (where the problem has it, else
    :meth:`Problem.predict` from the last two), and adapts the step (``step``: shrink after a
    failure, grow after a success unless the solve laboured, :meth:`Problem.effort`, give up
    below its minimum).
    ``before``: a state behind ``start`` on the curve, the first point, so that the first step
    has a secant predictor too.

    With ``until`` (a height ahead of ``start`` in the step's direction) a step that would pass
    it is shortened to end exactly there, and the march stops (reached) at the point of height
    ``until``; ``done`` may then be None.
    """
    points = [point(problem, start)] if before is None else [point(problem, before),
                                                              point(problem, start)]
    n_solves = 0
    effort = getattr(problem, "effort", None) or (lambda last, state: 1.0)
    extrapolate = getattr(problem, "predict_from", None)

    def predict(points: list[Point], height: float) -> Any:
        if extrapolate is not None:
            return extrapolate([p.state for p in points[-3:]], height)
        previous = points[-2].state if len(points) >= 2 else None
        return problem.predict(previous, points[-1].state, height)

    if until is not None:
        ahead = (until - points[-1].height) * step.size
        if ahead < 0:
            raise ValueError(f"until = {until:g} lies behind the start (height "
                             f"{points[-1].height:g}) for a step of {step.size:g}")
        if ahead == 0:
            return Marched(points, 0, f"reached height {until:g}", True)
    while True:
        if len(points) >= max_points:
            return Marched(points, n_solves, f"stopped after {max_points} points", False)
        last = points[-1]
        height = last.height + step.size
        clamped = until is not None and (height - until) * step.size >= 0
        if clamped:
            height = until
        try:
            n_solves += 1
            state = problem.solve_at_height(height, predict(points, height))
        except problem.errors as exc:
            if not step.failed():
                reason = getattr(exc, "reason", str(exc))
                return Marched(points, n_solves, f"stalled at height {last.height:.2f}: {reason}",
                               False)
            continue
        nxt = point(problem, state)
        points.append(nxt)
        if on_point is not None:
            on_point(nxt)
        if clamped:
            return Marched(points, n_solves, f"reached height {until:g}", True)
        if done is not None and done(nxt):
            return Marched(points, n_solves, "reached the end of the range", True)
        step.succeeded(effort(last.state, state))


def trace(problem: Problem, lo: float, hi: float, step: float = 4.0, max_step: float = 6.0,
          min_step: float = 1e-3, max_points: int = 600,
          on_point: Callable[[Point], None] | None = None) -> Branch:
    """The curve of ``problem`` over the parameter range [lo, hi] through its folds.

    Starts with a natural solve at the end of the range where the height is smallest
    (``problem.dome_side``) and a natural step of :data:`FIRST_STEP` of that value into the
    range (so that the first height step has a secant predictor: from one state alone the
    predictor is that state, within reach of the D0 traces of Fig 7 only for height steps ~60x
    shorter than ``step``; where the natural step fails or does not gain height the march
    starts from the first state alone), then raises the height in adaptive steps (``step`` to
    at most ``max_step``, x1.3 after an easy success, /2 after a failure, giving up below
    ``min_step``; height units) with the problem's predictor, until the parameter leaves
    [lo, hi] on the other side, or after ``max_points`` points of the height march (the
    natural step's point not counted: a trace capped to find its first folds reaches as far
    as without it).
    """
    t0 = time.perf_counter()
    dome_end = hi if problem.dome_side > 0 else lo

    def beyond(p: Point) -> bool:
        return p.value < lo if problem.dome_side > 0 else p.value > hi

    first = problem.solve(dome_end)
    before, n_solves = None, 2
    inward = dome_end - problem.dome_side * min(FIRST_STEP * abs(dome_end), (hi - lo) / 10)
    try:
        second = problem.step(first, inward)
        gained = problem.height(second) - problem.height(first)
        if 0 < gained <= max_step:
            before, first = first, second
    except problem.errors:
        pass
    run = march(problem, first, StepSize(step, min_step, max_step, recall=RECALL), beyond,
                max_points + (before is not None), on_point, before=before)
    return Branch(problem, lo, hi, tuple(run.points), run.n_solves + n_solves,
                  time.perf_counter() - t0, run.reason, run.reached)
