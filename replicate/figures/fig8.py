"""Fig 8: phase diagrams of E/kappa, tube length and tube radius in three parameter planes.

Planes (paper Fig. 8; ranges of paper Table 2):

* ``lambda0_kappa`` (a-c): lambda0 0.001-0.1 pN/nm x kappa 21-336 pN nm (log axes),
  coat 37,700 nm^2, D0 0.015 1/nm;
* ``coat_area_d0`` (d-f): coat area 25,000-62,832 nm^2 x D0 0.01-0.02 1/nm, kappa 42,
  lambda0 0.01;
* ``lambda0_d0`` (g-i): lambda0 (log) x D0, coat 37,700 nm^2, kappa 42.

Phase boundaries: per plane, the fold curve of the swept parameter x as y varies, by
two-parameter fold continuation (:func:`replicate.foldcurve.fold_curve`: both folds of a pair
and the cusp where they meet, smooth and exact), and on every grid line the folds solved
exactly at the line's y (:func:`replicate.foldcurve.folds_on`). The (lambda0, kappa) plane's
folds are lines lambda0/kappa = const (kappa enters only through lambda0 R0^2/kappa).

Every row of the grid (fixed y parameter) is one *grid line*: a warm-started natural sweep
(:func:`replicate.continuation.sweep`) along x in the paper's direction: lambda0 decreasing
(coming from the dome at high tension), coat area increasing (coming from the dome at small
coats). The line knows its folds (values and tip heights) and nothing else: past a fold the
sweep jumps at once, landing on the branch beyond by marching in tip height across the fold
(:func:`replicate.continuation.sweep.land_across`), and a warm step that converged onto the
unstable branch is re-solved on the stable one. A grid point's state is therefore the one the
paper's protocol reaches; inside a bistable window that is the dome. A point that cannot be
solved is recorded as failed and the sweep goes on cold from the next one. No grid line is
traced.

Outputs (tables written by :func:`replicate.figures.run_figure`):

* ``data/fig8.csv`` — one row per **converged** grid point;
* ``data/fig8_failed.csv`` — one row per failed grid point (``converged = False`` and the
  ``reason``; no numeric results);
* ``data/fig8_folds.csv`` — per line, its folds solved exactly at the line's y (``kind``
  fold_min / fold_max; ``transition`` on the one where the sweep jumps), or, on a line without
  a fold whose states go from dome to tube, the interval of the steepest change between grid
  points (``kind`` steepest_grid: located to one grid step only);
* ``data/fig8_foldcurves.csv`` — per plane, the continued fold curves (``fold`` lower / upper by
  tip height, ``cusp`` on the cusp point), with tip height, energy and radius along them.

Grid lines are independent and run on local processes (``--workers``) or a dask.distributed
cluster (``--dask ADDRESS``) via :mod:`replicate.parallel`; each finished line is cached at once
in ``OUT/data/fig8_lines/<config>/<plane>_<index>.json`` (one folder per resolution, model and
tolerance, so runs of other configurations do not overwrite each other's lines) keyed by a hash
of its parameters and folds, the solver settings, the model and the source of the numerical
core, with the digest of its content; a rerun computes only what is missing or fails its checks
(:func:`line_problem`). The planes' fold curves are cached the same way (``<plane>_boundary``,
:func:`boundary_problem`). ``--planes`` computes the planes named and keeps the cached lines of
the others (their rows and panels stay).
"""

from __future__ import annotations

import hashlib
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from .. import drawing, membrane, output
from ..continuation import Fold, known_folds
from ..foldcurve import fold_curve, folds_on
from ..model import ParameterError, Params
from ..parallel import (
    DASK_TIMEOUT,
    ParallelError,
    RunReport,
    Task,
    check_dask_address,
    default_workers,
    run_tasks,
    task_key,
)
from ..parameters import NAMES, columns, parameter
from ..pipeline import FigureData, FigureError, FigureSpec, Option, RunConfig
from ..solver import Solution, SolveError, SolverSettings
from . import common

#: Bump when the line computation or its record changes in a way the core-source digest does
#: not see (6: folds from fold continuation, no traces).
LINE_VERSION = 6
DEFAULT_RESOLUTION = 24
QUICK_RESOLUTION = 5
#: Sweep steps are halved on failure down to this fraction of a grid step (then cold restart).
MIN_STEP_FRACTION = 1.0 / 64



@dataclass(frozen=True)
class Plane:
    """A parameter plane: x is swept along each grid line (in ``direction``), y fixed per line."""

    name: str
    x: str
    y: str
    direction: int  # +1: increasing x, -1: decreasing x
    base: Params

    def x_values(self, n: int) -> np.ndarray:
        """Grid values of x in sweep order."""
        v = grid_values(self.x, n)
        return v if self.direction > 0 else v[::-1]

    def y_values(self, n: int) -> np.ndarray:
        return grid_values(self.y, n)

    @property
    def sweep_text(self) -> str:
        return f"{self.x} {'increasing' if self.direction > 0 else 'decreasing'}"


