"""What the figure modules share: the one sweep entry point, traced series, tidy rows with one
branch vocabulary, states either side of a jump, shapes, and the panels that draw them.

Nothing here knows the model equations: it calls :mod:`replicate.membrane` (the continuation
core applied to the membrane) and reads :class:`~replicate.solver.Solution` objects.

Tidy curve tables (Figs 6, 7, S1, ``models``, ``continue``): one row per point with ``panel``,
``kind`` (``sweep`` | ``curve`` | ``fold`` | ``steepest``), ``series`` (the legend label),
``swept`` (the parameter on the x axis), the four physical parameters (units in the names),
length, radius, E and E/kappa, ``overhang`` (the paper's tube criterion, see
:attr:`Solution.overhang`; missing on the steepest point and failed points), and:

* ``branch``: one vocabulary in every output (:data:`BRANCHES`): ``dome`` / ``unstable`` /
  ``tube`` for states (by the folds of the traced curve; on a curve without folds by the
  state's shape: a tube is at least ``TUBE_ASPECT`` radii long), ``fold`` for fold rows (and
  the refined fold states among the curve rows), empty for the steepest point (a point of the
  curve, not a state) and for failed points;
* ``extremum``: for fold rows ``min`` / ``max`` of the parameter along the curve, else empty;
* ``stable``: curve rows True/False by the fold rule (dome end stable, each fold flips it);
* ``direction`` (+1 / -1 for sweep rows, 0 otherwise), ``converged``, ``restarted`` (the point
  was not reached by warm steps: a jump past a fold or a move off the unstable branch) and
  ``reason``. A failed sweep point keeps its row with converged = False and the reason; its
  numbers are missing (empty cells).

Curve rows span exactly the traced range (see :func:`curve_rows`). The plotting helpers draw
these tables; :func:`place_legends` then moves every legend to a place where it covers no data
(:func:`covered` is the check the tests apply).
"""

from __future__ import annotations

import math
from collections.abc import Collection, Sequence
from dataclasses import dataclass, replace

import numpy as np
import pandas as pd

from .. import drawing, membrane, progress
from ..continuation import CurveAnalysis, SweepPoint, segment_at
from ..membrane import equilibrium
from ..model import LAM, Params, R, Z
from ..parameters import NAMES, columns, parameter
from ..solver import DERIVED, Solution, SolveError, SolverSettings

#: Half-width (nm) of the central r-z view of the shape panels; the inset shows the domain.
VIEW_HALF_WIDTH_NM = 250.0

#: Wall-time cap (s) of one solve_bvp call in figure sweeps: a safety net only, far above any
#: converging solve even on a loaded machine (a cap that converging solves can hit would make
#: the figures depend on the machine load).
SOLVE_SECONDS_CAP = 30.0

#: A state counts as a tube when its length is at least this many radii (l >= 2 diameters).
TUBE_ASPECT = 4.0

#: The branch labels of every output: states on the dome side, the unstable middle branch, a
#: stable branch between two unstable ones (curves with four folds), the tube side; fold rows.
BRANCHES = ("dome", "unstable", "intermediate", "tube", "fold")


# ---------------------------------------------------------------- sweeps


def sweep(base: Params, param: str, values: Sequence[float], settings: SolverSettings,
          guess: Solution | None = None, curve: CurveAnalysis | None = None,
          min_step_fraction: float = 1.0 / 4) -> list[SweepPoint]:
    """The figures' natural sweep: warm-started through ``values`` in order (the paper's
    protocol, :func:`replicate.membrane.natural_sweep`), jumping past folds (to the other stable
    branch of ``curve`` when given) and correcting landings on its unstable branch; a value
    that cannot be solved keeps its failed point with the reason and the sweep goes on cold.
    A failed warm step is bisected down to ``min_step_fraction`` of the gap before the sweep
    jumps. Unless ``settings`` caps it, one solve may take at most ``SOLVE_SECONDS_CAP`` s."""
    if settings.max_seconds is None:
        settings = replace(settings, max_seconds=SOLVE_SECONDS_CAP)
    return membrane.natural_sweep(base, param, values, settings, guess=guess, curve=curve,
                                  stop_on_failure=False, min_step_fraction=min_step_fraction)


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


def unstable_length(curve: CurveAnalysis, length_nm: float) -> bool:
    """Whether a state of this length lies on an unstable part of the curve (fold rule)."""
    return segment_at(curve.folds, length_nm) % 2 == 1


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


# ---------------------------------------------------------------- per-state quantities


