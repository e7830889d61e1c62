"""``replicate thermal``: how much of the snapthrough survives thermal fluctuations (issue 25).

Under the landscape's conditions (coat 37,700 nm^2, D0 0.015 1/nm, natural edge,
:mod:`replicate.commands.landscape`) the force-controlled path is traced at kappa 168 at ten
lambda0 across the bistable window and a window's width beyond it on each side (folds and
Maxwell point included); kappa 42 is the same dimensionless problem at a quarter of the
tension, its grand potential a quarter of kappa 168's (:mod:`replicate.thermal`). At each
lambda0 of a fine grid, for both kappa, p(l) ∝ exp(-[G0(l) - G0min] / kBT) gives <l>, sigma_l,
the tube-side probability and the barriers in kBT. Panels: (a, b) the deterministic l(lambda0)
curve with <l> ± sigma_l at kappa 168 and 42; (c) the tube-side probability across the window;
(d) p(l) at the Maxwell point and at the folds.

Tables: ``data/thermal.csv`` (per kappa and lambda0), ``_density`` (p(l) of panel d),
``_curve`` (the l(lambda0) curve). Sidecar: conditions, the l grid, the traces, and under
``verdict`` the numbers of the finding (keys carry their units). The plot reads only these.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from .. import drawing, progress
from ..continuation import CurveAnalysis
from ..continuation.analysis import dense
from ..pipeline import FigureData, FigureError, FigureSpec, Option, RunConfig
from ..pulling import zeros_of
from ..schemas import NUMBER, OBJECT, STRING, array, obj
from ..thermal import (
    BODY_TEMPERATURE_K,
    LANDSCAPE_MODELS,
    LANDSCAPE_WHY,
    TAIL_RATIO,
    PathTrace,
    ThermalPath,
    gaussian_sigma_nm,
    kappa_for_barrier_pN_nm,
    kbt_pN_nm,
    require_landscape_model,
    trace_landscape,
)
from .landscape import COAT, D0, KAPPA, KAPPA_SMALL, NATURAL_EDGE, lambda0_curve

#: traced lambda0, as fractions of the bistable window (0, 1: the folds; the Maxwell point is
#: added); kappa 42 uses the same traces (same lambda0 R0^2 / kappa)
TRACE_FRACTIONS = (-1.0, -0.5, 0.0, 0.25, 0.5, 0.75, 1.0, 1.5, 2.0)
QUICK_TRACE_FRACTIONS = (-1.0, 0.0, 0.5, 1.0, 2.0)
#: lambda0 of the table: this many evenly spaced fractions over the traced range (plus the
#: traced ones)
N_FRACTIONS, QUICK_N_FRACTIONS = 151, 61
#: l span first traced (nm); widened until the tails are below TAIL_RATIO of the peak
SPAN_NM = (25.0, 270.0)
#: spacing of the traced tip heights outside the core (nm; in it 4x denser,
#: replicate.thermal.CORE_DENSITY) and of the l grid (nm)
TRACE_STEP_NM, GRID_STEP_NM = 16.0, 0.2
QUICK_TRACE_STEP_NM = 24.0
#: barriers (kBT) whose kappa the verdict gives
TARGETS_KBT = (10.0, 20.0)
#: the p(l) of panel d: at the Maxwell point and the folds (window fractions), every n-th
#: grid point
DENSITY_AT = (("maxwell", None), ("lower_fold", 0.0), ("upper_fold", 1.0))
DENSITY_EVERY = 2

KAPPAS = (KAPPA, KAPPA_SMALL)


def _fraction(an: CurveAnalysis, lambda0: float) -> float:
    lo, hi = an.bistable
    return (lambda0 - lo) / (hi - lo)


def _lambda0(an: CurveAnalysis, fraction: float, kappa: float = KAPPA) -> float:
    """lambda0 (pN/nm) at ``kappa`` of a window fraction of the kappa-168 curve ``an``."""
    lo, hi = an.bistable
    return (lo + fraction * (hi - lo)) * kappa / KAPPA


def _row(an: CurveAnalysis, path: ThermalPath, lambda0: float, traced: bool,
         temperature: float) -> dict:
    d = path.at(lambda0)
    frac = _fraction(an, lambda0 * KAPPA / path.kappa)
    inside = -1e-9 <= frac <= 1 + 1e-9
    row = {"kappa_pN_nm": path.kappa, "lambda0_pN_per_nm": lambda0,
           "lambda_tilde": path.landscape.lambda_tilde_of(path.kappa, lambda0),
           "window_fraction": frac, "traced": traced, "in_window": inside,
           "temperature_K": temperature, "mean_length_nm": d.mean_nm,
           "std_length_nm": d.std_nm, "tube_probability": d.tube_probability,
           "divide_length_nm": d.divide_nm}
    for name, side in (("dome", d.dome), ("tube", d.tube)):
        well = side.minimum_nm is not None
        row[f"{name}_well_length_nm"] = side.minimum_nm if well else None
        row[f"{name}_std_length_nm"] = side.std_nm if well else None
        row[f"barrier_{name}_saddle_kBT"] = side.depth_kBT if inside and well else None
    row["tail_ratio"] = d.tail_ratio
    return row


#: columns empty where they do not apply (no well on a side; barriers outside the window)
SPARSE = [f"{s}_{k}" for s in ("dome", "tube") for k in ("well_length_nm", "std_length_nm")] \
    + [f"barrier_{s}_saddle_kBT" for s in ("dome", "tube")]


def curve_rows(an: CurveAnalysis, lambda0_range: tuple[float, float]) -> list[dict]:
    """The deterministic l(lambda0) curve at both kappa, dense in l (a cubic spline of lambda0
    in l through the traced points, folds included), inside ``lambda0_range`` (kappa 168);
    stable outside the fold heights (fold rule), and the folds."""
    h, v = an.branch.heights, an.branch.values
    ls, lam = dense(h, v, 600)
    f1, f2 = an.folds[0].height, an.folds[1].height
    keep = (lam >= lambda0_range[0]) & (lam <= lambda0_range[1])
    rows = []
    for kappa in KAPPAS:
        scale = kappa / KAPPA
        rows += [{"kappa_pN_nm": kappa, "kind": "curve", "lambda0_pN_per_nm": x * scale,
                  "window_fraction": _fraction(an, x), "length_nm": y,
                  "stable": not f1 < y < f2} for x, y in zip(lam[keep], ls[keep], strict=True)]
        rows += [{"kappa_pN_nm": kappa, "kind": "fold", "lambda0_pN_per_nm": f.value * scale,
                  "window_fraction": _fraction(an, f.value), "length_nm": f.height,
                  "stable": False} for f in an.folds[:2]]
    return rows


def density_rows(an: CurveAnalysis, path: ThermalPath, lambda0: float, at: str) -> list[dict]:
    """p(l) and the landscape in kBT at ``lambda0`` (pN/nm, the path's kappa), named ``at``."""
    d = path.at(lambda0)
    head = {"at": at, "kappa_pN_nm": path.kappa, "lambda0_pN_per_nm": lambda0,
            "window_fraction": _fraction(an, lambda0 * KAPPA / path.kappa)}
    k = slice(None, None, DENSITY_EVERY)
    return [{**head, "length_nm": x, "density_per_nm": p, "landscape_kBT": u}
            for x, p, u in zip(d.length_nm[k], d.density_per_nm[k], d.landscape_kBT[k],
                               strict=True)]


def _free_states(trace: PathTrace, kbt: float) -> dict:
    """Dome, saddle and tube of a trace inside the window (zeros of f refined, df/dl by a
    central difference, as ``replicate pull`` reports them) with the Gaussian sigma at the
    trace's kappa."""
    zeros = zeros_of(trace.family, list(trace.states))
    kinds = [z.kind for z in zeros]
    if kinds != ["dome", "saddle", "tube"]:
        raise FigureError(f"lambda0 = {trace.family.params.lambda0:.6g} pN/nm: free states "
                          f"{kinds}, not dome, saddle, tube")
    return {z.kind: {"length_nm": z.length_nm, "slope_pN_per_nm": z.slope_pN_per_nm,
                     "grand_potential_pN_nm": z.grand_potential_pN_nm,
                     "gaussian_sigma_nm": (gaussian_sigma_nm(z.slope_pN_per_nm, kbt)
                                           if z.kind != "saddle" else None)}
            for z in zeros}


def verdict(an: CurveAnalysis, paths: dict[float, ThermalPath], maxwell_states: dict,
            temperature: float, kbt: float) -> dict:
    """The finding as numbers (flat keys with units; kappa in the key where it matters)."""
    out: dict = {"temperature_K": temperature, "kBT_pN_nm": kbt}
    dome, saddle, tube = (maxwell_states[k] for k in ("dome", "saddle", "tube"))
    distance = tube["length_nm"] - dome["length_nm"]
    out["maxwell_dome_tube_distance_nm"] = distance
    refined = {"dome": (saddle["grand_potential_pN_nm"] - dome["grand_potential_pN_nm"]),
               "tube": (saddle["grand_potential_pN_nm"] - tube["grand_potential_pN_nm"])}
    for kappa, path in paths.items():
        k = f"kappa{kappa:g}_"
        scale = kappa / KAPPA
        lo, hi = (x * scale for x in an.bistable)
        p90, p10 = path.crossing(0.9), path.crossing(0.1)
        width = None if p90 is None or p10 is None else p10 - p90
        fixed = ThermalPath(path.landscape, kappa, kbt, (saddle["length_nm"],) * 2)
        f90, f10 = fixed.crossing(0.9), fixed.crossing(0.1)
        out[k + "width_10_90_over_window_maxwell_divide"] = (
            None if f90 is None or f10 is None else (f10 - f90) / (hi - lo))
        out |= {k + "window_width_pN_per_nm": hi - lo,
                k + "lambda0_tube_probability_90_pN_per_nm": p90,
                k + "lambda0_tube_probability_10_pN_per_nm": p10,
                k + "width_10_90_pN_per_nm": width,
                k + "width_10_90_over_window": None if width is None else width / (hi - lo)}
        m = path.at(an.maxwell * scale)
        sig_d = dome["gaussian_sigma_nm"] / np.sqrt(scale)  # sigma^2 ∝ 1 / kappa
        sig_t = tube["gaussian_sigma_nm"] / np.sqrt(scale)
        out |= {k + "maxwell_lambda0_pN_per_nm": an.maxwell * scale,
                k + "maxwell_tube_probability": m.tube_probability,
                k + "maxwell_mean_length_nm": m.mean_nm,
                k + "maxwell_std_length_nm": m.std_nm,
                k + "maxwell_dome_std_length_nm": m.dome.std_nm,
                k + "maxwell_tube_std_length_nm": m.tube.std_nm,
                k + "maxwell_dome_gaussian_sigma_nm": sig_d,
                k + "maxwell_tube_gaussian_sigma_nm": sig_t,
                k + "maxwell_distance_over_sigma_sum": distance / (sig_d + sig_t),
                k + "maxwell_barrier_dome_saddle_kBT": refined["dome"] * scale / kbt,
                k + "maxwell_barrier_tube_saddle_kBT": refined["tube"] * scale / kbt,
                k + "maxwell_barrier_dome_saddle_sampled_kBT": m.dome.depth_kBT,
                k + "maxwell_barrier_tube_saddle_sampled_kBT": m.tube.depth_kBT}
        upper, lower = path.at(hi), path.at(lo)  # at the folds: the largest barriers
        out |= {k + "upper_fold_barrier_dome_saddle_kBT": upper.dome.depth_kBT,
                k + "lower_fold_barrier_tube_saddle_kBT": lower.tube.depth_kBT,
                k + "largest_barrier_kBT": max(upper.dome.depth_kBT, lower.tube.depth_kBT)}
    base = f"kappa{KAPPA:g}_"
    largest = out[base + "largest_barrier_kBT"] * kbt
    maxwell = 0.5 * (refined["dome"] + refined["tube"])
    for target in TARGETS_KBT:
        out[f"kappa_largest_barrier_{target:g}_kBT_pN_nm"] = kappa_for_barrier_pN_nm(
            largest, KAPPA, target, kbt)
        out[f"kappa_maxwell_barrier_{target:g}_kBT_pN_nm"] = kappa_for_barrier_pN_nm(
            maxwell, KAPPA, target, kbt)
    return out


def compute(cfg: RunConfig) -> FigureData:
    require_landscape_model(cfg.model)
    temperature = float(cfg.options.get("temperature") or BODY_TEMPERATURE_K)
    kbt = kbt_pN_nm(temperature)
    settings, model = cfg.settings, cfg.model
    an = lambda0_curve(model, KAPPA, settings)
    if an.bistable is None or len(an.folds) < 2 or an.maxwell is None:
        raise FigureError("the lambda0 curve does not fold: no bistable window")
    fractions = QUICK_TRACE_FRACTIONS if cfg.quick else TRACE_FRACTIONS
    traced = sorted({*(_lambda0(an, f) for f in fractions), an.maxwell})
    try:
        land, traces = trace_landscape(
            an, traced, SPAN_NM, settings, step_nm=GRID_STEP_NM, kappa_min=min(KAPPAS),
            kbt=kbt, max_step_nm=QUICK_TRACE_STEP_NM if cfg.quick else TRACE_STEP_NM)
    except ValueError as exc:
        raise FigureError(str(exc)) from None
    between = (an.folds[0].height, an.folds[1].height)
    paths = {kappa: ThermalPath(land, kappa, kbt, between) for kappa in KAPPAS}
    maxwell_trace = next(t for t in traces if t.family.params.lambda0 == an.maxwell)
    free = _free_states(maxwell_trace, kbt)
    n = QUICK_N_FRACTIONS if cfg.quick else N_FRACTIONS
    grid = np.linspace(fractions[0], fractions[-1], n)
    rows, density = [], []
    with progress.stage("distributions", total=len(KAPPAS), unit="kappa") as line:
        for kappa, path in paths.items():
            line.show(f"kappa = {kappa:g} pN nm")
            scale = kappa / KAPPA
            lams = sorted({*(_lambda0(an, f, kappa) for f in grid), *(x * scale for x in traced)})
            exact = {x * scale for x in traced}
            rows += [_row(an, path, lam, lam in exact, temperature) for lam in lams]
            for at, frac in DENSITY_AT:
                lam = an.maxwell if frac is None else _lambda0(an, frac)
                density += density_rows(an, path, lam * scale, at)
            line.advance()
    table = pd.DataFrame(rows)
    meta = {
        "conditions": {"coat_area_nm2": COAT, "d0_per_nm": D0[model], "model": model,
                       "kappa_pN_nm": list(KAPPAS), "edge": "natural",
                       "temperature_K": temperature, "kBT_pN_nm": kbt,
                       "r0_nm": land.r0_nm, "traced_at_kappa_pN_nm": KAPPA},
        "solver": settings.as_dict(),
        "window": {"bistable_pN_per_nm_at_kappa_168": list(an.bistable),
                   "maxwell_pN_per_nm_at_kappa_168": an.maxwell,
                   "fold_lengths_nm": list(between)},
        "grid": {"length_range_nm": [float(land.length_nm[0]), float(land.length_nm[-1])],
                 "length_step_nm": float(land.length_nm[1] - land.length_nm[0]),
                 "first_span_nm": list(SPAN_NM), "tail_ratio_limit": TAIL_RATIO,
                 "largest_tail_ratio": float(table["tail_ratio"].max()),
                 "trace_max_step_nm": QUICK_TRACE_STEP_NM if cfg.quick else TRACE_STEP_NM,
                 "lambda0_interpolation": "cubic Hermite in lambda0 R0^2/kappa with "
                                          "dG0/dlambda0 = A - pi R_edge^2 (envelope theorem)"},
        "traces": [{"lambda0_pN_per_nm": t.family.params.lambda0,
                    "window_fraction": _fraction(an, t.family.params.lambda0),
                    "n_points": len(t.states), "seconds": t.seconds} for t in traces],
        "maxwell_free_states": free,
        "verdict": verdict(an, paths, free, temperature, kbt),
    }
    tail = meta["grid"]["largest_tail_ratio"]
    if tail > TAIL_RATIO:
        raise FigureError(f"density at the ends of the l grid {tail:.2g} of its peak "
                          f"(> {TAIL_RATIO:g})")
    lam_range = (_lambda0(an, fractions[0]), _lambda0(an, fractions[-1]))
    return FigureData(table, meta, {"density": pd.DataFrame(density),
                                    "curve": pd.DataFrame(curve_rows(an, lam_range))})


# ---------------------------------------------------------------- plot


def _curve_panel(ax, curve: pd.DataFrame, table: pd.DataFrame, kappa: float, maxwell: float,
                 legend: bool) -> None:
    c = curve[(curve["kappa_pN_nm"] == kappa) & (curve["kind"] == "curve")]
    drawing.draw_curve(ax, c["lambda0_pN_per_nm"].to_numpy(), c["length_nm"].to_numpy(),
                       c["stable"].to_numpy(bool), color="k", lw=1.0,
                       label="deterministic (dashed: unstable)")
    f = curve[(curve["kappa_pN_nm"] == kappa) & (curve["kind"] == "fold")]
    ax.plot(f["lambda0_pN_per_nm"], f["length_nm"], ls="none", color="k", label="fold",
            **drawing.CURVE_STYLES["fold"][1])
    t = table[table["kappa_pN_nm"] == kappa].sort_values("lambda0_pN_per_nm")
    x, m, s = t["lambda0_pN_per_nm"], t["mean_length_nm"], t["std_length_nm"]
    ax.fill_between(x, m - s, m + s, color="C0", alpha=0.25, lw=0,
                    label=r"$\langle l\rangle \pm \sigma_l$")
    ax.plot(x, m, color="C0", lw=1.4, label=r"$\langle l\rangle$")
    ax.axvline(maxwell, color="C3", ls=":", lw=0.8, label="Maxwell point")
    ax.set(xlabel=drawing.label("lambda0"), ylabel=drawing.label("tip_height"))
    drawing.panel_title(ax, drawing.value("kappa", kappa))
    if legend:  # one legend for (a, b), below the figure
        handles, labels = ax.get_legend_handles_labels()
        ax.figure.legend(handles, ["(a, b): " + labels[0], *labels[1:]],
                         loc="outside lower center", ncols=len(labels))


def _density_panel(ax, density: pd.DataFrame, kappas: list[float]) -> None:
    """p(l) at the Maxwell point and the two folds (colour) for each kappa (line style), with
    a legend of the colours and of the styles."""
    from matplotlib.lines import Line2D

    styles = {kappas[0]: "-", kappas[1]: "--"}
    names = {"maxwell": "Maxwell point", "lower_fold": "lower fold", "upper_fold": "upper fold"}
    colors = {at: f"C{k + 2}" for k, at in enumerate(names)}
    for (at, kappa), g in density.groupby(["at", "kappa_pN_nm"], sort=False):
        ax.plot(g["length_nm"], g["density_per_nm"], styles[kappa], color=colors[at])
    shown = [at for at in names if at in set(density["at"])]
    handles = [Line2D([], [], color=colors[at]) for at in shown]
    handles += [Line2D([], [], color="k", ls=styles[k]) for k in kappas]
    ax.legend(handles, [names[at] for at in shown] + [drawing.value("kappa", k) for k in kappas],
              loc="upper right")
    ax.set(xlabel=drawing.label("tip_height"), ylabel=drawing.label("density_per_nm"))


def plot(data: FigureData):
    """(a, b) l(lambda0) with <l> ± sigma_l; (c) tube-side probability; (d) p(l)."""
    table, density, curve = data.table, data.extra["density"], data.extra["curve"]
    meta, v = data.meta, data.meta["verdict"]
    kappas = meta["conditions"]["kappa_pN_nm"]
    fig, axes = drawing.figure(2, 2, (9.6, 7.6))
    (ax_a, ax_b), (ax_c, ax_d) = axes
    for ax, kappa in ((ax_a, kappas[0]), (ax_b, kappas[1])):
        _curve_panel(ax, curve, table, kappa, v[f"kappa{kappa:g}_maxwell_lambda0_pN_per_nm"],
                     ax is ax_a)
    ax_c.axvspan(0.0, 1.0, facecolor="0.88", edgecolor="0.55", lw=0.6, label="bistable window")
    for k, kappa in enumerate(kappas):
        t = table[table["kappa_pN_nm"] == kappa].sort_values("window_fraction")
        ratio = v[f"kappa{kappa:g}_width_10_90_over_window"]
        label = drawing.value("kappa", kappa) + ("" if ratio is None else
                                                 f": {ratio:.2f} windows")
        ax_c.plot(t["window_fraction"], t["tube_probability"], color=f"C{k}", label=label)
    for level in (0.1, 0.9):
        ax_c.axhline(level, color="0.5", ls=":", lw=0.8)
    ax_c.set(xlabel=r"window fraction $(\lambda_0 - \lambda_{fold,1}) / (\lambda_{fold,2} - "
                    r"\lambda_{fold,1})$", ylabel=drawing.label("tube_probability"))
    drawing.panel_title(ax_c, f"tube-side probability at {meta['conditions']['temperature_K']:g}"
                        " K (legend: its 10-90 % width)")
    ax_c.legend(loc="center right")
    _density_panel(ax_d, density, kappas)
    ax_d.axvline(meta["maxwell_free_states"]["saddle"]["length_nm"], color="0.5", lw=0.6,
                 ls=":")
    drawing.panel_title(ax_d, "$p(l)$ (dotted: the saddle at the Maxwell point)")
    cond = meta["conditions"]
    edge = NATURAL_EDGE if cond["edge"] == "natural" else f"{cond['edge']} edge"
    fig.suptitle(f"Tip height at {cond['temperature_K']:g} K along the pulled path: "
                 + drawing.fixed({"coat_area": cond["coat_area_nm2"], "d0": cond["d0_per_nm"]},
                                 cond["model"]) + f"; {edge}\none-coordinate reduction along "
                 "the axisymmetric constrained minimum (no fluctuation determinant, "
                 "axisymmetric paths only)", fontsize=8)
    drawing.place_legends(fig)
    return fig


def report(record: dict) -> str:
    v = record["verdict"]
    parts = [f"kappa {k:g}: 10-90 % over {v[f'kappa{k:g}_width_10_90_over_window']:.2f} "
             f"windows, largest barrier {v[f'kappa{k:g}_largest_barrier_kBT']:.2f} kBT"
             for k in record["conditions"]["kappa_pN_nm"]]
    return (f"thermal: {record['seconds']:.1f} s -> {record['outputs'].get('png', '')} ("
            + "; ".join(parts) + f"; 10 kBT at kappa {v['kappa_largest_barrier_10_kBT_pN_nm']:.0f}"
            " pN nm)")


SPEC = FigureSpec(
    default_model="variational",
    models=LANDSCAPE_MODELS,
    models_why=LANDSCAPE_WHY,
    name="thermal",
    alias="fluctuations",
    title="Thermal fluctuations of the tip height",
    summary="Thermal fluctuations of the tip height along the pulled path at body temperature: "
            "p(l) ∝ exp(-G0(l)/kBT), <l> ± sigma_l over the deterministic l(lambda0) curve, the "
            "tube-side probability across the bistable window, barriers in kBT and the kappa "
            "at which they reach 10 and 20 kBT (kappa 168 and 42).",
    compute=compute,
    plot=plot,
    accuracy="Halving the spacing of the traced tip heights (16 -> 8 nm, 4 -> 2 nm in the "
             "core) changes <l> by 2e-4 nm, sigma_l by 3e-4 nm, the tube-side probability by "
             "2e-5 and barriers by 2e-5 kBT (Maxwell point); against tip heights 4 nm apart (2 "
             "nm in the core) <l> is within 1.2e-3 nm, sigma_l 4e-4 nm, the probability 1.2e-4 "
             "and barriers 2.2e-4 kBT across the table; "
             "halving the l grid changes the probability by <= 6e-6; the lambda0 "
             "interpolation agrees with direct traces to <= 2.4e-4 in the probability and "
             "6e-4 kBT in the barriers; barriers agree with the landscape's refined ones to "
             "1e-3 kBT (docs/thermal.md).",
    options=(Option("temperature", "float", BODY_TEMPERATURE_K,
                    "Temperature (K) of the Boltzmann distribution of the tip height (above "
                    "about 400 K the lower tail at kappa 42 no longer fits above l = 0).",
                    bounds=(50.0, 400.0)),),
    sparse=SPARSE,
    report=report,
    record={"verdict": OBJECT,
            "conditions": obj(kappa_pN_nm=array(NUMBER, 2), temperature_K=NUMBER,
                              coat_area_nm2=NUMBER, d0_per_nm=NUMBER, model=STRING,
                              edge=STRING),
            "maxwell_free_states": obj(saddle=obj(length_nm=NUMBER))},
)