def planes(model_name: str = "published") -> tuple[Plane, ...]:
    """The three planes of Fig. 8 with the paper's fixed parameters."""
    base = Params(model=model_name)
    return (
        Plane("lambda0_kappa", "lambda0", "kappa", -1, base.with_(coat_area=37700.0, d0=0.015)),
        Plane("coat_area_d0", "coat_area", "d0", +1, base.with_(kappa=42.0, lambda0=0.01)),
        Plane("lambda0_d0", "lambda0", "d0", -1, base.with_(coat_area=37700.0, kappa=42.0)),
    )


def grid_values(param: str, n: int) -> np.ndarray:
    """``n`` values of ``param`` over the paper's range, geometric on log axes, increasing."""
    q = parameter(param)
    lo, hi = q.paper_range
    return np.geomspace(lo, hi, n) if q.log else np.linspace(lo, hi, n)


# ---------------------------------------------------------------- one grid line


@dataclass(frozen=True)
class Line:
    """One grid line: ``param`` swept through ``values`` (in order) at ``base``."""

    plane: str
    index: int
    base: Params
    param: str
    values: tuple[float, ...]
    settings: SolverSettings
    #: the line's folds (value of ``param``, tip height nm, ``min``/``max``), by tip height
    folds: tuple[tuple[float, float, str], ...] = ()

    @property
    def name(self) -> str:
        return f"{self.plane}_{self.index:02d}"

    def columns(self, value: float) -> dict[str, float]:
        """CSV parameter columns (with units) of the line's state at ``value``."""
        return columns(self.base.with_(**{self.param: value}))

    def describe(self) -> dict[str, Any]:
        return {"plane": self.plane, "index": self.index, "base": self.base.as_dict(),
                "param": self.param, "values": list(self.values),
                "settings": self.settings.as_dict(), "folds": [list(f) for f in self.folds]}


def _point_record(sol: Solution) -> dict[str, float | int | None]:
    """The derived quantities of a grid state (a missing radius as None) and its mesh size."""
    return {**output._jsonable(sol.derived()), "n_nodes": sol.n_nodes}


def compute_line(line: Line) -> dict[str, Any]:
    """Sweep one grid line; a JSON-serialisable dict (no NaN).

    :func:`replicate.continuation.sweep` visits the grid values in the paper's order, each
    warm-started from the previous state (``start = warm``; the first one and any after a
    failure ``cold``), knowing the line's folds: past a fold it jumps to the stable branch
    beyond, and a warm step that converged onto the unstable middle branch is re-solved on the
    stable one (``start = restarted`` for both). ``points``: per grid value ``value``,
    ``converged``, ``start``, ``reason`` and, when converged, the derived quantities.
    """
    t0 = time.perf_counter()
    curve = None
    if line.folds:
        family = membrane.Family(line.base, line.param, line.settings)
        curve = known_folds(family, tuple(Fold(v, h, k, None) for v, h, k in line.folds),
                            min(line.values), max(line.values))
    swept = common.sweep(line.base, line.param, line.values, line.settings, curve=curve,
                         min_step_fraction=MIN_STEP_FRACTION)
    points: list[dict[str, Any]] = []
    for k, pt in enumerate(swept):
        after_failure = k == 0 or not swept[k - 1].converged
        start = "cold" if after_failure else "restarted" if pt.restarted else "warm"
        record: dict[str, Any] = {"value": float(pt.value), "converged": pt.converged,
                                  "start": start, "reason": pt.reason}
        if pt.state is not None:
            record.update(_point_record(pt.state))
        points.append(record)
    return {"points": points, "sweep_seconds": time.perf_counter() - t0}


# ---------------------------------------------------------------- phase boundaries


def plane_boundary(plane: Plane, ys: tuple[float, ...], settings: SolverSettings
                   ) -> dict[str, Any]:
    """The phase boundary of ``plane`` (a JSON record): the fold curve of x as y varies over
    [min, max] of the grid's ``ys``, x within its paper range
    (:func:`replicate.foldcurve.fold_curve`), and at each y the folds solved exactly."""
    t0 = time.perf_counter()
    try:
        curve = fold_curve(plane.base, plane.x, plane.y, (min(ys), max(ys)), settings,
                           parameter(plane.x).paper_range)
        at = folds_on(curve, ys)
    except SolveError as exc:  # the lines then sweep without knowing their folds
        return {"curve": [], "lines": [[] for _ in ys], "cusps": [], "n_solves": 0,
                "message": f"fold continuation failed: {exc.reason}",
                "seconds": time.perf_counter() - t0}
    return {"curve": output._jsonable(curve.table.to_dict("records")),
            "lines": [[[f.value, f.height, f.kind] for f in at[float(y)]] for y in ys],
            "cusps": [{"x": c.value1, "y": c.value2, "length_nm": c.length_nm}
                      for c in curve.cusps],
            "message": curve.message, "n_solves": int(curve.n_solves),
            "seconds": time.perf_counter() - t0}


