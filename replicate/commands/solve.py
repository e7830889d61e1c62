"""``replicate solve``: one equilibrium shape at the user's parameters.

Table: the shape and fields in physical units, one row per mesh node; sidecar: the parameters,
solver settings and the derived quantities (``result``).
"""

from __future__ import annotations

import pandas as pd

from .. import drawing, output
from ..energy import grand_potential_pN_nm
from ..membrane import equilibrium
from ..model import coat_profiles, curvatures
from ..pipeline import (
    FigureData,
    FigureSpec,
    RunConfig,
    check_physics,
    physics_options,
    physics_params,
)
from ..schemas import INTEGER, NUMBER, PARAMETERS_RECORD, nullable, obj
from ..solver import Solution


def shape_table(sol: Solution) -> pd.DataFrame:
    """The shape and fields of a solution in physical units (one row per mesh node)."""
    p = sol.params
    h, dev = curvatures(sol.y)
    c0, d0, _, _ = coat_profiles(sol.a, sol.dimensionless)
    return pd.DataFrame({
        "area_nm2": sol.a * p.area_scale,
        "arclength_nm": sol.arclength_nm,
        "r_nm": sol.r_nm,
        "z_nm": sol.z_nm,
        "psi_rad": sol.y[2],
        "H_per_nm": h / p.r0,
        "D_per_nm": dev / p.r0,
        "lambda_pN_per_nm": p.tension_pN_per_nm(sol.y[5]),
        "C0_per_nm": c0 / p.r0,
        "D0_per_nm": d0 / p.r0,
    })


def compute(cfg: RunConfig) -> FigureData:
    params = physics_params(cfg)
    sol = equilibrium(params, settings=cfg.settings)
    # --json prints ``result``: the parameters it was solved at, the derived quantities, the
    # overhang (the paper's tube criterion) and the grand potential under tension control
    result = {"parameters": params.as_dict(), **sol.summary(), "overhang": sol.overhang,
              "grand_potential_pN_nm": grand_potential_pN_nm(sol)}
    meta = {"parameters": params.as_dict(), "solver": cfg.settings.as_dict(), "result": result}
    return FigureData(shape_table(sol), meta)


def plot(data: FigureData):
    """The meridian, its parameters and model in the title (on two lines), l and R below."""
    p, r = data.meta["parameters"], data.meta["result"]
    t = data.table
    fig, axes = drawing.figure(1, 1, (8.0, 3.6))
    ax = axes[0, 0]
    drawing.draw_shape(ax, t["r_nm"].to_numpy(), t["z_nm"].to_numpy(), color="k")
    ax.set_aspect("equal", adjustable="box")  # the whole domain, as high as the shape
    ax.set_xlim(-float(t["r_nm"].max()), float(t["r_nm"].max()))
    ax.set_ylim(min(-20.0, 1.1 * float(t["z_nm"].min())), max(150.0, 1.2 * float(t["z_nm"].max())))
    fig.suptitle(drawing.fixed({k: p[k] for k in ("kappa", "lambda0")}) + "\n"
                 + drawing.fixed({k: p[k] for k in ("d0", "coat_area")}, p["model"]),
                 fontsize=8)
    overhang = ", overhangs" if r.get("overhang") else ""
    drawing.panel_title(ax, f"$l$ = {output.number_text(r['length_nm'], 1)} nm, "
                            f"$R$ = {_radius(r, 1)}{overhang}", fontsize=8)
    return fig


def _radius(result: dict, digits: int) -> str:
    """The radius for a message: in nm, or why there is none."""
    text = output.number_text(result["radius_nm"], digits, none="none (no near-vertical band)")
    return text if result["radius_nm"] is None else f"{text} nm"


def report(record: dict) -> str:
    r = record["result"]
    overhang = " (overhangs: a tube)" if r.get("overhang") else ""
    grand = r.get("grand_potential_pN_nm")
    return (f"l = {output.number_text(r['length_nm'])} nm{overhang}, R = {_radius(r, 2)}, "
            f"E = {r['energy_pN_nm']:.1f} pN nm (E/kappa = {r['energy_over_kappa']:.3f})"
            + ("" if grand is None else f", G = {grand:.1f} pN nm")
            + f", {r['n_nodes']} nodes, {record['seconds']:.2f} s -> {record['outputs']['csv']}")


SPEC = FigureSpec(
    name="solve",
    alias="",
    title="One equilibrium shape at the given parameters",
    summary="One equilibrium shape at the given parameters: data/solve.csv (the shape and "
            "fields per mesh node), data/solve.json, figures/solve.png.",
    compute=compute,
    plot=plot,
    accuracy="l, R, E within 0.4 tol (relative) of the converged values (replicate accuracy).",
    options=physics_options(),
    in_all=False,
    report=report,
    json_result="result",
    check=check_physics,
    record={"parameters": PARAMETERS_RECORD,
            "result": obj(length_nm=NUMBER, radius_nm=nullable(NUMBER), energy_pN_nm=NUMBER,
                          energy_over_kappa=NUMBER, n_nodes=INTEGER)},
)
