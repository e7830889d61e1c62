"""compare-models: the ``published`` and ``variational`` model variants side by side.

At the paper's parameters (coat 37,700 nm^2, D0 0.015 1/nm): tube length and E/kappa against the
dimensionless tension lambda_tilde = lambda0 R0^2 / kappa (the only way kappa and lambda0 enter),
traced through the folds for each variant, with the folds / steepest point marked, natural
decreasing-lambda0 sweep points at kappa = 168 on top, and the first-variation check of each
variant along its curve (:func:`replicate.energy.max_relative_first_variation`: 0 for an
equilibrium of the energy, O(0.1-1) otherwise). Bottom row: the two readings the paper quotes,
l(lambda0) at kappa = 168 pN nm and l(kappa) at lambda0 = 0.01 pN/nm.

The published variant (f_L = 1/2, the authors' code) has no fold at D0 = 0.015: its tube grows
continuously, steepest at lambda_tilde ~ 0.0478 (lambda0 ~ 0.020 at kappa 168, inside the paper's
bracket 0.017-0.023). The variational variant (f_L = 1, the Euler-Lagrange equation of the
energy) folds: a genuine snapthrough at lambda_tilde ~ 0.105-0.116 (lambda0 0.0439-0.0487).
"""

from __future__ import annotations

import math

import numpy as np

from .. import drawing
from ..branches import behaviour
from ..energy import max_relative_first_variation
from ..model import F_L, Params
from ..paper import LAMBDA0_BRACKET
from ..pipeline import FigureData, FigureSpec, RunConfig
from ..rows import curve_summary, describe_transition, tidy
from ..series import run_series

COAT, D0 = 37700.0, 0.015
KAPPA, LAMBDA0 = 168.0, 0.01
LAMBDA_RANGE = (0.001, 0.1)
KAPPA_RANGE = (21.0, 336.0)
MODELS = ("published", "variational")
PAPER_BRACKET = LAMBDA0_BRACKET  # pN/nm, transition at kappa = 168 (docs/paper_claims.md)


def reading(an) -> dict | None:
    """Transition of a curve with its lambda_tilde."""
    t = describe_transition(an)
    if t is None:
        return None
    p = an.problem.at(t["value"])
    return {**t, "lambda_tilde": p.lambda_tilde, "behaviour": behaviour(an),
            "bistable": list(an.bistable) if an.bistable else None, "maxwell": an.maxwell,
            "folds": [{"value": f.value, "length_nm": f.height, "kind": f.kind}
                      for f in an.folds]}


def compute(cfg: RunConfig) -> FigureData:
    n = 7 if cfg.quick else 15
    rows, meta_models = [], {}
    for model in MODELS:
        base = Params(kappa=KAPPA, lambda0=LAMBDA0, d0=D0, coat_area=COAT, model=model)
        lam = run_series(base, "lambda0", *LAMBDA_RANGE,
                                np.geomspace(LAMBDA_RANGE[1], LAMBDA_RANGE[0], n), cfg.settings,
                                "abc", model)
        kap = run_series(base, "kappa", *KAPPA_RANGE, np.geomspace(*KAPPA_RANGE, n),
                                cfg.settings, "e", model)
        lam_rows = lam.rows()
        fv = {p.height: max_relative_first_variation(p.state)
              for p in lam.analysis.branch.points}
        fv |= {sol.length_nm: max_relative_first_variation(sol) for sol, _, _ in lam.ends}
        sweep_fv = {p.value: max_relative_first_variation(p.state)
                    for p in lam.points if p.state is not None}
        for r in lam_rows:
            if r["kind"] == "curve":
                r["first_variation_max_relative"] = fv[r["length_nm"]]
            elif r["kind"] == "sweep" and r["converged"]:
                r["first_variation_max_relative"] = sweep_fv[r["lambda0_pN_per_nm"]]
            else:
                r["first_variation_max_relative"] = math.nan
        rows += lam_rows
        rows += [{**r, "panel": "d"} for r in lam_rows]  # the kappa = 168 reading in lambda0
        rows += [{**r, "first_variation_max_relative": math.nan} for r in kap.rows()]
        fvs = np.array(list(fv.values()))
        meta_models[model] = {
            "f_L": F_L[model],
            "transition_lambda0_at_kappa_168": reading(lam.analysis),
            "transition_kappa_at_lambda0_0.01": reading(kap.analysis),
            "first_variation_max_relative": {"min": float(fvs.min()),
                                             "median": float(np.median(fvs)),
                                             "max": float(fvs.max())},
            "curve_lambda0": curve_summary(lam.analysis),
            "curve_kappa": curve_summary(kap.analysis),
        }
    table = tidy(rows)
    r0 = Params().r0
    table.insert(8, "lambda_tilde", table["lambda0_pN_per_nm"].astype(float) * r0**2
                 / table["kappa_pN_nm"].astype(float))
    pub = meta_models["published"]["transition_lambda0_at_kappa_168"]
    meta = {"conditions": {"coat_area_nm2": COAT, "d0_per_nm": D0, "r0_nm": r0},
            "paper_bracket_lambda0_pN_per_nm": list(PAPER_BRACKET),
            "published_in_paper_bracket": bool(pub and PAPER_BRACKET[0] <= pub["value"]
                                               <= PAPER_BRACKET[1]),
            "models": meta_models}
    return FigureData(table, meta)


