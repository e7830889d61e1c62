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

Every row of the grid (fixed y parameter) is one *grid line* (:mod:`replicate.phase_grid`): a
warm-started natural sweep along x in the paper's direction, lambda0 decreasing (coming from
the dome at high tension), coat area increasing (coming from the dome at small coats), that
knows the line's folds and jumps past them. A grid point's state is therefore the one the
paper's protocol reaches; inside a bistable window that is the dome. A point that cannot be
solved is recorded as failed and the sweep goes on cold from the next one. No grid line is
traced.

Outputs (tables written by :func:`replicate.pipeline.run_figure`):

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
of its parameters and folds, the solver settings, the model and the source of the modules that
compute a line (:func:`replicate.phase_grid.core_files`), with the digest of its content; a
rerun computes only what is missing or fails its checks
(:func:`replicate.phase_grid.line_problem`). The planes' fold curves are cached the same way
(``<plane>_boundary``). ``--planes`` computes the planes named and keeps the cached lines of
the others (their rows and panels stay).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from .. import drawing
from ..branches import branch
from ..model import ParameterError
from ..parallel import (
    DASK_TIMEOUT,
    ParallelError,
    check_cache,
    check_dask_address,
    default_workers,
)
from ..parameters import NAMES, parameter
from ..phase_grid import Line, Plane, lines_of, planes, run_boundaries, run_lines
from ..pipeline import FigureData, FigureError, FigureSpec, Option, RunConfig

DEFAULT_RESOLUTION = 24
QUICK_RESOLUTION = 5


#: The steepest change of a line without folds counts as its dome-to-tube transition only where
#: it is pronounced: a slope of l at least this many times the line's median slope. At the
#: default resolution the crossovers next to a cusp are 2.8-14 times their line's median, the
#: gentle rise of a dome whose tip passes the tube criterion (l >= 4 R) 1.07-1.42 times: such a
#: line has no transition in range (its steepest slope is anywhere along it, and a path through
#: such points bent back into the plane).
STEEP_FACTOR = 2.0


def steepest_between_grid_points(ln: Line, points: list[dict]) -> dict[str, float] | None:
    """On a line without folds whose states go from dome to tube: the midpoint of the interval
    between neighbouring grid points where the tube length changes fastest (per unit x, or per
    unit log x on a log axis), with its length, if that change is pronounced
    (:data:`STEEP_FACTOR`; at least four converged points). Located to one grid step only."""
    ok = [p for p in points if p["converged"]]
    if ln.folds or len(ok) < 4:
        return None
    shapes = {branch(p["length_nm"], p["radius_nm"]) for p in ok}
    if shapes != {"dome", "tube"}:
        return None
    log = parameter(ln.param).log
    x = np.array([p["value"] for p in ok])
    u = np.log(x) if log else x
    ell = np.array([p["length_nm"] for p in ok])
    slope = np.abs(np.diff(ell) / np.diff(u))
    k = int(np.argmax(slope))
    if slope[k] < STEEP_FACTOR * np.median(slope):
        return None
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
                           "branch": branch(pt["length_nm"], pt["radius_nm"],
                                            ln.known_folds),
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


def check(cfg: RunConfig) -> None:
    """The options as a whole, before any work: the planes named, the --dask address, a given
    --cache folder usable and holding nothing but cache files (ParameterError, OutputError)."""
    selected_planes(cfg)
    if cfg.options.get("dask_address") is not None:
        try:
            check_dask_address(cfg.options["dask_address"])
        except ValueError as exc:
            raise ParameterError(str(exc)) from None
    if cfg.options.get("cache"):
        check_cache(_cache_dir(cfg))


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
    found = {name[:-len("_boundary")]: b for name, b in
             {**bounds.results, **kept_bounds}.items()}
    ps = tuple(p for p in planes(cfg.model) if p.name in found)
    # in the planes' order, not the order their workers finished in
    boundaries = {p.name: found[p.name] for p in ps}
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
                     "line_seconds_max": float(np.max(line_seconds)),
                     "solves": _solves([report.results[n] for n in report.computed]
                                       + [bounds.results[n] for n in bounds.computed])},
    }
    return FigureData(table, meta, {"folds": folds, "failed": failed,
                                    "foldcurves": curve_table(boundaries)})


def _solves(records: list[dict[str, Any]]) -> dict[str, dict[str, float]]:
    """The solves of the lines and boundaries computed in this run, by kind, added up (their
    records' ``solves``: a run fact, for benchmarks)."""
    total: dict[str, dict[str, float]] = {"calls": {}, "failed": {}, "solve_cpu": {}}
    for rec in records:
        for part, by_kind in (rec.get("solves") or {}).items():
            for kind, v in by_kind.items():
                total[part][kind] = total[part].get(kind, 0) + v
    return total


#: The colour-mapped quantity of each column of panels.
QUANTITIES = ("energy_over_kappa", "length_nm", "radius_nm")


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


