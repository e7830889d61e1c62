"""The grid lines and phase boundaries of the phase diagrams (Fig 8): what each one computes,
the checks of a cached record and the cache key.

Every row of a plane's grid (fixed y parameter) is one *grid line* (:class:`Line`): a natural
sweep (:func:`replicate.membrane.natural_sweep`) along x in the paper's direction, knowing the
line's folds (values, tip heights and the fold states, kept thinned in the boundary record)
and nothing else: past a fold the sweep jumps at once, landing on the branch beyond from the
state beside the fold that ends it (:func:`replicate.continuation.sweep.nearest_on`; by
marching in tip height across the fold, :func:`replicate.continuation.sweep.land_across`,
only if that fails), and a warm step that converged onto the unstable branch is re-solved on
the stable one. A point that cannot be solved is recorded as failed and the sweep goes on cold
from the next one. The folds come from the plane's phase boundary (:func:`plane_boundary`):
two-parameter fold continuation (:func:`replicate.foldcurve.fold_curve`) with the folds solved
exactly at each line's y (:func:`replicate.foldcurve.folds_on`, to 1e-8).

Lines and boundaries are independent tasks for :func:`replicate.parallel.run_tasks`; each
record is cached under a key that hashes the task's parameters, the solver settings, the model
and the source of every module that computes a line (:func:`core_files`: not the drawing, the
tables or the CLI, whose edits leave the cache valid), and is checked when read back
(:func:`line_problem`, :func:`boundary_problem`).
"""

from __future__ import annotations

import hashlib
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from . import membrane, output
from .continuation import Fold, known_folds
from .foldcurve import fold_curve, folds_on
from .membrane import natural_sweep
from .model import Params
from .parallel import DASK_TIMEOUT, RunReport, Task, run_tasks, task_key
from .parameters import columns, parameter
from .solver import COUNTS, Guess, Solution, SolveError, SolverSettings

