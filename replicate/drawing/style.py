"""The project's plot style and the figure every command draws on.

Matplotlib is imported inside the functions (the non-interactive Agg backend), so that importing
the package stays cheap for commands that draw nothing.
"""

from __future__ import annotations

import textwrap

#: The smallest text of any figure (points): at the saved 150 dpi, 7 pt is 14.6 pixels, readable
#: at 100 % zoom (checked on every figure by the tests).
MIN_FONT_PT = 7.0

#: The matplotlib rcParams of every figure of the project. The layout is computed at the dpi
#: the PNG is saved with, once (:func:`replicate.drawing.legends.settle`).
STYLE = {
    "figure.dpi": 150,
    "savefig.dpi": 150,
    "font.size": 9,
    "axes.titlesize": 9,
    "axes.labelsize": 9,
    "xtick.labelsize": 8,
    "ytick.labelsize": 8,
    "legend.fontsize": MIN_FONT_PT,
    "legend.title_fontsize": MIN_FONT_PT,
    "legend.frameon": False,
    "legend.handlelength": 1.6,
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


def paper_ticks(ax, which: str, values) -> None:
    """Ticks of axis ``which`` (``x`` or ``y``) at ``values`` as plain numbers (21, 42, 84, ...
    on a log axis instead of 2 x 10^1, ...), no minor labels."""
    from matplotlib.ticker import FixedLocator, NullFormatter, ScalarFormatter

    axis = getattr(ax, f"{which}axis")
    axis.set_major_locator(FixedLocator(list(values)))
    formatter = ScalarFormatter()
    formatter.set_scientific(False)
    axis.set_major_formatter(formatter)
    axis.set_minor_formatter(NullFormatter())


def panel_title(ax, text: str = "", **kwargs) -> None:
    """The panel's title on the left, in bold: the letter :func:`figure` gave it (its place
    row by row, so the letters run (a), (b), ... whatever the figure) and what it shows."""
    letter = ax.get_title(loc="left").split(" ")[0]
    ax.set_title(f"{letter} {text}".strip(), loc="left", fontweight="bold", **kwargs)


def wrap(text: str, width: int) -> str:
    return "\n".join(textwrap.wrap(text, width))
