"""Natural-parameter sweeps: step the parameter with warm starts, as the paper did, and jump to
the other branch where the one being followed ends at a fold (the snapthrough).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from typing import Any

from .analysis import CurveAnalysis, segment_at
from .problem import Problem
from .stepping import StepSize
from .trace import march

#: The smallest warm step of a sweep, as a fraction of the gap between two requested values:
#: a failed step is bisected down to it before the branch is taken to have ended at a fold.
MIN_STEP_FRACTION = 1.0 / 4


@dataclass(frozen=True)
class SweepPoint:
    """One requested point of a natural sweep.

    Attributes:
        value: the parameter value requested.
        direction: +1 increasing, -1 decreasing.
        state: the converged state, or ``None`` when the point failed.
        reason: why the point is missing ('' when converged).
        restarted: the state was not reached by warm steps from the previous one: the branch
            ended at a fold and the sweep jumped, or a warm step landed on the unstable middle
            branch and was re-solved on the stable one.
    """

    value: float
    direction: int
    state: Any
    reason: str = ""
    restarted: bool = False

    @property
    def converged(self) -> bool:
        return self.state is not None


def sweep(
    problem: Problem,
    values: Sequence[float],
    guess: Any = None,
    curve: CurveAnalysis | None = None,
    *,
    stop_on_failure: bool = False,
    min_step_fraction: float = MIN_STEP_FRACTION,
    on_point: Callable[[SweepPoint], None] | None = None,
) -> list[SweepPoint]:
    """Natural-parameter sweep through ``values`` in the given order, warm-starting each solve
    from the previous state (the paper's protocol).

    A failed step between two requested values is bisected (the step halves and grows again by
    1.5x after each success) until it is below ``min_step_fraction`` of the gap; then the branch
    is taken to have ended at a fold and the sweep jumps (:func:`jump`): warm from the traced
    point of the other stable branch of ``curve`` when given, else cold. With ``curve``, every
    state is also checked against the traced curve: a warm step that lands on its unstable
    middle branch is re-solved on the stable branch the sweep is on. Jumped or corrected points
    are flagged ``restarted``. A point that cannot be solved keeps its failure (``state=None`` and
    the reason: where and why) and the sweep goes on cold; with ``stop_on_failure`` it stops
    there (the remaining points are returned with that reason). The first point is solved cold
    unless ``guess`` is given.
    """
    values = [float(v) for v in values]
    out: list[SweepPoint] = []
    current = guess
    stopped = ""
    previous = None
    for value in values:
        direction = 0 if previous is None else (1 if value > previous else -1)
        previous = value
        if stopped:
            out.append(SweepPoint(value, direction, None, stopped))
            continue
        try:
            if current is None:
                state, restarted = problem.solve(value), bool(out)
            else:
                state, restarted = advance(problem, current, value, min_step_fraction, curve)
            if curve is not None:
                state, corrected = on_stable_branch(problem, state, current, curve)
                restarted = restarted or corrected
            out.append(SweepPoint(value, direction, state, "", restarted))
            current = state
        except problem.errors as exc:
            reason = problem.describe(exc)
            out.append(SweepPoint(value, direction, None, reason))
            if stop_on_failure:
                stopped = reason
            current = None
        if on_point is not None:
            on_point(out[-1])
    if len(out) > 1:  # the first point's direction is that of the sweep
        out[0] = replace(out[0], direction=out[1].direction)
    return out


def advance(problem: Problem, current: Any, target: float, min_fraction: float,
            curve: CurveAnalysis | None = None) -> tuple[Any, bool]:
    """Warm steps (:meth:`Problem.step`) from ``current`` to parameter ``target`` with an
    adaptive step; returns the state and whether the sweep had to jump (:func:`jump`). When
    the traced ``curve`` shows that the branch of ``current`` ends at a fold before ``target``,
    the sweep jumps at once instead of bisecting towards the fold."""
    start = problem.value(current)
    gap = target - start
    if gap == 0:
        return current, False
    if curve is not None and curve.folds:
        here = segment_at(curve.folds, problem.height(current))
        if not covers(curve, here, target):
            return jump(problem, current, target, curve), True
    step = StepSize(gap, min_fraction * abs(gap), grow=1.5)
    at = start
    while True:
        nxt = target if abs(target - at) <= abs(step.size) else at + step.size
        try:
            current = problem.step(current, nxt)
        except problem.errors:
            if not step.failed():
                return jump(problem, current, target, curve), True
            continue
        at = nxt
        if at == target:
            return current, False
        step.succeeded()


def stable_segments(curve: CurveAnalysis) -> list[int]:
    """The stable segments by the fold rule: the first, and every other one after it."""
    return list(range(0, len(curve.folds) + 1, 2))


def nearest_on(curve: CurveAnalysis, value: float, segments: list[int]) -> Any:
    """The known state nearest in value to ``value`` on the given segments: the traced points
    there, else a state :data:`FOLD_MARGIN` off a fold that ends one of them, on its side
    (solved in height from the fold's state: a natural solve started exactly at a fold meets
    a singular Jacobian); None if there is neither."""
    cands = [p for p, s in zip(curve.branch.points, curve.segment, strict=True) if s in segments]
    inner = [p for p in cands if min(abs(p.height - f.height) for f in curve.folds) > 1e-6]
    if inner:
        return min(inner, key=lambda p: abs(p.value - value)).state
    ends = [(k, f) for k, f in enumerate(curve.folds)
            if (k in segments or k + 1 in segments) and f.state is not None]
    if ends:
        k, f = min(ends, key=lambda kf: abs(kf[1].value - value))
        side = FOLD_MARGIN if k + 1 in segments else -FOLD_MARGIN  # fold k ends segments k, k+1
        try:
            return curve.problem.solve_at_height(f.height + side, f.state)
        except curve.problem.errors:
            return f.state
    return min(cands, key=lambda p: abs(p.value - value)).state if cands else None


def jump(problem: Problem, current: Any, target: float, curve: CurveAnalysis | None) -> Any:
    """The state at ``target`` once the branch of ``current`` has ended at a fold: warm from
    the nearest known state of another stable branch of ``curve`` (the branch that still
    exists there: a traced point, solved at ``target`` from it; where the curve knows only its
    folds, a state beside the fold that ends that branch, marched from along it in height to
    ``target``, :func:`land_across`); where the curve knows neither, or that fails, by
    marching along it in height from ``current`` across the fold; else a cold solve."""
    if curve is not None:
        here = segment_at(curve.folds, problem.height(current))
        land = nearest_on(curve, target, [s for s in stable_segments(curve) if s != here])
        if land is not None:
            try:
                if curve.branch.points:
                    return problem.solve(target, land)
                on = segment_at(curve.folds, problem.height(land))
                return land_across(problem, land, target, curve, onto={on})
            except problem.errors:
                pass
    try:
        return land_across(problem, current, target, curve)
    except problem.errors:
        pass
    return problem.solve(target)


def land_across(problem: Problem, current: Any, target: float,
                curve: CurveAnalysis | None = None, step: float = 4.0, max_step: float = 6.0,
                max_points: int = 200, onto: set[int] | None = None) -> Any:
    """The state at parameter ``target`` on the next stable branch beyond the fold that ends the
    branch of ``current``: march along the curve in height from ``current`` towards that fold
    (height control passes it), through the unstable branch, until the parameter is past
    ``target`` (on a stable segment, when the folds of ``curve`` are known; on one of the
    segments ``onto`` when given: ``{the segment of current}`` marches along its own branch);
    that bracketing state warm-starts the natural solve at ``target``. Without a curve the
    branch of ``current`` is taken to be an end of an S-shaped curve (the dome or the tube
    branch), where the first crossing of ``target`` is on the other stable branch."""
    folds = curve.folds if curve is not None else ()
    here = segment_at(folds, problem.height(current))
    gap = 1.0 if target > problem.value(current) else -1.0
    # along increasing height the parameter moves in direction -dome_side on segment 0 and
    # turns at every fold (the tube end of an S-curve moves the same way as the dome end): go
    # up if that is towards the target, else down
    up = -problem.dome_side * (-1) ** here == gap
    stable = onto if onto is not None else set(range(0, len(folds) + 1, 2)) - {here}

    def past(p) -> bool:
        return gap * (p.value - target) >= 0 and (not folds
                                                  or segment_at(folds, p.height) in stable)

    run = march(problem, current, StepSize(step if up else -step, 1e-3, max_step), past,
                max_points)
    if not run.reached:
        raise problem.failure(current, f"no state beyond the fold at {target:g} ({run.reason})")
    return problem.solve(target, run.points[-1].state)


def covers(curve: CurveAnalysis, segment: int, value: float) -> bool:
    """Whether ``segment`` of the curve reaches parameter ``value``. Segment s lies between
    folds s - 1 and s; the first and the last run from their fold away to the ends of the
    range (along increasing height the parameter moves in direction -dome_side on the first
    segment and turns at every fold)."""
    folds = curve.folds
    if not folds:
        return True
    if 0 < segment < len(folds):
        a, b = folds[segment - 1].value, folds[segment].value
        return min(a, b) <= value <= max(a, b)
    direction = -curve.problem.dome_side * (-1) ** segment
    if segment == 0:
        return direction * (folds[0].value - value) >= 0
    return direction * (value - folds[-1].value) >= 0


#: Next to a fold the branches meet: a state within this height of a fold is as good as on
#: either branch (height units of the problem; nm for the membrane).
FOLD_MARGIN = 0.5


def on_stable_branch(problem: Problem, state: Any, previous: Any,
                     curve: CurveAnalysis) -> tuple[Any, bool]:
    """The state the sweep protocol is on, checked against the traced ``curve``: it stays on
    the stable segment ``previous`` was on while that segment still reaches this value, and
    moves to another stable segment only past its fold. A state on another segment (a warm
    step that converged onto the unstable middle branch, or jumped early) is re-solved from
    the traced point of the right segment. Returns the state and whether it was corrected."""
    if not curve.folds:
        return state, False
    value = problem.value(state)
    stable = [s for s in stable_segments(curve) if covers(curve, s, value)]
    prev = segment_at(curve.folds, problem.height(previous)) if previous is not None else None
    want = prev if prev in stable else None
    height = problem.height(state)
    seg = segment_at(curve.folds, height)
    if seg == want or (want is None and seg in stable) or not stable:
        return state, False
    if min(abs(height - f.height) for f in curve.folds) < FOLD_MARGIN:
        return state, False
    order = ([want] if want is not None else []) + [s for s in stable if s != want]
    for s in order:
        land = nearest_on(curve, value, [s])
        try:
            fixed = problem.solve(value, land)
        except problem.errors:
            continue
        if segment_at(curve.folds, problem.height(fixed)) == s:
            return fixed, True
    try:  # last resort: a cold solve (for the membrane: the homotopy from the dome side)
        fixed = problem.solve(value)
    except problem.errors:
        fixed = None
    if fixed is not None and segment_at(curve.folds, problem.height(fixed)) in stable:
        return fixed, True
    raise problem.failure(state, f"the sweep landed on segment {seg} of the traced curve and "
                                 "no state on the stable one was found at this value")
