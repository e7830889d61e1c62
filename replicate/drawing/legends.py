"""Legends and insets placed where they cover no data.

:func:`place_legends` moves every legend of a figure to the first place in :data:`LEGEND_LOCS`
where it covers no data point, inset or text of its axes; :func:`free_box` finds such a place
for an inset; :func:`covered` and :func:`unused_entries` are the checks the tests apply to every
figure (nothing covers data; a legend lists only styles that are drawn).

Measuring costs one layout pass and no pixels (:func:`settle`): the figure is laid out once,
without rendering, and that layout is kept, so that saving the PNG draws it once without laying
it out again; a legend's place is then tried by its own window extent at each location.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

#: Where a legend may go when its own place covers data, in this order.
LEGEND_LOCS = ("upper left", "upper right", "lower left", "lower right", "center left",
               "center right", "upper center", "lower center")

#: Margin (pixels) kept between a legend or inset and the data points it must not cover.
CLEARANCE_PX = 3.0


def data_fractions(ax, step: float = 0.004) -> np.ndarray:
    """Where ``ax`` draws data, in axes fractions, shape (n, 2): the vertices of its lines in
    data coordinates (with points every ``step`` along drawn segments) and its scatter points;
    only the part inside the axes. Guides in axes coordinates (axvline, axhline, spans) are not
    data. Independent of the figure layout (the limits fix it)."""
    ax.get_xlim(), ax.get_ylim()  # settle pending autoscaling
    to_axes = ax.transData + ax.transAxes.inverted()
    parts = []
    for line in ax.get_lines():
        if not line.get_visible() or line.get_transform() is not ax.transData:
            continue
        xy = np.asarray(line.get_xydata(), dtype=float)
        f = to_axes.transform(xy[np.isfinite(xy).all(axis=1)]) if len(xy) else xy
        f = f[np.isfinite(f).all(axis=1)]
        if len(f) > 1 and line.get_linestyle() not in ("None", "none", " ", ""):
            seg = np.diff(f, axis=0)
            n = np.clip(np.ceil(np.hypot(*seg.T) / step), 1, 2000).astype(int)
            i = np.repeat(np.arange(len(seg)), n)
            t = (np.arange(n.sum()) - np.repeat(np.cumsum(n) - n, n)) / np.repeat(n, n)
            f = np.vstack([f[i] + seg[i] * t[:, None], f[-1:]])
        parts.append(f)
    for coll in ax.collections:
        if coll.get_offset_transform() is ax.transData and len(coll.get_offsets()):
            parts.append(to_axes.transform(np.asarray(coll.get_offsets(), dtype=float)))
    if not parts:
        return np.empty((0, 2))
    pts = np.vstack(parts)
    return pts[((pts >= 0) & (pts <= 1)).all(axis=1)]


def _hits(pts: np.ndarray, box: tuple[float, float, float, float], pad: tuple[float, float]
          ) -> int:
    """How many points lie in the box (x0, y0, x1, y1) grown by ``pad`` (axes fractions)."""
    x0, y0, x1, y1 = box
    return int(((pts[:, 0] >= x0 - pad[0]) & (pts[:, 0] <= x1 + pad[0])
                & (pts[:, 1] >= y0 - pad[1]) & (pts[:, 1] <= y1 + pad[1])).sum())


def free_box(ax, size: tuple[float, float], corners: Sequence[tuple[float, float]],
             margin: tuple[float, float] = (0.07, 0.08)) -> list[float]:
    """The first of ``corners`` (lower-left corners, axes fractions) where a box of ``size``,
    grown by ``margin`` on the left and below for its tick labels, covers no data of ``ax``
    (the one covering least if none is clear): the bounds [x0, y0, w, h] of an inset. Call it
    once the limits of ``ax`` are set."""
    pts = data_fractions(ax)
    w, h = size

    def cover(c: tuple[float, float]) -> int:
        return _hits(pts, (c[0] - margin[0], c[1] - margin[1], c[0] + w, c[1] + h),
                     (0.01, 0.01))

    best = min(corners, key=cover)  # min keeps the first of equals: the preferred order
    return [best[0], best[1], w, h]


def settle(fig):
    """Lay ``fig`` out once (constrained layout) without rendering pixels and keep that
    layout: saving the figure then draws it without laying it out again, and extents measured
    now are those of the PNG. Returns a renderer for measuring them. Call it once everything
    that takes room (titles, labels, colour bars, figure legends) is drawn."""
    from matplotlib.layout_engine import ConstrainedLayoutEngine

    if isinstance(fig.get_layout_engine(), ConstrainedLayoutEngine):
        fig.draw_without_rendering()
        fig.set_layout_engine("none")
    return fig.canvas.get_renderer()


def _obstacles(ax, renderer) -> list:
    """Display boxes a legend of ``ax`` must keep clear of: its insets and texts."""
    boxes = [child.get_tightbbox(renderer) for child in ax.child_axes]
    boxes += [t.get_window_extent(renderer) for t in ax.texts if t.get_text()]
    return [b for b in boxes if b is not None]


def _covers(ax, bbox, renderer, pts: np.ndarray) -> int:
    """Data points of ``ax`` (axes fractions) under the display box ``bbox``, plus one for each
    inset or text it overlaps."""
    frac = bbox.transformed(ax.transAxes.inverted())
    width, height = ax.get_window_extent(renderer).size
    pad = (CLEARANCE_PX / max(width, 1.0), CLEARANCE_PX / max(height, 1.0))
    n = _hits(pts, (frac.x0, frac.y0, frac.x1, frac.y1), pad)
    return n + sum(bbox.overlaps(b) for b in _obstacles(ax, renderer))


def place_legends(fig, shared: Sequence[Sequence] = ()) -> None:
    """Move each axes legend of ``fig`` that covers data, an inset or a text of its axes to the
    first place in :data:`LEGEND_LOCS` that covers none. ``shared``: groups of axes that show
    the same series (an l and an E panel): the legend of the first may move to another of the
    group where it fits better. Where no place is clear, the legend goes to the place covering
    least (:func:`covered` then names it). Call it last, once everything is drawn: it lays the
    figure out (:func:`settle`), which fixes the legends' extent in axes fractions."""
    from matplotlib.legend import Legend

    renderer = settle(fig)
    for ax in list(fig.axes):
        leg = ax.get_legend()
        if leg is None:
            continue
        hosts = next((list(g) for g in shared if len(g) and g[0] is ax), [ax])
        cover: dict[tuple[int, str | None], int] = {}
        where = leg._loc
        for h, host in enumerate(hosts):
            if host is not ax:
                leg = _move_legend(leg, host)
            pts = data_fractions(host)
            for loc in (None, *LEGEND_LOCS) if h == 0 else LEGEND_LOCS:  # None: where it is
                if loc is not None:
                    leg._loc = Legend.codes[loc]
                cover[h, loc] = _covers(host, leg.get_window_extent(renderer), renderer, pts)
                if not cover[h, loc]:
                    break
            else:
                continue
            break
        else:  # the least covered place (the first of equals)
            h, loc = min(cover, key=lambda k: cover[k])
            leg = _move_legend(leg, hosts[h])
            leg._loc = where if loc is None else Legend.codes[loc]