def boundary_problem(task: Task, result: dict[str, Any]) -> str:
    """What is wrong with a cached boundary record ("" if nothing)."""
    _, ys, _ = task.args
    lines, curve = result.get("lines"), result.get("curve")
    if not isinstance(lines, list) or len(lines) != len(ys):
        return "per-line folds missing"
    for folds in lines:
        if not (isinstance(folds, list) and all(
                isinstance(f, list) and len(f) == 3 and _number(f[0], 0.0) and _number(f[1])
                and f[2] in ("min", "max") for f in folds)):
            return "malformed folds"
    if not (isinstance(curve, list) and all(isinstance(r, dict) for r in curve)):
        return "malformed fold curve"
    if not (isinstance(result.get("message"), str) and isinstance(result.get("cusps"), list)
            and _number(result.get("seconds"), 0.0)):
        return "malformed record"
    return ""


def boundary_tasks(ps: tuple[Plane, ...], n: int, settings: SolverSettings) -> list[Task]:
    digest = core_digest()
    out = []
    for p in ps:
        ys = tuple(float(v) for v in p.y_values(n))
        out.append(Task(f"{p.name}_boundary", (p, ys, settings),
                        task_key(LINE_VERSION, digest, p.name, p.base.as_dict(), ys,
                                 settings.as_dict())))
    return out


def run_boundaries(ps: tuple[Plane, ...], n: int, settings: SolverSettings, cache_dir: Path,
                   workers: int | None = None, limit: int | None = None,
                   dask_address: str | None = None, dask_timeout: float = DASK_TIMEOUT
                   ) -> RunReport:
    """Compute, or load from ``cache_dir``, the phase boundary of every plane, in parallel on
    the same workers as the lines (see :func:`run_lines`)."""
    return run_tasks(plane_boundary, boundary_tasks(ps, n, settings), cache_dir, workers=workers,
                     dask_address=dask_address, limit=limit, validate=boundary_problem,
                     progress=True, label="fold curves of the planes",
                     dask_timeout=dask_timeout)


def _number(x: Any, low: float = -np.inf, high: float = np.inf) -> bool:
    """A finite JSON number (not a bool) in [low, high]."""
    return (isinstance(x, (int, float)) and not isinstance(x, bool) and bool(np.isfinite(x))
            and low <= x <= high)


def _point_problem(pt: Any, value: float, line: Line) -> str:
    if not isinstance(pt, dict):
        return "not a record"
    if pt.get("value") != value:
        return f"value {pt.get('value')!r} instead of {value!r}"
    if not (isinstance(pt.get("converged"), bool) and isinstance(pt.get("reason"), str)
            and pt.get("start") in ("cold", "warm", "restarted")):
        return "converged / start / reason missing"
    if not pt["converged"]:
        return ""
    reach = 10.0 * np.sqrt(line.base.domain_area)  # no length or radius beyond 10x the patch
    radius = pt.get("radius_nm")
    ok = (_number(pt.get("length_nm"), -reach, reach)
          and (radius is None or _number(radius, 0.0, reach))
          and _number(pt.get("energy_pN_nm"), 0.0) and _number(pt.get("energy_over_kappa"), 0.0)
          and isinstance(pt.get("n_nodes"), int) and pt["n_nodes"] >= 2)
    return "" if ok else "a derived quantity is missing, not finite or out of range"


def line_problem(task: Task, result: dict[str, Any]) -> str:
    """What is wrong with a cached line record for ``task`` ("" if nothing): every grid point
    present with its value, every number finite and in range (the schema of
    :func:`compute_line`)."""
    (line,) = task.args
    points = result.get("points")
    if not isinstance(points, list) or len(points) != len(line.values):
        return f"{len(points) if isinstance(points, list) else 'no'} points of {len(line.values)}"
    for k, (pt, value) in enumerate(zip(points, line.values, strict=True)):
        why = _point_problem(pt, value, line)
        if why:
            return f"point {k}: {why}"
    if not _number(result.get("sweep_seconds"), 0.0):
        return "malformed sweep record"
    return ""


#: The package modules that compute a grid line or a plane's boundary (the cache key hashes
#: their source; modules outside, e.g. the claims ledger or the CLI, do not invalidate it).
CORE_MODULES = ("model.py", "parameters.py", "solver.py", "energy.py", "membrane.py",
                "foldcurve.py")