def tube_tension_pN_per_nm(sol: Solution) -> float:
    """Tension lambda (pN/nm) inside the tube: the arclength-weighted mean of lambda over the
    near-vertical band where Solution.radius_nm averages r (:meth:`Solution.band_mean`).

    lambda is piecewise constant (it changes only where the coat profiles change), so this is
    the tension of the coated cylinder between the cap and the coat edge.
    """
    return sol.params.tension_scale * sol.band_mean(LAM)


def is_tube(sol: Solution) -> bool:
    """Whether a state is a tube: at least ``TUBE_ASPECT`` radii long."""
    return sol.length_nm >= TUBE_ASPECT * sol.radius_nm


def state_values(sol: Solution | None) -> dict:
    """The derived quantities of one state and its ``overhang`` (the paper's tube criterion,
    :attr:`Solution.overhang`); missing (NaN / None) for a state that did not converge."""
    if sol is None:
        return {**dict.fromkeys(DERIVED, math.nan), "overhang": None}
    return {**sol.derived(), "overhang": sol.overhang}


def summary_row(sol: Solution | None, reason: str = "") -> dict:
    """Length, radius, energy and overhang of one state (missing when it did not converge)."""
    return {
        **state_values(sol),
        "n_nodes": sol.n_nodes if sol else 0,
        "converged": sol is not None,
        "reason": reason,
    }


def meridian(sol: Solution, n: int = 400) -> pd.DataFrame:
    """The meridian resampled at ``n`` points uniform in arclength: arclength, r, z (nm)."""
    s = sol.arclength_nm
    grid = np.linspace(0.0, s[-1], n)
    y = sol(np.interp(grid, s, sol.a))
    return pd.DataFrame({"arclength_nm": grid, "r_nm": sol.params.r0 * y[R],
                         "z_nm": -sol.params.r0 * y[Z]})


def steepest_rise(x: np.ndarray, y: np.ndarray) -> dict[str, float]:
    """Where y(x) rises fastest between neighbouring points (x sorted): the interval, its slope
    dy/dx and its midpoint. Used to locate a change of regime (a knee or a jump)."""
    order = np.argsort(x)
    x, y = np.asarray(x)[order], np.asarray(y)[order]
    slope = np.diff(y) / np.diff(x)
    i = int(np.argmax(slope))
    lo, hi = i, i + 1
    return {"x_low": float(x[lo]), "x_high": float(x[hi]), "x_mid": float(0.5 * (x[lo] + x[hi])),
            "y_low": float(y[lo]), "y_high": float(y[hi]), "y_mid": float(0.5 * (y[lo] + y[hi])),
            "slope": float(slope[i]), "median_slope": float(np.median(slope))}


def domain_radius_nm(p: Params) -> float:
    """Radius (nm) of the flat domain of area ``p.domain_area``."""
    return math.sqrt(p.domain_area / math.pi)


# ---------------------------------------------------------------- branches and curve tables


def branch_label(segment: int, n_segments: int) -> str:
    """The branch of a state on segment ``segment`` of a curve with ``n_segments`` segments
    (folds + 1): dome (first), tube (last), unstable (odd), intermediate (even inner)."""
    if segment == 0:
        return "dome"
    if segment == n_segments - 1:
        return "tube"
    return "unstable" if segment % 2 else "intermediate"


def branch_of(an: CurveAnalysis, state: Solution) -> str:
    """The branch label of a state on the curve ``an``: by the curve's folds (its segment);
    on a curve without folds, by the state's shape (tube if :func:`is_tube`, else dome)."""
    if an.folds:
        return branch_label(segment_at(an.folds, state.length_nm), len(an.folds) + 1)
    return "tube" if is_tube(state) else "dome"


def curve_table(an: CurveAnalysis) -> pd.DataFrame:
    """Every traced point: parameter (units in the name), length, radius, E, E/kappa,
    overhang, grand potential G, stable flag (fold rule), branch label (the refined fold
    states: ``fold``) and, when computed, the smallest second variation."""
    param = parameter(an.problem.param)
    fold_states = {id(f.state) for f in an.folds}
    rows = []
    for i, p in enumerate(an.branch.points):
        s = p.state
        rows.append({
            param.column: p.value,
            **state_values(s),
            "grand_potential_pN_nm": an.problem.potential(s),
            "stable": bool(an.stable[i]),
            "branch": "fold" if id(s) in fold_states else branch_of(an, s),
            "second_variation_min": an.second_variation[i],
        })
    df = pd.DataFrame(rows)
    if np.isnan(an.second_variation).all():
        df = df.drop(columns="second_variation_min")
    return df


