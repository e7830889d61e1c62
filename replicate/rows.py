"""The row schema of the curve tables and the tables built from it.

Tidy curve tables (Figs 6, 7, S1, ``models``, ``continue``): one row per point with ``panel``,
``kind`` (``sweep`` | ``curve`` | ``fold`` | ``steepest``), ``series`` (the legend label),
``swept`` (the parameter on the x axis), the four physical parameters (units in the names),
length, radius, E and E/kappa, ``overhang`` (the paper's tube criterion, see
:attr:`Solution.overhang`; missing on the steepest point and failed points), and:

* ``branch``: :data:`replicate.branches.BRANCHES` (:func:`replicate.branches.branch`); ``fold``
  for fold rows (and the refined fold states among the curve rows), empty for the steepest
  point (a point of the curve, not a state) and for failed points;
* ``extremum``: for fold rows ``min`` / ``max`` of the parameter along the curve, else empty;
* ``stable``: curve rows True/False by the fold rule (dome end stable, each fold flips it);
* ``direction`` (+1 / -1 for sweep rows, 0 otherwise), ``converged``, ``restarted`` (the point
  was not reached by warm steps: a jump past a fold or a move off the unstable branch) and
  ``reason``. A failed sweep point keeps its row with converged = False and the reason; its
  numbers are missing (empty cells).

Curve rows span exactly the traced range (see :func:`curve_rows`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pandas as pd

from .branches import behaviour, branch, branch_of
from .continuation import CurveAnalysis, SweepPoint
from .model import Params, R, Z
from .parameters import NAMES, columns, parameter
from .solver import DERIVED, Solution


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


def domain_radius_nm(p: Params) -> float:
    """Radius (nm) of the flat domain of area ``p.domain_area``."""
    return math.sqrt(p.domain_area / math.pi)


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


def _row(head: dict, kind: str, params: Params, values: dict, label: str, **rest) -> dict:
    return {**head, "kind": kind, **columns(params), **values, "branch": label,
            "extremum": rest.pop("extremum", ""), "stable": rest.pop("stable", None),
            "direction": rest.pop("direction", 0), "converged": rest.pop("converged", True),
            "restarted": rest.pop("restarted", False), "reason": rest.pop("reason", "")}


def sweep_rows(points: Sequence[SweepPoint], base: Params, param: str, panel: str, series: str,
               curve: CurveAnalysis | None = None) -> list[dict]:
    """Rows (kind ``sweep``) of a natural sweep of ``param``; branches by the folds of ``curve``
    when given, else by shape (:func:`replicate.branches.branch`)."""
    head = {"panel": panel, "series": series, "swept": param}
    rows = []
    for p in points:
        s = p.state
        values = state_values(s)
        label = "" if s is None else branch(s.length_nm, s.radius_nm,
                                            curve.folds if curve is not None else ())
        rows.append(_row(head, "sweep", base.with_(**{param: p.value}), values, label,
                         direction=p.direction, converged=p.converged, restarted=p.restarted,
                         reason=p.reason))
    return rows


def curve_rows(an: CurveAnalysis, panel: str, series: str,
               ends: Sequence[tuple[Solution, str, bool]] = ()) -> list[dict]:
    """Rows of a traced curve (kind ``curve``) inside its range [lo, hi], its folds (``fold``)
    and, on a curve without folds, its point of steepest change (``steepest``; values
    interpolated in length, overhang missing: it is a point of the curve, not a state).
    ``ends``: extra states exactly at the ends of the range (see
    :func:`replicate.series.range_ends`) with their branch label and stability. The trace runs
    one length step past the tube end of its range, which in the parameter can be far; those
    points are left out, so the rows span exactly the range the figure states (every fold is
    kept: the labels follow from them)."""
    param = an.problem.param
    table = curve_table(an)
    head = {"panel": panel, "series": series, "swept": param}
    rows = [_row(head, "curve", sol.params, state_values(sol), label, stable=stable)
            for sol, label, stable in ends]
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
    for kind, label, extremum, value, length, overhang in marks:
        interp = {k: float(np.interp(length, h, table[k])) for k in DERIVED if k != "length_nm"}
        rows.append(_row(head, kind, base.with_(**{param: value}),
                         {"length_nm": length, **interp, "overhang": overhang}, label,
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


def jump_shape_rows(states, panel: str, param: str, note: str, n: int = 400) -> pd.DataFrame:
    """Shapes table rows for the output of :func:`replicate.series.jump_states`: panel, role
    (before / after), swept parameter, note (what the two states are), parameters, length,
    overhang and the meridian."""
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


def concat_shapes(shapes: list[pd.DataFrame]) -> pd.DataFrame:
    """The non-empty shape tables stacked (an empty table with a ``panel`` column if none)."""
    nonempty = [s for s in shapes if not s.empty]
    return pd.concat(nonempty, ignore_index=True) if nonempty else pd.DataFrame({"panel": []})
