"""Fold curves in a parameter plane (Fig 8, ``replicate folds``): the bistable region between
the lower and the upper fold, the folds as lines, the cusp where they meet.

The region is drawn above the colour map and under thin fold lines, with an edge of its own
colour, so that even a window a few pixels wide (next to the cusp, or the narrow coat-area
windows of Fig 8 (d-f)) shows as a red stripe between two lines.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd

#: Colour of the bistable region.
BISTABLE_COLOR = "tab:red"


def bistable_band(curves: pd.DataFrame, x: str, y: str, log_y: bool,
                  pair: tuple[str, str] = ("lower", "upper"), n: int = 400
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """The bistable region between the two folds of ``pair`` (values of the ``fold`` column):
    (y, x_low, x_high) on ``n`` points of y over the y range both folds cover (geometric on a
    log axis); None where the two do not overlap in y."""
    sides = [curves[curves["fold"] == name].sort_values(y) for name in pair]
    if any(len(g) < 2 for g in sides):
        return None
    lo, hi = max(g[y].min() for g in sides), min(g[y].max() for g in sides)
    if not lo < hi:
        return None
    grid = np.geomspace(lo, hi, n) if log_y else np.linspace(lo, hi, n)
    xa, xb = (np.interp(grid, g[y].to_numpy(float), g[x].to_numpy(float)) for g in sides)
    return grid, np.minimum(xa, xb), np.maximum(xa, xb)


def draw_folds(ax, curves: pd.DataFrame, x: str, y: str, log_y: bool,
               colors: Mapping[str, str] | None = None, labels: bool = True,
               cusp_label: str = "cusp") -> None:
    """The fold curves of a plane (rows with ``fold`` lower / upper and the ``cusp`` flag) in
    the columns ``x``, ``y``: the bistable region between them (red, labelled ``bistable``),
    each fold a thin line (``colors``: per fold; default all black, labelled ``fold``), the
    cusp a star (``cusp_label``)."""
    band = bistable_band(curves, x, y, log_y)
    if band is not None:
        grid, xa, xb = band
        ax.fill_betweenx(grid, xa, xb, facecolor=BISTABLE_COLOR, edgecolor=BISTABLE_COLOR,
                         linewidth=1.2, zorder=3,
                         label="bistable" if labels else None)
    labelled = set()
    for name, g in curves.groupby("fold", sort=False):
        color = (colors or {}).get(str(name), "k")
        text = f"{name} fold" if colors else "fold (continued)"
        ax.plot(g[x].to_numpy(float), g[y].to_numpy(float), "-", color=color, lw=0.6, zorder=4,
                label=text if labels and text not in labelled else None)
        labelled.add(text)
    cusp = curves[curves["cusp"].astype(bool)]
    if not cusp.empty:
        ax.plot(cusp[x].to_numpy(float)[:1], cusp[y].to_numpy(float)[:1], "*", color="w",
                mec="k", ms=10, zorder=5, label=cusp_label if labels else None)