def curve_summary(an: CurveAnalysis) -> dict:
    """Folds, transition, bistable window and Maxwell point of a curve (JSON, lengths in nm)."""
    t = an.transition
    return {
        "param": an.problem.param,
        "folds": [{"param": an.problem.param, "value": f.value, "length_nm": f.height,
                   "kind": f.kind} for f in an.folds],
        "transition": None if t is None else {"value": t.value, "kind": t.kind,
                                              "length_nm": t.height},
        "bistable": None if an.bistable is None else list(an.bistable),
        "maxwell": an.maxwell,
        "n_points": len(an.branch.points),
        "n_solves": an.n_solves,
        "seconds": an.seconds,
        "complete": an.branch.complete,
        "stop_reason": an.branch.stop_reason,
    }


def describe_transition(an: CurveAnalysis) -> dict | None:
    """The transition as a JSON record (value, kind, length) or ``None``."""
    t = an.transition
    return None if t is None else {"value": t.value, "kind": t.kind, "length_nm": t.height}


def _row(head: dict, kind: str, params: Params, values: dict, branch: str, **rest) -> dict:
    return {**head, "kind": kind, **columns(params), **values, "branch": branch,
            "extremum": rest.pop("extremum", ""), "stable": rest.pop("stable", None),
            "direction": rest.pop("direction", 0), "converged": rest.pop("converged", True),
            "restarted": rest.pop("restarted", False), "reason": rest.pop("reason", "")}


def sweep_rows(points: Sequence[SweepPoint], base: Params, param: str, panel: str, series: str,
               curve: CurveAnalysis | None = None) -> list[dict]:
    """Rows (kind ``sweep``) of a natural sweep of ``param``; branches from ``curve`` when
    given, else by the tube criterion (:func:`is_tube`)."""
    head = {"panel": panel, "series": series, "swept": param}
    rows = []
    for p in points:
        s = p.state
        values = state_values(s)
        branch = "" if s is None else (branch_of(curve, s) if curve is not None
                                       else "tube" if is_tube(s) else "dome")
        rows.append(_row(head, "sweep", base.with_(**{param: p.value}), values, branch,
                         direction=p.direction, converged=p.converged, restarted=p.restarted,
                         reason=p.reason))
    return rows


def curve_rows(an: CurveAnalysis, panel: str, series: str,
               ends: Sequence[tuple[Solution, str, bool]] = ()) -> list[dict]:
    """Rows of a traced curve (kind ``curve``) inside its range [lo, hi], its folds (``fold``)
    and, on a curve without folds, its point of steepest change (``steepest``; values
    interpolated in length, overhang missing: it is a point of the curve, not a state).
    ``ends``: extra states exactly at the ends of the range (see :func:`range_ends`) with their
    branch label and stability. The trace runs one length step past the tube end of its range,
    which in the parameter can be far; those points are left out, so the rows span exactly
    the range the figure states (every fold is kept: the labels follow from them)."""
    param = an.problem.param
    table = curve_table(an)
    head = {"panel": panel, "series": series, "swept": param}
    rows = [_row(head, "curve", sol.params, state_values(sol), branch, stable=stable)
            for sol, branch, stable in ends]
    br = an.branch
    for p, (_, t) in zip(br.points, table.iterrows(), strict=True):
        if in_range(p.value, br.lo, br.hi):
            rows.append(_row(head, "curve", p.state.params, state_values(p.state), t["branch"],
                             stable=bool(t["stable"])))
    h = table["length_nm"].to_numpy()
    marks = [("fold", "fold", f.kind, f.value, f.height, f.state.overhang) for f in an.folds]
    t = an.transition
    if t is not None and t.kind == "steepest" and behaviour(an) == "continuous":
        marks.append(("steepest", "", "", t.value, t.height, None))
    base = an.problem.base
    for kind, branch, extremum, value, length, overhang in marks:
        interp = {k: float(np.interp(length, h, table[k])) for k in DERIVED if k != "length_nm"}
        rows.append(_row(head, kind, base.with_(**{param: value}),
                         {"length_nm": length, **interp, "overhang": overhang}, branch,
                         extremum=extremum))
    return rows


def in_range(value: float, lo: float, hi: float, rel: float = 1e-9) -> bool:
    """Whether ``value`` lies in [lo, hi] (to ``rel`` relative: the range ends as solved)."""
    return lo * (1 - rel) <= value <= hi * (1 + rel)


def tidy(rows: list[dict]) -> pd.DataFrame:
    """The figure table from rows (column order fixed; missing numbers are NaN)."""
    df = pd.DataFrame(rows)
    lead = ["panel", "kind", "series", "swept", *(parameter(k).column for k in NAMES)]
    return df[lead + [c for c in df.columns if c not in lead]]


