"""Everything that draws: the plot style and figure, solution curves and shapes.

The computing side of the package (tables, sweeps, fold curves) never imports this package;
figure and command modules call it from their ``plot``.
"""

from .curves import draw_curve
from .shapes import draw_shape
from .style import STYLE, figure

__all__ = ["STYLE", "draw_curve", "draw_shape", "figure"]
