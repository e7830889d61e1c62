"""What Fig 8 asks of a fold curve: the folds at given values of its second parameter, each
solved exactly, as :class:`replicate.continuation.Fold` records, and states beside a fold that
warm-start natural solves on its two branches.
"""

from __future__ import annotations

from collections.abc import Sequence

from ..continuation import Fold
from ..foldsystem.points import FoldPoint, Pair, fold_at_value
from ..foldsystem.refine import tightened_point
from ..model import Params
from ..parameters import parameter
from ..solver import Solution, SolverSettings, solve_controlled
from .curve import FoldCurve, fold_curve, fold_names, on_line
from .start import start_folds


def folds_at(curve: FoldCurve, value2: float, tight: bool = True) -> dict[str, FoldPoint]:
    """The folds of ``curve`` at ``p2 = value2`` (physical units), each solved exactly (13-BC
    extended BVP, p1 unknown) from the two traced points of its fold that bracket the value,
    then solved tight (:func:`replicate.foldsystem.refine.tightened_point`: within 1e-8) unless
    ``tight`` is False; on the lines of the (lambda0, kappa) plane the state of the line,
    rescaled.

    Returns ``{fold name: FoldPoint}`` for every fold of the curve that crosses the value (for
    a fold that crosses it more than once, the crossing nearest the start of its rows); empty
    for a curve without folds."""
    if not curve.points:
        return {}
    names = list(curve.table["fold"])
    if parameter(curve.p1).unknown == parameter(curve.p2).unknown:
        return _line_folds_at(curve, names, value2)
    settings = curve.points[0].solution.settings
    pair = Pair(curve.base, curve.p1, curve.p2, settings)
    out = {}
    for name in dict.fromkeys(names):
        pts = [p for p, nm in zip(curve.points, names, strict=True) if nm == name]
        for p, q in zip(pts[:-1], pts[1:], strict=True):
            if (p.value2 - value2) * (q.value2 - value2) <= 0 and p.value2 != q.value2:
                near, other = (p, q) if abs(p.value2 - value2) <= abs(q.value2 - value2) \
                    else (q, p)
                out[name] = near if near.value2 == value2 else \
                    fold_at_value(pair, value2, near, other)
                if tight:
                    out[name] = tightened_point(pair, out[name])
                break
    return out


def _line_folds_at(curve: FoldCurve, names: list[str], value2: float) -> dict[str, FoldPoint]:
    """:func:`folds_at` on the lines lambda0 / kappa = const of
    :func:`replicate.foldcurve.fold_lines`."""
    out = {}
    lo1, hi1 = curve.p1_range
    for name in dict.fromkeys(names):
        line = curve.points[names.index(name)]
        ratio = line.solution.params.lambda0 / line.solution.params.kappa  # 1/nm^2
        kappa = value2 if curve.p2 == "kappa" else value2 / ratio
        p = on_line(line, curve.p1, kappa)
        if lo1 * (1 - 1e-12) <= p.value1 <= hi1 * (1 + 1e-12):
            out[name] = p
    return out


def fold_kind(name: str, p1: str) -> str:
    """``min`` or ``max``: whether the fold named ``name`` (``lower``/``upper`` or ``foldK``)
    is a minimum or a maximum of ``p1`` along the curve in tip height. The folds are named in
    the order in which the trace from the dome end meets them, and that trace starts with p1
    moving away from the dome side (decreasing lambda0, increasing D0 or coat area): the first
    fold ends that motion and the kinds alternate."""
    index = {"lower": 0, "upper": 1}.get(name)
    if index is None:
        index = int(name.removeprefix("fold")) - 1
    first = "min" if parameter(p1).dome_side > 0 else "max"
    return first if index % 2 == 0 else ("max" if first == "min" else "min")


def folds_along(base: Params, p1: str, p2: str, values2: Sequence[float],
                settings: SolverSettings | None = None,
                p1_range: tuple[float, float] | None = None) -> dict[float, list[Fold]]:
    """The folds of the one-parameter curves in ``p1`` at each value of ``p2`` in ``values2``
    (physical units), for phase diagrams (Fig 8: p1 swept along x, p2 fixed per grid line).

    One fold curve over [min, max] of ``values2`` (:func:`fold_curve`, ``p1`` within
    ``p1_range``, default its paper range), then each fold solved exactly at each value
    (:func:`folds_at`). Returns ``{value2: [Fold, ...]}`` in order of tip height, each a
    :class:`replicate.continuation.Fold` with ``value`` = p1 there (its unit), ``height`` = tip
    height (nm), ``kind`` = ``min``/``max`` of p1 along the curve (:func:`fold_kind`) and
    ``state`` = the membrane :class:`~replicate.solver.Solution` at the fold (a warm start for
    tip-height-controlled solves; a *natural* solve must not start from it: its Jacobian is
    singular there, and solve_bvp diverges from it even 3 % away in p1. The states either side
    on the two branches, :func:`beside_fold`, are natural warm starts); an empty list where the
    curve in p1 does not fold inside ``p1_range``."""
    values = [float(v) for v in values2]
    lo, hi = min(values), max(values)
    box = p1_range or parameter(p1).paper_range
    if lo == hi:  # one value: the folds of the curve there
        pair = Pair(base, p1, p2, settings or SolverSettings())
        found, _, _ = start_folds(pair, lo, box)
        found = [tightened_point(pair, f) for f in found]
        named = dict(zip(fold_names(len(found)), found, strict=True))
        return {v: _as_folds(named, p1, box) for v in values}
    return folds_on(fold_curve(base, p1, p2, (lo, hi), settings, box), values)


def folds_on(curve: FoldCurve, values2: Sequence[float]) -> dict[float, list[Fold]]:
    """The folds of ``curve`` at each value of its p2 in ``values2``, each solved exactly
    (:func:`folds_at`), as :class:`replicate.continuation.Fold` in order of tip height (see
    :func:`folds_along`); an empty list where the curve does not cross the value."""
    box = curve.p1_range or parameter(curve.p1).paper_range
    return {float(v): _as_folds(folds_at(curve, float(v)), curve.p1, box) for v in values2}


def beside_fold(fold: Fold, p1: str, dh_nm: float = 0.5,
                settings: SolverSettings | None = None) -> tuple[Solution, Solution]:
    """The states at tip heights ``fold.height - dh_nm`` and ``+ dh_nm`` (nm) on the two
    branches that meet at ``fold`` (a fold of the curve in ``p1``), by tip-height-controlled
    solves from its state: warm starts for natural solves on either side of the fold (from
    0.5 nm off the folds of kappa 168 / D0 0.017, natural solves 0.1-1 % away in lambda0
    converge onto the branch of the start). Two solves."""
    settings = settings or fold.state.settings
    return (solve_controlled(fold.state, fold.height - dh_nm, p1, settings),
            solve_controlled(fold.state, fold.height + dh_nm, p1, settings))


def _as_folds(named: dict[str, FoldPoint], p1: str, box: tuple[float, float]) -> list[Fold]:
    folds = [Fold(p.value1, p.length_nm, fold_kind(name, p1), p.solution)
             for name, p in named.items() if box[0] <= p.value1 <= box[1]]
    return sorted(folds, key=lambda f: f.height)
