"""The fold curve of a pair of parameters (the phase boundary of the snapthrough): the public
:func:`fold_curve` and :func:`find_cusp`, and the straight fold lines of the (lambda0, kappa)
plane (:func:`fold_lines`).
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, field, replace

import numpy as np
import pandas as pd

from ..foldsystem.points import FoldPoint, Pair
from ..foldsystem.refine import tightened_point
from ..model import ParameterError, Params
from ..parameters import NAMES, columns, parameter, value_range
from ..solver import Solution, SolveError, SolverSettings
from .cusp import CuspPoint, refine_cusp
from .start import start_folds
from .trace import PASSED_CUSP, TraceSettings, p2_turns, progress_line, trace_piece

#: Columns of :attr:`FoldCurve.table` besides the four parameter columns.
TABLE_COLUMNS = ("fold", "length_nm", "energy_pN_nm", "radius_nm", "energy_over_kappa", "cusp")


@dataclass(frozen=True)
class FoldCurve:
    """A fold curve in (p1, p2): the phase boundary of the snapthrough.

    Attributes:
        p1, p2: the parameter whose folds are followed and the one varied along the curve.
        p2_range, p1_range: the rectangle (physical units) the curve is clipped to.
        base: the other parameters.
        table: one row per point, in order along each fold: ``fold`` (``lower`` / ``upper``
            by tip height relative to the cusp, ``fold1``, ... when a curve in p1 has more
            than two folds), the four parameters with units (``lambda0_pN_per_nm``,
            ``kappa_pN_nm``, ``d0_per_nm``, ``coat_area_nm2``), ``length_nm``,
            ``energy_pN_nm``, ``radius_nm``, ``energy_over_kappa``, ``cusp`` (True on the cusp
            point, which ends both folds: it appears under each). Empty (with these columns)
            when there is no fold.
        cusps: cusps on the curve (extrema of p2 along it), usually none or one.
        seconds: wall time (s); cpu_seconds: CPU time of this process (s).
        n_solves: BVP solves, the one-parameter start trace included.
        message: why the curve is empty or how it was computed ('' when nothing to say).
        points: the fold points behind the table rows (``None`` for mapped lines).
    """

    p1: str
    p2: str
    p2_range: tuple[float, float]
    base: Params
    table: pd.DataFrame
    cusps: tuple[CuspPoint, ...]
    seconds: float
    cpu_seconds: float
    n_solves: int
    message: str = ""
    points: tuple[FoldPoint | None, ...] = field(default=(), repr=False)
    p1_range: tuple[float, float] | None = None

    @property
    def cusp(self) -> CuspPoint | None:
        """The first cusp, or ``None``."""
        return self.cusps[0] if self.cusps else None

    @property
    def has_folds(self) -> bool:
        return not self.table.empty

    def summary(self) -> dict:
        """JSON-ready summary (no table)."""
        return {
            "p1": self.p1, "p2": self.p2, "p2_range": list(self.p2_range),
            "p1_range": None if self.p1_range is None else list(self.p1_range),
            "folds": sorted(set(self.table["fold"])) if self.has_folds else [],
            "n_points": int(len(self.table)),
            "cusps": [{parameter(self.p1).column: c.value1, parameter(self.p2).column: c.value2,
                       "length_nm": c.length_nm, "energy_pN_nm": c.energy_pN_nm,
                       "radius_nm": c.radius_nm, "rel_error": c.rel_error} for c in self.cusps],
            "seconds": self.seconds, "cpu_seconds": self.cpu_seconds,
            "n_solves": self.n_solves, "message": self.message,
        }


def _row(label: str, sol: Solution, cusp: bool = False) -> dict:
    return {"fold": label, **columns(sol.params), "length_nm": sol.length_nm,
            "energy_pN_nm": sol.energy_pN_nm, "radius_nm": sol.radius_nm,
            "energy_over_kappa": sol.energy_over_kappa, "cusp": cusp}


def _empty_table() -> pd.DataFrame:
    cols = ["fold", *(parameter(p).column for p in NAMES), *TABLE_COLUMNS[1:]]
    kinds = {"fold": object, "cusp": bool}
    return pd.DataFrame({c: pd.Series(dtype=kinds.get(c, float)) for c in cols})


def fold_names(n: int) -> list[str]:
    return ["lower", "upper"] if n == 2 else [f"fold{k + 1}" for k in range(n)]


def _check_pair(p1: str, p2: str, p2_range: tuple[float, float]) -> tuple[float, float]:
    """The range of ``p2``, checked (:func:`replicate.parameters.value_range`), for two
    different registered parameters."""
    parameter(p1)
    if p1 == p2:
        raise ParameterError(f"p1 and p2 must differ, both are {p1!r}")
    return value_range(p2, *p2_range, ends=("p2_range low", "p2_range high"))


def _near_piece(fold: FoldPoint, piece: Sequence[FoldPoint]) -> bool:
    """Whether the fold point lies on a traced piece: at one of its points, or on the chord of
    two consecutive points that bracket its p2 (to a quarter of the chord)."""
    for p in piece:
        if np.linalg.norm(p.x - fold.x) < 1e-4:
            return True
    for p, q in zip(piece[:-1], piece[1:], strict=True):
        if (p.value2 - fold.value2) * (q.value2 - fold.value2) <= 0 and p.value2 != q.value2:
            w = (fold.value2 - p.value2) / (q.value2 - p.value2)
            x = p.x + w * (q.x - p.x)
            if np.linalg.norm(x - fold.x) < 0.25 * np.linalg.norm(q.x - p.x) + 1e-4:
                return True
    return False


def fold_curve(
    base: Params,
    p1: str,
    p2: str,
    p2_range: tuple[float, float],
    settings: SolverSettings | None = None,
    p1_range: tuple[float, float] | None = None,
    start: float | None = None,
    trace: TraceSettings | None = None,
    until_cusp: bool = False,
    tight: bool = True,
) -> FoldCurve:
    """The fold curve (phase boundary) of the curves in ``p1`` as ``p2`` varies over
    ``p2_range``, by continuation of the extended BVP (module docstring), every point solved
    tight at the end (:func:`replicate.foldsystem.refine.tightened_point`: p1 within 1e-8 of
    the fold's at that p2) unless ``tight`` is False (then to ~1e-6 at tol 1e-4: curves that
    are only drawn or interpolated).

    Parameters
    ----------
    base : Params
        The other parameters (and the model variant).
    p1, p2 : str
        ``lambda0`` (pN/nm), ``kappa`` (pN nm), ``d0`` (1/nm) or ``coat_area`` (nm^2); e.g.
        ``("lambda0", "d0")``, ``("coat_area", "d0")``, ``("lambda0", "kappa")``.
    p2_range : (float, float)
        Range of p2, physical units. The curve is clipped to ``p1_range`` x ``p2_range``: its
        ends are the folds on the bounds, solved exactly (a part that leaves the rectangle and
        comes back is not followed).
    settings : SolverSettings, optional
        Solver tolerance etc. (default tol 1e-4).
    p1_range : (float, float), optional
        Range of p1, physical units: the starting folds are searched in it (one curve traced
        by continuation.trace) and the fold curve is clipped to it; default the paper's range.
    start : float, optional
        Value of p2 for that search; default: the middle of ``p2_range``, then its upper and
        lower bound, then its quarter points (:data:`SEARCH`), until a curve in p1 folds.
        Each value without a fold costs one whole traced curve. Only the fold curves through
        the folds of that one curve are followed: a separate fold pair that does not reach
        p2 = start inside ``p1_range`` (an island of bistability elsewhere in the rectangle)
        is not found.
    trace : TraceSettings, optional
        Step control along the curve.
    until_cusp : bool
        Stop at the first cusp (:func:`find_cusp`): only the part of the curve from the start
        to the cusp is traced.
    tight : bool
        Solve every point of the table tight (the cusp always is, :func:`refine_cusp`).

    Returns
    -------
    FoldCurve
        Empty table, no cusp and a ``message`` when the curves do not fold (never raises for
        that).

    For (lambda0, kappa) (either order) the folds are straight lines lambda0/kappa = const,
    computed once in the dimensionless tension (see :func:`fold_lines`).
    """
    lo, hi = _check_pair(p1, p2, p2_range)
    settings = settings or SolverSettings()
    trace = trace or TraceSettings()
    p1_range = p1_range or parameter(p1).paper_range
    if parameter(p1).unknown == parameter(p2).unknown:
        return fold_lines(base, p1, p2, (lo, hi), settings, p1_range)
    t0, c0 = time.perf_counter(), time.process_time()
    pair = Pair(base, p1, p2, settings)
    n_solves = 0
    tried = [start] if start is not None else [lo + f * (hi - lo) for f in SEARCH]
    starts: list[FoldPoint] = []
    notes = []
    for value in tried:
        try:
            starts, n, why = start_folds(pair, value, p1_range)
            n_solves += n
        except SolveError as exc:
            notes.append(f"{p2} = {value:g}: {exc.reason}")
            continue
        if starts:
            start = value
            break
        notes.append(f"{p2} = {value:g}: no fold (trace {why})")
    if not starts:
        msg = (f"no fold: the curves in {p1} over [{p1_range[0]:g}, {p1_range[1]:g}] do not fold "
               f"at {p2} = {', '.join(f'{v:g}' for v in tried)} ({'; '.join(notes)})")
        return FoldCurve(p1, p2, (lo, hi), base, _empty_table(), (), time.perf_counter() - t0,
                         time.process_time() - c0, n_solves, msg, (), tuple(p1_range))
    directions = [-1] if start >= hi else [+1] if start <= lo else [-1, +1]
    names = fold_names(len(starts))
    pieces: list[tuple[list[FoldPoint], list[int]]] = []  # points, start folds on them
    reasons = []
    for k, fold in enumerate(starts):
        if any(_near_piece(fold, pts) for pts, _ in pieces):
            continue
        parts = []
        for direction in directions:
            with progress_line(p1, p2, hi if direction > 0 else lo) as seen:
                pts, n, why = trace_piece(pair, fold, direction, lo, hi, trace, until_cusp,
                                           stops=starts, p1_box=p1_range, on_point=seen)
            n_solves += n
            reasons.append(f"{names[k]} ({'+' if direction > 0 else '-'}{p2}): {why}")
            parts.append(pts)
            if until_cusp and why == PASSED_CUSP:
                break
        piece = (parts[0][::-1] + [fold] + parts[1]) if len(parts) == 2 else [fold] + parts[0]
        on = [j for j, f in enumerate(starts) if j == k or _near_piece(f, piece)]
        pieces.append((piece, on))
        if until_cusp and any(r.endswith(PASSED_CUSP) for r in reasons):
            break
    rows, points, cusps = [], [], []
    loose = 0
    for piece, on in pieces:
        turns = [i for i in range(1, len(piece) - 1) if p2_turns(piece[i - 1:i + 2])]
        found = []
        for i in turns:
            cusp, n = refine_cusp(pair, piece, i, trace)
            n_solves += n
            found.append((i, cusp))
        cusps += [c for _, c in found]
        at_cusp = {id(c.point) for _, c in found}
        for name, side in _sides(piece, found, {names[j]: starts[j] for j in on}, names):
            for p in side:
                if tight and id(p) not in at_cusp:
                    try:
                        p = tightened_point(pair, p)
                        n_solves += 1
                    except SolveError:
                        loose += 1
                rows.append(_row(name, p.solution, id(p) in at_cusp))
                points.append(p)
    table = pd.DataFrame(rows) if rows else _empty_table()
    msg = f"started from the folds at {p2} = {start:g}; " + "; ".join(reasons)
    if tight:
        msg += ("; every point solved tight at its tip height" if not loose else
                f"; {loose} of {len(rows)} points not solved tight (their tight solve failed)")
    return FoldCurve(p1, p2, (lo, hi), base, table, tuple(cusps), time.perf_counter() - t0,
                     time.process_time() - c0, n_solves, msg, tuple(points), tuple(p1_range))


#: Where in the p2 range the starting folds are searched, in this order (fractions of it).
SEARCH = (0.5, 1.0, 0.0, 0.25, 0.75)


def _sides(piece: list[FoldPoint], found: list[tuple[int, CuspPoint]],
           start_names: dict[str, FoldPoint], names: list[str]
           ) -> list[tuple[str, list[FoldPoint]]]:
    """Split a traced piece at its cusps (each cusp point ends one side and starts the next)
    and name the sides. For a pair of folds the side leaving a cusp towards lower tip height is
    ``lower``, the other ``upper``; a side without a cusp, and every side when a curve in p1
    has one or more than two folds, is named after the start fold on it."""
    bounds = []
    for i, c in found:  # piece[i] goes to the side of the cusp it lies on
        beyond = (piece[i].length_nm - c.length_nm) * (piece[i - 1].length_nm - c.length_nm) < 0
        bounds.append(i if beyond else i + 1)
    edges = [0, *bounds, len(piece)]
    sides = [list(piece[edges[s]:edges[s + 1]]) for s in range(len(found) + 1)]
    for s, (_, c) in enumerate(found):
        sides[s].append(c.point)
        sides[s + 1].insert(0, c.point)
    where = {nm: int(np.argmin([np.linalg.norm(p.x - f.x) for p in piece]))
             for nm, f in start_names.items()}
    label = {int(np.searchsorted(edges[1:-1], i, side="right")): nm for nm, i in where.items()}
    spare = iter([nm for nm in names if nm not in label.values()]
                 + [f"fold{len(names) + m + 1}" for m in range(len(sides))])
    out = []
    for s, side in enumerate(sides):
        adjacent = [found[s - 1][1]] if s > 0 else []
        adjacent += [found[s][1]] if s < len(found) else []
        if len(names) == 2 and adjacent and len(side) > 1:
            c = adjacent[0]
            nb = side[1] if side[0] is c.point else side[-2]
            name = "lower" if nb.length_nm < c.length_nm else "upper"
        else:
            name = label.get(s) or next(spare)
        out.append((name, side))
    return out


def find_cusp(
    base: Params,
    p1: str,
    p2: str,
    p2_range: tuple[float, float],
    settings: SolverSettings | None = None,
    p1_range: tuple[float, float] | None = None,
    start: float | None = None,
) -> FoldCurve:
    """The cusp of the folds in ``p1`` as ``p2`` varies over ``p2_range``: :func:`fold_curve`
    with ``until_cusp=True`` (only the part of the curve from the start to the first cusp is
    traced, its points not solved tight). Its ``.cusp`` is the answer, solved tight
    (within 1e-8), ``None`` (with a ``message``) if there is none."""
    return fold_curve(base, p1, p2, p2_range, settings, p1_range, start, until_cusp=True,
                      tight=False)


def fold_lines(
    base: Params,
    p1: str,
    p2: str,
    p2_range: tuple[float, float],
    settings: SolverSettings | None = None,
    p1_range: tuple[float, float] | None = None,
    n_points: int = 11,
) -> FoldCurve:
    """The folds in the (lambda0, kappa) plane (either order): straight lines.

    kappa enters the dimensionless problem only through lam = lambda0 R0^2 / kappa, so a fold
    at lam_f is the line lambda0 = lam_f kappa / R0^2 with the same shape all along it (same
    tip height and radius; E = kappa (E/kappa) grows linearly with kappa). The folds in lam are
    computed once, from one curve traced in lambda0 at ``base.kappa`` over every lam of the
    rectangle ``p1_range`` x ``p2_range``, and each line is sampled at ``n_points`` inside it.
    There is no cusp in this plane. No fold gives an empty table and a ``message``.
    """
    lo, hi = _check_pair(p1, p2, p2_range)
    if {p1, p2} != {"lambda0", "kappa"}:
        raise ParameterError(f"fold_lines is for (lambda0, kappa), got ({p1!r}, {p2!r})")
    settings = settings or SolverSettings()
    p1_range = p1_range or parameter(p1).paper_range
    t0, c0 = time.perf_counter(), time.process_time()
    lam_r, kap_r = (p1_range, (lo, hi)) if p1 == "lambda0" else ((lo, hi), p1_range)
    r2 = base.r0**2
    lam_lo, lam_hi = lam_r[0] * r2 / kap_r[1], lam_r[1] * r2 / kap_r[0]
    k_b = base.kappa
    search = (lam_lo * k_b / r2, lam_hi * k_b / r2)  # lambda0 at base.kappa
    pair = Pair(base, "lambda0", "d0", settings)
    starts, n_solves, why = start_folds(pair, base.d0, search)
    starts = [tightened_point(pair, f) for f in starts]
    n_solves += len(starts)
    rows, points = [], []
    names = fold_names(len(starts))
    for name, f in zip(names, starts, strict=True):
        lam_f = f.solution.dimensionless.lam
        k_lo = max(kap_r[0], lam_r[0] * r2 / lam_f)
        k_hi = min(kap_r[1], lam_r[1] * r2 / lam_f)
        if k_lo > k_hi:
            continue
        for kap in np.linspace(k_lo, k_hi, n_points):
            p = on_line(f, p1, float(kap))
            rows.append(_row(name, p.solution))
            points.append(p)
    lam_txt = (f"lam = lambda0 R0^2/kappa in [{lam_lo:.4g}, {lam_hi:.4g}] "
               f"(lambda0/kappa in [{lam_lo / r2:.4g}, {lam_hi / r2:.4g}] 1/nm^2)")
    if not starts:
        msg = (f"no fold: kappa enters only through lam = lambda0 R0^2/kappa, and the curve in "
               f"lam does not fold for {lam_txt} at d0 = {base.d0:g} 1/nm, coat_area = "
               f"{base.coat_area:g} nm^2, model {base.model} (trace {why})")
    else:
        ratios = ", ".join(f"{f.solution.dimensionless.lam / r2:.6g}" for f in starts)
        msg = (f"kappa enters only through lam = lambda0 R0^2/kappa: the folds are the lines "
               f"lambda0/kappa = {ratios} 1/nm^2 (searched {lam_txt})")
    table = pd.DataFrame(rows) if rows else _empty_table()
    return FoldCurve(p1, p2, (lo, hi), base, table, (), time.perf_counter() - t0,
                     time.process_time() - c0, n_solves, msg, tuple(points), tuple(p1_range))


def on_line(fold: FoldPoint, p1: str, kappa: float) -> FoldPoint:
    """The fold point of the (lambda0, kappa) plane at ``kappa`` (pN nm) on the line through
    ``fold``: the same dimensionless state (lam = lambda0 R0^2 / kappa fixed), lambda0 scaled
    with kappa. ``p1`` says which of the two is the first parameter."""
    base = fold.solution.params
    lambda0 = fold.solution.dimensionless.lam * kappa / base.r0**2
    sol = replace(fold.solution, params=base.with_(kappa=kappa, lambda0=lambda0))
    v1, v2 = (lambda0, kappa) if p1 == "lambda0" else (kappa, lambda0)
    return replace(fold, value1=v1, value2=v2, solution=sol)
