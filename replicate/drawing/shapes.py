"""Membrane shapes in the r-z plane (nm): a meridian mirrored about the axis, the shapes either
side of a jump, and shape panels with an inset of the whole domain."""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..parameters import label, parameter
from .labels import tex
from .style import panel_title, wrap

#: Half-width (nm) of the central r-z view of the shape panels; the inset shows the domain.
VIEW_HALF_WIDTH_NM = 250.0


def draw_shape(ax, r_nm: np.ndarray, z_nm: np.ndarray, **kwargs) -> None:
    """The axisymmetric meridian in the r-z plane, mirrored about the axis, equal aspect."""
    (line,) = ax.plot(r_nm, z_nm, **kwargs)
    kwargs.pop("label", None)
    kwargs["color"] = line.get_color()
    ax.plot(-r_nm, z_nm, **kwargs)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel(label("r_nm"))
    ax.set_ylabel(label("z_nm"))


def shapes_panel(ax, shapes: pd.DataFrame, panel: str, title: str, half_width: float = 200.0
                 ) -> None:
    """Shapes before (dashed) and after (solid) a jump in the r-z plane (nm); ``title`` after
    the panel's letter."""
    sub = shapes[shapes["panel"] == panel] if not shapes.empty else shapes
    panel_title(ax, title)
    if sub.empty:
        ax.text(0.5, 0.5, "no transition in range", transform=ax.transAxes, ha="center")
        return
    for role, g in sub.groupby("role", sort=False):
        q = parameter(str(g["swept"].iloc[0]))
        text = f"{role}: {q.tex_legend(float(g[q.column].iloc[0]))}"
        draw_shape(ax, g["r_nm"].to_numpy(), g["z_nm"].to_numpy(),
                          ls="--" if role == "before" else "-",
                          color="C3" if role == "before" else "C0",
                          label=f"{text}, $l$ = {float(g['length_nm'].iloc[0]):.0f} nm")
    top = max(150.0, 1.75 * float(sub["z_nm"].max()))
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlim(-half_width, half_width)
    ax.set_ylim(-20.0, top)
    ax.legend(loc="upper center", title=tex(wrap(str(sub["note"].iloc[0]), 44)))


def shape_panel(ax, curves: list[tuple[str, pd.DataFrame]], domain_r_nm: float,
                top_nm: float, half_width: float = VIEW_HALF_WIDTH_NM,
                legend_title: str = "") -> None:
    """Shapes in the r-z plane (nm, equal aspect) in the central view |r| <= half_width,
    0 <= z <= top_nm, with an inset of the whole domain where a dashed rectangle marks the view."""
    from matplotlib.patches import Rectangle

    inset = ax.inset_axes([0.64, 0.70, 0.35, 0.28])
    for text, df in curves:
        draw_shape(ax, df["r_nm"].to_numpy(), df["z_nm"].to_numpy(), label=text)
        color = ax.lines[-1].get_color()
        for sign in (1, -1):
            inset.plot(sign * df["r_nm"], df["z_nm"], lw=0.6, color=color)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlim(-half_width, half_width)
    ax.set_ylim(-20.0, top_nm)
    inset.set_xlim(-domain_r_nm, domain_r_nm)
    inset.set_ylim(-20.0, top_nm)
    inset.set_aspect("equal", adjustable="box")
    ylim = ax.get_ylim()
    inset.add_patch(Rectangle((-half_width, ylim[0]), 2 * half_width, ylim[1] - ylim[0],
                              fill=False, ls="--", lw=0.6, color="k"))
    inset.set_xticks([])
    inset.set_yticks([])
    inset.set_title("whole domain", fontsize=7, pad=2.5)
    ax.legend(loc="upper left", title=legend_title)
