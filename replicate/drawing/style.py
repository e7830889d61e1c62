"""The project's plot style and the figure every command draws on.

Matplotlib is imported inside the functions (the non-interactive Agg backend), so that importing
the package stays cheap for commands that draw nothing.
"""

from __future__ import annotations

import textwrap

#: The matplotlib rcParams of every figure of the project.
STYLE = {
    "figure.dpi": 110,
    "savefig.dpi": 150,
    "font.size": 9,
    "axes.titlesize": 9,
    "axes.labelsize": 9,
    "legend.fontsize": 7,
    "legend.frameon": False,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "lines.linewidth": 1.4,
}


def figure(nrows: int = 1, ncols: int = 1, size: tuple[float, float] | None = None):
    """A figure in the project style with panels labelled a, b, c, ... row by row; returns
    (figure, axes) with axes of shape (nrows, ncols). ``size``: inches (default 3.2 x 2.7 per
    panel)."""
    import matplotlib

    matplotlib.use("Agg")  # no screen here or in CI
    import matplotlib.pyplot as plt

    plt.rcParams.update(STYLE)
    size = size or (3.2 * ncols, 2.7 * nrows)
    fig, axes = plt.subplots(nrows, ncols, figsize=size, squeeze=False, constrained_layout=True)
    for i, ax in enumerate(axes.flat):
        ax.set_title(f"({chr(ord('a') + i)})", loc="left", fontweight="bold")
    return fig, axes


def ticks(lo: float, hi: float) -> list[float]:
    """Doubling ticks 21, 42, 84, ... (or 1, 2, 4, ...) inside [lo, hi]."""
    start = lo if lo > 0 else 1.0
    out, v = [], start
    while v <= hi * (1 + 1e-9):
        out.append(round(v, 6))
        v *= 2
    return out


def wrap(text: str, width: int) -> str:
    return "\n".join(textwrap.wrap(text, width))
