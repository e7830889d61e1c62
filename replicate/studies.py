"""Targeted computations that no figure makes, for questions the paper's claims raise.

Each function takes the solver settings and returns plain results (tables, records); nothing
here reads or writes outputs. The claims ledger (:mod:`replicate.ledger`) runs them for the
model a figure was not run with, and for checks no figure needs:

* :func:`variational_grid`: the variational model on Fig 3's six panels, a lambda0 grid at
  kappa 42 that also samples Fig 4 (the lambda-tilde scaling) and Fig 8's three planes;
* :func:`fold_curves`: the variational fold curves of Fig 8's two planes with D0;
* :func:`published_cusp`: where the published model's lambda0 folds are born (kappa 168);
* :func:`fig7_curves`: the variational l(D0) and l(coat) curves of Fig 7 (traced, no sweeps);
* :func:`domain_study`: tube length against the domain size, both models.

The curve and row helpers come from :mod:`replicate.series`, :mod:`replicate.rows` and
:mod:`replicate.branches` (what the figures compute with), so that a table made here has the
columns of the figure it stands in for.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import pandas as pd

from . import membrane
from .branches import behaviour
from .continuation import CurveAnalysis, SweepPoint
from .figures import fig5, fig7
from .figures.shapes import SHAPE_PANELS
from .foldcurve import FoldCurve, find_cusp, fold_curve
from .membrane import equilibrium
from .model import LAM, ModelVariant, Params, R
from .parameters import columns, parameter
from .rows import curve_rows, curve_summary, tidy
from .series import jump_reading, jump_states, nearest
from .solver import Guess, Solution, SolveError, SolverSettings, solve

MODELS: tuple[ModelVariant, ...] = ("published", "variational")
#: Paper-range states of the stress command's independence checks (pole offset, domain size)
#: and of :func:`domain_study`: a dome, a tube, a stiff low-tension tube.
INDEPENDENCE_STATES: dict[str, Params] = {
    "dome": Params(lambda0=0.05),
    "tube": Params(lambda0=0.002),
    "stiff-low-tension": Params(kappa=336, lambda0=0.001, d0=0.02, coat_area=62832),
}
#: lambda0 (pN/nm) of the variational grid: Fig 3's 0.1 / 0.01 / 0.001 and, at kappa 42, the
#: lambda0 equivalent to Fig 4's kappa 21 / 42 / 168 at lambda0 0.01 (0.02 / 0.01 / 0.0025).
GRID_LAMBDA0 = (0.1, 0.04, 0.02, 0.01, 0.005, 0.0025, 0.001)
GRID_KAPPA = 42.0
#: Half width (1/nm) of the D0 window traced around a fold pair (fig7's own window).
D0_WINDOW = fig7.D0_WINDOW


def protocol_state(an: CurveAnalysis, value: float, settings: SolverSettings) -> Solution:
    """The state a natural sweep from the dome side reaches at ``value`` on the traced curve
    ``an``: the stable segment nearest the dome end whose values cover ``value``, solved warm
    from its traced point nearest in value."""
    seg = np.asarray(an.segment)
    vals = np.array([p.value for p in an.branch.points])
    for s in sorted(set(seg.tolist())):
        on = seg == s
        if not an.stable[np.argmax(on)]:
            continue
        lo, hi = vals[on].min(), vals[on].max()
        if lo * (1 - 1e-9) <= value <= hi * (1 + 1e-9):
            return equilibrium(an.problem.at(value), nearest(an, value, int(s)), settings)
    raise SolveError(an.problem.at(value), "value outside the traced curve")


def variational_grid(settings: SolverSettings) -> tuple[pd.DataFrame, dict[str, Any]]:
    """The variational model on Fig 3's six panels (kappa 42): per (D0, coat) one traced lambda0
    curve (0.001-0.1 pN/nm) and the protocol's state at each of :data:`GRID_LAMBDA0`, as rows of
    Fig 5's table (:func:`replicate.figures.fig5.table_row`, its ``overhang`` the paper's tube
    criterion, paper.tex:270); and per curve
    its behaviour and folds."""
    rows, summary = [], {}
    for d0, coat in dict.fromkeys((d, c) for _, d, c in SHAPE_PANELS):
        base = Params(kappa=GRID_KAPPA, d0=d0, coat_area=coat, model="variational")
        an = membrane.traced(base, "lambda0", min(GRID_LAMBDA0), max(GRID_LAMBDA0), settings)
        summary[f"d0={d0:g},coat={coat:g}"] = {
            "behaviour": behaviour(an), "folds": [f.value for f in an.folds]}
        for v in GRID_LAMBDA0:
            sol = protocol_state(an, v, settings)
            rows.append(fig5.table_row("grid", "lambda0", SweepPoint(v, -1, sol),
                                       base.with_(lambda0=v)))
    return pd.DataFrame(rows), summary


def fold_curves(settings: SolverSettings) -> dict[str, FoldCurve]:
    """The variational fold curves of the Fig 8 planes with D0 (0.01-0.02 1/nm): lambda0 folds
    at kappa 42, coat 37,700 nm^2 (``lambda0_d0``) and coat-area folds at kappa 42, lambda0
    0.01 pN/nm (``coat_area_d0``)."""
    var = Params(kappa=42.0, lambda0=0.01, d0=0.015, coat_area=37700.0, model="variational")
    # read where they cross a line, interpolated between points: not solved tight
    return {"lambda0_d0": fold_curve(var, "lambda0", "d0", (0.01, 0.02), settings, tight=False),
            "coat_area_d0": fold_curve(var, "coat_area", "d0", (0.01, 0.02), settings,
                                       tight=False)}


def published_cusp(settings: SolverSettings) -> dict[str, Any]:
    """Where the published model's lambda0 folds are born in D0 (kappa 168, coat 37,700 nm^2):
    the cusp of the lambda0-D0 fold curve searched in D0 0.015-0.017 1/nm."""
    pub = Params(kappa=168.0, d0=0.015, coat_area=37700.0, model="published")
    cusp = find_cusp(pub, "lambda0", "d0", (0.015, 0.017), settings)
    return {**cusp.summary(), "base": pub.as_dict()}


def crossings(table: pd.DataFrame, fold: str, x: str, x0: float, y: str) -> list[float]:
    """Where fold ``fold`` of a fold-curve table crosses ``x = x0``: ``y`` there, linearly
    interpolated between the two traced points around each crossing (empty if none)."""
    t = table[table["fold"] == fold]
    xs, ys = t[x].to_numpy(float), t[y].to_numpy(float)
    d = xs - x0
    d[np.abs(d) <= 1e-9 * abs(x0)] = 0.0  # a curve clipped at x0 ends exactly there
    out = []
    for i in range(len(xs) - 1):
        if d[i] * d[i + 1] <= 0 and xs[i] != xs[i + 1]:
            w = (x0 - xs[i]) / (xs[i + 1] - xs[i])
            out.append(float(ys[i] + w * (ys[i + 1] - ys[i])))
    return out


def fold_pair(table: pd.DataFrame, x: str, x0: float, y: str) -> list[float]:
    """The values of ``y`` where the lower and the upper fold of a fold-curve table cross
    ``x = x0`` (dome-side fold first); empty unless both do."""
    pair = [crossings(table, f, x, x0, y)[:1] for f in ("lower", "upper")]
    return [v[0] for v in pair] if all(pair) else []


def fig7_curves(settings: SolverSettings, lambda0_d0: FoldCurve, kappas: Sequence[float],
                d0s: Sequence[float], traced_kappa: float = fig7.KAPPA
                ) -> tuple[pd.DataFrame, dict[str, Any]]:
    """The variational model along Fig 7's curves (lambda0 0.01 pN/nm), no natural sweeps.

    (b, c), l(D0) at coat 37,700 nm^2 per kappa of ``kappas``: its fold pair from the lambda0-D0
    fold curve at kappa 42 (``lambda0_d0``) where it crosses lambda0 = 0.01 x 42 / kappa (the
    lambda-tilde scaling; E scaled by kappa / 42), as ``fold`` rows; at ``traced_kappa`` (the
    paper's, 359) also traced over a window around the pair (``curve`` rows, the shapes either
    side of the jump). D0 traces cost seconds each, the fold curve is already there.
    (e, f), l(coat area) over 25,312-62,832 nm^2 at kappa 42 per D0 of ``d0s``, traced.

    Returns the rows (the columns of data/fig7.csv) and a record like fig7's sidecar:
    ``series`` (folds, transition, behaviour, ``traced``) and the shapes either side of the
    jump at kappa 42 and at D0 0.017 (the dome at the fold, the tube at the same value)."""
    base = Params(kappa=fig7.KAPPA, lambda0=fig7.LAMBDA0, coat_area=37700.0, model="variational")
    rows: list[dict] = []
    series, analyses = [], {}
    for k in kappas:
        name = parameter("kappa").legend(k)
        lam = fig7.LAMBDA0 * GRID_KAPPA / k
        pair = [r for f in ("lower", "upper") for r in _fold_rows(lambda0_d0.table, f, lam)[:1]]
        if k == traced_kappa:
            lo, hi = (min(r["d0_per_nm"] for r in pair) - D0_WINDOW,
                      max(r["d0_per_nm"] for r in pair) + D0_WINDOW) if len(pair) == 2 \
                else fig7.D0_RANGE
            analyses[f"kappa={k:g}"] = an = membrane.curve(base.with_(kappa=k), "d0", lo, hi,
                                                           settings)
            rows += curve_rows(an, "bc", name)
            series.append({**_series_record(an, name, "bc"), "traced": True})
            continue
        kinds = ("max", "min")  # D0 increasing from the dome: the dome-side fold is a maximum
        for r, kind in zip(pair, kinds, strict=False):
            p = base.with_(kappa=k, d0=r["d0_per_nm"])
            energy = r["energy_pN_nm"] * k / GRID_KAPPA
            rows.append({"panel": "bc", "kind": "fold", "series": name, "swept": "d0",
                         **columns(p), "length_nm": r["length_nm"], "radius_nm": r["radius_nm"],
                         "energy_pN_nm": energy, "energy_over_kappa": energy / k,
                         "branch": "fold", "extremum": kind, "direction": 0,
                         "converged": True, "restarted": False, "reason": ""})
        folds = [{"param": "d0", "value": r["d0_per_nm"], "length_nm": r["length_nm"],
                  "kind": kind} for r, kind in zip(pair, kinds, strict=False)]
        series.append({"series": name, "panel": "bc", "traced": False,
                       "behaviour": "snapthrough" if len(pair) == 2 else "no fold in range",
                       "folds": folds, "bistable": sorted(f["value"] for f in folds)
                       if len(pair) == 2 else None,
                       "transition": {"value": folds[0]["value"], "kind": "fold",
                                      "length_nm": folds[0]["length_nm"]} if folds else None})
    for d0 in d0s:
        name = parameter("d0").legend(d0)
        analyses[f"d0={d0:g}"] = an = membrane.curve(base.with_(d0=d0), "coat_area",
                                                     *fig7.COAT_RANGE, settings)
        rows += curve_rows(an, "ef", name)
        series.append({**_series_record(an, name, "ef"), "traced": True})
    record: dict[str, Any] = {"series": series}
    for key, where in (("transition_d0_at_kappa_42", f"kappa={traced_kappa:g}"),
                       ("transition_coat_area_at_d0_0.017", "d0=0.017")):
        if where in analyses:
            an = analyses[where]
            record[key] = {"at": where, **jump_reading(an, jump_states(
                an, settings, factor=1.03))}
    return tidy(rows), record


def _fold_rows(table: pd.DataFrame, fold: str, lambda0: float) -> list[dict[str, float]]:
    """Where fold ``fold`` of a lambda0-D0 fold-curve table crosses ``lambda0``: D0, length,
    radius and energy there (interpolated), one dict per crossing."""
    cross = {c: crossings(table, fold, "lambda0_pN_per_nm", lambda0, c)
             for c in ("d0_per_nm", "length_nm", "radius_nm", "energy_pN_nm")}
    return [dict(zip(cross, v, strict=True)) for v in zip(*cross.values(), strict=True)]


def _series_record(an: CurveAnalysis, name: str, panel: str) -> dict[str, Any]:
    s = curve_summary(an)
    return {"series": name, "panel": panel, "behaviour": behaviour(an),
            **{k: s[k] for k in ("folds", "transition", "bistable")}}


def larger_domain_guess(sol: Solution, domain_area: float) -> Guess:
    """``sol`` as a warm start on a larger domain (nm^2): its state on its own mesh, then the
    flat membrane from its edge out to the new one (r^2 grows by 2 da, the rest 0, the
    tension of its edge)."""
    new = sol.params.with_(domain_area=domain_area)
    a_old, a_new = sol.params.dimensionless().a_total, new.dimensionless().a_total
    a = np.linspace(a_old, a_new, 60)[1:]
    y = np.zeros((sol.y.shape[0], a.size))
    y[R] = np.sqrt(sol.y[R, -1] ** 2 + 2.0 * (a - a_old))
    y[LAM] = sol.y[LAM, -1]
    return Guess(new, np.concatenate([sol.a, a]), np.concatenate([sol.y, y], axis=1))


def domain_study(settings: SolverSettings) -> pd.DataFrame:
    """Tube length against the domain size for both models: the states of the stress
    command's independence check (:data:`INDEPENDENCE_STATES`: a dome, a tube, a stiff
    low-tension tube) at their domain (1e6 nm^2) and twice it.
    Published: a cold solve; variational: warm from the published state (these states are
    unique, far from either model's folds); the doubled domain warm from the state on the
    smaller one (:func:`larger_domain_guess`)."""
    rows = []
    for name, p in INDEPENDENCE_STATES.items():
        pub = equilibrium(p.with_(model="published"), settings=settings)
        for model in MODELS:
            q = p.with_(model=model)
            ref = pub if model == "published" else solve(q, pub, settings)
            big = solve(q.with_(domain_area=2 * q.domain_area),
                        larger_domain_guess(ref, 2 * q.domain_area), settings)
            rows.append({"model": model, "state": name, **columns(q),
                         "domain_area_nm2": q.domain_area, "length_nm": ref.length_nm,
                         "length_2x_domain_nm": big.length_nm,
                         "relchange_length_per_doubling": big.length_nm / ref.length_nm - 1})
    return pd.DataFrame(rows)


__all__ = ["GRID_LAMBDA0", "GRID_KAPPA", "protocol_state",
           "variational_grid", "fold_curves", "published_cusp", "crossings", "fold_pair",
           "fig7_curves", "larger_domain_guess", "domain_study"]
