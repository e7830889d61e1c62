"""Figs 3 and 4 from one factory: equilibrium shapes in six panels for three values of one
parameter, each state reached by a warm-started natural sweep in the paper's direction.

Panels (a-c): D0 = 0.010 / 0.015 / 0.017 1/nm at coat 37,700 nm^2; (d-f): coat 25,312 /
37,700 / 62,832 nm^2 at D0 = 0.015 1/nm. Past a snapthrough a sweep's state is the branch it
jumps to.
"""

from __future__ import annotations

from collections.abc import Sequence

import pandas as pd

from .. import drawing
from ..membrane import natural_sweep
from ..model import Params
from ..parameters import NAMES, columns, parameter
from ..pipeline import FigureData, FigureSpec, RunConfig
from ..rows import domain_radius_nm, meridian, summary_row
from ..schemas import NUMBER
from ..series import dense_grid, states_at

#: Panels (a-c) vary D0 at coat 37,700 nm^2; panels (d-f) vary the coat area at D0 0.015.
SHAPE_PANELS: tuple[tuple[str, float, float], ...] = (
    ("a", 0.010, 37700.0), ("b", 0.015, 37700.0), ("c", 0.017, 37700.0),
    ("d", 0.015, 25312.0), ("e", 0.015, 37700.0), ("f", 0.015, 62832.0),
)


def shape_grid(cfg: RunConfig, base: Params, param: str, curves: Sequence[float],
               grid: Sequence[float]) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The states of the six panels: per (D0, coat) one natural sweep of ``param`` over
    ``grid`` (which contains ``curves``), the states at ``curves`` kept.

    Returns (shapes, summary): shapes has one row per resampled meridian point, summary one
    row per curve (length, radius, energy, converged, reason, restarted).
    """
    shapes, rows, cache = [], [], {}
    for panel, d0, coat in SHAPE_PANELS:
        key = (d0, coat)
        if key not in cache:
            p = base.with_(d0=d0, coat_area=coat, **{param: grid[0]})
            cache[key] = states_at(natural_sweep(p, param, grid, cfg.settings), curves)
        for value in curves:
            pt = cache[key].get(value)
            sol = pt.state if pt else None
            head = {"panel": panel, **columns(base.with_(d0=d0, coat_area=coat,
                                                         **{param: value}))}
            reason = pt.reason if pt else "value not reached"
            rows.append({**head, **summary_row(sol, reason),
                         "restarted": bool(pt and pt.restarted)})
            if sol is not None:
                shapes.append(meridian(sol, 300 if cfg.quick else 800).assign(**head))
    if not shapes:  # nothing converged: an empty shape table with the right columns
        shapes = [pd.DataFrame(columns=["arclength_nm", "r_nm", "z_nm"]).assign(
            **{"panel": "", **columns(base)})]
    shape_df = pd.concat(shapes, ignore_index=True)
    lead = ["panel", *(parameter(k).column for k in NAMES)]
    shape_df = shape_df[lead + [c for c in shape_df.columns if c not in lead]]
    return shape_df, pd.DataFrame(rows)


def plot_shape_grid(data: FigureData, param: str, figure: str) -> object:
    """The six shape panels (2 x 3), one curve per value of ``param``; the title (after
    ``figure``, ``Fig 3``) says what is fixed (the other parameters, the model) and how the
    states were reached."""
    shapes, summary, meta = data.table, data.extra["summary"], data.meta
    q = parameter(param)
    top = max(150.0, 1.12 * float(shapes["z_nm"].max()))
    fig, axes = drawing.figure(2, 3, (11.0, 7.8))
    for ax, (panel, d0, coat) in zip(axes.flat, SHAPE_PANELS, strict=True):
        sub = shapes[shapes["panel"] == panel]
        mine = summary[summary["panel"] == panel]
        ok = mine[mine["converged"]].set_index(q.column)
        curves = [(f"{v:g}: {ok.at[v, 'length_nm']:.0f} nm"
                   + (" *" if bool(ok.at[v, "overhang"]) else ""), g)
                  for v, g in sub.groupby(q.column, sort=True)]
        drawing.shape_panel(ax, curves, float(meta["domain_radius_nm"]), top,
                            legend_title=f"{q.label}: $l$")
        missing = mine[~mine["converged"]]
        note = "" if missing.empty else f"\n(no state: {', '.join(map(str, missing[q.column]))})"
        drawing.panel_title(ax, drawing.fixed({"d0": d0, "coat_area": coat}) + note)
    held = {k: meta[parameter(k).column] for k in NAMES if parameter(k).column in meta}
    sweep = meta.get("sweep", {})
    fig.suptitle(f"{figure}: shapes at " + drawing.fixed(held, meta.get("config", {}).get(
        "model")) + f"; each panel one {sweep.get('direction', '')}-{q.tex} sweep; insets: the "
        f"whole domain, $|r| \\leq$ {float(meta['domain_radius_nm']):.0f} nm (dashed: the view)"
        "\n* overhang: the meridian turns back (some $r$ at several heights $z$), the paper's "
        "criterion for a tube", fontsize=8)
    drawing.place_legends(fig)
    return fig


def shape_figure(name: str, alias: str, param: str, fixed: dict[str, float],
                 curves: tuple[float, ...], span: tuple[float, float],
                 per_decade: tuple[int, int], title: str, summary: str, accuracy: str
                 ) -> FigureSpec:
    """The spec of a shape-grid figure: ``param`` swept from ``span[0]`` to ``span[1]``
    (log-spaced, ``per_decade`` values per decade, quick / default, with ``curves`` inserted),
    at the ``fixed`` parameters (physical units)."""
    q = parameter(param)
    direction = "decreasing" if span[1] < span[0] else "increasing"

    def grid(quick: bool) -> list[float]:
        return dense_grid(*span, per_decade[0] if quick else per_decade[1], curves)

    def compute(cfg: RunConfig) -> FigureData:
        base = Params(model=cfg.model, **fixed)
        values = grid(cfg.quick)
        shapes, table = shape_grid(cfg, base, param, curves, values)
        meta = {
            "sweep": {"param": param, "direction": direction, f"values_{q.column_unit}": values},
            **{parameter(k).column: v for k, v in fixed.items()},
            "domain_radius_nm": domain_radius_nm(base),
            "view": f"|r| <= {drawing.VIEW_HALF_WIDTH_NM:g} nm; inset: whole domain, view dashed",
            "curves": table.to_dict("records"),
        }
        return FigureData(shapes, meta, {"summary": table})

    def plot(data: FigureData):
        return plot_shape_grid(data, param, title.split(":")[0])

    return FigureSpec(name=name, alias=alias, summary=summary, compute=compute, plot=plot,
                      accuracy=accuracy, title=title,
                      record={"domain_radius_nm": NUMBER})