def core_files() -> list[Path]:
    """The source files of everything that computes a grid line: :data:`CORE_MODULES`, the
    continuation core, the figure helpers and this module."""
    root = Path(__file__).resolve().parents[1]
    return [*(root / m for m in CORE_MODULES), *sorted((root / "continuation").glob("*.py")),
            root / "figures" / "common.py", Path(__file__).resolve()]


def core_digest() -> str:
    """Hash of :func:`core_files`: cached lines are recomputed whenever that code changes."""
    h = hashlib.sha256()
    for f in core_files():
        h.update(f.read_bytes())
    return h.hexdigest()[:16]


def lines_of(plane: Plane, n: int, settings: SolverSettings,
             boundary: dict[str, Any] | None = None) -> list[Line]:
    """The ``n`` grid lines of ``plane`` (one per y value), with their folds from the plane's
    ``boundary`` record (:func:`plane_boundary`) when given."""
    xs = tuple(float(v) for v in plane.x_values(n))
    folds = boundary["lines"] if boundary else [[] for _ in range(n)]
    return [Line(plane.name, i, plane.base.with_(**{plane.y: float(y)}), plane.x, xs, settings,
                 tuple(tuple(f) for f in folds[i]))
            for i, y in enumerate(plane.y_values(n))]


def lines_with_folds(plane: Plane, n: int, settings: SolverSettings) -> list[Line]:
    """The grid lines of ``plane`` with their folds, the boundary computed here (uncached)."""
    ys = tuple(float(v) for v in plane.y_values(n))
    return lines_of(plane, n, settings, plane_boundary(plane, ys, settings))


def tasks_of(lines: list[Line]) -> list[Task]:
    digest = core_digest()
    return [Task(ln.name, (ln,), task_key(LINE_VERSION, digest, ln.describe())) for ln in lines]


def run_lines(lines: list[Line], cache_dir: Path, workers: int | None = None,
              dask_address: str | None = None, progress: bool = False,
              limit: int | None = None, dask_timeout: float = DASK_TIMEOUT) -> RunReport:
    """Compute, or load from ``cache_dir``, every grid line (see parallel.run_tasks); cached
    lines are checked against :func:`line_problem` and recomputed if they fail."""
    return run_tasks(compute_line, tasks_of(lines), cache_dir, workers=workers,
                     dask_address=dask_address, progress=progress, limit=limit,
                     label="grid lines",
                     validate=line_problem, dask_timeout=dask_timeout)


# ---------------------------------------------------------------- tables


def _branch(point: dict, folds: tuple[tuple[float, float, str], ...]) -> str:
    """The branch (:data:`replicate.figures.common.BRANCHES`) of a grid state: by its length
    against the line's folds; on a line without folds by its shape (as
    :func:`replicate.figures.common.branch_of`)."""
    length, radius = point["length_nm"], point["radius_nm"]
    if folds:
        segment = sum(length > h for _, h, _ in folds)
        return common.branch_label(segment, len(folds) + 1)
    return "tube" if radius is not None and length >= common.TUBE_ASPECT * radius else "dome"


def steepest_between_grid_points(ln: Line, points: list[dict]) -> dict[str, float] | None:
    """On a line without folds whose states go from dome to tube: the midpoint of the interval
    between neighbouring grid points where the tube length changes fastest (per unit x, or per
    unit log x on a log axis), with its length. Located to one grid step only."""
    ok = [p for p in points if p["converged"]]
    if ln.folds or len(ok) < 3:
        return None
    shapes = {_branch(p, ()) for p in ok}
    if shapes != {"dome", "tube"}:
        return None
    log = parameter(ln.param).log
    x = np.array([p["value"] for p in ok])
    u = np.log(x) if log else x
    ell = np.array([p["length_nm"] for p in ok])
    k = int(np.argmax(np.abs(np.diff(ell) / np.diff(u))))
    mid = 0.5 * (u[k] + u[k + 1])
    return {"value": float(np.exp(mid) if log else mid),
            "length_nm": float(0.5 * (ell[k] + ell[k + 1]))}


PARAM_COLUMNS = [parameter(k).column for k in NAMES]
POINT_COLUMNS = ["plane", "line", "point", "swept_param", "direction", *PARAM_COLUMNS,
                 "start", "branch", "length_nm", "radius_nm", "energy_pN_nm",
                 "energy_over_kappa", "n_nodes", "converged"]
FAILED_COLUMNS = ["plane", "line", "point", "stage", "swept_param", *PARAM_COLUMNS,
                  "converged", "reason"]
FOLD_COLUMNS = ["plane", "line", "swept_param", "kind", "transition", *PARAM_COLUMNS,
                "length_nm"]
CURVE_COLUMNS = ["plane", "fold", *PARAM_COLUMNS, "length_nm", "energy_pN_nm", "radius_nm",
                 "cusp"]


