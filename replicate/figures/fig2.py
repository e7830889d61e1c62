"""Fig 2: the computational domain and the input distributions C0(s), D0(s) of the coat.

Panel (a): the flat membrane patch (the domain before deformation), coat and cap marked;
(b): C0 and D0 (1/nm) against the meridian arclength s (nm) of a solved shape;
(c): that solved shape in the r-z plane, coat coloured. Coat 37,700 nm^2, D0 = 0.015 1/nm,
kappa = 42 pN nm, lambda0 = 0.01 pN/nm.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from .. import drawing
from ..membrane import equilibrium
from ..model import Params, coat_profiles
from ..pipeline import FigureData, FigureSpec, RunConfig
from ..rows import domain_radius_nm
from ..schemas import NUMBER, obj

BASE = dict(kappa=42.0, lambda0=0.01, d0=0.015, coat_area=37700.0)


def _profile_rows(state: str, area: np.ndarray, s_nm: np.ndarray, r_nm: np.ndarray,
                  z_nm: np.ndarray, p: Params) -> pd.DataFrame:
    c0, d0, _, _ = coat_profiles(area, p.dimensionless())
    return pd.DataFrame({
        "panel": "a" if state == "flat" else "b",
        "state": state,
        "area_nm2": area * p.area_scale,
        "arclength_nm": s_nm,
        "r_nm": r_nm,
        "z_nm": z_nm,
        "C0_per_nm": c0 / p.r0,
        "D0_per_nm": d0 / p.r0,
    })


def compute(cfg: RunConfig) -> FigureData:
    p = Params(model=cfg.model, **BASE)
    d = p.dimensionless()
    sol = equilibrium(p, settings=cfg.settings)
    # flat domain: r = sqrt(2 a) (dimensionless), arclength = r
    n = 300 if cfg.quick else 1200
    r_flat = np.linspace(0.0, math.sqrt(2 * d.a_total), n)
    flat = _profile_rows("flat", 0.5 * r_flat**2, p.r0 * r_flat, p.r0 * r_flat,
                         np.zeros(n), p)
    solved = _profile_rows("solved", sol.a, sol.arclength_nm, sol.r_nm, sol.z_nm, p)
    s_edges = np.interp([d.a_cap, d.a_coat], sol.a, sol.arclength_nm)
    meta = {
        "parameters": p.as_dict(),
        "cap_area_nm2": d.a_cap * p.area_scale,
        "flat_cap_radius_nm": p.r0 * math.sqrt(2 * d.a_cap),
        "flat_coat_radius_nm": p.r0 * math.sqrt(2 * d.a_coat),
        "domain_radius_nm": domain_radius_nm(p),
        "solved_cap_edge_arclength_nm": s_edges[0],
        "solved_coat_edge_arclength_nm": s_edges[1],
        "solved_length_nm": sol.length_nm,
        "solved_radius_nm": sol.radius_nm,
        "solved_overhang": sol.overhang,
        "coat_values": "cap: C0 = 2 D0_coat, D0 = 0; rest of coat: C0 = D0 = D0_coat; "
                       "outside: 0 (smooth tanh steps of sharpness 20 in area units)",
        "n_points": {"flat": n, "solved_mesh_nodes": sol.n_nodes},
    }
    return FigureData(pd.concat([flat, solved], ignore_index=True), meta)


def _coat_mask(df: pd.DataFrame) -> np.ndarray:
    return (df["C0_per_nm"] > 0.25 * df["C0_per_nm"].max()).to_numpy()  # C0 >= c on the coat


def plot(data: FigureData):
    df = data.table
    flat = df[df["state"] == "flat"]
    solved = df[df["state"] == "solved"]
    fig, axes = drawing.figure(1, 3, (10.0, 3.3))
    ax = axes[0, 0]
    coat = _coat_mask(flat)
    cap = (flat["D0_per_nm"] < 0.5 * flat["D0_per_nm"].max()).to_numpy() & coat
    r = flat["r_nm"].to_numpy()
    for sign in (1, -1):
        ax.plot(sign * r, 0 * r, color="0.6", lw=2)
        ax.plot(sign * r[coat], 0 * r[coat], color="tab:orange", lw=4)
        ax.plot(sign * r[cap], 0 * r[cap], color="tab:red", lw=4)
    ax.plot([], [], color="tab:red", lw=4, label="cap: $C_0 = 2D_0$, no deviatoric curvature")
    ax.plot([], [], color="tab:orange", lw=4, label="coat: $C_0 = D_0$")
    ax.plot([], [], color="0.6", lw=2, label="bare membrane")
    ax.annotate("", xy=(r.max(), -25), xytext=(0, -25),
                arrowprops={"arrowstyle": "<->", "lw": 0.8})
    ax.text(0.5 * r.max(), -45, f"{r.max():.0f} nm", ha="center", fontsize=7)
    ax.annotate("clamped edge", xy=(r.max(), 0), xytext=(0.55 * r.max(), 60), fontsize=7,
                arrowprops={"arrowstyle": "->", "lw": 0.6})
    ax.axvline(0, color="k", ls=":", lw=0.6)
    ax.set_ylim(-80, 140)
    ax.set_xlabel(drawing.label("r_nm"))
    ax.set_yticks([])
    drawing.panel_title(ax, "flat domain (axis dotted)")
    ax.legend(loc="upper left")

    ax = axes[0, 1]
    ax.plot(solved["arclength_nm"], solved["C0_per_nm"], label="$C_0(s)$")
    ax.plot(solved["arclength_nm"], solved["D0_per_nm"], ls="--", label="$D_0(s)$")
    ax.set_xlabel(drawing.label("arclength_nm"))
    ax.set_ylabel("spontaneous curvature (1/nm)")
    drawing.panel_title(ax, "coat profiles of the solved shape")
    edge = float(data.meta["solved_coat_edge_arclength_nm"])
    ax.set_xlim(0, min(float(solved["arclength_nm"].max()), 2.0 * edge))
    ax.legend(loc="upper right")

    ax = axes[0, 2]
    drawing.draw_shape(ax, solved["r_nm"].to_numpy(), solved["z_nm"].to_numpy(), color="0.6",
                      label="membrane")
    on = _coat_mask(solved)
    drawing.draw_shape(ax, solved["r_nm"].to_numpy()[on], solved["z_nm"].to_numpy()[on],
                      color="tab:orange", lw=2.5, label="coat")
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlim(-drawing.VIEW_HALF_WIDTH_NM, drawing.VIEW_HALF_WIDTH_NM)
    ax.set_ylim(-20, max(120.0, 1.15 * float(solved["z_nm"].max())))
    p = data.meta["parameters"]
    drawing.panel_title(ax, "solved shape")
    ax.legend(loc="upper right")
    fig.suptitle("Fig 2: " + drawing.fixed({k: p[k] for k in ("kappa", "lambda0", "d0",
                                                                "coat_area")}, p["model"]),
                 fontsize=8)
    drawing.place_legends(fig)
    return fig


SPEC = FigureSpec(
    name="fig2",
    alias="inputs",
    title="Fig 2: the domain and the coat profiles",
    summary="Domain sketch and coat input distributions C0(s), D0(s) along the arclength "
            "(coat 37,700 nm^2, D0 0.015 1/nm).",
    compute=compute,
    plot=plot,
    accuracy="C0, D0 are evaluated exactly from the coat profiles; the arclength s of the "
             "solved shape (trapezoidal ds = da/r on the solver mesh) agrees between tol 1e-3 "
             "and 1e-5 to 0.04 nm at the coat edge.",
    record={"solved_coat_edge_arclength_nm": NUMBER,
            "parameters": obj(kappa=NUMBER, lambda0=NUMBER)},
)
