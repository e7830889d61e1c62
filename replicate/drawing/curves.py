"""Solution curves: stable stretches solid, unstable ones dashed."""

from __future__ import annotations

import numpy as np


def draw_curve(ax, x: np.ndarray, y: np.ndarray, stable: np.ndarray, **kwargs) -> None:
    """A traced solution curve: stable stretches solid, unstable ones dashed, one colour."""
    stable = np.asarray(stable, dtype=bool)
    color = kwargs.pop("color", None)
    label = kwargs.pop("label", None)
    start = 0
    for end in range(1, len(x) + 1):
        if end == len(x) or stable[end] != stable[start]:
            stop = min(end + 1, len(x))  # overlap one point so the pieces join
            (line,) = ax.plot(x[start:stop], y[start:stop], color=color,
                              linestyle="-" if stable[start] else "--", label=label, **kwargs)
            color, label = line.get_color(), None
            start = end
