"""Compare two output sets, or two tables, within what the numbers are good to.

A and B are each an output folder (a ``data/`` folder or the root holding one) or one CSV (a
figure's table or a user's own). For every table both hold, rows are matched on the
identifier columns (:data:`IDENTIFIERS`: panel, series, branch, ...) and the input columns
(:data:`INPUTS`: the registered parameters, tolerances, ...); along a curve whose points
differ, B is interpolated at A's points (a cubic spline in the curve's x, with the gap between
the spline and a straight line as the interpolation error allowed). Per column the largest
absolute difference and the largest relative one — relative to the column's magnitude on
that curve or row group — are set against a relative tolerance, by default the accuracy
study's error bound (``data/accuracy.csv``) at the solver settings each set was made with
(its sidecar), summed over the two sets. A set's sidecar findings (folds, transitions,
counts, ...) are compared as values too, leaf by leaf.

Unit suffixes in column names are parsed (:data:`UNITS`), never assumed: a quantity in
different units on the two sides, or a column of one missing in the other, means the two
cannot be compared. Measurements of the run (:func:`replicate.output.is_measurement`: run
times, time stamps) are never compared; columns that measure the numerics rather than the
result (error estimates, residuals, mesh and solve counts: :data:`NUMERICS`) and free text
(:data:`PROSE`) are reported, not judged.

Two folders are compared set by set (the sidecars' names); a set in one folder only is listed,
not compared (``replicate all`` does not make the studies that have their own command).

The verdict: ``agree`` (exit status 0), ``differ`` (1: a judged column beyond its tolerance, a
row of one set without a partner in the other, a finding that changed) or ``cannot compare``
(2: a table or column of one missing in the other, different units, no set in common, no
tolerance to judge by).
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import asdict, dataclass, field, fields
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from . import output
from .parameters import PARAMETERS

#: Unit suffixes of column names (the project's and common alternatives), longest first when
#: matched: a column name is ``<quantity>_<unit>`` or a dimensionless ``<quantity>``.
UNITS = ("pN_per_nm", "pN_per_um", "mN_per_m", "N_per_m", "pN_nm", "pN_um", "N_m", "per_nm",
         "per_um", "per_m", "nm2", "um2", "m2", "nm", "um", "mm", "m", "pN", "nN", "N", "J",
         "kBT", "seconds", "ms", "s")
_UNIT = re.compile(r"^(.+?)_(" + "|".join(sorted(UNITS, key=len, reverse=True)) + r")$")

#: Columns that name a row's group (matched exactly): curve, panel, branch, grid line, ...
IDENTIFIERS = frozenset({
    "panel", "kind", "series", "swept", "swept_param", "branch", "extremum", "direction",
    "plane", "line", "point", "fold", "case", "state", "group", "check", "setting", "role",
    "stage", "model", "curve", "claim_id", "figure", "verify"})
#: Input columns besides the registered parameters: rows are matched on them (a block of rows
#: at one value, or the x of a curve).
INPUTS = frozenset({*(p.column for p in PARAMETERS.values()), "tol", "n_initial", "value",
                    "window_fraction", "domain_area_nm2", "lambda0_lo_pN_per_nm",
                    "lambda0_hi_pN_per_nm"})
#: The x of a curve when no input varies along it (a shape: area or arclength; a pulled
#: membrane: its tip height), in order of preference.
CURVE_X = ("area_nm2", "arclength_nm", "length_nm")
#: Columns that measure the numerics, not the result (error estimates, residuals, mesh and
#: solve counts, how a point was started): what differs between two correct runs; reported,
#: not judged.
NUMERICS = re.compile(r"^(relerr_|ref_spread_|rel_diff|relchange_|length_diff_nm$)|residual"
                      r"|^(n_)?nodes$|^n_solves$|^n_points$|^start$|^restarted$"
                      r"|^sweep_(failed|restarted)$|^failed$")
#: Free-text columns (reasons, notes, evidence): reported, not judged.
PROSE = frozenset({"reason", "verification", "note", "evidence", "claim", "changes", "text",
                   "message", "stop_reason", "table", "protocol", "failed_points_policy"})
#: Sidecar keys that describe the set rather than its findings (never compared as findings):
#: its files and their digests (``generated``: the digests the ledger's README section and
#: docs page must have, whose content its tables hold), versions, texts, settings (``config``:
#: compared as a whole, a difference is reported).
BOOKKEEPING = frozenset({"outputs", "digests", "generated", "replicate_version", "python",
                         "libraries", "description", "accuracy", "config", "figure", "alias"})
#: Significant digits to which input values are rounded when rows are matched on them.
KEY_DIGITS = 6
#: A spline needs this many points of B along a curve; fewer cannot be interpolated.
MIN_SPLINE_POINTS = 4


class CompareError(output.OutputError):
    """A or B cannot be read as output sets or tables (one line; exit status 2)."""


def split_unit(column: str) -> tuple[str, str]:
    """``length_nm`` -> (``length``, ``nm``); a name without a known unit suffix ->
    (name, '')."""
    m = _UNIT.match(column)
    return (m.group(1), m.group(2)) if m else (column, "")


def judged(column: str) -> bool:
    """Whether differences in ``column`` decide the verdict (not numerics, not prose)."""
    return column not in PROSE and not NUMERICS.search(column)


# ---------------------------------------------------------------- results


@dataclass
class ColumnDiff:
    """The differences in one column (or one sidecar finding) of one table.

    Attributes:
        column: its name (unit suffix included); unit: the parsed unit ('' dimensionless).
        judged: whether it decides the verdict; numeric: a number column (else a label).
        n: values compared; interpolated: how many of them through interpolation.
        max_abs: largest |B - A| (column unit); max_rel: largest (|B - A| - the interpolation
        error allowed) / magnitude, what the verdict judges; max_rel_raw: largest |B - A| /
        magnitude; max_allowance: largest interpolation error allowed / magnitude.
        mismatched: labels that differ, or values present on one side only.
        where: the row (or pointer) of the largest difference; tolerance: the relative bound.
    """

    column: str
    unit: str
    judged: bool
    numeric: bool
    tolerance: float
    n: int = 0
    interpolated: int = 0
    max_abs: float = 0.0
    max_rel: float = 0.0
    max_rel_raw: float = 0.0
    max_allowance: float = 0.0
    mismatched: int = 0
    where: str = ""

    @property
    def agrees(self) -> bool:
        return self.mismatched == 0 and self.max_rel <= self.tolerance

    def add(self, a: np.ndarray, b: np.ndarray, scale: float, where: Callable[[int], str],
            allowance: np.ndarray | None = None, interpolated: bool = False) -> None:
        """Record pairs of values (``where(i)``: the row of pair i; ``allowance``: the
        interpolation error allowed, per pair)."""
        a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
        both = ~np.isnan(a) & ~np.isnan(b)
        one = np.isnan(a) != np.isnan(b)
        self.mismatched += int(one.sum())
        if one.any() and not self.where:
            self.where = where(int(np.flatnonzero(one)[0])) + " (missing on one side)"
        if not both.any():
            return
        raw = np.where(both, np.abs(b - a), 0.0)
        allowed = np.zeros_like(raw) if allowance is None else \
            np.where(both, np.asarray(allowance, dtype=float), 0.0)

        def relative(d: np.ndarray) -> np.ndarray:
            return d / scale if scale > 0 else np.where(d > 0, np.inf, 0.0)

        rel = relative(np.maximum(raw - allowed, 0.0))
        self.n += int(both.sum())
        self.interpolated += int(both.sum()) if interpolated else 0
        worst = int(np.argmax(rel))
        if rel[worst] > self.max_rel or (rel[worst] == self.max_rel and not self.where):
            self.max_rel, self.where = float(rel[worst]), where(worst)
        self.max_abs = max(self.max_abs, float(raw.max()))
        self.max_rel_raw = max(self.max_rel_raw, float(relative(raw).max()))
        self.max_allowance = max(self.max_allowance, float(relative(allowed).max()))

    def merge(self, other: ColumnDiff) -> None:
        """Add the differences recorded in ``other`` (the same column, other rows)."""
        self.n += other.n
        self.interpolated += other.interpolated
        self.mismatched += other.mismatched
        self.max_abs = max(self.max_abs, other.max_abs)
        self.max_rel_raw = max(self.max_rel_raw, other.max_rel_raw)
        self.max_allowance = max(self.max_allowance, other.max_allowance)
        if other.max_rel > self.max_rel or (other.where and not self.where):
            self.max_rel = max(self.max_rel, other.max_rel)
            self.where = other.where

    def add_labels(self, a: Sequence[str], b: Sequence[str], where: Callable[[int], str]
                   ) -> None:
        differ = [i for i, (x, y) in enumerate(zip(a, b, strict=True)) if x != y]
        self.n += len(a)
        self.mismatched += len(differ)
        if differ and not self.where:
            self.where = where(differ[0])

    def as_dict(self) -> dict[str, Any]:
        return {**asdict(self), "agrees": self.agrees}


@dataclass
class Pairs:
    """Matched values of one column, for the overlay.

    Attributes:
        x_column: the x of every curve of the table ('' where they differ or there is none);
        x: its values; row: the A row of each pair; a, b: the values; scale: the magnitude
        the relative difference is taken against; allowance: the interpolation error allowed.
    """

    x_column: str | None = None
    x: list[float] = field(default_factory=list)
    row: list[float] = field(default_factory=list)
    a: list[float] = field(default_factory=list)
    b: list[float] = field(default_factory=list)
    scale: list[float] = field(default_factory=list)
    allowance: list[float] = field(default_factory=list)


@dataclass
class TableComparison:
    """One table (or the sidecar findings) of A against the same of B.

    Attributes:
        name: the file (``fig6.csv``, ``fig6.json``); set: the set it belongs to.
        tolerance: relative bound; columns: per column differences.
        rows_a, rows_b: rows; unmatched_a, unmatched_b: rows without a partner.
        unmatched_where: the first few unmatched rows; problems: why it cannot be compared.
        not_compared: columns of B that A lacks (with ``partial``), prose, measurements.
    """

    name: str
    set: str
    tolerance: float
    columns: list[ColumnDiff] = field(default_factory=list)
    rows_a: int = 0
    rows_b: int = 0
    unmatched_a: int = 0
    unmatched_b: int = 0
    unmatched_where: list[str] = field(default_factory=list)
    problems: list[str] = field(default_factory=list)
    not_compared: list[str] = field(default_factory=list)
    pairs: dict[str, Pairs] = field(default_factory=dict, repr=False)

    @property
    def verdict(self) -> str:
        if self.problems:
            return "cannot compare"
        if self.unmatched_a or self.unmatched_b or any(not c.agrees for c in self.columns
                                                       if c.judged):
            return "differ"
        return "agree"

    def worst(self) -> ColumnDiff | None:
        """The judged column furthest from agreeing (relative to its tolerance)."""
        cols = [c for c in self.columns if c.judged]
        return max(cols, key=lambda c: (c.mismatched > 0, c.max_rel), default=None)

    def as_dict(self) -> dict[str, Any]:
        """Everything but the pairs kept for the overlay."""
        return {**{f.name: getattr(self, f.name) for f in fields(self)
                   if f.name not in ("columns", "pairs")},
                "verdict": self.verdict, "columns": [c.as_dict() for c in self.columns]}


# ---------------------------------------------------------------- tables


def _key_text(value: Any) -> str:
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return ""
    if isinstance(value, (float, np.floating)):
        return f"{float(value):.{KEY_DIGITS}g}"
    return str(value)


def _groups(df: pd.DataFrame, columns: Sequence[str]) -> dict[tuple, pd.DataFrame]:
    """The rows of ``df`` by the (text of the) values of ``columns``, in order of appearance."""
    if not columns:
        return {(): df}
    labels = pd.DataFrame({c: df[c].map(_key_text) for c in columns}, index=df.index)
    found = labels.groupby(list(columns), sort=False).indices
    return {(k if isinstance(k, tuple) else (k,)): df.iloc[v] for k, v in found.items()}


def column_problems(a: pd.DataFrame, b: pd.DataFrame, partial: bool) -> list[str]:
    """Why the columns of A and B cannot be compared: a quantity in different units (or with a
    unit on one side only), a column of A missing in B (and, unless ``partial``, of B in A)."""
    problems = []
    units_b = {}
    for c in b.columns:
        units_b.setdefault(split_unit(c)[0], []).append(c)
    for c in a.columns:
        if c in b.columns:
            continue
        quantity, unit = split_unit(c)
        others = [o for o in units_b.get(quantity, []) if o not in a.columns]
        if others:
            problems.append(f"units differ: {c} ({unit or 'no unit'}) in A, "
                            + ", ".join(f"{o} ({split_unit(o)[1] or 'no unit'})"
                                        for o in others) + " in B")
        else:
            problems.append(f"column {c} of A is missing in B")
    if not partial:
        quantities_a = {split_unit(c)[0] for c in a.columns}
        problems += [f"column {c} of B is missing in A" for c in b.columns
                     if c not in a.columns and split_unit(c)[0] not in quantities_a]
    return problems


def _is_number(series: pd.Series) -> bool:
    return series.dtype.kind in "fiu"


def compare_tables(a: pd.DataFrame, b: pd.DataFrame, tolerance: float, name: str = "",
                   set_name: str = "", partial: bool = False) -> TableComparison:
    """Table A against table B (see the module docstring); ``partial``: B may hold more rows
    and columns than A (A is checked against B)."""
    a = a.drop(columns=[c for c in a.columns if output.is_measurement(str(c))])
    b = b.drop(columns=[c for c in b.columns if output.is_measurement(str(c))])
    res = TableComparison(name, set_name, tolerance, rows_a=len(a), rows_b=len(b))
    res.problems = column_problems(a, b, partial)
    if res.problems:
        return res
    shared = [c for c in a.columns if c in b.columns]
    res.not_compared = [c for c in b.columns if c not in a.columns]
    keys = [c for c in shared if c in IDENTIFIERS]
    # identifiers of B that A lacks (a user's table without `kind`): each of A's curves is
    # compared with the curve of B it matches best
    extra = [c for c in b.columns if c in IDENTIFIERS and c not in a.columns]
    inputs = [c for c in shared if c in INPUTS and _is_number(a[c]) and _is_number(b[c])]
    values = [c for c in shared if c not in keys]
    for c in values:
        numeric = _is_number(a[c]) and _is_number(b[c])
        res.columns.append(ColumnDiff(c, split_unit(c)[1], judged(c), numeric, tolerance))
    cols = {c.column: c for c in res.columns}
    matched_b: set[int] = set()
    groups_b = _groups(b, keys)
    for key, ga in _groups(a, keys).items():
        label = ", ".join(f"{k}={v}" for k, v in zip(keys, key, strict=True) if v)
        gb = groups_b.get(key)
        if gb is None:
            _unmatched(res, len(ga), f"{label or 'all rows'}: only in A")
            continue
        if extra:
            used = _match_best(ga, gb, extra, inputs, values, cols, res, label)
        else:
            used = _match_group(ga, gb, inputs, values, cols, res, label)
        matched_b.update(used)
    if not partial:
        unmatched_b = [i for i in b.index if i not in matched_b]
        res.unmatched_b = len(unmatched_b)
        if unmatched_b:
            row = b.loc[unmatched_b[0]]
            res.unmatched_where.append(
                "B row " + ", ".join(f"{k}={_key_text(row[k])}" for k in [*keys, *inputs]
                                     if _key_text(row[k])) + ": only in B")
    return res


def _unmatched(res: TableComparison, n: int, where: str) -> None:
    res.unmatched_a += n
    if len(res.unmatched_where) < 5:
        res.unmatched_where.append(where)


def _blocks(ga: pd.DataFrame, inputs: Sequence[str]) -> tuple[list[str], list[str]]:
    """The inputs that are constant over blocks of rows of group A (block keys) and those that
    vary from row to row (the x of a curve)."""
    blocks, varying = [], []
    for c in inputs:
        n = ga[c].nunique(dropna=False)
        (blocks if n * 2 <= len(ga) or n == 1 else varying).append(c)
    return blocks, varying


def _match_group(ga: pd.DataFrame, gb: pd.DataFrame, inputs: Sequence[str],
                 values: Sequence[str], cols: Mapping[str, ColumnDiff], res: TableComparison,
                 label: str) -> list[int]:
    """Match the rows of one group; returns the B rows used."""
    blocks, varying = _blocks(ga, inputs)
    used: list[int] = []
    sub_b = _groups(gb, blocks)
    for bkey, ba in _groups(ga, blocks).items():
        where = ", ".join(x for x in [label, *(f"{k}={v}" for k, v in
                                             zip(blocks, bkey, strict=True) if v)] if x)
        bb = sub_b.get(bkey)
        if bb is None:
            _unmatched(res, len(ba), f"{where or 'all rows'}: only in A")
            continue
        x = varying[0] if len(varying) == 1 else None
        if x is None and not varying:
            x = next((c for c in CURVE_X if c in ba and _is_number(ba[c])
                      and _monotonic(ba[c].to_numpy(float))), None)
        if len(ba) == len(bb) and (x is None or _close(ba[x], bb[x], res.tolerance)):
            _pair(ba, bb, values, cols, res, where, x)
            used += list(bb.index)
        elif x is not None and len(varying) <= 1:
            used += _interpolate(ba, bb, x, values, cols, res, where)
        else:
            used += _exact(ba, bb, varying, values, cols, res, where)
    return used


def _match_best(ga: pd.DataFrame, gb: pd.DataFrame, extra: Sequence[str],
                inputs: Sequence[str], values: Sequence[str], cols: Mapping[str, ColumnDiff],
                res: TableComparison, label: str) -> list[int]:
    """A's group against the one of B's curves (told apart by the identifiers ``extra`` that A
    lacks) it matches best: the fewest rows without a partner, then the smallest relative
    difference of a judged column."""
    best = None
    for key, sub_b in _groups(gb, extra).items():
        trial = TableComparison(res.name, res.set, res.tolerance)
        trial_cols = {c: ColumnDiff(d.column, d.unit, d.judged, d.numeric, d.tolerance)
                      for c, d in cols.items()}
        where = ", ".join(s for s in [label, *(f"{k}={v}" for k, v in
                                               zip(extra, key, strict=True) if v)] if s)
        used = _match_group(ga, sub_b, inputs, values, trial_cols, trial, where)
        # raw differences: a rough curve of B with a large interpolation error must not win
        worst = max(((c.mismatched > 0, c.max_rel_raw) for c in trial_cols.values()
                     if c.judged), default=(False, 0.0))
        score = (trial.unmatched_a, worst)
        if best is None or score < best[0]:
            best = (score, trial, trial_cols, used)
    _, trial, trial_cols, used = best
    res.unmatched_a += trial.unmatched_a
    res.unmatched_where += trial.unmatched_where[:max(0, 5 - len(res.unmatched_where))]
    for c, d in trial_cols.items():
        cols[c].merge(d)
    for c, p in trial.pairs.items():
        q = res.pairs.setdefault(c, Pairs(p.x_column))
        if q.x_column != p.x_column:
            q.x_column = ""
        for name in ("x", "row", "a", "b", "scale", "allowance"):
            getattr(q, name).extend(getattr(p, name))
    return used


def _monotonic(v: np.ndarray) -> bool:
    d = np.diff(v[~np.isnan(v)])
    return len(d) > 0 and (bool(np.all(d > 0)) or bool(np.all(d < 0)))


def _close(xa: pd.Series, xb: pd.Series, tol: float) -> bool:
    a, b = xa.to_numpy(float), xb.to_numpy(float)
    scale = np.nanmax(np.abs(np.concatenate([a, b]))) if len(a) else 0.0
    return bool(np.all((np.abs(a - b) <= tol * scale) | (np.isnan(a) & np.isnan(b))))


def _row_label(where: str, ra: pd.Series, x: str | None) -> str:
    if x is None or pd.isna(ra[x]):
        return where
    return ", ".join(s for s in [where, f"{x}={_key_text(ra[x])}"] if s)


def _scale(*arrays: np.ndarray) -> float:
    v = np.abs(np.concatenate([np.asarray(x, dtype=float) for x in arrays]))
    v = v[~np.isnan(v)]
    return float(v.max()) if len(v) else 0.0


def _record_pairs(res: TableComparison, c: str, x: str | None, xs: np.ndarray, rows: Sequence,
                  a: np.ndarray, b: np.ndarray, scale: float,
                  allowance: np.ndarray | None = None) -> None:
    p = res.pairs.setdefault(c, Pairs(x or ""))
    if p.x_column != (x or ""):
        p.x_column = ""  # curves of this table run along different x: plot by row
    p.x += list(xs)
    p.row += [float(r) for r in rows]
    p.a += list(a)
    p.b += list(b)
    p.scale += [scale] * len(a)
    p.allowance += list(np.zeros(len(a)) if allowance is None else allowance)


def _pair(ba: pd.DataFrame, bb: pd.DataFrame, values: Sequence[str],
          cols: Mapping[str, ColumnDiff], res: TableComparison, where: str, x: str | None
          ) -> None:
    """Rows paired in order."""
    def labels(i: int) -> str:
        return _row_label(where, ba.iloc[i], x)

    xs = ba[x].to_numpy(float) if x else np.full(len(ba), np.nan)
    for c in values:
        col = cols[c]
        if col.numeric:
            va, vb = ba[c].to_numpy(float), bb[c].to_numpy(float)
            scale = _scale(va, vb)
            col.add(va, vb, scale, labels)
            _record_pairs(res, c, x, xs, ba.index, va, vb, scale)
        else:
            col.add_labels([_key_text(v) for v in ba[c]], [_key_text(v) for v in bb[c]], labels)


def _exact(ba: pd.DataFrame, bb: pd.DataFrame, inputs: Sequence[str], values: Sequence[str],
           cols: Mapping[str, ColumnDiff], res: TableComparison, where: str) -> list[int]:
    """Rows matched on the rounded values of the inputs that vary within the block (a
    grid)."""
    def key(r: pd.Series) -> tuple:
        return tuple(_key_text(r[c]) for c in inputs)

    if not inputs:  # nothing identifies a row
        _unmatched(res, len(ba), f"{where or 'all rows'}: {len(ba)} rows in A, {len(bb)} in B")
        return []
    index_b: dict[tuple, int] = {}
    for i, r in bb.iterrows():
        index_b.setdefault(key(r), i)
    rows_a, rows_b = [], []
    for i, r in ba.iterrows():
        j = index_b.get(key(r))
        if j is None:
            _unmatched(res, 1, ", ".join(s for s in [where, *(f"{c}={v}" for c, v in
                                                           zip(inputs, key(r), strict=True))]
                                         if s) + ": only in A")
        else:
            rows_a.append(i)
            rows_b.append(j)
    if rows_a:
        _pair(ba.loc[rows_a], bb.loc[rows_b], values, cols, res, where, None)
    return rows_b


def _interpolate(ba: pd.DataFrame, bb: pd.DataFrame, x: str, values: Sequence[str],
                 cols: Mapping[str, ColumnDiff], res: TableComparison, where: str) -> list[int]:
    """B's values at A's x along one curve: a cubic spline through B's points, with the gap
    between spline and straight line as the interpolation error allowed."""
    from scipy.interpolate import CubicSpline

    order = np.argsort(bb[x].to_numpy(float), kind="stable")
    rows = bb.iloc[order]
    rows = rows[~np.isnan(rows[x].to_numpy(float))]
    xb = rows[x].to_numpy(float)
    if len(xb) < MIN_SPLINE_POINTS or not np.all(np.diff(xb) > 0):
        why = "too few points" if len(xb) < MIN_SPLINE_POINTS else f"{x} not monotonic"
        _unmatched(res, len(ba), f"{where}: cannot interpolate B along {x} ({why})")
        return []
    xa = ba[x].to_numpy(float)
    lo, hi = xb[0], xb[-1]
    slack = res.tolerance * max(abs(lo), abs(hi))
    inside = (xa >= lo - slack) & (xa <= hi + slack)
    if (~inside).any():
        _unmatched(res, int((~inside).sum()),
                   f"{where}: {int((~inside).sum())} rows of A at {x} outside B's "
                   f"{_key_text(lo)}..{_key_text(hi)}")
    if not inside.any():
        return []
    xin = np.clip(xa[inside], lo, hi)
    def labels(i: int) -> str:
        return ", ".join(s for s in [where, f"{x}={_key_text(xin[i])}"] if s)

    for c in values:
        col = cols[c]
        if c == x:
            continue
        if not col.numeric:  # the label of B's neighbours, where both agree
            vals = [_key_text(v) for v in rows[c]]
            right = np.searchsorted(xb, xin).clip(1, len(xb) - 1)
            good = [i for i, r in enumerate(right) if vals[r - 1] == vals[r]]
            mine = [_key_text(v) for v in ba[c].to_numpy()[inside]]
            col.add_labels([mine[i] for i in good], [vals[right[i]] for i in good],
                           lambda k, good=good: labels(good[k]))
            continue
        yb = rows[c].to_numpy(float)
        have = ~np.isnan(yb)
        if have.sum() < MIN_SPLINE_POINTS:
            continue
        spline = CubicSpline(xb[have], yb[have])(xin)
        straight = np.interp(xin, xb[have], yb[have])
        ya = ba[c].to_numpy(float)[inside]
        scale = _scale(ya, yb[have])
        allowance = np.abs(spline - straight)
        col.add(ya, spline, scale, labels, allowance=allowance, interpolated=True)
        _record_pairs(res, c, x, xin, ba.index[inside], ya, spline, scale, allowance)
    span = (np.nanmin(xa) - slack, np.nanmax(xa) + slack)
    return list(rows.index[(xb >= span[0]) & (xb <= span[1])])


# ---------------------------------------------------------------- sidecar findings


def _leaves(value: Any, parts: tuple = ()) -> Iterable[tuple[tuple, Any]]:
    if isinstance(value, dict):
        for k, v in value.items():
            if not parts and k in BOOKKEEPING:
                continue
            if output.is_measurement(k):
                continue
            yield from _leaves(v, (*parts, k))
    elif isinstance(value, list):
        yield (*parts, "#"), len(value)  # the number of folds, states, ... is a finding
        for i, v in enumerate(value):
            yield from _leaves(v, (*parts, i))
    else:
        yield parts, value


def compare_records(a: Mapping[str, Any], b: Mapping[str, Any], tolerance: float,
                    name: str = "", set_name: str = "") -> TableComparison:
    """The findings of two sidecars, leaf by leaf (JSON pointers): numbers relative to their
    own size, booleans, and the length of every list (how many folds, ...); text is not
    judged. A finding on one side only is a difference."""
    res = TableComparison(name, set_name, tolerance, rows_a=1, rows_b=1)
    la, lb = dict(_leaves(output._jsonable(a))), dict(_leaves(output._jsonable(b)))
    numbers = ColumnDiff("numbers", "", True, True, tolerance)
    flags = ColumnDiff("flags and list lengths", "", True, False, tolerance)
    numerics = ColumnDiff("numerics (counts, error estimates)", "", False, True, tolerance)
    text = ColumnDiff("text", "", False, False, tolerance)
    for parts in [*la, *(p for p in lb if p not in la)]:
        where = "/" + "/".join(str(p) for p in parts)
        numerics_leaf = not all(judged(p) for p in parts if isinstance(p, str) and p != "#")
        va, vb = la.get(parts, _MISSING), lb.get(parts, _MISSING)
        if va is _MISSING or vb is _MISSING:
            flags.mismatched += 1
            flags.where = flags.where or f"{where} only in {'B' if va is _MISSING else 'A'}"
            continue
        if isinstance(va, bool) or isinstance(vb, bool) or parts[-1] == "#":
            flags.add_labels([str(va)], [str(vb)], lambda _, w=where: w)
        elif isinstance(va, (int, float)) and isinstance(vb, (int, float)):
            target = numerics if numerics_leaf else numbers
            target.add(np.array([va]), np.array([vb]), max(abs(va), abs(vb)), lambda _, w=where: w)
        elif va is None or vb is None:
            flags.add_labels([str(va)], [str(vb)], lambda _, w=where: w)
        else:
            text.add_labels([str(va)], [str(vb)], lambda _, w=where: w)
    res.columns = [numbers, flags, numerics, text]
    return res


_MISSING = object()


# ---------------------------------------------------------------- tolerance


def accuracy_bound(study: pd.DataFrame, tol: float, n_initial: int = 400) -> float:
    """The largest relative error of tip height, radius and energy that the accuracy study
    (``data/accuracy.csv``) found at solver tolerance ``tol`` (the study's nearest looser
    tolerance) and initial mesh ``n_initial`` (its nearest mesh), over its states."""
    ok = study[study["converged"].astype(str) == "True"]
    meshes = np.array(sorted(ok["n_initial"].unique()), dtype=float)
    tols = np.array(sorted(ok["tol"].unique()), dtype=float)
    if not len(tols) or tol > tols.max() * (1 + 1e-9):
        raise CompareError(f"the accuracy study covers tol {tols.min():g}..{tols.max():g}, "
                           f"not {tol:g}; give --rtol")
    looser = tols[tols >= tol * (1 - 1e-9)].min()
    mesh = meshes[np.argmin(np.abs(np.log(meshes / n_initial)))]
    rows = ok[np.isclose(ok["tol"], looser) & (ok["n_initial"] == mesh)]
    errors = rows[[c for c in rows.columns if c.startswith("relerr_")]].to_numpy(float)
    return float(np.nanmax(errors))


@dataclass(frozen=True)
class Tolerance:
    """The relative tolerance of one set and how it was found."""

    rtol: float
    source: str


def set_tolerance(side_a: Mapping[str, Any] | None, side_b: Mapping[str, Any] | None,
                  study: pd.DataFrame | None, rtol: float | None) -> Tolerance:
    """``rtol`` if given; else the accuracy study's bound at each set's solver settings
    (sidecar ``config.solver``), summed (a set without a sidecar taken at the other's)."""
    if rtol is not None:
        return Tolerance(rtol, "--rtol")
    settings = [_settings(s) for s in (side_a, side_b)]
    if settings[0] is None and settings[1] is None:
        raise CompareError("neither side names its solver settings (no sidecar); give --rtol")
    if study is None:
        raise CompareError("no accuracy study (data/accuracy.csv) beside A or B; give "
                           "--accuracy FILE or --rtol")
    settings = [s or next(t for t in settings if t) for s in settings]
    bounds = [accuracy_bound(study, tol, n) for tol, n in settings]
    text = " + ".join(f"{b:.2g} (tol {tol:g}, {n} nodes)"
                      for b, (tol, n) in zip(bounds, settings, strict=True))
    return Tolerance(sum(bounds), f"accuracy study: {text}")


def _settings(side: Mapping[str, Any] | None) -> tuple[float, int] | None:
    solver = ((side or {}).get("config") or {}).get("solver") or {}
    if not isinstance(solver.get("tol"), (int, float)):
        return None
    return float(solver["tol"]), int(solver.get("n_initial") or 400)


# ---------------------------------------------------------------- sets and folders


@dataclass
class Comparison:
    """A against B: every table and sidecar compared, and what could not be.

    Attributes:
        a, b: what was compared; tables: per table; problems: why A and B cannot be compared
        as a whole; tolerances: per set, its tolerance; settings_differ: sets made with other
        settings in A than in B; only_in_a, only_in_b: sets of one folder only (listed, not
        compared: ``replicate all`` does not make the studies that have their own command).
    """

    a: str
    b: str
    tables: list[TableComparison] = field(default_factory=list)
    problems: list[str] = field(default_factory=list)
    tolerances: dict[str, Tolerance] = field(default_factory=dict)
    settings_differ: list[str] = field(default_factory=list)
    only_in_a: list[str] = field(default_factory=list)
    only_in_b: list[str] = field(default_factory=list)

    @property
    def verdict(self) -> str:
        verdicts = {t.verdict for t in self.tables}
        if self.problems or "cannot compare" in verdicts or not self.tables:
            return "cannot compare"
        return "differ" if "differ" in verdicts else "agree"

    @property
    def exit_code(self) -> int:
        return {"agree": 0, "differ": 1, "cannot compare": 2}[self.verdict]

    def as_dict(self) -> dict[str, Any]:
        return {"a": self.a, "b": self.b, "verdict": self.verdict, "problems": self.problems,
                "settings_differ": self.settings_differ, "only_in_a": self.only_in_a,
                "only_in_b": self.only_in_b,
                "tolerances": {k: {"rtol": t.rtol, "source": t.source}
                               for k, t in self.tolerances.items()},
                "tables": [t.as_dict() for t in self.tables]}


def data_folder(path: Path) -> Path:
    """The ``data/`` folder of an output root, or ``path`` itself if it is one."""
    if (path / "data").is_dir():
        return path / "data"
    if path.resolve().name == "data":
        return path
    raise CompareError(f"{path} is not an output folder (no data/ folder in it)")


def sets_in(folder: Path) -> list[str]:
    """The output sets of a data folder: the names of its sidecars."""
    return sorted(p.stem for p in folder.glob("*.json") if not p.name.endswith(output.RUN_SUFFIX))


def _load(folder: Path, name: str) -> output.Loaded:
    try:
        return output.load(name, folder.parent)
    except output.OutputError as exc:
        raise CompareError(str(exc)) from None


def read_table(path: Path) -> pd.DataFrame:
    """A CSV table the user names (links followed; a regular file of at most
    :data:`replicate.output.MAX_TABLE_BYTES`); CompareError in one line otherwise."""
    try:
        data = output.read_regular(path, output.MAX_TABLE_BYTES, follow=True)
        return output.read_csv_text(data.decode())
    except (OSError, output.OutputError, UnicodeDecodeError, pd.errors.ParserError,
            pd.errors.EmptyDataError) as exc:
        raise CompareError(f"cannot read {path} as a CSV table ({exc})") from None


def _study(paths: Iterable[Path]) -> pd.DataFrame | None:
    for p in paths:
        if p.is_file():
            return read_table(p)
    return None


def compare_folders(a: Path, b: Path, rtol: float | None = None, partial: bool = False,
                    accuracy: Path | None = None) -> Comparison:
    """Every set of data folder (or output root) A against the same set of B."""
    fa, fb = data_folder(a), data_folder(b)
    res = Comparison(str(a), str(b))
    names_a, names_b = sets_in(fa), sets_in(fb)
    if not names_a:
        raise CompareError(f"{a} holds no output sets (no data/*.json sidecar)")
    res.only_in_a = [n for n in names_a if n not in names_b]
    res.only_in_b = [n for n in names_b if n not in names_a]
    if len(res.only_in_a) == len(names_a):
        res.problems.append(f"{a} and {b} hold no set of the same name")
    study = _study([accuracy] if accuracy else [fa / "accuracy.csv", fb / "accuracy.csv"])
    for name in (n for n in names_a if n in names_b):
        la, lb = _load(fa, name), _load(fb, name)  # digests checked: a mixed set is refused
        _compare_sets(res, name, la, lb, study, rtol, partial)
    return res


def _compare_sets(res: Comparison, name: str, la: output.Loaded, lb: output.Loaded,
                  study: pd.DataFrame | None, rtol: float | None, partial: bool) -> None:
    tol = set_tolerance(la.record, lb.record, study, rtol)
    res.tolerances[name] = tol
    if la.record.get("config") != lb.record.get("config"):
        res.settings_differ.append(name)
    for key, ta in la.tables.items():
        file = f"{name}_{key}.csv" if key else f"{name}.csv"
        if key not in lb.tables:
            res.problems.append(f"table {file} of A is missing in B")
            continue
        res.tables.append(compare_tables(ta, lb.tables[key], tol.rtol, file, name, partial))
    if not partial:
        res.problems += [f"table {name}_{k}.csv of B is missing in A" for k in lb.tables
                         if k not in la.tables]
    res.tables.append(compare_records(la.record, lb.record, tol.rtol, f"{name}.json", name))


def sidecar_of(csv: Path) -> dict[str, Any] | None:
    """The sidecar that names ``csv`` among its outputs (in the same ``data/`` folder), if
    any."""
    if csv.resolve().parent.name != "data":
        return None
    for name in sets_in(csv.parent):
        try:
            record = output.load(name, csv.parent.parent).record
        except output.OutputError:
            continue
        if any(Path(p).name == csv.name for k, p in record.get("outputs", {}).items()
               if k.startswith("csv")):
            return record
    return None


def compare_files(a: Path, b: Path, rtol: float | None = None, partial: bool = False,
                  accuracy: Path | None = None) -> Comparison:
    """Table A against table B (two CSV files: a figure's or a user's own)."""
    res = Comparison(str(a), str(b))
    tables = [read_table(p) for p in (a, b)]
    sides = [sidecar_of(a), sidecar_of(b)]
    study = _study([accuracy] if accuracy else [a.parent / "accuracy.csv",
                                                b.parent / "accuracy.csv"])
    tol = set_tolerance(*sides, study, rtol)
    res.tolerances[a.stem] = tol
    res.tables.append(compare_tables(*tables, tol.rtol, a.name, a.stem, partial))
    return res


def compare_paths(a: Path, b: Path, rtol: float | None = None, partial: bool = False,
                  accuracy: Path | None = None) -> Comparison:
    """A against B, each a folder (output root or data folder) or a CSV file."""
    for p in (a, b):
        if not p.exists():
            raise CompareError(f"{p} does not exist")
    if a.is_dir() != b.is_dir():
        raise CompareError(f"compare two folders or two CSV files, not {a} and {b}")
    if a.is_dir():
        return compare_folders(a, b, rtol, partial, accuracy)
    return compare_files(a, b, rtol, partial, accuracy)
