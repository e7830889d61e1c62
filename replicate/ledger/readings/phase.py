"""Readings of Fig 8: the maps of E, l and R over three parameter planes, their transition
lines and whether these fold.

Published values come from data/fig8.* (a 24 x 24 grid per plane, every row a warm-started
natural sweep, each line's folds solved exactly). The variational model has no Fig 8 grid;
its readings take the variational grid of the Fig 3 panels (:func:`replicate.studies.
variational_grid`, kappa 42), which lies in all three planes: the lambda0-D0 plane's D0 0.010
/ 0.015 / 0.017 lines at coat 37,700; the coat-D0 plane's D0 0.015 line (three coats) and
coat 37,700 line (three D0) at lambda0 0.01; the lambda0-kappa plane by the lambda-tilde
scaling (a state at (kappa, lambda0) is the grid's at lambda0 x 42 / kappa, with E x kappa /
42). Whether its lines fold comes from the variational fold curves.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ... import paper, studies
from ...branches import TUBE_ASPECT
from ..evidence import Missing
from ..rules import Curve, Judgement, checks, continuous, fold, share, threshold, trend
from ..sources import Reader
from . import ReadingFn, reading, register

#: Per plane: its x (swept) and y (per line) parameters as CSV columns, and the parameters
#: the paper fixes (paper.tex:389).
PLANES = {"lambda0_kappa": ("lambda0_pN_per_nm", "kappa_pN_nm"),
          "coat_area_d0": ("coat_area_nm2", "d0_per_nm"),
          "lambda0_d0": ("lambda0_pN_per_nm", "d0_per_nm")}
VALUES = ["length_nm", "radius_nm", "energy_pN_nm", "branch"]


def points(r: Reader, plane: str) -> pd.DataFrame:
    """The converged states of a Fig 8 plane: the four parameters, l, R, E, branch."""
    x, y = PLANES[plane]
    if r.published:
        t = r.csv("fig8", "", ["plane", x, y, *VALUES], f"plane == '{plane}'")
        return t[t["plane"] == plane]
    grid = r.src.variational_grid().copy()
    r.table("variational", ["lambda0_pN_per_nm", "d0_per_nm", "coat_area_nm2", "length_nm",
                            "radius_nm", "energy_pN_nm"])
    grid["branch"] = np.where(grid["length_nm"] >= TUBE_ASPECT * grid["radius_nm"], "tube",
                              "dome")
    if plane == "lambda0_d0":
        return grid[np.isclose(grid["coat_area_nm2"], 37700.0)]
    if plane == "coat_area_d0":
        return grid[np.isclose(grid["lambda0_pN_per_nm"], 0.01)]
    return _lambda0_kappa_from_grid(r, grid)


def _lambda0_kappa_from_grid(r: Reader, grid: pd.DataFrame) -> pd.DataFrame:
    """The grid at D0 0.015, coat 37,700 (kappa 42) placed in the lambda0-kappa plane: on each
    published kappa line and each published lambda0 line, the states of equal lambda-tilde."""
    base = grid[np.isclose(grid["d0_per_nm"], 0.015) & np.isclose(grid["coat_area_nm2"], 37700.0)]
    pub = points(r.as_published(), "lambda0_kappa")
    kappas, lambdas = sorted(pub["kappa_pN_nm"].unique()), sorted(pub["lambda0_pN_per_nm"].unique())
    lo, hi = min(lambdas), max(lambdas)
    rows = []
    for _, s in base.iterrows():
        lam0 = float(s["lambda0_pN_per_nm"])
        for k in kappas:  # on the published kappa lines
            lam = lam0 * k / studies.GRID_KAPPA
            if lo * (1 - 1e-9) <= lam <= hi * (1 + 1e-9):
                rows.append({**s.to_dict(), "kappa_pN_nm": k, "lambda0_pN_per_nm": lam,
                             "energy_pN_nm": s["energy_pN_nm"] * k / studies.GRID_KAPPA})
        for lam in lambdas:  # on the published lambda0 lines
            k = studies.GRID_KAPPA * lam / lam0
            if min(kappas) * (1 - 1e-9) <= k <= max(kappas) * (1 + 1e-9):
                rows.append({**s.to_dict(), "kappa_pN_nm": k, "lambda0_pN_per_nm": lam,
                             "energy_pN_nm": s["energy_pN_nm"] * k / studies.GRID_KAPPA})
    return pd.DataFrame(rows).drop_duplicates(["kappa_pN_nm", "lambda0_pN_per_nm"])


def lines(t: pd.DataFrame, along: str, by: str, y: str, min_points: int = 2) -> list[Curve]:
    """``y`` against ``along`` on each line of fixed ``by`` with enough points (NaN dropped)."""
    out = []
    for k, g in t.groupby(by):
        g = g.dropna(subset=[y, along])
        if len(g) >= min_points:
            out.append(Curve(g[along].to_numpy(float), g[y].to_numpy(float), f"{by} {k:g}"))
    return out


def trend_reading(plane: str, y: str, along: str, by: str, direction: str,
                  ends: bool = False) -> ReadingFn:
    """Reading: ``y`` is monotone in ``along`` on every line of fixed ``by`` of ``plane``
    (``ends``: only its values at the two ends of each line are compared)."""

    def fn(r: Reader) -> tuple[str, Judgement]:
        curves = lines(points(r, plane), along, by, y)
        if ends:
            curves = [Curve(c.x[[np.argmin(c.x), np.argmax(c.x)]],
                            c.y[[np.argmin(c.x), np.argmax(c.x)]], c.label) for c in curves]
        ratios = [float(np.asarray(c.y)[np.argmax(c.x)] / np.asarray(c.y)[np.argmin(c.x)])
                  for c in curves]
        what = y.split("_")[0]
        text = (f"{what}({along.split('_')[0]} max) / {what}(min) = {min(ratios):.3g} ... "
                f"{max(ratios):.3g} over {len(curves)} lines") if ratios else "no lines"
        return text, trend(curves, direction)

    return fn


register("fig8a-energy-vs-kappa", trend_reading("lambda0_kappa", "energy_pN_nm", "kappa_pN_nm",
                                                "lambda0_pN_per_nm", "increasing", ends=True))
register("fig8a-energy-vs-tension", trend_reading("lambda0_kappa", "energy_pN_nm",
                                                  "lambda0_pN_per_nm", "kappa_pN_nm",
                                                  "decreasing"))
register("fig8c-radius-vs-tension", trend_reading("lambda0_kappa", "radius_nm",
                                                  "lambda0_pN_per_nm", "kappa_pN_nm",
                                                  "increasing"))
register("fig8c-radius-vs-kappa", trend_reading("lambda0_kappa", "radius_nm", "kappa_pN_nm",
                                                "lambda0_pN_per_nm", "decreasing"))
register("fig8d-energy-vs-coat", trend_reading("coat_area_d0", "energy_pN_nm", "coat_area_nm2",
                                               "d0_per_nm", "increasing"))
register("fig8f-radius-vs-d0", trend_reading("coat_area_d0", "radius_nm", "d0_per_nm",
                                             "coat_area_nm2", "decreasing"))
register("fig8g-energy-vs-d0", trend_reading("lambda0_d0", "energy_pN_nm", "d0_per_nm",
                                             "lambda0_pN_per_nm", "increasing", ends=True))


@reading("fig8e-length-vs-coat-and-d0")
def _length_coat_d0(r: Reader) -> tuple[str, Judgement]:
    t = points(r, "coat_area_d0")
    curves = lines(t, "coat_area_nm2", "d0_per_nm", "length_nm") + \
        lines(t, "d0_per_nm", "coat_area_nm2", "length_nm")
    j = trend(curves, "increasing")
    return f"l along coat and along D0 lines: {j.why}", j


@reading("fig8-max-energy")
def _max_energy(r: Reader) -> tuple[str, Judgement]:
    if not r.published:
        raise Missing("the variational model's planes are sampled on the lines of the Fig 3 "
                      "grid only, not at their corners, where E is largest")
    named, text = [], []
    tol = threshold("round_number")
    for plane, want in paper.FIG8_MAX_ENERGY_PN_NM.items():
        e = points(r, plane)["energy_pN_nm"].max()
        named.append((f"{plane}: max E within {tol:.0%} of {want:g}", abs(e / want - 1) <= tol))
        text.append(f"{plane} {e:.0f}")
    return "max E (pN nm): " + ", ".join(text), checks(named)


def _flat_spread(g: pd.DataFrame) -> float:
    rad = g["radius_nm"].dropna().to_numpy(float)
    return float(rad.max() / rad.min() - 1) if rad.size > 1 else float("nan")


@reading("fig8f-radius-vs-coat")
def _radius_vs_coat(r: Reader) -> tuple[str, Judgement]:
    t = points(r, "coat_area_d0")
    tubes = t[t["branch"] == "tube"]
    along_coat = [_flat_spread(g) for _, g in tubes.groupby("d0_per_nm") if len(g) > 1]
    along_d0 = [_flat_spread(g) for _, g in tubes.groupby("coat_area_nm2") if len(g) > 1]
    if not along_coat or not along_d0:
        raise Missing("too few tubes along the lines of the coat area-D0 plane")
    thr = threshold("radius_flat")
    worst, typical = max(along_coat), float(np.median(along_d0))
    return (f"tubes' R spread along coat lines <= {worst:.1%}; along D0 lines median "
            f"{typical:.1%}",
            checks([(f"R spread along every coat line <= {thr:.0%}", worst <= thr),
                    ("less than along D0", worst < typical)]))


@reading("fig8h-long-tubes-low-tension")
def _long_tubes_low_tension(r: Reader) -> tuple[str, Judgement]:
    t = points(r, "lambda0_d0")
    ok, shares = 0, []
    lines_ = list(t.groupby("d0_per_nm"))
    for _, g in lines_:
        g = g.sort_values("lambda0_pN_per_nm")
        tube = (g["branch"] == "tube").to_numpy()
        n = int(tube.sum())
        # the tubes, if any, are the first n points (lowest tension) and fewer than half
        at_low = bool(np.all(tube[:n])) and 2 * n < len(g)
        ok += at_low
        shares.append(n / len(g))
    return (f"tubes cover {min(shares):.0%} ... {max(shares):.0%} of the lambda0 grid per D0 line",
            share(ok, len(lines_), "D0 lines with tubes only at the low-tension end, on less "
                                   "than half the grid"))


@reading("fig8i-radius-weak-tension")
def _radius_weak(r: Reader) -> tuple[str, Judgement]:
    t = points(r, "lambda0_d0")
    spreads = [(float(d), _flat_spread(g)) for d, g in t.groupby("d0_per_nm")]
    if len(spreads) < 3:
        raise Missing("fewer than three D0 lines")
    inner = max(s for _, s in spreads[1:-1])
    low, high = spreads[0][1], spreads[-1][1]
    return (f"R spread along lambda0: {low:.0%} (D0 {spreads[0][0]:.3g}), up to {inner:.0%} "
            f"between, {high:.0%} (D0 {spreads[-1][0]:.3g})",
            checks([("weak at the lowest D0", low < inner), ("weak at the highest D0",
                                                             high < inner)]))


@reading("fig8-radius-transition")
def _radius_transition(r: Reader) -> tuple[str, Judgement]:
    ok = n = 0
    worst = 0.0
    for plane, (x, y) in PLANES.items():
        t = points(r, plane)
        for _, g in t.groupby(y):
            g = g.sort_values(x).dropna(subset=["radius_nm"])
            if len(g) < 2 or set(g["branch"]) != {"dome", "tube"}:
                continue  # no transition on this line
            ll, rr = g["length_nm"].to_numpy(float), g["radius_nm"].to_numpy(float)
            k = int(np.argmax(np.abs(np.diff(ll))))
            dl = abs(ll[k + 1] / ll[k] - 1)
            dr = abs(rr[k + 1] / rr[k] - 1)
            n += 1
            ok += threshold("radius_changes") < dr < dl
            worst = max(worst, dr / dl)
    return (f"across the largest length step of each line R changes by up to {worst:.0%} of "
            f"l's relative change", share(ok, n, "lines where R changes, less than l"))


# ---------------------------------------------------------------- do the transitions fold?


def line_folds(r: Reader, plane: str) -> list[bool]:
    """Per line of a Fig 8 plane that has a transition in range: whether it folds. Published:
    data/fig8_folds.csv (a ``fold_*`` row, or a ``steepest_grid`` row only). Variational: on
    the published plane's grid lines, a line folds where the fold curve crosses it; a line it
    does not cross has a continuous transition if a cusp lies inside the plane, else none in
    range; the lambda0-kappa plane from the folds of l(lambda0) at kappa 168 (data/models.json)
    by the lambda-tilde scaling."""
    if r.published:
        t = r.csv("fig8", "folds", ["plane", "line", "kind"], f"plane == '{plane}'")
        t = t[t["plane"] == plane]
        return [bool(g["kind"].str.startswith("fold").any()) for _, g in t.groupby("line")]
    pub = points(r.as_published(), plane)
    x, y = PLANES[plane]
    if plane == "lambda0_kappa":
        rec = r.json("models", "models/variational/transition_lambda0_at_kappa_168")
        lo, hi = pub[x].min(), pub[x].max()
        return [len(rec["folds"]) >= 2 and all(lo <= f["value"] * k / 168.0 <= hi
                                               for f in rec["folds"])
                for k in sorted(pub[y].unique())]
    fc = r.src.fold_curves()[plane]
    r.table("foldcurves", ["curve", "fold", x, y], f"curve == '{plane}'")
    cusps = r.computed(f"fold_curves/{plane}/cusps")
    out = []
    for v in sorted(pub[y].unique()):
        if studies.crossings(fc.table, "lower", y, v, x):
            out.append(True)
        elif cusps:
            out.append(False)
    return out


def grid_steps(r: Reader, plane: str) -> str:
    """What the natural sweeps of a plane's lines without a fold show (published): the largest
    length step between neighbouring grid points on each, as a range over the lines."""
    t = r.csv("fig8", "folds", ["plane", "line", "kind"], f"plane == '{plane}'")
    t = t[t["plane"] == plane]
    smooth = [k for k, g in t.groupby("line") if not g["kind"].str.startswith("fold").any()]
    x, _ = PLANES[plane]
    pts = r.csv("fig8", "", ["plane", "line", x, "length_nm"], f"plane == '{plane}'")
    pts = pts[(pts["plane"] == plane) & pts["line"].isin(smooth)]
    steps = [float(np.abs(np.diff(g.sort_values(x)["length_nm"].to_numpy())).max())
             for _, g in pts.groupby("line") if len(g) > 1]
    if not steps:
        return ""
    return (f"; on the {len(steps)} lines without a fold a natural sweep's largest step "
            f"between grid points is {min(steps):.0f}-{max(steps):.0f} nm")


def fold_share(plane: str) -> ReadingFn:
    def fn(r: Reader) -> tuple[str, Judgement]:
        found = line_folds(r, plane)
        text = f"{sum(found)} of {len(found)} lines with a transition fold"
        return text + (grid_steps(r, plane) if r.published else ""), fold(found, "lines")

    return fn


register("fig8-coat-d0-transition", fold_share("coat_area_d0"))
register("fig8-lambda0-d0-transition", fold_share("lambda0_d0"))


def lambda0_kappa_smooth(r: Reader) -> tuple[str, Judgement]:
    """Whether the lambda0-kappa plane's transition is smooth (no line folds), with the
    transition line's lambda0 / kappa spread where it is read."""
    found = line_folds(r, "lambda0_kappa")
    text = f"{sum(found)} of {len(found)} lines fold"
    if r.published:
        spread = r.json("fig8", "planes/lambda0_kappa/transition_lambda0_over_kappa_per_nm2/"
                                "rel_spread")
        text += (f"; the steepest points lie on lambda0/kappa = const (spread {spread:.1g})"
                 + grid_steps(r, "lambda0_kappa"))
    else:
        text += "; folds on lines lambda0/kappa = const (scaling)"
    return text, continuous(found, "lines")


register("fig8b-smooth-linear", lambda0_kappa_smooth)


@reading("title-snapthrough-governs")
def _title(r: Reader) -> tuple[str, Judgement]:
    per = {plane: line_folds(r, plane) for plane in PLANES}
    found = [f for v in per.values() for f in v]
    text = ", ".join(f"{plane} {sum(v)}/{len(v)}" for plane, v in per.items())
    if r.published:  # where the published model's lambda0 folds start: the cusp
        cusp = r.src.published_cusp()["cusps"]
        if cusp:
            r.computed("cusp_published/cusps")
            text += (f"; the lambda0 folds at kappa 168 start at the cusp D0 "
                     f"{cusp[0]['d0_per_nm']:.6g} 1/nm")
    return f"lines whose transition folds: {text}", fold(found, "Fig 8 lines")


__all__ = ["PLANES", "points", "lines", "line_folds", "lambda0_kappa_smooth"]
