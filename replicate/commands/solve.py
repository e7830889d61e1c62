"""``replicate solve``: one equilibrium shape at the user's parameters.

Table: the shape and fields in physical units, one row per mesh node; sidecar: the parameters,
solver settings and the derived quantities (``result``).
"""

from __future__ import annotations

import pandas as pd

from .. import drawing, output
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
    meta = {"parameters": params.as_dict(), "solver": cfg.settings.as_dict(),
            "result": sol.summary()}
    return FigureData(shape_table(sol), meta)


def plot(data: FigureData):
    p, r = data.meta["parameters"], data.meta["result"]
    t = data.table
    fig, axes = drawing.figure(1, 1, (4.0, 4.0))
    drawing.draw_shape(axes[0, 0], t["r_nm"].to_numpy(), t["z_nm"].to_numpy(), color="k")
    axes[0, 0].set_title(
        f"kappa={p['kappa']:g} pN nm, lambda0={p['lambda0']:g} pN/nm, D0={p['d0']:g} 1/nm, "
        f"coat={p['coat_area']:g} nm$^2$ ({p['model']})\n"
        f"l = {output.number_text(r['length_nm'], 1)} nm, R = {_radius(r, 1)}", fontsize=7)
    return fig


def _radius(result: dict, digits: int) -> str:
    """The radius for a message: in nm, or why there is none."""
    text = output.number_text(result["radius_nm"], digits, none="none (no near-vertical band)")
    return text if result["radius_nm"] is None else f"{text} nm"


def report(record: dict) -> str:
    r = record["result"]
    return (f"l = {output.number_text(r['length_nm'])} nm, R = {_radius(r, 2)}, "
            f"E = {r['energy_pN_nm']:.1f} pN nm (E/kappa = {r['energy_over_kappa']:.3f}), "
            f"{r['n_nodes']} nodes, {record['seconds']:.2f} s -> {record['outputs']['csv']}")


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
