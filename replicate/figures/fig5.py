"""Fig 5 (scaling): tube radius against the effective tension, and tube length against the two
dimensionless groups of the paper.

(a) numerical radius R against lambda_eff = lambda + 2 kappa D0^2 for kappa = 42 and 168 pN nm,
    long tubes only (l >= 6 R), with the ideal-cylinder theory R = sqrt(kappa / (2 lambda_eff)).
    lambda is taken two ways: the boundary tension lambda0 (as the paper does) and the tension
    inside the tube, lambda_tube = mean of lambda over the near-vertical band |sin psi| >= 0.99
    max (the band the radius is averaged over; lambda is piecewise constant, so this is the
    tension of the coated cylinder between cap and coat edge). The pole tension (inside the cap)
    is written as a third variant.
(b) length l against lambda0 / (kappa D0^2) at coat 37,700 nm^2 (same sweeps as (a): decreasing
    lambda0 from 0.1 to 0.001 pN/nm for each kappa and D0).
(c) length l against sqrt(a_coat) D0 at kappa = 42 pN nm, lambda0 = 0.01 pN/nm: increasing-D0
    sweeps for several coat areas. The change of regime is located per curve as the steepest
    rise of l between neighbouring points.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
from matplotlib.ticker import NullFormatter, ScalarFormatter

from .. import drawing, paper
from ..continuation import SweepPoint
from ..membrane import natural_sweep
from ..model import LAM, Params
from ..parameters import columns, parameter
from ..pipeline import FigureData, FigureSpec, RunConfig
from ..rows import summary_row
from ..series import dense_grid
from ..solver import Solution

KAPPAS = (42.0, 168.0)
D0S = (0.010, 0.0125, 0.015, 0.0175, 0.020)
D0S_QUICK = (0.015, 0.020)
COATS = (25000.0, 37700.0, 50000.0, 62832.0)
COATS_QUICK = (25000.0, 62832.0)
LAMBDA0_C = 0.01
KAPPA_C = 42.0
#: Panel (a) takes long tubes only: at least this many radii long (the ideal-cylinder theory
#: of the radius ignores the cap and the edges).
LONG_TUBE_ASPECT = 6.0


def tube_tension_pN_per_nm(sol: Solution) -> float:
    """Tension lambda (pN/nm) inside the tube: the arclength-weighted mean of lambda over the
    near-vertical band where Solution.radius_nm averages r (:meth:`Solution.band_mean`).

    lambda is piecewise constant (it changes only where the coat profiles change), so this is
    the tension of the coated cylinder between the cap and the coat edge.
    """
    return sol.params.tension_scale * sol.band_mean(LAM)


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


def _theory_radius(kappa: float, lam_eff: float) -> float:
    """Ideal coated cylinder: R = sqrt(kappa / (2 lambda_eff)) (nm); NaN if lambda_eff <= 0."""
    return math.sqrt(kappa / (2.0 * lam_eff)) if lam_eff > 0 else math.nan


def table_row(panel: str, param: str, pt: SweepPoint, base: Params) -> dict:
    sol = pt.state
    p = base.with_(**{param: pt.value})
    row = {"panel": panel, **columns(p),
           **summary_row(sol, pt.reason), "restarted": pt.restarted,
           "lambda0_over_kappa_d0sq": p.lambda0 / (p.kappa * p.d0**2),
           "sqrt_coat_area_times_d0": math.sqrt(p.coat_area) * p.d0}
    lam = {"boundary": p.lambda0, "tube": math.nan, "pole": math.nan}
    if sol is not None:
        lam["tube"] = tube_tension_pN_per_nm(sol)
        lam["pole"] = p.tension_pN_per_nm(sol.tension_tip)
        row["tube"] = bool(sol.length_nm >= LONG_TUBE_ASPECT * sol.radius_nm)
    else:
        row["tube"] = False
    for k in ("tube", "pole"):
        row[f"lambda_{k}_pN_per_nm"] = lam[k]
    for k, v in lam.items():
        eff = v + 2.0 * p.kappa * p.d0**2
        theory = _theory_radius(p.kappa, eff)
        row[f"lambda_eff_{k}_pN_per_nm"] = eff
        row[f"R_theory_{k}_nm"] = theory
        row[f"R_rel_dev_{k}"] = (sol.radius_nm / theory - 1.0) if sol else math.nan
    return row


def deviation_stats(df: pd.DataFrame) -> dict:
    out = {}
    for k in ("boundary", "tube", "pole"):
        dev = pd.to_numeric(df[f"R_rel_dev_{k}"]).dropna().to_numpy()
        if dev.size == 0:
            out[k] = {"n": 0}
            continue
        within = [pd.to_numeric(g[f"R_rel_dev_{k}"]).std(ddof=0)
                  for _, g in df.groupby(["kappa_pN_nm", "d0_per_nm"]) if len(g) > 1]
        out[k] = {"n": int(dev.size), "mean": float(dev.mean()), "std": float(dev.std()),
                  "rms": float(np.sqrt((dev**2).mean())), "min": float(dev.min()),
                  "max": float(dev.max()),
                  "within_curve_std": float(np.mean(within)) if within else None}
    return out


def compute(cfg: RunConfig) -> FigureData:
    q = cfg.quick
    rows = []
    lam_grid = dense_grid(0.1, 0.001, 3 if q else 8, ())
    for kappa in KAPPAS:
        for d0 in D0S_QUICK if q else D0S:
            base = Params(kappa=kappa, d0=d0, lambda0=lam_grid[0], model=cfg.model)
            for pt in natural_sweep(base, "lambda0", lam_grid, cfg.settings):
                row = table_row("b", "lambda0", pt, base)
                rows.append(row)
                if row["tube"]:
                    rows.append({**row, "panel": "a"})
    d0_grid = list(np.linspace(0.008, 0.022, 8 if q else 29).round(6))
    for coat in COATS_QUICK if q else COATS:
        base = Params(kappa=KAPPA_C, lambda0=LAMBDA0_C, coat_area=coat, d0=d0_grid[0],
                      model=cfg.model)
        for pt in natural_sweep(base, "d0", d0_grid, cfg.settings):
            rows.append(table_row("c", "d0", pt, base))
    table = pd.DataFrame(rows)
    meta = _findings(table)
    meta["sweeps"] = {
        "ab": {"param": "lambda0", "direction": "decreasing", "values_pN_per_nm": lam_grid,
               "kappa_pN_nm": list(KAPPAS), "d0_per_nm": list(D0S_QUICK if q else D0S),
               "coat_area_nm2": 37700.0},
        "c": {"param": "d0", "direction": "increasing", "values_per_nm": d0_grid,
              "coat_area_nm2": list(COATS_QUICK if q else COATS), "kappa_pN_nm": KAPPA_C,
              "lambda0_pN_per_nm": LAMBDA0_C},
    }
    return FigureData(table, meta)


def _findings(table: pd.DataFrame) -> dict:
    a = table[table["panel"] == "a"]
    stats = deviation_stats(a)
    # "explains the radii": the deviation that stays constant over lambda0, kappa and D0 (the
    # spread, std); the rms is reported too, since a constant offset counts against it.
    best = min(("boundary", "tube"), key=lambda k: stats[k].get("std", math.inf))
    best = best if stats[best]["n"] else "no tubes"
    by_d0 = {
        f"{d0:g}": {k: float(pd.to_numeric(g[f"R_rel_dev_{k}"]).mean())
                    for k in ("boundary", "tube")}
        for d0, g in a.groupby("d0_per_nm")
    }
    knees = []
    c = table[(table["panel"] == "c") & table["converged"]]
    for coat, g in c.groupby("coat_area_nm2"):
        if len(g) >= 3:
            k = steepest_rise(g["sqrt_coat_area_times_d0"].to_numpy(),
                                     g["length_nm"].to_numpy())
            knees.append({"coat_area_nm2": coat, **k})
    b = table[(table["panel"] == "b") & table["converged"]]
    jumps_b = []
    for (kappa, d0), g in b.groupby(["kappa_pN_nm", "d0_per_nm"]):
        if len(g) >= 3:  # l falls with x = lambda0/(kappa D0^2): steepest rise in -log10 x
            k = steepest_rise(-np.log10(g["lambda0_over_kappa_d0sq"].to_numpy()),
                                     g["length_nm"].to_numpy())
            jumps_b.append({"kappa_pN_nm": kappa, "d0_per_nm": d0,
                            "x_interval": [10 ** -k["x_low"], 10 ** -k["x_high"]],
                            "l_low_nm": k["y_low"], "l_high_nm": k["y_high"]})
    regime = {}
    if knees:
        regime = {
            "definition": "per coat area, the interval of the increasing-D0 sweep where l rises "
                          "fastest with x = sqrt(a_coat) D0 (a_coat in nm^2, D0 in 1/nm)",
            "per_curve": knees,
            "x_mid_mean": float(np.mean([k["x_mid"] for k in knees])),
            "x_mid_range": [min(k["x_mid"] for k in knees), max(k["x_mid"] for k in knees)],
            "l_mid_mean_nm": float(np.mean([k["y_mid"] for k in knees])),
            "l_below_nm": [min(k["y_low"] for k in knees), max(k["y_low"] for k in knees)],
            "l_above_nm": [min(k["y_high"] for k in knees), max(k["y_high"] for k in knees)],
            "paper": "change of regime near l = {:g}-{:g} nm".format(
                *paper.REGIME_CHANGE_LENGTH_NM),
        }
    return {
        "radius_theory": "R = sqrt(kappa / (2 lambda_eff)), lambda_eff = lambda + 2 kappa D0^2",
        "tube_criterion": f"l >= {LONG_TUBE_ASPECT:g} R",
        "tube_tension_definition": "lambda_tube: arclength-weighted mean of lambda over the band "
                                   "|sin psi| >= 0.99 max (where radius_nm is measured); "
                                   "lambda_pole: lambda at the pole (inside the cap)",
        "radius_deviation": stats,
        "radius_explained_best_by": best,
        "radius_explained_criterion": "smallest spread (std) of R/R_theory - 1 over all tubes",
        "radius_mean_deviation_by_d0": by_d0,
        "regime_change_c": regime,
        "steepest_fall_b": {
            "definition": "per curve, the neighbouring lambda0 values between which l changes "
                          "fastest with log10(lambda0 / (kappa D0^2))",
            "per_curve": jumps_b},
        "failed_points": int((~table["converged"]).sum()),
    }


def plot(data: FigureData):
    """The paper's (a), (b), (c) and, as (d), the deviation of (a)'s radii from the ideal
    cylinder (the project's)."""
    df = data.table
    fig, axes = drawing.figure(2, 2, (10.0, 7.8))
    df = df[df["converged"]]
    a = df[df["panel"] == "a"]
    _radius_panel(axes[0, 0], a)
    _length_tension_panel(axes[0, 1], df[df["panel"] == "b"])
    _length_coat_panel(axes[1, 0], df[df["panel"] == "c"], data.meta.get("regime_change_c") or {})
    _deviation_panel(axes[1, 1], a)
    model = data.meta.get("config", {}).get("model", "")
    fig.suptitle(f"Fig 5 ({model} model): scaling of the tube radius and length; (d): how far "
                 "(a)'s radii are from the ideal cylinder", fontsize=8)
    drawing.place_legends(fig)
    return fig


#: Marker per kappa (pN nm) in (a, a', b); colour per kappa in (a, a'), per D0 in (b).
MARKERS = {42.0: "o", 168.0: "s"}
KAPPA_COLORS = {42.0: "tab:blue", 168.0: "tab:orange"}


def _kappa_style(kappa: float) -> tuple[str, str]:
    return MARKERS.get(kappa, "^"), KAPPA_COLORS.get(kappa, "tab:green")


def _filled_and_hollow(ax, filled: tuple[pd.Series, pd.Series],
                       hollow: tuple[pd.Series, pd.Series], marker: str, color: str,
                       labels: tuple[str, str]) -> None:
    """(x, y) points with lambda from lambda0 as small filled markers under those with lambda
    inside the tube as larger hollow ones: a hollow marker on a filled one shows as a ring."""
    ax.scatter(*filled, marker=marker, s=9, color=color, zorder=3, label=labels[0] or None)
    ax.scatter(*hollow, marker=marker, s=30, facecolors="none", edgecolors=color,
               linewidths=0.8, zorder=4, label=labels[1] or None)


def _radius_panel(ax, a: pd.DataFrame) -> None:
    from matplotlib.lines import Line2D

    handles, labels = [], []
    for kappa, g in a.groupby("kappa_pN_nm"):
        m, col = _kappa_style(kappa)
        _filled_and_hollow(ax, (g["lambda_eff_boundary_pN_per_nm"], g["radius_nm"]),
                           (g["lambda_eff_tube_pN_per_nm"], g["radius_nm"]), m, col,
                           ("", ""))
        lam = np.geomspace(0.7 * g["lambda_eff_tube_pN_per_nm"].min(),
                           1.3 * g["lambda_eff_boundary_pN_per_nm"].max(), 100)
        ax.plot(lam, np.sqrt(kappa / (2 * lam)), color=col, lw=0.9)
        handles.append(Line2D([], [], color=col, marker=m, ms=3, lw=0.9))
        labels.append(drawing.value("kappa", kappa))
    handles += [Line2D([], [], color="k", marker="o", ms=3, ls="none"),
                Line2D([], [], color="k", marker="o", ms=5, ls="none", mfc="none"),
                Line2D([], [], color="k", lw=0.9)]
    labels += [r"$\lambda = \lambda_0$ (at the boundary)",
               r"$\lambda = \lambda_\mathrm{tube}$ (inside the tube)", IDEAL_RADIUS]
    ax.set_xscale("log")
    ax.set_yscale("log")
    for axis in (ax.xaxis, ax.yaxis):
        axis.set_major_formatter(ScalarFormatter())
        axis.set_minor_formatter(NullFormatter())
    ax.set_yticks([20, 30, 40])
    ax.set_xticks([0.02, 0.05, 0.1, 0.2])
    ax.set_xlabel(drawing.label("lambda_eff_pN_per_nm"))
    ax.set_ylabel(drawing.label("radius_nm"))
    ax.legend(handles, labels, loc="lower left")
    drawing.panel_title(ax, rf"tubes ($l \geq {LONG_TUBE_ASPECT:g}R$), "
                        + drawing.value("coat_area", _coat(a)))


#: The ideal cylinder's radius (Derenyi et al.) with the coat's effective tension.
IDEAL_RADIUS = r"$R = \sqrt{\kappa / 2\lambda_\mathrm{eff}}$"


def _coat(df: pd.DataFrame) -> float:
    return float(df["coat_area_nm2"].iloc[0]) if len(df) else float("nan")


def _deviation_panel(ax, a: pd.DataFrame) -> None:
    for kappa, g in a.groupby("kappa_pN_nm"):
        m, col = _kappa_style(kappa)
        k = drawing.value("kappa", kappa)
        _filled_and_hollow(ax, (g["lambda0_pN_per_nm"], 100 * g["R_rel_dev_boundary"]),
                           (g["lambda0_pN_per_nm"], 100 * g["R_rel_dev_tube"]), m, col,
                           (rf"{k}: $\lambda = \lambda_0$",
                            rf"{k}: $\lambda = \lambda_\mathrm{{tube}}$"))
    ax.axhline(0, color="k", lw=0.5)
    ax.set_xscale("log")
    ax.set_xlabel(drawing.label("lambda0"))
    ax.set_ylabel(r"$R\,/\sqrt{\kappa/2\lambda_\mathrm{eff}} - 1$ (%)")
    ax.legend(loc="upper left")
    drawing.panel_title(ax, "deviation of (a) from the ideal cylinder")


def _length_tension_panel(ax, b: pd.DataFrame) -> None:
    from matplotlib.lines import Line2D

    d0s = sorted(b["d0_per_nm"].unique())
    colors = {d0: f"C{i}" for i, d0 in enumerate(d0s)}
    for (kappa, d0), g in b.groupby(["kappa_pN_nm", "d0_per_nm"]):
        ax.plot(g["lambda0_over_kappa_d0sq"], g["length_nm"], marker=_kappa_style(kappa)[0],
                ms=2.5, lw=0.9, ls="-" if kappa == min(MARKERS) else "--", color=colors[d0],
                mfc="none" if kappa != min(MARKERS) else colors[d0])
    handles = [Line2D([], [], color=colors[d0], lw=1.5) for d0 in d0s]
    labels = [drawing.value("d0", d0) for d0 in d0s]
    for kappa in sorted(b["kappa_pN_nm"].unique()):
        m = _kappa_style(kappa)[0]
        handles.append(Line2D([], [], color="k", marker=m, ms=3, lw=0.9,
                              ls="-" if kappa == min(MARKERS) else "--",
                              mfc="none" if kappa != min(MARKERS) else "k"))
        labels.append(drawing.value("kappa", kappa))
    ax.set_xscale("log")
    ax.set_xlabel(drawing.label("lambda0_over_kappa_d0sq"))
    ax.set_ylabel(drawing.label("length_nm"))
    ax.legend(handles, labels, loc="lower left")
    drawing.panel_title(ax, drawing.value("coat_area", _coat(b)) + r", decreasing $\lambda_0$")


def _length_coat_panel(ax, c: pd.DataFrame, regime: dict) -> None:
    for coat, g in c.groupby("coat_area_nm2"):
        ax.plot(g["sqrt_coat_area_times_d0"], g["length_nm"], marker="o", ms=2.5, lw=0.9,
                label=drawing.value("coat_area", coat))
    lo, hi = paper.REGIME_CHANGE_LENGTH_NM
    ax.axhspan(lo, hi, color="0.9", zorder=0,
               label=f"paper: regime change at $l$ = {lo:g}-{hi:g} nm")
    for k in regime.get("per_curve", []):
        ax.axvline(k["x_mid"], color="0.5", ls=":", lw=0.7)
    ax.set_xlabel(drawing.label("sqrt_coat_area_times_d0")
                  + r" ($a_\mathrm{coat}$ in nm$^2$, $D_0$ in 1/nm)")
    ax.set_ylabel(drawing.label("length_nm"))
    ax.legend(loc="upper left")
    held = {k: float(c[parameter(k).column].iloc[0]) for k in ("kappa", "lambda0")} \
        if len(c) else {}
    drawing.panel_title(ax, drawing.fixed(held) + r", increasing $D_0$")
    ax.text(0.98, 0.02, "dotted: steepest rise per curve", transform=ax.transAxes,
            ha="right", fontsize=7)


SPEC = FigureSpec(
    name="fig5",
    alias="scaling",
    title="Fig 5: scaling of the tube radius and length",
    summary="Scaling: tube radius vs lambda_eff with sqrt(kappa/(2 lambda_eff)) (from lambda0 "
            "and from the tension in the tube), length vs lambda0/(kappa D0^2) and vs "
            "sqrt(a_coat) D0.",
    compute=compute,
    plot=plot,
    accuracy=(
        "On the same sweeps, tol 1e-3 (--quick) vs tol 1e-5: length, radius, energy within "
        "5e-5 relative; R/R_theory - 1 within 3e-5 (from lambda0); lambda_eff from the tube "
        "tension (band mean with interpolated band edges, as the radius) within 1e-6 between "
        "tol 1e-3, 1e-4 and 1e-5 on long tubes; at the default tol 1e-4 length, radius and "
        "energy within 2.5e-6, 1e-6. The regime change is located to one grid "
        "interval of D0 (0.0005 1/nm default, 0.002 quick): x = sqrt(a_coat) D0 to +-0.04-0.06 "
        "(default) and +-0.16-0.25 (quick)."
    ),
)