def behaviour(an: CurveAnalysis) -> str:
    """What the curve does over its range: ``snapthrough`` (a fold in range), ``continuous``
    (no fold, domes and tubes in range and an interior steepest point), ``tubes throughout`` /
    ``domes throughout`` (every traced point in range is / is not a tube, :func:`is_tube`; a
    steepest point there is only a bend of the curve), or ``gradual`` (dome to tube with the
    steepest change at an end of the range)."""
    t = an.transition
    if t is not None and t.kind == "fold":
        return "snapthrough"
    if an.folds:
        return "folds outside the range"
    br = an.branch
    pts = [p.state for p in br.points if br.lo <= p.value <= br.hi] \
        or [p.state for p in br.points]
    tube = [is_tube(s) for s in pts]
    if all(tube):
        return "tubes throughout"
    if not any(tube):
        return "domes throughout"
    return "continuous" if t is not None else "gradual"


# ---------------------------------------------------------------- series: curve + sweep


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
        an = membrane.curve(base, param, lo, hi, settings)
        points = sweep(base, param, sweep_values, settings, start_guess(an, sweep_values), an)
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


# ---------------------------------------------------------------- states either side of a jump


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


def jump_shape_rows(states, panel: str, param: str, note: str, n: int = 400) -> pd.DataFrame:
    """Shapes table rows for :func:`jump_states` output: panel, role (before / after), swept
    parameter, note (what the two states are), parameters, length, overhang and the
    meridian."""
    frames = []
    for role, _, sol in states:
        head = {"panel": panel, "role": role, "swept": param, "note": note,
                **columns(sol.params), "length_nm": sol.length_nm, "overhang": sol.overhang}
        frames.append(meridian(sol, n).assign(**head))
    if not frames:
        return pd.DataFrame()
    df = pd.concat(frames, ignore_index=True)
    lead = ["panel", "role", "swept", "note", *(parameter(k).column for k in NAMES), "length_nm",
            "overhang"]
    return df[lead + [c for c in df.columns if c not in lead]]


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


def concat_shapes(shapes: list[pd.DataFrame]) -> pd.DataFrame:
    """The non-empty shape tables stacked (an empty table with a ``panel`` column if none)."""
    nonempty = [s for s in shapes if not s.empty]
    return pd.concat(nonempty, ignore_index=True) if nonempty else pd.DataFrame({"panel": []})


# ---------------------------------------------------------------- plotting


def _flag(col: pd.Series) -> np.ndarray:
    return col.astype(str).str.lower().eq("true").to_numpy()


def flag(value: object) -> bool:
    """A boolean cell as a table read back from CSV holds it (True, 'True', False, NaN...)."""
    return str(value).lower() == "true"


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """(start, stop) of maximal runs of equal values in ``mask``."""
    edges = [0, *(np.nonzero(np.diff(mask.astype(int)))[0] + 1), mask.size]
    return list(zip(edges[:-1], edges[1:], strict=True))


def draw_series(ax, table: pd.DataFrame, x: str, y: str, color, series_label: str,
                xscale: float = 1.0, yscale: float = 1.0, markers: dict | None = None,
                xrange: tuple[float, float] | None = None) -> set[str]:
    """One series of a panel: curve (stable solid, unstable dashed), folds (open circles),
    steepest point (cross) and sweep points (small filled markers, by direction). With
    ``xrange`` the curve and its marks are drawn only inside it (outputs written before the
    rows were clipped to the range hold trace points past it). Returns the styles drawn (keys
    of :data:`CURVE_STYLES`)."""
    markers = markers or {1: "^", -1: "v", 0: "o"}
    drawn: set[str] = set()
    if xrange is not None:
        xv = table[x].astype(float) * xscale
        table = table[(xv >= xrange[0] * (1 - 1e-9)) & (xv <= xrange[1] * (1 + 1e-9))]
    curve = table[table["kind"] == "curve"].sort_values("length_nm")
    labelled = False
    if not curve.empty:
        stable = _flag(curve["stable"])
        xs, ys = curve[x].astype(float) * xscale, curve[y].astype(float) * yscale
        for a, b in _runs(stable):
            # overlap one point so the solid and dashed parts join up
            lo, hi = max(a - 1, 0) if not stable[a] else a, min(b + 1, stable.size)
            ax.plot(xs.iloc[lo:hi], ys.iloc[lo:hi], color=color, lw=1.2,
                    ls="-" if stable[a] else "--", label=None if labelled else series_label)
            labelled = True
            drawn.add("stable" if stable[a] else "unstable")
    for kind in ("fold", "steepest"):
        m = table[table["kind"] == kind]
        if not m.empty:
            ax.plot(m[x].astype(float) * xscale, m[y].astype(float) * yscale, ls="none",
                    color=color, zorder=5, **CURVE_STYLES[kind][1])
            drawn.add(kind)
    pts = table[(table["kind"] == "sweep") & _flag(table["converged"])]
    for direction, marker in markers.items():
        d = pts[pts["direction"].astype(int) == direction]
        if not d.empty:
            ax.plot(d[x].astype(float) * xscale, d[y].astype(float) * yscale, ls="none",
                    marker=marker, ms=3, color=color, alpha=0.8, zorder=6,
                    label=None if labelled else series_label)
            labelled = True
    return drawn