def _move_legend(leg, host):
    """The legend ``leg`` drawn on the axes ``host`` instead (same entries, size, title)."""
    if leg.axes is host:
        return leg
    kwargs = {"fontsize": leg.texts[0].get_fontsize() if leg.texts else None,
              "title": leg.get_title().get_text() or None, "ncols": leg._ncols,
              "title_fontsize": leg.get_title().get_fontsize()}
    handles, labels = leg.legend_handles, [t.get_text() for t in leg.texts]
    loc = leg._loc
    leg.remove()
    new = host.legend(handles, labels, **kwargs)
    new._loc = loc
    return new


def _name(ax) -> str:
    return ax.get_title(loc="left") or ax.get_title() or ax.get_label()


def covered(fig) -> list[str]:
    """What in ``fig`` covers data: for each axes, its legend and each inset that lies over
    data points, an inset or a text of the axes (see :func:`data_fractions`) or a legend that
    sticks out of its axes (over an axis and its labels), and each figure legend that lies over
    data points of any axes, described in one line each; empty when nothing does. For tests
    and for checking a figure by eye."""
    renderer = settle(fig)
    found = []
    for ax in fig.axes:
        pts = data_fractions(ax)
        leg = ax.get_legend()
        if leg is not None:
            box = leg.get_window_extent(renderer)
            n = _covers(ax, box, renderer, pts)
            if n:
                found.append(f"{_name(ax)}: legend over {n} data points, insets or texts")
            frame = ax.get_window_extent(renderer).expanded(1.0, 1.0).padded(2.0)
            if not (frame.x0 <= box.x0 and box.x1 <= frame.x1 and frame.y0 <= box.y0
                    and box.y1 <= frame.y1):
                found.append(f"{_name(ax)}: legend out of its axes (over an axis)")
        for child in ax.child_axes:
            box = child.get_tightbbox(renderer).transformed(ax.transAxes.inverted())
            n = _hits(pts, (box.x0, box.y0, box.x1, box.y1), (0.0, 0.0))
            if n:
                found.append(f"{_name(ax)}: inset over {n} data points")
        for leg in fig.legends:
            box = leg.get_window_extent(renderer).transformed(ax.transAxes.inverted())
            n = _hits(pts, (box.x0, box.y0, box.x1, box.y1), (0.0, 0.0))
            if n:
                found.append(f"{_name(ax)}: figure legend over {n} data points")
    return found