def tables(lines: list[Line], results: dict[str, dict], directions: dict[str, int]
           ) -> tuple[pd.DataFrame, pd.DataFrame, pd.DataFrame]:
    """(converged points, failed points, folds) as tidy tables (see the module docstring)."""
    ok, bad, folds = [], [], []
    for ln in lines:
        res = results[ln.name]
        head = {"plane": ln.plane, "line": ln.index}
        for k, pt in enumerate(res["points"]):
            params = ln.columns(pt["value"])
            if pt["converged"]:
                ok.append({**head, "point": k, "swept_param": ln.param,
                           "direction": directions[ln.plane], **params, "start": pt["start"],
                           "branch": _branch(pt, ln.folds),
                           **{c: pt[c] for c in ("length_nm", "radius_nm", "energy_pN_nm",
                                                 "energy_over_kappa", "n_nodes")},
                           "converged": True})
            else:
                bad.append({**head, "point": k, "stage": "sweep", "swept_param": ln.param,
                            **params, "converged": False, "reason": pt["reason"]})
        head_fold = {**head, "swept_param": ln.param}
        for j, (value, height, kind) in enumerate(ln.folds):
            # coming from the dome side, the sweep jumps at the first fold along the curve
            folds.append({**head_fold, "kind": f"fold_{kind}", "transition": j == 0,
                          **ln.columns(value), "length_nm": height})
        steep = steepest_between_grid_points(ln, res["points"])
        if steep is not None:
            folds.append({**head_fold, "kind": "steepest_grid", "transition": True,
                          **ln.columns(steep["value"]), "length_nm": steep["length_nm"]})
    return (pd.DataFrame(ok, columns=POINT_COLUMNS), pd.DataFrame(bad, columns=FAILED_COLUMNS),
            pd.DataFrame(folds, columns=FOLD_COLUMNS))


def curve_table(boundaries: dict[str, dict[str, Any]]) -> pd.DataFrame:
    """The continued fold curves of every plane (one row per point, see the module
    docstring)."""
    rows = [{"plane": name, **{c: r.get(c) for c in CURVE_COLUMNS[1:]}}
            for name, b in boundaries.items() for r in b["curve"]]
    return pd.DataFrame(rows, columns=CURVE_COLUMNS)


# ---------------------------------------------------------------- findings


def findings(plane: Plane, table: pd.DataFrame, failed: pd.DataFrame, folds: pd.DataFrame,
             boundary: dict[str, Any]) -> dict[str, Any]:
    """What a plane shows: where its lines fold, the bistable windows, the cusp, checks."""
    xc, yc = parameter(plane.x).column, parameter(plane.y).column
    pts = table[table.plane == plane.name]
    fl = folds[folds.plane == plane.name]
    windows = []
    for _, grp in fl[fl.kind.str.startswith("fold")].groupby("line"):
        if len(grp) >= 2:
            v = sorted(grp[xc].iloc[:2])
            windows.append({yc: float(grp[yc].iloc[0]), f"{xc}_low": v[0], f"{xc}_high": v[1],
                            "width": v[1] - v[0], "fold_lengths_nm": list(grp.length_nm)})
    steep = fl[fl.kind == "steepest_grid"]
    out: dict[str, Any] = {
        "swept": plane.sweep_text,
        "fixed": {k: getattr(plane.base, k) for k in NAMES if k not in (plane.x, plane.y)},
        "converged_points": int(len(pts)),
        "failed_points": int(((failed.plane == plane.name) & (failed.stage == "sweep")).sum()),
        "fold_curve": {"cusps": [{xc: c["x"], yc: c["y"], "length_nm": c["length_nm"]}
                                 for c in boundary["cusps"]],
                       "points": len(boundary["curve"]), "message": boundary["message"],
                       "solves": boundary["n_solves"], "seconds": boundary["seconds"]},
        "lines_with_bistable_window": len(windows),
        "bistable_windows": windows,
        "lines_with_steepest_change_between_grid_points": int(len(steep)),
        "steepest_change_between_grid_points": [
            {yc: float(r[yc]), xc: float(r[xc]), "length_nm": r.length_nm}
            for _, r in steep.iterrows()],
        # the protocol's state should never be on the unstable branch, nor a dome past the fold
        "points_on_unstable_branch": int((pts.branch == "unstable").sum()),
        "cold_restarts": int(((pts.start == "cold") & (pts.point > 0)).sum()),
        "starts": {str(k): int(v) for k, v in pts.start.value_counts().items()},
    }
    if plane.name == "lambda0_kappa":
        # the dimensionless problem depends on lambda0/kappa only: transitions at constant ratio
        ratio = (fl[parameter("lambda0").column] / fl[parameter("kappa").column]).to_numpy()
        if ratio.size:
            out["transition_lambda0_over_kappa_per_nm2"] = {
                "mean": float(ratio.mean()), "rel_spread": float(np.ptp(ratio) / ratio.mean())}
    return out