def curve_panel(ax, table: pd.DataFrame, panel: str, y: str, ylabel: str, log_x: bool = False,
                xscale: float = 1.0, xlabel: str | None = None, markers: dict | None = None,
                x: str | None = None, legend_loc: str | None = "upper left",
                styles: bool = True) -> set[str]:
    """All series of one l(param) or E(param) panel, with a legend of series and (``styles``)
    the curve symbols that occur (no legend with ``legend_loc=None``; :func:`place_legends`
    moves it off the data); ``x``: the column on the x axis (default: the swept parameter's).
    Returns the curve styles drawn (keys of :data:`CURVE_STYLES`), e.g. for
    :func:`figure_legend`."""
    sub = table[table["panel"] == panel]
    drawn: set[str] = set()
    if sub.empty:
        ax.text(0.5, 0.5, "no data", transform=ax.transAxes, ha="center")
        return drawn
    param = sub["swept"].iloc[0]
    x = x or parameter(param).column
    swept = sub.loc[sub["kind"] == "sweep", x].astype(float) * xscale
    xrange = (float(swept.min()), float(swept.max())) if swept.size else None
    for i, (series, g) in enumerate(sub.groupby("series", sort=False)):
        drawn |= draw_series(ax, g, x, y, f"C{i}", series, xscale, markers=markers,
                             xrange=xrange)
    if log_x:
        ax.set_xscale("log")
        from matplotlib.ticker import NullFormatter, ScalarFormatter

        if swept.size and swept.max() / swept.min() < 50:  # short log range: plain numbers
            ax.xaxis.set_major_formatter(ScalarFormatter())
            ax.xaxis.set_minor_formatter(NullFormatter())
            ax.set_xticks(sorted(set(np.round(swept.iloc[[0, -1]].tolist(), 6))
                                 | set(ticks(swept.min(), swept.max()))))
    if swept.size:  # the traced curve ends one step past the swept range: clip there
        lo, hi = float(swept.min()), float(swept.max())
        pad = (hi / lo) ** 0.03 if log_x else 0.03 * (hi - lo)
        ax.set_xlim((lo / pad, hi * pad) if log_x else (lo - pad, hi + pad))
    ax.set_xlabel(xlabel or parameter(param).label)
    ax.set_ylabel(ylabel)
    handles, labels = ax.get_legend_handles_labels()
    style_handles, style_labels = style_legend(drawn if styles else ())
    if legend_loc is not None:
        ax.legend(handles + style_handles, labels + style_labels, fontsize=6, loc=legend_loc)
    return drawn


#: The symbols of a traced curve: key -> (legend label, line style). Stability is the fold
#: rule's (:attr:`CurveAnalysis.stable`): the dome end stable, each fold flips it.
CURVE_STYLES: dict[str, tuple[str, dict]] = {
    "stable": ("traced, stable", {"ls": "-"}),
    "unstable": ("traced, unstable (fold rule)", {"ls": "--"}),
    "fold": ("fold", {"marker": "o", "mfc": "white", "ms": 5, "mew": 1.2}),
    "steepest": ("steepest (no fold)", {"marker": "x", "ms": 6, "mew": 1.4}),
}


def style_legend(drawn: Collection[str]) -> tuple[list, list[str]]:
    """Legend handles and labels (black) of the curve styles that occur in a panel."""
    from matplotlib.lines import Line2D

    keys = [k for k in CURVE_STYLES if k in drawn]
    handles = [Line2D([], [], color="k", **({"ls": "none"} | CURVE_STYLES[k][1])) for k in keys]
    return handles, [CURVE_STYLES[k][0] for k in keys]


