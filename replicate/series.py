"""Series of a figure panel (a traced curve with the natural sweep over its range), the states
either side of a jump, and the sweep helpers the figures share.

Nothing here knows the model equations: it calls :mod:`replicate.membrane` (the continuation
core applied to the membrane) and reads :class:`~replicate.solver.Solution` objects; the
tables it makes follow :mod:`replicate.rows`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from . import membrane, progress
from .branches import behaviour, branch_of
from .continuation import CurveAnalysis, SweepPoint
from .membrane import equilibrium, natural_sweep
from .model import Params
from .parameters import parameter
from .rows import curve_rows, curve_summary, describe_transition, sweep_rows
from .solver import Solution, SolveError, SolverSettings


def states_at(points: list[SweepPoint], wanted: Sequence[float]) -> dict[float, SweepPoint]:
    """The points of a sweep at the ``wanted`` values (matched to 1e-9 relative)."""
    found = {}
    for w in wanted:
        for p in points:
            if math.isclose(p.value, w, rel_tol=1e-9):
                found[w] = p
                break
    return found


def dense_grid(start: float, stop: float, per_decade: int, wanted: Sequence[float]) -> list:
    """Log-spaced values from ``start`` to ``stop`` (either direction) with ``per_decade`` steps
    per decade, with the ``wanted`` values inserted exactly; ordered like start -> stop."""
    n = max(2, int(round(abs(math.log10(stop / start)) * per_decade)) + 1)
    grid = set(np.geomspace(start, stop, n).round(12)) | {float(w) for w in wanted}
    return [float(v) for v in sorted(grid, reverse=stop < start)]


def start_guess(curve: CurveAnalysis, values: Sequence[float]) -> Solution:
    """Warm start of a sweep through ``values``: the traced point nearest ``values[0]`` on the
    branch the sweep starts on (the dome when it runs from the dome side, else the tube)."""
    from_dome = curve.problem.dome_side * (values[-1] - values[0]) < 0
    return nearest(curve, float(values[0]), 0 if from_dome else int(curve.segment.max()))


def nearest(an: CurveAnalysis, value: float, segment: int | None = None) -> Solution:
    """The traced state nearest in value to ``value`` (on ``segment`` when given)."""
    pts = [(p, s) for p, s in zip(an.branch.points, an.segment, strict=True)
           if segment is None or s == segment]
    return min(pts, key=lambda ps: abs(ps[0].value - value))[0].state


def jump(points: Sequence[SweepPoint]) -> dict[str, float] | None:
    """The largest change of length between consecutive converged sweep points: the interval
    [value_before, value_after] and the lengths on either side (nm)."""
    ok = [p for p in points if p.state is not None]
    if len(ok) < 2:
        return None
    dl = [abs(b.state.length_nm - a.state.length_nm) for a, b in zip(ok, ok[1:], strict=False)]
    k = int(np.argmax(dl))
    a, b = ok[k], ok[k + 1]
    return {"value_before": a.value, "value_after": b.value,
            "length_before_nm": a.state.length_nm, "length_after_nm": b.state.length_nm,
            "jump_nm": b.state.length_nm - a.state.length_nm}


@dataclass(frozen=True)
class Series:
    """One series of a panel: the traced curve, the natural sweep over the same range and the
    states exactly at the range ends."""

    name: str
    panel: str
    analysis: CurveAnalysis
    points: tuple[SweepPoint, ...]
    ends: tuple[tuple[Solution, str, bool], ...] = ()

    def rows(self) -> list[dict]:
        an = self.analysis
        return (curve_rows(an, self.panel, self.name, self.ends)
                + sweep_rows(self.points, an.problem.base, an.problem.param, self.panel,
                             self.name, an))

    def meta(self) -> dict:
        """Folds / transition / bistable window / Maxwell point of the curve, the largest jump
        of the sweep and the behaviour (:func:`behaviour`)."""
        s = curve_summary(self.analysis)
        return {"series": self.name, "panel": self.panel,
                **{k: s[k] for k in ("folds", "transition", "bistable", "maxwell", "n_points",
                                     "seconds", "complete", "stop_reason")},
                "behaviour": behaviour(self.analysis), "sweep_jump": jump(self.points),
                "sweep_failed": sum(not p.converged for p in self.points),
                "sweep_restarted": sum(p.restarted for p in self.points)}


def run_series(base: Params, param: str, lo: float, hi: float, sweep_values: Sequence[float],
               settings: SolverSettings, panel: str, name: str | None = None) -> Series:
    """Trace + analyse the curve of ``param`` over [lo, hi] and run the natural sweep through
    ``sweep_values`` (in the given order) at the same fixed parameters."""
    with progress.stage(f"({panel}) {name or param}", count=False):
        an = membrane.traced(base, param, lo, hi, settings)
        points = natural_sweep(base, param, sweep_values, settings,
                               start_guess(an, sweep_values), an)
        return Series(name or "", panel, an, tuple(points), range_ends(an, settings))


def range_ends(an: CurveAnalysis, settings: SolverSettings
               ) -> tuple[tuple[Solution, str, bool], ...]:
    """The states exactly at lo and hi of the traced range, each solved warm from the nearest
    traced point inside the range (same branch): the trace itself starts at the dome end and
    stops one length step past the tube end, which near a long tube can be far in the
    parameter. Returned with that point's branch label and stability."""
    br = an.branch
    inside = [i for i, p in enumerate(br.points) if br.lo <= p.value <= br.hi]
    out = []
    for edge in (br.lo, br.hi):
        if not inside:
            break
        i = min(inside, key=lambda j: abs(br.points[j].value - edge))
        if math.isclose(br.points[i].value, edge, rel_tol=1e-9):
            continue
        try:
            sol = equilibrium(an.problem.at(edge), br.points[i].state, settings)
        except SolveError:
            continue
        out.append((sol, branch_of(an, sol), bool(an.stable[i])))
    return tuple(out)