def _first_variation_panel(ax, t, tol: float) -> None:
    """The relative first variation of the energy along each model's lambda0 curve against
    the tip height (single-valued through the folds, and smooth through the published
    model's steep transition, where against lambda_tilde it is a spike); the band below the
    solver tolerance is zero to the solver's accuracy."""
    sub = t[(t["panel"] == "abc") & t["first_variation_max_relative"].notna()]
    for i, (model, g) in enumerate(sub.groupby("series", sort=False)):
        c = g[g["kind"] == "curve"].sort_values("length_nm")
        s = g[g["kind"] == "sweep"]
        ax.plot(c["length_nm"], c["first_variation_max_relative"].astype(float), color=f"C{i}",
                label=model)
        ax.plot(s["length_nm"], s["first_variation_max_relative"].astype(float), "v", ms=3,
                color=f"C{i}")
    ax.set_yscale("log")
    low = min(ax.get_ylim()[0], 0.3 * tol)
    ax.axhspan(low, tol, color="0.9", zorder=0, label=f"below tol {tol:g}: zero to accuracy")
    ax.set_ylim(low, None)
    ax.set_xlabel(drawing.label("length_nm"))
    ax.set_ylabel("first variation of the energy (relative)")
    ax.legend(title="0: an equilibrium of the energy")
    drawing.panel_title(ax, "first variation along (a)")


def _readings(ax, models: dict) -> None:
    """The transitions each model's curves show, as text."""
    ax.axis("off")
    lines = []
    for model, m in models.items():
        lines.append(f"{model} ($f_L$ = {m['f_L']:g})")
        for key, name, unit in (("transition_lambda0_at_kappa_168",
                                 r"$\lambda_0$ at $\kappa$ = 168", "pN/nm"),
                                ("transition_kappa_at_lambda0_0.01",
                                 r"$\kappa$ at $\lambda_0$ = 0.01", "pN nm")):
            r = m[key]
            if r is None:
                lines.append(f"    {name}: none")
            elif r["kind"] == "fold":
                lo, hi = r["bistable"]
                lines.append(f"    {name}: folds {lo:.5g}-{hi:.5g} {unit}")
            else:
                lines.append(f"    {name}: no fold, steepest at {r['value']:.4g} {unit}")
        fvm = m["first_variation_max_relative"]
        lines.append(f"    first variation {fvm['min']:.1e} ... {fvm['max']:.1e}")
    ax.text(0.0, 1.0, "\n".join(lines), va="top", fontsize=8, linespacing=1.5,
            transform=ax.transAxes)
    drawing.panel_title(ax, "readings")


def plot(data: FigureData):
    t = data.table
    fig, axes = drawing.figure(2, 3, (11.0, 7.6))
    drawing.curve_panel(axes[0, 0], t, "abc", "length_nm", log_x=True, x="lambda_tilde")
    drawing.curve_panel(axes[0, 1], t, "abc", "energy_over_kappa", log_x=True, x="lambda_tilde",
                        legend_loc=None)
    for ax in axes[0, :2]:
        drawing.panel_title(ax, drawing.value("kappa", KAPPA) + ", both models")
    _first_variation_panel(axes[0, 2], t, data.meta.get("config", {}).get("solver", {}).get(
        "tol", 1e-4))
    drawing.curve_panel(axes[1, 0], t, "d", "length_nm", log_x=True)
    axes[1, 0].axvspan(*PAPER_BRACKET, color="0.9", zorder=0)
    drawing.panel_title(axes[1, 0], drawing.value("kappa", KAPPA) + " (grey: paper's bracket)")
    drawing.curve_panel(axes[1, 1], t, "e", "length_nm", log_x=True)
    drawing.panel_title(axes[1, 1], drawing.value("lambda0", LAMBDA0))
    _readings(axes[1, 2], data.meta.get("models", {}))
    fig.suptitle("Model variants at " + drawing.fixed({"coat_area": COAT, "d0": D0})
                 + ": published ($f_L$ = 1/2) and variational ($f_L$ = 1); points: "
                 r"decreasing-$\lambda_0$ (▼) / increasing-$\kappa$ (▲) sweeps"
                 "\n" + drawing.stability_note(MODELS), fontsize=8)
    drawing.place_legends(fig, shared=[axes[0, :2]])  # (a, b): one legend
    return fig


SPEC = FigureSpec(
    name="models",
    alias="compare-models",
    title="The two model variants side by side",
    summary="published vs variational model at coat 37,700 nm^2, D0 0.015: l and E/kappa "
            "against lambda0 R0^2/kappa with folds / steepest point, the kappa = 168 and "
            "lambda0 = 0.01 readings, and each model's first-variation check.",
    compute=compute,
    plot=plot,
    sparse=("first_variation_max_relative",),
    accuracy="Lengths/energies ~1e-4 relative at tol 1e-4 (1e-3 with --quick); folds to the "
             "solver tolerance, steepest points ~1e-3 relative (spline on points ~6 nm apart). "
             "The first-variation check of the variational model falls with the tolerance "
             "(<= ~1e-4 at tol 1e-4); that of the published model stays O(0.1) whatever the "
             "tolerance: it measures the model, not the numerics.",
)
