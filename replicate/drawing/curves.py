"""Solution curves and the panels of curve tables (:mod:`replicate.rows`): stable stretches
solid, unstable ones dashed (the fold rule), folds as open circles, the steepest point of a
curve without folds as a cross, natural-sweep points as small markers by direction.
"""

from __future__ import annotations

from collections.abc import Collection, Sequence

import numpy as np
import pandas as pd

from ..parameters import label, parameter
from .labels import tex
from .legends import place_legends
from .shapes import shapes_panel
from .style import figure, panel_title, paper_ticks, ticks

#: The symbols of a traced curve: key -> (legend label, line style). Stability is the fold
#: rule's (:attr:`CurveAnalysis.stable`): the dome end stable, each fold flips it.
CURVE_STYLES: dict[str, tuple[str, dict]] = {
    "stable": ("traced, stable", {"ls": "-"}),
    "unstable": ("traced, unstable (fold rule)", {"ls": "--"}),
    "fold": ("fold", {"marker": "o", "mfc": "white", "ms": 5, "mew": 1.2}),
    "steepest": ("steepest (no fold)", {"marker": "x", "ms": 6, "mew": 1.4}),
}


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """(start, stop) of maximal runs of equal values in ``mask``."""
    edges = [0, *(np.nonzero(np.diff(mask.astype(int)))[0] + 1), mask.size]
    return list(zip(edges[:-1], edges[1:], strict=True))


def draw_curve(ax, x: np.ndarray, y: np.ndarray, stable: np.ndarray, color=None,
               label: str | None = None, **kwargs) -> set[str]:
    """A traced solution curve, in order along it: stable stretches solid, unstable ones dashed,
    one colour (``color``, default the axes' next), ``label`` on the first piece; an unstable
    stretch takes in the points either side, so the pieces join. Returns the styles drawn
    (``stable`` / ``unstable``, keys of :data:`CURVE_STYLES`)."""
    stable = np.asarray(stable, dtype=bool)
    drawn: set[str] = set()
    if stable.size == 0:
        return drawn
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    for a, b in _runs(stable):
        lo, hi = max(a - 1, 0) if not stable[a] else a, min(b + 1, stable.size)
        (line,) = ax.plot(x[lo:hi], y[lo:hi], color=color, ls="-" if stable[a] else "--",
                          label=label, **kwargs)
        color, label = line.get_color(), None
        drawn.add("stable" if stable[a] else "unstable")
    return drawn


def draw_series(ax, table: pd.DataFrame, x: str, y: str, color, series_label: str,
                xscale: float = 1.0, yscale: float = 1.0, markers: dict | None = None,
                xrange: tuple[float, float] | None = None) -> set[str]:
    """One series of a panel: curve (stable solid, unstable dashed), folds (open circles),
    steepest point (cross) and sweep points (small filled markers, by direction). With
    ``xrange`` the curve and its marks are drawn only inside it (outputs written before the
    rows were clipped to the range hold trace points past it). Returns the styles drawn (keys
    of :data:`CURVE_STYLES`)."""
    markers = markers or {1: "^", -1: "v", 0: "o"}
    drawn: set[str] = set()
    if xrange is not None:
        xv = table[x].astype(float) * xscale
        table = table[(xv >= xrange[0] * (1 - 1e-9)) & (xv <= xrange[1] * (1 + 1e-9))]
    curve = table[table["kind"] == "curve"].sort_values("length_nm")
    drawn |= draw_curve(ax, curve[x].to_numpy(float) * xscale, curve[y].to_numpy(float) * yscale,
                        curve["stable"].to_numpy(bool), color, series_label, lw=1.2)
    labelled = bool(drawn)
    for kind in ("fold", "steepest"):
        m = table[table["kind"] == kind]
        if not m.empty:
            ax.plot(m[x].astype(float) * xscale, m[y].astype(float) * yscale, ls="none",
                    color=color, zorder=5, **CURVE_STYLES[kind][1])
            drawn.add(kind)
    pts = table[(table["kind"] == "sweep") & table["converged"]]
    for direction, marker in markers.items():
        d = pts[pts["direction"].astype(int) == direction]
        if not d.empty:
            ax.plot(d[x].astype(float) * xscale, d[y].astype(float) * yscale, ls="none",
                    marker=marker, ms=3, color=color, alpha=0.8, zorder=6,
                    label=None if labelled else series_label)
            labelled = True
    return drawn