def jump_states(an: CurveAnalysis, settings: SolverSettings, factor: float = 1.15,
                bracket: tuple[float, float] | None = None
                ) -> tuple[tuple[str, float, Solution], ...]:
    """The states on either side of the transition of a curve, coming from the dome side:
    ``(role, value, solution)`` for role ``before`` and ``after``.

    At a fold (``transition.kind == "fold"``): the dome state at the fold (the last state
    before the jump) and the tube-branch state at the same parameter value (where a natural
    sweep lands). Without a fold: the states at the ends of ``bracket`` (the paper's bracket
    of the transition: ``before`` at its dome-side end) when given, else at the steepest
    point's value times / divided by ``factor``; each solved warm from the nearest traced
    point. Empty when the curve has no transition.
    """
    t = an.transition
    if t is None:
        return ()
    if t.kind == "fold":
        # before: the refined fold state itself (an exact solution there); after: the
        # tube-branch state at the same value
        tube = nearest(an, t.value, int(an.segment.max()))
        try:
            after = equilibrium(an.problem.at(t.value), tube, settings)
        except SolveError:
            return (("before", t.value, t.fold.state),)
        return (("before", t.value, t.fold.state), ("after", t.value, after))
    out = []
    for role, value in zip(("before", "after"), _sides(an, factor, bracket), strict=True):
        try:
            sol = equilibrium(an.problem.at(value), nearest(an, value), settings)
        except SolveError:
            continue
        out.append((role, value, sol))
    return tuple(out)


def _sides(an: CurveAnalysis, factor: float, bracket: tuple[float, float] | None
           ) -> tuple[float, float]:
    """The (dome side, tube side) values of the shapes of a curve without a fold."""
    dome_side = an.problem.dome_side
    if bracket is not None:
        lo, hi = sorted(bracket)
        return (hi, lo) if dome_side > 0 else (lo, hi)
    value = an.transition.value
    return value * factor ** dome_side, value / factor ** dome_side


def jump_reading(an: CurveAnalysis, states) -> dict:
    """The sidecar record of a shapes panel: the curve's transition and behaviour and the two
    states shown (role, parameter value, length, overhang)."""
    return {"transition": describe_transition(an), "behaviour": behaviour(an),
            "shapes": [{"role": r, "value": v, "length_nm": sol.length_nm,
                        "overhang": sol.overhang} for r, v, sol in states]}


def shape_note(an: CurveAnalysis, factor: float = 1.15,
               bracket: tuple[float, float] | None = None, source: str = "the paper's") -> str:
    """Legend title of a shapes panel: what the two shapes are."""
    t = an.transition
    q = parameter(an.problem.param)
    if t is None:
        return "no transition in range"
    if t.kind == "fold":
        return f"at the fold {q.symbol} = {t.value:.5g} {q.unit}: dome at the fold (dashed), " \
            "tube at the same value (solid)"
    before, after = _sides(an, factor, bracket)
    where = (f"at {source} bracket ends {before:g} / {after:g} {q.unit}" if bracket is not None
             else f"at x and / {factor:g} of it")
    return (f"no fold (steepest at {q.symbol} = {t.value:.4g} {q.unit}): shapes {where}, "
            "dome side dashed, tube side solid")