# ---------------------------------------------------------------- compute and plot


def _cache_dir(cfg: RunConfig) -> Path:
    """The line cache of this configuration: ``<--cache or OUT/data/fig8_lines>/n<N>_<model>_
    tol<tol>`` (lines of other resolutions, models or tolerances stay in their own folders)."""
    root = Path(cfg.options["cache"]) if cfg.options.get("cache") else \
        Path(cfg.out) / "data" / "fig8_lines"
    return root / f"n{resolution(cfg)}_{cfg.model}_tol{cfg.settings.tol:g}"


def selected_planes(cfg: RunConfig) -> tuple[Plane, ...]:
    """The planes named by ``--planes`` (comma-separated; default all three)."""
    every = planes(cfg.model)
    spec = cfg.options.get("planes") or "all"
    if spec == "all":
        return every
    names = [s.strip() for s in spec.split(",") if s.strip()]
    known = {p.name: p for p in every}
    unknown = [n for n in names if n not in known]
    if unknown or not names:
        raise ParameterError(f"planes = {spec!r} is unknown; allowed: all or a comma-separated "
                             f"list of {', '.join(known)}")
    return tuple(known[n] for n in known if n in names)


def cached_other_planes(cfg: RunConfig, selected: tuple[Plane, ...], n: int
                        ) -> tuple[list[Line], dict[str, dict[str, Any]], dict[str, dict]]:
    """The cached (and valid) lines and boundaries of the planes not selected by ``--planes``,
    computing nothing: a run over some planes keeps the rows and panels of the others."""
    others = tuple(p for p in planes(cfg.model) if p not in selected)
    bounds = run_boundaries(others, n, cfg.settings, _cache_dir(cfg), limit=0).results
    lines = [ln for p in others if f"{p.name}_boundary" in bounds
             for ln in lines_of(p, n, cfg.settings, bounds[f"{p.name}_boundary"])]
    results = run_lines(lines, _cache_dir(cfg), limit=0).results
    kept = [ln for ln in lines if ln.name in results]
    planes_kept = {ln.plane for ln in kept}
    return kept, results, {k: v for k, v in bounds.items() if k[:-len("_boundary")] in
                           planes_kept}


def resolution(cfg: RunConfig) -> int:
    n = cfg.options.get("resolution")
    return int(n) if n else (QUICK_RESOLUTION if cfg.quick else DEFAULT_RESOLUTION)


def compute(cfg: RunConfig) -> FigureData:
    n = resolution(cfg)
    cache = _cache_dir(cfg)
    ps = selected_planes(cfg)
    dask_address = cfg.options.get("dask_address")
    if dask_address is not None:  # "" too: an empty address is a mistake, not "no dask"
        try:
            dask_address = check_dask_address(dask_address)
        except ValueError as exc:
            raise ParameterError(str(exc)) from None
    workers = cfg.options.get("workers") or default_workers()
    dask_timeout = cfg.options.get("dask_timeout") or DASK_TIMEOUT
    try:
        bounds = run_boundaries(ps, n, cfg.settings, cache, workers, dask_address=dask_address,
                                dask_timeout=dask_timeout)
        lines = [ln for p in ps
                 for ln in lines_of(p, n, cfg.settings, bounds.results[f"{p.name}_boundary"])]
        report = run_lines(lines, cache, workers=workers, dask_address=dask_address,
                           progress=cfg.progress, limit=cfg.options.get("limit"),
                           dask_timeout=dask_timeout)
    except ParallelError as exc:
        raise FigureError(str(exc)) from None
    if not report.complete:
        raise FigureError(f"{len(report.missing)} grid lines not computed (limit); "
                          "rerun to finish")
    kept, kept_results, kept_bounds = cached_other_planes(cfg, ps, n)
    boundaries = {name[:-len("_boundary")]: b for name, b in
                  {**bounds.results, **kept_bounds}.items()}
    ps = tuple(p for p in planes(cfg.model) if p.name in boundaries)
    lines += kept
    report.results.update(kept_results)
    table, failed, folds = tables(lines, report.results, {p.name: p.direction for p in ps})
    line_seconds = [r["sweep_seconds"] for r in report.results.values()]
    meta = {
        "resolution": n,
        "planes": {p.name: findings(p, table, failed, folds, boundaries[p.name]) for p in ps},
        "protocol": ("each grid line is a warm-started natural sweep (continuation.sweep) in the "
                     "paper's direction: lambda0 decreasing (a-c, g-i), coat area increasing "
                     "(d-f); a point's state is the one that protocol reaches (the dome inside "
                     "a bistable window). The folds of every line come from two-parameter fold "
                     "continuation (foldcurve.fold_curve over the plane, solved exactly at the "
                     "line's y); no line is traced."),
        "failed_points_policy": ("data/fig8.csv holds converged points only; failed points are "
                                 "in data/fig8_failed.csv with converged=False and the reason "
                                 "(never dropped, never filled)"),
        "parallel": {"workers": 0 if dask_address else workers, "dask": dask_address or "",
                     "cache_dir": cache, "lines_computed": len(report.computed),
                     "lines_from_cache": len(report.reused),
                     "lines_recomputed_failing_their_checks": report.invalid,
                     "lines_kept_from_other_planes": len(kept_results),
                     "boundaries_computed": bounds.computed,
                     "line_seconds_mean": float(np.mean(line_seconds)),
                     "line_seconds_max": float(np.max(line_seconds))},
    }
    return FigureData(table, meta, {"folds": folds, "failed": failed,
                                    "foldcurves": curve_table(boundaries)})


