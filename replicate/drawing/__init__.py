"""Everything that draws, in one place: the plot style and figure (:mod:`.style`), solution
curves and the panels of curve tables (:mod:`.curves`), membrane shapes (:mod:`.shapes`) and
legends placed off the data (:mod:`.legends`).

The computing side of the package (tables, sweeps, fold curves) never imports this package;
the figure and command modules call it from their ``plot``. Matplotlib is imported only when
something is drawn.
"""

from .curves import (
    CURVE_STYLES,
    curve_panel,
    draw_curve,
    draw_series,
    figure_legend,
    stability_note,
    style_legend,
    transition_figure,
)
from .legends import covered, data_fractions, free_box, place_legends
from .shapes import VIEW_HALF_WIDTH_NM, draw_shape, shape_panel, shapes_panel
from .style import STYLE, figure, ticks, wrap

__all__ = [
    "CURVE_STYLES", "STYLE", "VIEW_HALF_WIDTH_NM", "covered", "curve_panel", "data_fractions",
    "draw_curve", "draw_series", "draw_shape", "figure", "figure_legend", "free_box",
    "place_legends", "shape_panel", "shapes_panel", "stability_note", "style_legend", "ticks",
    "transition_figure", "wrap",
]
