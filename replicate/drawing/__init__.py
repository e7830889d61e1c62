"""Everything that draws, in one place: the plot style and figure (:mod:`.style`), every label
from the parameter registry (:mod:`.labels`), solution curves and the panels of curve tables
(:mod:`.curves`), membrane shapes (:mod:`.shapes`), fold curves and bistable regions in a
parameter plane (:mod:`.phase`) and legends placed off the data (:mod:`.legends`).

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
from .labels import fixed, label, tex, value
from .legends import covered, data_fractions, free_box, place_legends, settle, unused_entries
from .phase import draw_folds
from .shapes import VIEW_HALF_WIDTH_NM, draw_shape, shape_panel, shapes_panel
from .style import MIN_FONT_PT, STYLE, figure, panel_title, paper_ticks, ticks, wrap

__all__ = [
    "CURVE_STYLES", "MIN_FONT_PT", "STYLE", "VIEW_HALF_WIDTH_NM", "covered", "curve_panel",
    "data_fractions", "draw_curve", "draw_folds", "draw_series", "draw_shape", "figure",
    "figure_legend", "fixed", "free_box", "label", "panel_title", "paper_ticks",
    "place_legends", "settle", "shape_panel", "shapes_panel", "stability_note", "style_legend",
    "tex", "ticks", "transition_figure", "unused_entries", "value", "wrap",
]