QUANTITIES = (("energy_over_kappa", r"$E/\kappa$"), ("length_nm", "tube length (nm)"),
              ("radius_nm", "tube radius (nm)"))


def _edges(values: np.ndarray, log: bool) -> np.ndarray:
    """Cell edges around sorted grid values (geometric midpoints on log axes)."""
    v = np.log10(values) if log else np.asarray(values, float)
    if v.size == 1:
        e = np.array([v[0] - 0.5, v[0] + 0.5])
    else:
        mid = 0.5 * (v[1:] + v[:-1])
        e = np.concatenate([[2 * v[0] - mid[0]], mid, [2 * v[-1] - mid[-1]]])
    return 10**e if log else e


def _grid(plane_rows: pd.DataFrame, all_rows: pd.DataFrame, xc: str, yc: str,
          quantity: str) -> tuple[np.ndarray, np.ndarray, np.ma.MaskedArray]:
    xs = np.sort(all_rows[xc].unique().astype(float))
    ys = np.sort(all_rows[yc].unique().astype(float))
    z = np.full((ys.size, xs.size), np.nan)
    ix = {v: i for i, v in enumerate(xs)}
    iy = {v: i for i, v in enumerate(ys)}
    for xv, yv, q in zip(plane_rows[xc], plane_rows[yc], plane_rows[quantity], strict=True):
        z[iy[yv], ix[xv]] = q
    return xs, ys, np.ma.masked_invalid(z)


def _band(curves: pd.DataFrame, xc: str, yc: str, log_y: bool
          ) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """The bistable region between the lower and the upper fold curve: (y, x_low, x_high) on
    a fine y grid over the y range both folds cover."""
    sides = [curves[curves["fold"] == name].sort_values(yc) for name in ("lower", "upper")]
    if any(len(g) < 2 for g in sides):
        return None
    lo = max(g[yc].min() for g in sides)
    hi = min(g[yc].max() for g in sides)
    if not lo < hi:
        return None
    y = np.geomspace(lo, hi, 400) if log_y else np.linspace(lo, hi, 400)
    x1, x2 = (np.interp(y, g[yc].to_numpy(float), g[xc].to_numpy(float)) for g in sides)
    return y, np.minimum(x1, x2), np.maximum(x1, x2)


def _overlay(ax, curves: pd.DataFrame, fl: pd.DataFrame, xc: str, yc: str, log_y: bool,
             legend: bool) -> None:
    """The continued fold curves (white, outlined), the bistable region between them (red),
    the cusp (star) and, on lines without a fold, the steepest change between grid points
    (dotted)."""
    from matplotlib import patheffects

    outline = [patheffects.withStroke(linewidth=2.4, foreground="k")]
    band = _band(curves, xc, yc, log_y)
    if band is not None:
        y, x1, x2 = band
        ax.fill_betweenx(y, x1, x2, facecolor="tab:red", alpha=0.8, edgecolor="tab:red",
                         linewidth=0.8, label="bistable" if legend else None, zorder=3)
    labelled = False
    for _, g in curves.groupby("fold", sort=False):
        ax.plot(g[xc].to_numpy(float), g[yc].to_numpy(float), "w-", lw=1.0,
                path_effects=outline, zorder=4,
                label="fold (continued)" if legend and not labelled else None)
        labelled = True
    cusp = curves[curves["cusp"].astype(bool)]
    if not cusp.empty:
        ax.plot(cusp[xc].to_numpy(float)[:1], cusp[yc].to_numpy(float)[:1], "*", color="w",
                mec="k", ms=9, zorder=5, label="cusp" if legend else None)
    steep = fl[fl.kind == "steepest_grid"].sort_values(yc)
    if not steep.empty:
        ax.plot(steep[xc], steep[yc], color="w", ls=":", lw=1.5, path_effects=outline,
                zorder=4, label="steepest change between grid points (no fold)"
                if legend else None)