#: Bump when the line computation or its record changes in a way the core-source digest does
#: not see (6: folds from fold continuation, no traces; 7: the folds' states).
LINE_VERSION = 7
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
    #: per fold, its state from the fold curve as (area mesh, state) on a thinned mesh, or
    #: None (:func:`fold_state_record`): the sweep lands beyond a fold from beside it instead
    #: of marching across it (not in :meth:`describe`; its digest is in the task key)
    fold_states: tuple[tuple[np.ndarray, np.ndarray] | None, ...] = ()

    @property
    def name(self) -> str:
        return f"{self.plane}_{self.index:02d}"

    def columns(self, value: float) -> dict[str, float]:
        """CSV parameter columns (with units) of the line's state at ``value``."""
        return columns(self.base.with_(**{self.param: value}))

    @property
    def known_folds(self) -> tuple[Fold, ...]:
        """The line's folds as :class:`replicate.continuation.Fold`, each with its state (a
        warm start, :class:`~replicate.solver.Guess`) where the fold curve gave one."""
        states = self.fold_states or (None,) * len(self.folds)
        return tuple(Fold(v, h, k, None if st is None else
                          Guess(self.base.with_(**{self.param: v}), st[0], st[1]))
                     for (v, h, k), st in zip(self.folds, states, strict=True))

    def states_digest(self) -> str:
        """Hash of :attr:`fold_states` (part of the line's cache key)."""
        h = hashlib.sha256()
        for st in self.fold_states:
            for arr in st or ():
                h.update(np.ascontiguousarray(arr, float).tobytes())
        return h.hexdigest()[:16]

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
    t0, counted = time.perf_counter(), _Counted()
    curve = None
    if line.folds:
        family = membrane.Family(line.base, line.param, line.settings)
        curve = known_folds(family, line.known_folds, min(line.values), max(line.values))
    swept = natural_sweep(line.base, line.param, line.values, line.settings, curve=curve,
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
    return {"points": points, "sweep_seconds": time.perf_counter() - t0,
            "solves": counted.since()}


class _Counted:
    """The solves of this process (:data:`replicate.solver.COUNTS`) from its creation on, as a
    JSON record (a task's cost: benchmarks add them up, ``bench/figures.py``)."""

    def __init__(self) -> None:
        self.calls, self.failed = dict(COUNTS.calls), dict(COUNTS.failed)
        self.cpu = dict(COUNTS.cpu_seconds)

    def since(self) -> dict[str, dict[str, float]]:
        def minus(now: dict, before: dict) -> dict:
            return {k: v - before.get(k, 0) for k, v in now.items() if v != before.get(k, 0)}

        return {"calls": minus(COUNTS.calls, self.calls),
                "failed": minus(COUNTS.failed, self.failed),
                "solve_cpu": minus(COUNTS.cpu_seconds, self.cpu)}


# ---------------------------------------------------------------- phase boundaries


def plane_boundary(plane: Plane, ys: tuple[float, ...], settings: SolverSettings
                   ) -> dict[str, Any]:
    """The phase boundary of ``plane`` (a JSON record): the fold curve of x as y varies over
    [min, max] of the grid's ``ys``, x within its paper range
    (:func:`replicate.foldcurve.fold_curve`), and at each y the folds solved exactly."""
    t0, counted = time.perf_counter(), _Counted()
    try:
        curve = fold_curve(plane.base, plane.x, plane.y, (min(ys), max(ys)), settings,
                           parameter(plane.x).paper_range, tight=False)  # drawn only
        at = folds_on(curve, ys)
    except SolveError as exc:  # the lines then sweep without knowing their folds
        return {"curve": [], "lines": [[] for _ in ys], "states": [[] for _ in ys],
                "cusps": [], "n_solves": 0,
                "message": f"fold continuation failed: {exc.reason}",
                "seconds": time.perf_counter() - t0}
    return {"curve": output._jsonable(curve.table.to_dict("records")),
            "lines": [[[f.value, f.height, f.kind] for f in at[float(y)]] for y in ys],
            "states": [[fold_state_record(f.state) for f in at[float(y)]] for y in ys],
            "cusps": [{"x": c.value1, "y": c.value2, "length_nm": c.length_nm}
                      for c in curve.cusps],
            "message": curve.message, "n_solves": int(curve.n_solves),
            "seconds": time.perf_counter() - t0, "solves": counted.since()}


#: A fold state kept in a boundary record has at most this many nodes (a warm start only).
STATE_NODES = 800


def fold_state_record(sol: Solution) -> dict[str, list]:
    """A fold's state as JSON: mesh ``a`` and state ``y`` (6 rows) on every k-th node (the
    last kept) so that at most :data:`STATE_NODES` remain, to 10 significant digits."""
    k = max(1, -(-sol.n_nodes // STATE_NODES))
    idx = np.unique(np.append(np.arange(0, sol.n_nodes, k), sol.n_nodes - 1))

    def short(v: np.ndarray) -> list[float]:
        return [float(f"{x:.10g}") for x in v]

    return {"a": short(sol.a[idx]), "y": [short(row) for row in sol.y[:, idx]]}


def _state_problem(st: Any) -> str:
    """What is wrong with a fold state record ("" if nothing)."""
    if not isinstance(st, dict):
        return "not a record"
    a, y = st.get("a"), st.get("y")
    if not (isinstance(a, list) and len(a) >= 10 and isinstance(y, list) and len(y) == 6
            and all(isinstance(row, list) and len(row) == len(a) for row in y)):
        return "malformed"
    if not all(_number(x) for x in a) or not all(_number(x) for row in y for x in row):
        return "not finite"
    if any(b <= c for b, c in zip(a[1:], a[:-1], strict=True)) or min(y[0]) <= 0:
        return "not a mesh and a state"
    return ""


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
    states = result.get("states")
    if not (isinstance(states, list) and len(states) == len(ys)
            and all(isinstance(st, list) and len(st) == len(f)
                    for st, f in zip(states, lines, strict=True))):
        return "fold states missing"
    why = next((w for st in states for w in map(_state_problem, st) if w), "")
    if why:
        return f"fold state {why}"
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


#: The package modules and packages that compute a grid line or a plane's boundary, besides
#: this one: the cache key hashes their source (the tables, the figure, the drawing, the claims
#: ledger and the CLI do not compute a line: editing them leaves the cached lines valid).
CORE_MODULES = ("model", "parameters", "bvp", "solver", "energy", "membrane", "continuation",
                "foldsystem", "foldcurve")


def core_files() -> list[Path]:
    """The source files of everything that computes a grid line: :data:`CORE_MODULES` (every
    ``.py`` of a package) and this module."""
    root = Path(__file__).resolve().parent
    files = []
    for name in CORE_MODULES:
        package = root / name
        files += sorted(package.glob("*.py")) if package.is_dir() else [root / f"{name}.py"]
    return [*files, Path(__file__).resolve()]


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
    states = boundary["states"] if boundary else [[None] * len(f) for f in folds]
    return [Line(plane.name, i, plane.base.with_(**{plane.y: float(y)}), plane.x, xs, settings,
                 tuple(tuple(f) for f in folds[i]),
                 tuple(None if st is None else (np.array(st["a"]), np.array(st["y"]))
                       for st in states[i]))
            for i, y in enumerate(plane.y_values(n))]


def lines_with_folds(plane: Plane, n: int, settings: SolverSettings) -> list[Line]:
    """The grid lines of ``plane`` with their folds, the boundary computed here (uncached)."""
    ys = tuple(float(v) for v in plane.y_values(n))
    return lines_of(plane, n, settings, plane_boundary(plane, ys, settings))


def tasks_of(lines: list[Line]) -> list[Task]:
    digest = core_digest()
    return [Task(ln.name, (ln,), task_key(LINE_VERSION, digest, ln.describe(),
                                          ln.states_digest())) for ln in lines]


def run_lines(lines: list[Line], cache_dir: Path, workers: int | None = None,
              dask_address: str | None = None, progress: bool = False,
              limit: int | None = None, dask_timeout: float = DASK_TIMEOUT) -> RunReport:
    """Compute, or load from ``cache_dir``, every grid line (see parallel.run_tasks); cached
    lines are checked against :func:`line_problem` and recomputed if they fail."""
    return run_tasks(compute_line, tasks_of(lines), cache_dir, workers=workers,
                     dask_address=dask_address, progress=progress, limit=limit,
                     label="grid lines",
                     validate=line_problem, dask_timeout=dask_timeout)


__all__ = ["Line", "Plane", "compute_line", "core_files", "line_problem", "lines_of",
           "lines_with_folds", "plane_boundary", "planes", "run_boundaries", "run_lines",
           "tasks_of"]
