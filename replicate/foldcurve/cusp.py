"""The cusp: the extremum of the second parameter along a fold curve, refined by successive
parabolic interpolation in the tip height (a regular coordinate there).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from ..foldsystem.points import FoldPoint, Pair, at_height
from ..foldsystem.refine import tightened_at_height
from ..solver import SolveError
from .trace import TraceSettings


@dataclass(frozen=True)
class CuspPoint:
    """The cusp: where the two folds of a pair meet, the extremum of p2 along the fold curve.

    Attributes:
        value1, value2: first and second parameter there (physical units).
        length_nm, energy_pN_nm, radius_nm: tube length, bending energy and radius there.
        length_step_nm: last change of the cusp's tip height in its refinement (nm).
        rel_error: estimated relative error of ``value2`` from that step (quadratic in it).
        point: the fold point at the cusp.
    """

    value1: float
    value2: float
    length_nm: float
    energy_pN_nm: float
    radius_nm: float
    length_step_nm: float
    rel_error: float
    point: FoldPoint = field(repr=False, compare=False)


def _vertex(pts: Sequence[FoldPoint]) -> tuple[float, float]:
    """Vertex (tip height, nm) of the parabola p2(l) through three points, and its curvature
    d2 p2 / dl2."""
    h = np.array([p.length_nm for p in pts])
    q = np.array([p.value2 for p in pts])
    c2, c1, _ = np.polyfit(h - h.mean(), q, 2)
    if c2 == 0:
        return math.nan, 0.0
    return float(h.mean() - c1 / (2 * c2)), float(2 * c2)


#: Half width (nm) of the three tight solves around the cusp whose parabola places it:
#: small enough that p2(l) is a parabola there (at 0.5 nm its quartic terms moved the vertex
#: by 0.014 nm, 1e-7 in p2), wide enough for the tight solves' noise (~1e-10 of p2).
TIGHT_SPAN_NM = 0.05


def _tight_vertex(pair: Pair, near: FoldPoint, rounds: int = 3
                  ) -> tuple[FoldPoint, float, float, int]:
    """The cusp solved tight. p2 along the fold curve is flat there (its curvature is ~9e-4
    of p2 per nm^2), so the vertex of the parabola through points at the solver's tolerance
    (noise ~1e-7 of p2) is uncertain by ~0.02 nm, which is 1e-7 in p2. Three tight solves
    (:func:`replicate.foldsystem.refine.tightened_at_height`) at the vertex and
    :data:`TIGHT_SPAN_NM` either side place it to ~1e-5 nm (recentred while it moves by more
    than the span, at most ``rounds`` times), and a fourth solves it there. Returns that
    point, the vertex's last move (nm), the curvature d2 p2 / dl2 and the solves made."""
    h0, centre = near.length_nm, near
    vertex, curv, n = h0, 0.0, 1
    for _ in range(rounds):
        three = [tightened_at_height(pair, centre, h0 + k * TIGHT_SPAN_NM) for k in (-1, 0, 1)]
        n += 3
        vertex, curv = _vertex(three)
        if not math.isfinite(vertex) or abs(vertex - h0) > 10 * TIGHT_SPAN_NM:
            vertex = h0  # no parabola here: keep the centre
            break
        centre = three[1]
        if abs(vertex - h0) <= TIGHT_SPAN_NM:
            break
        h0 = vertex
    return tightened_at_height(pair, centre, vertex), abs(vertex - h0), curv, n


def refine_cusp(pair: Pair, piece: list[FoldPoint], i: int, ctl: TraceSettings,
                 max_iter: int = 12) -> tuple[CuspPoint, int]:
    """Refine the extremum of p2 next to point ``i`` of a traced piece by successive parabolic
    interpolation in the tip height (a regular coordinate of the fold curve near the cusp)."""
    sign = 1.0 if piece[i].value2 < piece[i - 1].value2 else -1.0  # +1: a minimum of p2
    cand = list(piece[i - 1:i + 2])
    lo_l, hi_l = sorted((piece[i - 1].length_nm, piece[i + 1].length_nm))
    n, last_vertex, step, curv = 0, math.nan, math.inf, 0.0
    for _ in range(max_iter):
        best = min(cand, key=lambda p: sign * p.value2)
        three = sorted(cand, key=lambda p: abs(p.length_nm - best.length_nm))[:3]
        vertex, curv = _vertex(three)
        if not (math.isfinite(vertex) and lo_l < vertex < hi_l):
            nb = sorted(cand, key=lambda p: abs(p.length_nm - best.length_nm))[1]
            vertex = 0.5 * (best.length_nm + nb.length_nm)
        step = abs(vertex - last_vertex) if math.isfinite(last_vertex) else \
            abs(vertex - best.length_nm)
        last_vertex = vertex
        near = sorted(cand, key=lambda p: abs(p.length_nm - vertex))
        n += 1
        try:
            cand.append(at_height(pair, vertex, near[0], near[1]))
        except SolveError:
            break
        if step < ctl.cusp_xatol_nm:
            break
    best = min(cand, key=lambda p: sign * p.value2)
    try:
        best, step, curv, k = _tight_vertex(pair, best)
        n += k
    except SolveError:
        pass
    s = best.solution
    rel = 0.5 * abs(curv) * step**2 / abs(best.value2) if math.isfinite(step) else math.inf
    return CuspPoint(best.value1, best.value2, s.length_nm, s.energy_pN_nm, s.radius_nm,
                     step, rel, best), n