def plot(data: FigureData):
    from matplotlib.ticker import FuncFormatter, MaxNLocator

    table, folds, failed = data.table, data.extra["folds"], data.extra["failed"]
    curves = data.extra["foldcurves"]
    fig, axes = drawing.figure(3, 3, (10.8, 9.4))
    ps = planes()
    for row, plane in enumerate(ps):
        xc, yc = parameter(plane.x).column, parameter(plane.y).column
        rows = table[table.plane == plane.name]
        lost = failed[(failed.plane == plane.name) & (failed.point >= 0)]
        everything = pd.concat([rows[[xc, yc]], lost[[xc, yc]]]).astype(float)
        fl = folds[folds.plane == plane.name]
        cv = curves[curves.plane == plane.name]
        for col, (quantity, label) in enumerate(QUANTITIES):
            ax = axes[row, col]
            if everything.empty:
                ax.set_axis_off()
                continue
            xs, ys, z = _grid(rows, everything, xc, yc, quantity)
            xlog, ylog = parameter(plane.x).log, parameter(plane.y).log
            ax.set_facecolor("0.8")  # failed points show as grey cells
            mesh = ax.pcolormesh(_edges(xs, xlog), _edges(ys, ylog), z, cmap="viridis",
                                 shading="flat")
            fig.colorbar(mesh, ax=ax, label=label, shrink=0.9)
            _overlay(ax, cv, fl, xc, yc, parameter(plane.y).log, legend=True)
            if xlog:
                ax.set_xscale("log")
            if ylog:
                ax.set_yscale("log")
            ax.set_xlim(_edges(xs, xlog)[[0, -1]])
            ax.set_ylim(_edges(ys, ylog)[[0, -1]])
            ax.set_xlabel(parameter(plane.x).label + (" (sweep ←)" if plane.direction < 0 else
                                                      " (sweep →)"))
            ax.set_ylabel(parameter(plane.y).label)
            if plane.x == "coat_area":
                ax.xaxis.set_major_locator(MaxNLocator(4))
                ax.xaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:,.0f}"))
    # one legend for the figure, below the panels (every panel is covered by its colour map)
    seen: dict[str, object] = {}
    for ax in axes.flat:
        for handle, text in zip(*ax.get_legend_handles_labels(), strict=True):
            seen.setdefault(text, handle)
    if seen:
        fig.legend(list(seen.values()), list(seen), loc="outside lower center",
                   ncol=len(seen), fontsize=7, facecolor="0.6", framealpha=0.7, frameon=True)
    fig.suptitle("Each grid row is one warm-started sweep in the paper's direction "
                 r"($\lambda_0$ decreasing; coat area increasing)." "\nWhite lines: the two "
                 "folds by two-parameter continuation (red: bistable between them; star: the "
                 "cusp); dotted: steepest change between grid points where the curves do not "
                 "fold; grey: failed points.", fontsize=7)
    return fig


OPTIONS = (
    Option("resolution", "int", None, f"Grid N x N per plane [default: {DEFAULT_RESOLUTION}, "
           f"{QUICK_RESOLUTION} with --quick].", bounds=(2, 400)),
    Option("workers", "int", None, "Local worker processes, one grid line each "
           "[default: CPU count].", bounds=(1, 1024)),
    Option("dask_address", "str", None, "Run the grid lines on this dask.distributed scheduler "
           "([tcp://]HOST:PORT) instead of local processes.", cli_name="--dask"),
    Option("dask_timeout", "float", DASK_TIMEOUT, "Seconds to wait for the --dask scheduler "
           "to answer, and for a cluster left without workers to get one back.",
           bounds=(0.1, 3600.0)),
    Option("planes", "str", "all", "Planes to compute (comma-separated): lambda0_kappa (a-c), "
           "coat_area_d0 (d-f), lambda0_d0 (g-i); the others keep their cached lines (their "
           "panels stay empty if there are none)."),
    Option("cache", "path", None, "Folder of finished grid lines [default: "
           "OUT/data/fig8_lines], one subfolder per resolution, model and tolerance; a rerun "
           "computes only the lines missing there."),
)

SPEC = FigureSpec(
    name="fig8",
    alias="phase",
    summary="Phase diagrams: E/kappa, tube length and radius over the lambda0-kappa, "
            "coat area-D0 and lambda0-D0 planes, with the fold curves and bistable regions.",
    compute=compute,
    plot=plot,
    accuracy="every grid point is a checked solve_bvp solution at --tol (1e-4; 1e-3 with "
             "--quick: lengths within ~1e-4 relative); folds are solutions of the extended "
             "(fold) BVP, good to ~2e-6 relative at tol 1e-4 (AUTO-07p agrees to 1.2e-6); "
             "steepest changes of lines without folds only to one grid step.",
    options=OPTIONS,
)

__all__ = ["SPEC", "Plane", "Line", "planes", "lines_of", "lines_with_folds", "compute_line",
           "run_lines", "run_boundaries", "plane_boundary", "tables", "compute", "plot"]