def _scatter_marker(coll) -> str | None:
    """The marker a scatter collection draws (one of the common ones), None if it is none."""
    from matplotlib.markers import MarkerStyle

    paths = coll.get_paths()
    if not paths:
        return None
    vertices = paths[0].vertices
    for m in ("o", "s", "^", "v", "x", "*", "D", "d", "+", "<", ">", "p", "h", "."):
        style = MarkerStyle(m)
        ref = style.get_path().transformed(style.get_transform()).vertices
        if ref.shape == vertices.shape and np.allclose(ref, vertices, atol=1e-6):
            return m
    return None


def _style_of(artist) -> tuple:
    """What a legend entry or a drawn artist looks like: ("line", line style, marker) for a
    line or a scatter collection, ("area", face colour) for a patch or a filled collection."""
    from matplotlib.collections import PathCollection
    from matplotlib.colors import to_rgb
    from matplotlib.lines import Line2D

    if isinstance(artist, PathCollection) and _scatter_marker(artist) is not None:
        return ("line", "None", _scatter_marker(artist))
    if isinstance(artist, Line2D):
        ls = artist.get_linestyle()
        return ("line", "None" if ls in ("None", "none", " ", "") else ls,
                str(artist.get_marker()) if artist.get_marker() not in (None, "") else "None")
    face = artist.get_facecolor()
    face = face[0] if getattr(face, "ndim", 1) == 2 and len(face) else face
    return ("area", tuple(round(c, 3) for c in to_rgb(face)) if len(face) else ())


def _drawn_styles(axes) -> set[tuple]:
    styles = set()
    for ax in axes:
        for a in (*ax.lines, *ax.patches, *ax.collections):
            if not a.get_visible():
                continue
            style = _style_of(a)
            styles.add(style)
            if style[0] == "line":  # a line with markers shows both its line and its markers
                styles |= {("line", style[1], "None"), ("line", "None", style[2])}
    return styles


def unused_entries(fig) -> list[str]:
    """Legend entries of ``fig`` whose style (line style and marker of a line, face colour of
    an area) no artist of their axes (of any axes, for a figure legend) is drawn with, one
    line each; empty when every legend lists only styles that occur."""
    found = []
    every = [a for ax in fig.axes for a in (ax, *ax.child_axes)]
    legends = [(ax.get_legend(), [ax, *ax.child_axes]) for ax in fig.axes
               if ax.get_legend() is not None] + [(leg, every) for leg in fig.legends]
    for leg, axes in legends:
        drawn = _drawn_styles(axes)
        for handle, text in zip(leg.legend_handles, leg.texts, strict=True):
            style = None if handle is None else _style_of(handle)
            if style is None or style in drawn:
                continue
            # a line with markers is drawn if its line style and its marker are (a curve
            # under scatter points)
            if style[0] == "line" and all(part in drawn for part in (
                    ("line", style[1], "None"), ("line", "None", style[2]))):
                continue
            found.append(f"legend entry {text.get_text()!r}: no {style} drawn")
    return found