def transition_figure(data, rows: Sequence[tuple[str, str, str]], log_x: bool, title: str):
    """Figs 6 and 7: per row, the shapes either side of a transition (:func:`shapes_panel`)
    and the l and E curves of one panel of the table (:func:`curve_panel`), one series legend
    per row (in the l or the E panel, wherever it covers no data), the curve symbols below the
    panels and, after ``title``, the stability rule. ``rows``: (shapes panel, its title,
    curve panel)."""
    t, shapes = data.table, data.extra["shapes"]
    fig, axes = drawing.figure(len(rows), 3, (11.0, 3.9 * len(rows)))
    drawn: set[str] = set()
    for ax, (shape_key, shape_title, key) in zip(axes, rows, strict=True):
        shapes_panel(ax[0], shapes, shape_key, shape_title)
        drawn |= curve_panel(ax[1], t, key, "length_nm", "tube length l (nm)", log_x=log_x,
                             styles=False)
        drawn |= curve_panel(ax[2], t, key, "energy_pN_nm", "bending energy E (pN nm)",
                             log_x=log_x, legend_loc=None)
    model = data.meta.get("conditions", {}).get("model", "")
    fig.suptitle(f"{title}\n{stability_note([model])}", fontsize=8)
    figure_legend(fig, drawn)
    place_legends(fig, shared=[ax[1:] for ax in axes])
    return fig


def figure_legend(fig, drawn: Collection[str], handles: Sequence = (),
                  labels: Sequence[str] = ()) -> None:
    """A legend for the whole figure below its panels: ``handles`` / ``labels`` and the curve
    symbols ``drawn`` (those that occur in the figure), in one row."""
    style_handles, style_labels = style_legend(drawn)
    entries = [*labels, *style_labels]
    if entries:
        fig.legend([*handles, *style_handles], entries, loc="outside lower center",
                   ncols=len(entries), fontsize=7)


def stability_note(models: Collection[str]) -> str:
    """The caption's sentence on what marks a branch unstable, for the models shown."""
    note = "stable / unstable by the fold rule (dome end stable, each fold flips it)"
    if "published" in models:
        note += "; published states are not equilibria of the energy: no energy test backs it"
    return note


def ticks(lo: float, hi: float) -> list[float]:
    """Doubling ticks 21, 42, 84, ... (or 1, 2, 4, ...) inside [lo, hi]."""
    start = lo if lo > 0 else 1.0
    out, v = [], start
    while v <= hi * (1 + 1e-9):
        out.append(round(v, 6))
        v *= 2
    return out


def wrap(text: str, width: int) -> str:
    import textwrap

    return "\n".join(textwrap.wrap(text, width))


def shapes_panel(ax, shapes: pd.DataFrame, panel: str, title: str, half_width: float = 200.0
                 ) -> None:
    """Shapes before (dashed) and after (solid) a jump in the r-z plane (nm)."""
    sub = shapes[shapes["panel"] == panel] if not shapes.empty else shapes
    if sub.empty:
        ax.text(0.5, 0.5, "no transition in range", transform=ax.transAxes, ha="center")
        ax.set_title(title, loc="left", fontweight="bold")
        return
    for role, g in sub.groupby("role", sort=False):
        q = parameter(str(g["swept"].iloc[0]))
        text = f"{role}: {q.legend(float(g[q.column].iloc[0]))}"
        drawing.draw_shape(ax, g["r_nm"].to_numpy(), g["z_nm"].to_numpy(),
                          ls="--" if role == "before" else "-",
                          color="C3" if role == "before" else "C0",
                          label=f"{text}, l = {float(g['length_nm'].iloc[0]):.0f} nm")
    top = max(150.0, 1.6 * float(sub["z_nm"].max()))
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlim(-half_width, half_width)
    ax.set_ylim(-20.0, top)
    ax.legend(fontsize=5.5, loc="upper center", title=wrap(str(sub["note"].iloc[0]), 48),
              title_fontsize=5.5)
    ax.set_title(title, loc="left", fontweight="bold")


def shape_panel(ax, curves: list[tuple[str, pd.DataFrame]], domain_r_nm: float,
                top_nm: float, half_width: float = VIEW_HALF_WIDTH_NM,
                legend_title: str = "") -> None:
    """Shapes in the r-z plane (nm, equal aspect) in the central view |r| <= half_width,
    0 <= z <= top_nm, with an inset of the whole domain where a dashed rectangle marks the view."""
    from matplotlib.patches import Rectangle

    inset = ax.inset_axes([0.64, 0.70, 0.35, 0.28])
    for label, df in curves:
        drawing.draw_shape(ax, df["r_nm"].to_numpy(), df["z_nm"].to_numpy(), label=label)
        color = ax.lines[-1].get_color()
        for sign in (1, -1):
            inset.plot(sign * df["r_nm"], df["z_nm"], lw=0.6, color=color)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlim(-half_width, half_width)
    ax.set_ylim(-20.0, top_nm)
    inset.set_xlim(-domain_r_nm, domain_r_nm)
    inset.set_ylim(-20.0, top_nm)
    inset.set_aspect("equal", adjustable="box")
    ylim = ax.get_ylim()
    inset.add_patch(Rectangle((-half_width, ylim[0]), 2 * half_width, ylim[1] - ylim[0],
                              fill=False, ls="--", lw=0.6, color="k"))
    inset.set_xticks([])
    inset.set_yticks([])
    inset.set_title(f"whole domain (|r| <= {domain_r_nm:.0f} nm)", fontsize=5, pad=2.5)
    ax.legend(loc="upper left", fontsize=6, title=legend_title, title_fontsize=6)