def _steepest_path(ax, fl: pd.DataFrame, xc: str, yc: str) -> None:
    """On lines without folds, the steepest change between grid points (dotted, white with a
    black outline so that it shows on every colour)."""
    from matplotlib import patheffects

    steep = fl[fl.kind == "steepest_grid"].sort_values(yc)
    if not steep.empty:
        ax.plot(steep[xc], steep[yc], color="w", ls=":", lw=1.5, zorder=4,
                path_effects=[patheffects.withStroke(linewidth=2.6, foreground="k")],
                label="steepest change between grid points (no fold)")


def _axes(ax, plane: Plane, xs: np.ndarray, ys: np.ndarray) -> None:
    """Limits at the grid's cell edges, log axes where the registry says, the paper's kappa
    ticks (21, 42, 84, 168, 336), coat areas with thousands separators."""
    from matplotlib.ticker import FuncFormatter, MaxNLocator

    qx, qy = parameter(plane.x), parameter(plane.y)
    if qx.log:
        ax.set_xscale("log")
    if qy.log:
        ax.set_yscale("log")
    ax.set_xlim(_edges(xs, qx.log)[[0, -1]])
    ax.set_ylim(_edges(ys, qy.log)[[0, -1]])
    if plane.y == "kappa":
        drawing.paper_ticks(ax, "y", drawing.ticks(*qy.paper_range))
    ax.set_xlabel(qx.label + (" (sweep ←)" if plane.direction < 0 else " (sweep →)"))
    ax.set_ylabel(qy.label)
    if plane.x == "coat_area":
        ax.xaxis.set_major_locator(MaxNLocator(4))
        ax.xaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:,.0f}"))


def plot(data: FigureData):
    table, folds, failed = data.table, data.extra["folds"], data.extra["failed"]
    curves = data.extra["foldcurves"]
    model = data.meta.get("config", {}).get("model", "published")
    fig, axes = drawing.figure(3, 3, (10.8, 9.8))
    for row, plane in enumerate(planes(model)):
        xc, yc = parameter(plane.x).column, parameter(plane.y).column
        rows = table[table.plane == plane.name]
        lost = failed[(failed.plane == plane.name) & (failed.point >= 0)]
        everything = pd.concat([rows[[xc, yc]], lost[[xc, yc]]]).astype(float)
        fl = folds[folds.plane == plane.name]
        cv = curves[curves.plane == plane.name]
        held = {k: getattr(plane.base, k) for k in NAMES if k not in (plane.x, plane.y)}
        drawing.panel_title(axes[row, 0], drawing.fixed(held))
        for col, quantity in enumerate(QUANTITIES):
            ax = axes[row, col]
            if everything.empty:
                ax.set_axis_off()
                continue
            xs, ys, z = _grid(rows, everything, xc, yc, quantity)
            xlog, ylog = parameter(plane.x).log, parameter(plane.y).log
            ax.set_facecolor("0.8")  # failed points show as grey cells
            mesh = ax.pcolormesh(_edges(xs, xlog), _edges(ys, ylog), z, cmap="viridis",
                                 shading="flat")
            fig.colorbar(mesh, ax=ax, label=drawing.label(quantity), shrink=0.9)
            drawing.draw_folds(ax, cv, xc, yc, ylog)
            _steepest_path(ax, fl, xc, yc)
            _axes(ax, plane, xs, ys)
    # one legend for the figure, below the panels (every panel is covered by its colour map)
    seen: dict[str, object] = {}
    for ax in axes.flat:
        for handle, text in zip(*ax.get_legend_handles_labels(), strict=True):
            seen.setdefault(text, handle)
    if seen:
        fig.legend(list(seen.values()), list(seen), loc="outside lower center",
                   ncol=len(seen), facecolor="0.75", framealpha=1.0, frameon=True)
    fig.suptitle(f"Fig 8 ({model} model): each grid row is one warm-started sweep in the "
                 r"paper's direction ($\lambda_0$ decreasing, $a_\mathrm{coat}$ increasing)"
                 "\nRed: bistable, between the two folds continued in two parameters (black "
                 "lines; star: the cusp); dotted: steepest change where the lines do not "
                 "fold; grey cells: failed points", fontsize=8)
    drawing.place_legends(fig)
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
    title="Fig 8: phase diagrams in three planes",
    summary="Phase diagrams: E/kappa, tube length and radius over the lambda0-kappa, "
            "coat area-D0 and lambda0-D0 planes, with the fold curves and bistable regions.",
    compute=compute,
    plot=plot,
    accuracy="every grid point is a checked solve_bvp solution at --tol (1e-4; 1e-3 with "
             "--quick: lengths within ~1e-4 relative); folds are solutions of the extended "
             "(fold) BVP and solved again at their tip height at tol 1e-6: within 1e-8 "
             "relative (the drawn fold curves between them to ~1e-6); "
             "steepest changes of lines without folds only to one grid step.",
    options=OPTIONS,
    check=check,
)

__all__ = ["SPEC", "tables", "compute", "plot"]
