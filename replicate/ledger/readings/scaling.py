"""Readings of Fig 5 and of the scaling theory: the radius against sqrt(kappa / (2 lambda_eff)),
the collapses of the length, the change of regime near 150-200 nm.

Published values from data/fig5.*; variational ones from the variational grid's long tubes (Fig
3's panels at kappa 42; kappa 168 is the same curve by the lambda-tilde scaling) and from the
variational fold curves (data/claims_foldcurves.csv).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pandas as pd
from scipy.optimize import minimize_scalar

from ... import paper, studies
from ...figures import fig5
from ..evidence import Missing
from ..rules import (
    Curve,
    Judgement,
    bracket,
    checks,
    collapse,
    number,
    threshold,
    trend,
)
from ..sources import Reader, flag
from . import reading


def tubes(r: Reader, columns: Sequence[str]) -> pd.DataFrame:
    """Long tubes (l >= 6 R, Fig 5's criterion): published Fig 5 (a); variational: the grid's
    tubes at coat 37,700 nm^2."""
    if r.published:
        t = r.csv("fig5", "", ["panel", "converged", "tube", *columns],
                  "panel == 'a' and tube == True")
        return t[(t["panel"] == "a") & flag(t["converged"]) & flag(t["tube"])]
    grid = r.src.variational_grid()
    r.table("variational", ["tube", "coat_area_nm2", *columns],
            "tube == True and coat_area_nm2 == 37700")
    return grid[flag(grid["tube"]) & np.isclose(grid["coat_area_nm2"], 37700.0)]


@reading("fig5a-radius-theory")
def _radius_theory(r: Reader) -> tuple[str, Judgement]:
    dev = tubes(r, ["R_rel_dev_boundary"])["R_rel_dev_boundary"].to_numpy(float)
    if dev.size == 0:
        raise Missing("no long tubes")
    return (f"R/R_theory - 1: {dev.min():+.1%} ... {dev.max():+.1%} ({dev.size} tubes)",
            number(list(dev), 0.0, threshold("radius_theory"), "tubes"))


@reading("fig5a-radius-deviation-cause")
def _radius_cause(r: Reader) -> tuple[str, Judgement]:
    if r.published:
        std = {k: r.json("fig5", f"radius_deviation/{k}/within_curve_std")
               for k in ("boundary", "tube")}
    else:
        stats = fig5.deviation_stats(tubes(r, ["R_rel_dev_boundary", "R_rel_dev_tube",
                                              "kappa_pN_nm", "d0_per_nm"]))
        std = {k: stats[k].get("within_curve_std") for k in ("boundary", "tube")}
    if any(v is None for v in std.values()):
        raise Missing("fewer than two tubes per curve")
    thr = threshold("radius_constant")
    return (f"within-curve std: {std['boundary']:.3g} (lambda_eff from lambda0), "
            f"{std['tube']:.3g} (from the tension in the tube)",
            checks([("deviation from lambda0's lambda_eff constant along each curve",
                     std["boundary"] <= thr),
                    ("deviation with the tube's tension constant", std["tube"] <= thr)]))


def radius_tension_curves(r: Reader) -> tuple[list[Curve], list[str]]:
    """Per (kappa, D0) curve of tubes: R against lambda0, with the fall it must reach (half the
    formula's), and a one-line account per curve."""
    t = tubes(r, ["radius_nm", "lambda0_pN_per_nm", "R_theory_boundary_nm", "kappa_pN_nm",
                  "d0_per_nm"])
    curves, spans = [], []
    for (k, d), g in t.groupby(["kappa_pN_nm", "d0_per_nm"]):
        if len(g) < 2:
            continue
        g = g.sort_values("lambda0_pN_per_nm")
        th = g["R_theory_boundary_nm"].to_numpy(float)
        rad = g["radius_nm"].to_numpy(float)
        want = abs(th[-1] - th[0]) / float(np.mean(np.abs(rad)))
        curves.append(Curve(g["lambda0_pN_per_nm"].to_numpy(float), rad,
                            f"kappa {k:g}, D0 {d:g}", threshold("radius_fall") * want))
        spans.append(f"D0 {d:g}: R {rad[0]:.1f}->{rad[-1]:.1f} nm vs theory "
                     f"{th[0]:.1f}->{th[-1]:.1f}")
    return curves, spans


@reading("radius-falls-with-tension")
def _radius_vs_tension(r: Reader) -> tuple[str, Judgement]:
    curves, spans = radius_tension_curves(r)
    return "; ".join(spans[:2]), trend(curves, "decreasing")


def radius_d0_curves(r: Reader) -> list[Curve]:
    """Per (kappa, lambda0): the tubes' R against D0."""
    t = tubes(r, ["radius_nm", "lambda0_pN_per_nm", "kappa_pN_nm", "d0_per_nm"])
    return [Curve(g["d0_per_nm"].to_numpy(float), g["radius_nm"].to_numpy(float),
                  f"kappa {k:g}, lambda0 {lam:g}")
            for (k, lam), g in t.groupby(["kappa_pN_nm", "lambda0_pN_per_nm"]) if len(g) > 1]


@reading("abs-radius-effective-tension")
def _radius_lambda_eff(r: Reader) -> tuple[str, Judgement]:
    d0 = trend(radius_d0_curves(r), "decreasing")
    lam = trend(radius_tension_curves(r)[0], "decreasing")
    return (f"R vs D0: {d0.why}; R vs lambda0 (half the formula's fall): {lam.why}",
            checks([("R falls with D0", d0.verdict == "reproduced"),
                    ("R falls with lambda0 as lambda_eff says", lam.verdict == "reproduced")]))


def cylinder_radius(kappa: float, lambda0: float, d0: float) -> float:
    """The radius (nm) minimising the ideal cylinder's energy per length, E/l = 4 pi R kappa
    (1/(2R) - D0)^2 + 2 pi R lambda0 (paper.tex:334), found numerically."""

    def energy(radius: float) -> float:
        return 4 * math.pi * radius * kappa * (1 / (2 * radius) - d0) ** 2 \
            + 2 * math.pi * radius * lambda0

    return float(minimize_scalar(energy, bounds=(1.0, 500.0), method="bounded",
                                 options={"xatol": 1e-10}).x)


@reading("scaling-cylinder-radius")
def _cylinder(r: Reader) -> tuple[str, Judgement]:
    cases = [(k, lam, d) for k in (21.0, 42.0, 168.0, 336.0) for lam in (0.001, 0.01, 0.1)
             for d in (0.01, 0.015, 0.02)]
    dev = []
    for k, lam, d in cases:
        formula = math.sqrt(k / (2 * (lam + 2 * k * d**2)))
        dev.append(cylinder_radius(k, lam, d) / formula - 1)
    r.src.record("cylinder_minimum", {"cases": len(cases), "max_rel_diff": max(map(abs, dev))})
    worst = r.computed("cylinder_minimum/max_rel_diff")
    return (f"numerical minimum of E(R) vs sqrt(kappa / 2 lambda_eff): largest relative "
            f"difference {worst:.1e} over {len(cases)} cases",
            number(dev, 0.0, threshold("algebra"), "cases"))


def spread_at_common_x(curves: Sequence[Curve], n: int = 8) -> list[float]:
    """max/min - 1 of y across the curves at ``n`` log-spaced x in their common range (each
    curve interpolated in log x - log y)."""
    lo = max(float(np.min(c.x)) for c in curves)
    hi = min(float(np.max(c.x)) for c in curves)
    if not lo < hi:
        return []
    xs = np.geomspace(lo, hi, n)
    ys = []
    for c in curves:
        o = np.argsort(c.x)
        ys.append(np.exp(np.interp(np.log(xs), np.log(np.asarray(c.x)[o]),
                                   np.log(np.asarray(c.y)[o]))))
    ys = np.array(ys)
    return list(ys.max(axis=0) / ys.min(axis=0) - 1)


@reading("fig5b-collapse-tension")
def _collapse_tension(r: Reader) -> tuple[str, Judgement]:
    cols = ["lambda0_over_kappa_d0sq", "length_nm", "kappa_pN_nm", "d0_per_nm"]
    if r.published:
        t = r.csv("fig5", "", ["panel", "converged", *cols], "panel == 'b'")
        t = t[(t["panel"] == "b") & flag(t["converged"])]
    else:
        grid = r.src.variational_grid()
        r.table("variational", [*cols, "coat_area_nm2"], "coat_area_nm2 == 37700")
        t = grid[np.isclose(grid["coat_area_nm2"], 37700.0)]
    curves = [Curve(g[cols[0]].to_numpy(float), g["length_nm"].to_numpy(float))
              for _, g in t.groupby(["kappa_pN_nm", "d0_per_nm"])]
    s = spread_at_common_x(curves)
    return (f"{len(curves)} curves, l spread {min(s, default=0):.0%} ... {max(s, default=0):.0%}",
            collapse(s, threshold("collapse_curves"), "x points"))


def fig5c_coats(r: Reader) -> list[float]:
    """The coat areas of Fig 5 (c) (its sidecar)."""
    return [float(c) for c in r.as_published().json("fig5", "sweeps/c/coat_area_nm2")]


def _fold_table(r: Reader, plane: str, columns: Sequence[str]) -> pd.DataFrame:
    fc = r.src.fold_curves()[plane]
    r.table("foldcurves", ["curve", "fold", *columns], f"curve == '{plane}'")
    return fc.table


@reading("fig5c-collapse-coat")
def _collapse_coat(r: Reader) -> tuple[str, Judgement]:
    if r.published:
        xs = [float(x) for x in r.json("fig5", "regime_change_c/per_curve[*]/x_mid", many=True)]
    else:
        table = _fold_table(r, "coat_area_d0", ["coat_area_nm2", "d0_per_nm"])
        xs = [math.sqrt(c) * d[0] for c in fig5c_coats(r)
              for d in [studies.crossings(table, "lower", "coat_area_nm2", c, "d0_per_nm")]
              if d]
    if len(xs) < 2:
        raise Missing("fewer than two transitions")
    spread = (max(xs) - min(xs)) / float(np.mean(xs))
    return (f"transition x = sqrt(a_coat) D0: {min(xs):.2f} ... {max(xs):.2f}",
            collapse([spread], threshold("collapse_transition"), "coat sets"))


def _fold_mids(table: pd.DataFrame, x: str, values: Sequence[float]) -> list[float]:
    """The mid length (nm) of the fold pair where a fold-curve table crosses each ``x``."""
    return [float(np.mean(pair)) for v in values
            for pair in [studies.fold_pair(table, x, v, "length_nm")] if pair]


@reading("fig5b-regime-change-length")
def _regime_b(r: Reader) -> tuple[str, Judgement]:
    lo, hi = paper.REGIME_CHANGE_LENGTH_NM
    if r.published:
        long = tubes(r, ["kappa_pN_nm", "d0_per_nm"])
        reach = {(float(k), float(d)) for k, d in zip(long["kappa_pN_nm"], long["d0_per_nm"],
                                                       strict=True)}
        steps = r.json("fig5", "steepest_fall_b/per_curve[*]", many=True)
        mids = [0.5 * (s["l_low_nm"] + s["l_high_nm"]) for s in steps
                if (float(s["kappa_pN_nm"]), float(s["d0_per_nm"])) in reach]
        what = "steepest sampled steps of the curves reaching long tubes"
    else:
        table = _fold_table(r, "lambda0_d0", ["d0_per_nm", "length_nm"])
        d0s = r.as_published().json("fig5", "sweeps/ab/d0_per_nm")
        mids = _fold_mids(table, "d0_per_nm", d0s)
        what = "lambda0 fold pairs at Fig 5 (b)'s D0"
    if not mids:
        raise Missing("no transition on the Fig 5 (b) curves")
    value = float(np.mean(mids))
    return f"{value:.0f} nm (mean mid length of the {len(mids)} {what})", bracket(value, lo, hi)


@reading("fig5c-regime-change-length")
def _regime_c(r: Reader) -> tuple[str, Judgement]:
    lo, hi = paper.REGIME_CHANGE_LENGTH_NM
    if r.published:
        value = float(r.json("fig5", "regime_change_c/l_mid_mean_nm"))
        text = f"{value:.0f} nm (mean of the steepest rises of l(D0))"
    else:
        table = _fold_table(r, "coat_area_d0", ["coat_area_nm2", "length_nm"])
        mids = _fold_mids(table, "coat_area_nm2", fig5c_coats(r))
        if not mids:
            raise Missing("no variational D0 folds at Fig 5 (c)'s coats")
        value = float(np.mean(mids))
        text = f"{value:.0f} nm (mean of the D0 fold pairs' mid lengths)"
    return text, bracket(value, lo, hi)


__all__ = ["tubes", "radius_tension_curves", "radius_d0_curves", "cylinder_radius",
           "spread_at_common_x", "fig5c_coats"]