# ---------------------------------------------------------------- legends and insets off the data

#: Where a legend may go when its own place covers data, in this order.
LEGEND_LOCS = ("upper left", "upper right", "lower left", "lower right", "center left",
               "center right", "upper center", "lower center")

#: Margin (pixels) kept between a legend or inset and the data points it must not cover.
CLEARANCE_PX = 3.0


def data_fractions(ax, step: float = 0.004) -> np.ndarray:
    """Where ``ax`` draws data, in axes fractions, shape (n, 2): the vertices of its lines in
    data coordinates (with points every ``step`` along drawn segments) and its scatter points;
    only the part inside the axes. Guides in axes coordinates (axvline, axhline, spans) are not
    data. Independent of the figure layout (the limits fix it)."""
    ax.get_xlim(), ax.get_ylim()  # settle pending autoscaling
    to_axes = ax.transData + ax.transAxes.inverted()
    parts = []
    for line in ax.get_lines():
        if not line.get_visible() or line.get_transform() is not ax.transData:
            continue
        xy = np.asarray(line.get_xydata(), dtype=float)
        f = to_axes.transform(xy[np.isfinite(xy).all(axis=1)]) if len(xy) else xy
        f = f[np.isfinite(f).all(axis=1)]
        if len(f) > 1 and line.get_linestyle() not in ("None", "none", " ", ""):
            seg = np.diff(f, axis=0)
            n = np.clip(np.ceil(np.hypot(*seg.T) / step), 1, 2000).astype(int)
            i = np.repeat(np.arange(len(seg)), n)
            t = (np.arange(n.sum()) - np.repeat(np.cumsum(n) - n, n)) / np.repeat(n, n)
            f = np.vstack([f[i] + seg[i] * t[:, None], f[-1:]])
        parts.append(f)
    for coll in ax.collections:
        if coll.get_offset_transform() is ax.transData and len(coll.get_offsets()):
            parts.append(to_axes.transform(np.asarray(coll.get_offsets(), dtype=float)))
    if not parts:
        return np.empty((0, 2))
    pts = np.vstack(parts)
    return pts[((pts >= 0) & (pts <= 1)).all(axis=1)]


def _hits(pts: np.ndarray, box: tuple[float, float, float, float], pad: tuple[float, float]
          ) -> int:
    """How many points lie in the box (x0, y0, x1, y1) grown by ``pad`` (axes fractions)."""
    x0, y0, x1, y1 = box
    return int(((pts[:, 0] >= x0 - pad[0]) & (pts[:, 0] <= x1 + pad[0])
                & (pts[:, 1] >= y0 - pad[1]) & (pts[:, 1] <= y1 + pad[1])).sum())


def free_box(ax, size: tuple[float, float], corners: Sequence[tuple[float, float]],
             margin: tuple[float, float] = (0.07, 0.08)) -> list[float]:
    """The first of ``corners`` (lower-left corners, axes fractions) where a box of ``size``,
    grown by ``margin`` on the left and below for its tick labels, covers no data of ``ax``
    (the one covering least if none is clear): the bounds [x0, y0, w, h] of an inset. Call it
    once the limits of ``ax`` are set."""
    pts = data_fractions(ax)
    w, h = size

    def cover(c: tuple[float, float]) -> int:
        return _hits(pts, (c[0] - margin[0], c[1] - margin[1], c[0] + w, c[1] + h),
                     (0.01, 0.01))

    best = min(corners, key=cover)  # min keeps the first of equals: the preferred order
    return [best[0], best[1], w, h]


def _renderer(fig):
    fig.canvas.draw()
    return fig.canvas.get_renderer()


def _obstacles(ax, renderer) -> list:
    """Display boxes a legend of ``ax`` must keep clear of: its insets and texts."""
    boxes = [child.get_tightbbox(renderer) for child in ax.child_axes]
    boxes += [t.get_window_extent(renderer) for t in ax.texts if t.get_text()]
    return [b for b in boxes if b is not None]