def curve_panel(ax, table: pd.DataFrame, panel: str, y: str, ylabel: str | None = None,
                log_x: bool = False, xscale: float = 1.0, xlabel: str | None = None,
                markers: dict | None = None, x: str | None = None,
                legend_loc: str | None = "upper left", styles: bool = True) -> set[str]:
    """All series of one l(param) or E(param) panel, with a legend of series (their names in
    mathtext, :func:`replicate.drawing.labels.tex`) and (``styles``) the curve symbols that
    occur (no legend with ``legend_loc=None``; :func:`place_legends` moves it off the data);
    ``x``: the column on the x axis (default: the swept parameter's); labels default to the
    registry's (:func:`replicate.parameters.label`). Returns the curve styles drawn (keys of
    :data:`CURVE_STYLES`), e.g. for :func:`figure_legend`."""
    sub = table[table["panel"] == panel]
    drawn: set[str] = set()
    if sub.empty:
        ax.text(0.5, 0.5, "no data", transform=ax.transAxes, ha="center")
        return drawn
    param = sub["swept"].iloc[0]
    x = x or parameter(param).column
    swept = sub.loc[sub["kind"] == "sweep", x].astype(float) * xscale
    xrange = (float(swept.min()), float(swept.max())) if swept.size else None
    for i, (series, g) in enumerate(sub.groupby("series", sort=False)):
        drawn |= draw_series(ax, g, x, y, f"C{i}", tex(str(series)), xscale, markers=markers,
                             xrange=xrange)
    if log_x:
        ax.set_xscale("log")
        if swept.size and swept.max() / swept.min() < 50:  # short log range: plain numbers
            paper_ticks(ax, "x", sorted(set(np.round(swept.iloc[[0, -1]].tolist(), 6))
                                        | set(ticks(swept.min(), swept.max()))))
    if swept.size:  # the traced curve ends one step past the swept range: clip there
        lo, hi = float(swept.min()), float(swept.max())
        pad = (hi / lo) ** 0.03 if log_x else 0.03 * (hi - lo)
        ax.set_xlim((lo / pad, hi * pad) if log_x else (lo - pad, hi + pad))
    if param == "coat_area":  # 25,000 ... 60,000: a few ticks, thousands separated
        from matplotlib.ticker import FuncFormatter, MaxNLocator

        ax.xaxis.set_major_locator(MaxNLocator(4))
        ax.xaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:,.0f}"))
    ax.set_xlabel(xlabel or label(x))
    ax.set_ylabel(ylabel or label(y))
    handles, labels = ax.get_legend_handles_labels()
    style_handles, style_labels = style_legend(drawn if styles else ())
    if legend_loc is not None:
        ax.legend(handles + style_handles, labels + style_labels, loc=legend_loc)
    return drawn


def partly_traced(table: pd.DataFrame, panel: str) -> str:
    """The series of ``panel`` whose traced curve covers less of the swept range than its sweep
    points do (``kappa = 21 pN nm: D0 0.0184-0.02``, in mathtext), '' if none: what a caption
    must say when a curve is drawn only over a window."""
    sub = table[table["panel"] == panel]
    if sub.empty:
        return ""
    q = parameter(sub["swept"].iloc[0])
    out = []
    for series, g in sub.groupby("series", sort=False):
        sweep = g.loc[g["kind"] == "sweep", q.column].astype(float)
        curve = g.loc[g["kind"] == "curve", q.column].astype(float)
        if sweep.empty or curve.empty:
            continue
        span = sweep.max() - sweep.min()
        if curve.min() > sweep.min() + 0.05 * span or curve.max() < sweep.max() - 0.05 * span:
            out.append(f"{tex(str(series))}: {q.tex} {curve.min():.4g}-{curve.max():.4g}")
    return ", ".join(out)


def style_legend(drawn: Collection[str]) -> tuple[list, list[str]]:
    """Legend handles and labels (black) of the curve styles that occur in a panel."""
    from matplotlib.lines import Line2D

    keys = [k for k in CURVE_STYLES if k in drawn]
    handles = [Line2D([], [], color="k", **({"ls": "none"} | CURVE_STYLES[k][1])) for k in keys]
    return handles, [CURVE_STYLES[k][0] for k in keys]


def figure_legend(fig, drawn: Collection[str], handles: Sequence = (),
                  labels: Sequence[str] = ()) -> None:
    """A legend for the whole figure below its panels: ``handles`` / ``labels`` and the curve
    symbols ``drawn`` (those that occur in the figure), in one row."""
    style_handles, style_labels = style_legend(drawn)
    entries = [*labels, *style_labels]
    if entries:
        fig.legend([*handles, *style_handles], entries, loc="outside lower center",
                   ncols=len(entries))


def stability_note(models: Collection[str]) -> str:
    """The caption's sentence on what marks a branch unstable, for the models shown."""
    note = "stable / unstable by the fold rule (dome end stable, each fold flips it)"
    if "published" in models:
        note += "; published states are not equilibria of the energy: no energy test backs it"
    return note


def transition_figure(data, rows: Sequence[tuple[str, str, str, str]], log_x: bool, title: str):
    """Figs 6 and 7: per row, the shapes either side of a transition (:func:`shapes_panel`)
    and the l and E curves of one panel of the table (:func:`curve_panel`), one series legend
    per row (in the l or the E panel, wherever it covers no data), the curve symbols below the
    panels and, after ``title``, the stability rule. ``rows``: (shapes panel, its title,
    curve panel, the curve panels' title: what is fixed along them)."""
    t, shapes = data.table, data.extra["shapes"]
    fig, axes = figure(len(rows), 3, (11.0, 4.1 * len(rows)))
    drawn: set[str] = set()
    for ax, (shape_key, shape_title, key, curves_title) in zip(axes, rows, strict=True):
        shapes_panel(ax[0], shapes, shape_key, shape_title)
        drawn |= curve_panel(ax[1], t, key, "length_nm", log_x=log_x, styles=False)
        drawn |= curve_panel(ax[2], t, key, "energy_pN_nm", log_x=log_x, legend_loc=None)
        for a in ax[1:]:
            panel_title(a, curves_title)
    model = data.meta.get("conditions", {}).get("model", "")
    partial = [partly_traced(t, key) for _, _, key, _ in rows]
    partial = "; ".join(p for p in partial if p)
    fig.suptitle(f"{title}\n{stability_note([model])}"
                 + (f"\ntraced over part of the range only: {partial}" if partial else ""),
                 fontsize=8)
    figure_legend(fig, drawn)
    place_legends(fig, shared=[ax[1:] for ax in axes])
    return fig