def _covers(ax, bbox, renderer, pts: np.ndarray) -> int:
    """Data points of ``ax`` (axes fractions) under the display box ``bbox``, plus one for each
    inset or text it overlaps."""
    frac = bbox.transformed(ax.transAxes.inverted())
    width, height = ax.get_window_extent(renderer).size
    pad = (CLEARANCE_PX / max(width, 1.0), CLEARANCE_PX / max(height, 1.0))
    n = _hits(pts, (frac.x0, frac.y0, frac.x1, frac.y1), pad)
    return n + sum(bbox.overlaps(b) for b in _obstacles(ax, renderer))


def place_legends(fig, outside: bool = False, shared: Sequence[Sequence] = ()) -> None:
    """Move each axes legend of ``fig`` that covers data, an inset or a text of its axes to the
    first place in :data:`LEGEND_LOCS` that covers none. ``shared``: groups of axes that show
    the same series (an l and an E panel): the legend of the first may move to another of the
    group where it fits better. Where no place is clear, the legend goes to the place covering
    least or, with ``outside``, out of the axes on the right (the layout makes room; the other
    legends are placed again). Call it last, once everything is drawn: the layout fixes the
    legends' extent in axes fractions."""
    moved = _place(fig, outside, shared)
    if moved:  # the axes shrank to make room: place the other legends again, inside
        _place(fig, False, shared, skip=moved)


def _place(fig, outside: bool, shared: Sequence[Sequence], skip: Collection[int] = ()
           ) -> set[int]:
    """One pass of :func:`place_legends`; returns the ids of the legends moved out."""
    from matplotlib.legend import Legend

    renderer = _renderer(fig)
    moved: set[int] = set()
    for ax in list(fig.axes):
        leg = ax.get_legend()
        if leg is None or id(leg) in skip:
            continue
        hosts = next((list(g) for g in shared if len(g) and g[0] is ax), [ax])
        cover: dict[tuple[int, str | None], int] = {}
        where = leg._loc
        for h, host in enumerate(hosts):
            if host is not ax:
                leg = _move_legend(leg, host)
            pts = data_fractions(host)
            for loc in (None, *LEGEND_LOCS) if h == 0 else LEGEND_LOCS:  # None: where it is
                if loc is not None:
                    leg._loc = Legend.codes[loc]
                cover[h, loc] = _covers(host, leg.get_window_extent(renderer), renderer, pts)
                if not cover[h, loc]:
                    break
            else:
                continue
            break
        else:
            if outside:
                leg = _move_legend(leg, ax)
                leg._loc = Legend.codes["upper left"]
                leg.set_bbox_to_anchor((1.02, 1.0), ax.transAxes)
                moved.add(id(leg))
            else:  # the least covered place (the first of equals)
                h, loc = min(cover, key=lambda k: cover[k])
                leg = _move_legend(leg, hosts[h])
                leg._loc = where if loc is None else Legend.codes[loc]
    return moved


def _move_legend(leg, host):
    """The legend ``leg`` drawn on the axes ``host`` instead (same entries, size, title)."""
    if leg.axes is host:
        return leg
    kwargs = {"fontsize": leg.texts[0].get_fontsize() if leg.texts else None,
              "title": leg.get_title().get_text() or None, "ncols": leg._ncols,
              "title_fontsize": leg.get_title().get_fontsize()}
    handles, labels = leg.legend_handles, [t.get_text() for t in leg.texts]
    loc = leg._loc
    leg.remove()
    new = host.legend(handles, labels, **kwargs)
    new._loc = loc
    return new


def covered(fig) -> list[str]:
    """What in ``fig`` covers data: for each axes, its legend and each inset that lies over
    data points of the axes (see :func:`data_fractions`), described in one line each; empty
    when nothing does. For tests and for checking a figure by eye."""
    renderer = _renderer(fig)
    found = []
    for ax in fig.axes:
        pts = data_fractions(ax)
        title = ax.get_title(loc="left") or ax.get_title() or ax.get_label()
        leg = ax.get_legend()
        if leg is not None:
            n = _covers(ax, leg.get_window_extent(renderer), renderer, pts)
            if n:
                found.append(f"{title}: legend over {n} data points, insets or texts")
        for child in ax.child_axes:
            box = child.get_tightbbox(renderer).transformed(ax.transAxes.inverted())
            n = _hits(pts, (box.x0, box.y0, box.x1, box.y1), (0.0, 0.0))
            if n:
                found.append(f"{title}: inset over {n} data points")
    return found
