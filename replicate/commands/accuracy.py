"""Accuracy study (issue 6): errors of length, radius and energy against tolerance and mesh.

For three reference states (a dome, a state next to a fold, a long tube) every combination of
solve_bvp tolerance and initial-mesh size is solved cold, as a figure command would, and the
derived quantities are compared with a reference solved at tol 1e-8 on two different initial
meshes (their difference is the reference's own uncertainty, reported as ``ref_spread``).

A second study counts spurious solutions: a natural sweep of decreasing lambda0 past a fold,
each accepted point checked by :func:`replicate.solver.verify`.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace

import numpy as np
import pandas as pd

from .. import progress
from ..membrane import equilibrium, natural_sweep
from ..model import Params
from ..pipeline import FigureData, FigureSpec, RunConfig
from ..solver import Solution, SolveError, SolverSettings, solve, verify

#: Reference states. "fold": kappa 168, D0 0.017 has a fold pair at lambda0 ~ 0.04344 and
#: ~ 0.04425 pN/nm (tip-height trace at tol 1e-4); 0.0445 is just above both, on the only branch.
STATES: dict[str, Params] = {
    "dome": Params(kappa=42.0, lambda0=0.05),
    "fold": Params(kappa=168.0, lambda0=0.0445, d0=0.017),
    "tube": Params(kappa=42.0, lambda0=0.002),
}
QUANTITIES = ("length_nm", "radius_nm", "energy_pN_nm")
TOLS = (1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7)
MESHES = (250, 400, 1000, 4000, 10000)  # 400: the default n_initial
QUICK_TOLS = (1e-2, 1e-3, 1e-4)
QUICK_MESHES = (400, 1000)
REF_TOL = 1e-8
REF_MESHES = (250, 4000)
#: caps of one grid solve (pathological combinations fail quickly instead of hanging)
MAX_NODES = 50000
MAX_SECONDS = 20.0


def _quantities(sol: Solution) -> dict[str, float]:
    return {q: float(getattr(sol, q)) for q in QUANTITIES}


@dataclass(frozen=True)
class Reference:
    """Reference values of one state and their uncertainty (relative spread of two meshes)."""

    values: dict[str, float]
    spread: dict[str, float]
    seconds: float


def reference(params: Params) -> Reference:
    """Solve at REF_TOL on the REF_MESHES initial meshes; values from the first."""
    t0 = time.perf_counter()
    sols = [equilibrium(params, settings=SolverSettings(tol=REF_TOL, n_initial=n,
                                                        max_nodes=MAX_NODES))
            for n in REF_MESHES]
    vals = [_quantities(s) for s in sols]
    spread = {q: abs(vals[1][q] / vals[0][q] - 1) for q in QUANTITIES}
    return Reference(vals[0], spread, time.perf_counter() - t0)


def grid(params: Params, ref: Reference, tols=TOLS, meshes=MESHES) -> list[dict[str, object]]:
    """One row per (tol, n_initial): time, nodes and the relative error of each quantity."""
    rows = []
    with progress.stage("tolerance x mesh grid", total=len(meshes) * len(tols)) as line:
        for n in meshes:
            for tol in tols:
                line.show(f"tol {tol:g}, {n} nodes")
                rows.append(_grid_point(params, ref, tol, n))
                line.advance()
    return rows


def _grid_point(params: Params, ref: Reference, tol: float, n: int) -> dict[str, object]:
    """One cold solve of the accuracy grid: time, nodes and the relative errors."""
    s = SolverSettings(tol=tol, n_initial=n, max_nodes=max(MAX_NODES, n), max_seconds=MAX_SECONDS)
    row: dict[str, object] = {"tol": tol, "n_initial": n}
    t0 = time.perf_counter()
    try:
        sol = equilibrium(params, settings=s)
    except SolveError as exc:
        return {**row, "converged": False, "reason": exc.reason,
                "seconds": time.perf_counter() - t0}
    row.update(converged=True, reason="", seconds=time.perf_counter() - t0, nodes=sol.n_nodes)
    for q, v in _quantities(sol).items():
        row[f"relerr_{q}"] = abs(v / ref.values[q] - 1)
    return row


def observed_order(table: pd.DataFrame, quantity: str, floor: float) -> float | None:
    """Slope of log(error) against log(tol) over converged rows with error above ``floor``
    (errors at the reference's uncertainty carry no information); None if < 3 such rows."""
    col = f"relerr_{quantity}"
    ok = table[table["converged"] & (table[col] > max(floor, 1e-15))]
    if len(ok) < 3:
        return None
    slope, _ = np.polyfit(np.log10(ok["tol"].astype(float)), np.log10(ok[col].astype(float)), 1)
    return float(slope)


def study(quick: bool = False) -> tuple[pd.DataFrame, dict]:
    """The accuracy table (all states) and a summary for the sidecar."""
    tols, meshes = (QUICK_TOLS, QUICK_MESHES) if quick else (TOLS, MESHES)
    frames, summary = [], {}
    for name, params in STATES.items():
        with progress.stage(f"{name}: reference at tol {REF_TOL:g}", count=False):
            ref = reference(params)
        df = pd.DataFrame(grid(params, ref, tols, meshes))
        df.insert(0, "state", name)
        for q in QUANTITIES:
            df[f"ref_{q}"] = ref.values[q]
            df[f"ref_spread_{q}"] = ref.spread[q]
        frames.append(df)
        summary[name] = {
            "params": params.as_dict(),
            "reference": ref.values,
            "reference_spread": ref.spread,
            "order_in_tol": {q: observed_order(df, q, 10 * ref.spread[q]) for q in QUANTITIES},
            "failed": int((~df["converged"]).sum()),
        }
    return pd.concat(frames, ignore_index=True), summary


# ---------------------------------------------------------------- spurious solutions

#: The fold sweep: decreasing lambda0 = 0.05 * 0.995^k pN/nm at kappa 168, D0 0.017, coat 37,700
#: (the dome branch ends at the fold lambda0 ~ 0.04344 pN/nm, k ~ 28).
FOLD_BASE = Params(kappa=168.0, lambda0=0.05, d0=0.017)
FOLD_VALUES = tuple(0.05 * 0.995 ** np.arange(37))


#: The sweeps past the fold bisect a failed warm step down to 1/32 of the grid step (finer than
#: the figures' 1/4): they probe how close to the fold each setting accepts a state.
FOLD_STEP_FRACTION = 1.0 / 32


def spurious_sweeps(quick: bool = False) -> tuple[pd.DataFrame, dict]:
    """Natural sweeps past the fold at several settings, without and with verification.

    For the unverified sweep, every accepted point is checked afterwards with
    :func:`verify`; a point that fails is a spurious solution the setting would have accepted.
    Returns one row per (setting, point) and a summary with counts and times.
    """
    values = FOLD_VALUES
    settings = {"tol1e-3": SolverSettings(tol=1e-3, max_nodes=5000),
                "tol1e-3_n1000": SolverSettings(tol=1e-3, n_initial=1000, max_nodes=5000),
                "tol1e-2_n1000": SolverSettings(tol=1e-2, n_initial=1000, max_nodes=5000)}
    if quick:
        settings.pop("tol1e-3_n1000")
    rows, summary = [], {}
    for label, s in settings.items():
        counts = {}
        for verified in (False, True):
            st = replace(s, verify=verified)
            t0 = time.perf_counter()
            pts = natural_sweep(FOLD_BASE, "lambda0", values, st, stop_on_failure=True,
                                min_step_fraction=FOLD_STEP_FRACTION)
            seconds = time.perf_counter() - t0
            n_spurious = 0
            for pt in pts:
                row: dict[str, object] = {"setting": label, "tol": s.tol,
                                          "n_initial": s.n_initial, "verify": verified,
                                          "lambda0_pN_per_nm": pt.value,
                                          "converged": pt.converged, "reason": pt.reason}
                if pt.converged:
                    row["length_nm"] = pt.state.length_nm
                    row["nodes"] = pt.state.n_nodes
                    check = "" if verified else _check(pt.state)
                    row["verification"] = check or "passed"
                    n_spurious += bool(check)
                rows.append(row)
            counts["verified" if verified else "plain"] = {
                "seconds": seconds, "converged": sum(p.converged for p in pts),
                "spurious_accepted": n_spurious, "points": len(pts)}
        summary[label] = counts
    return pd.DataFrame(rows), summary


def _check(sol: Solution) -> str:
    try:
        verify(sol)
    except SolveError as exc:
        return exc.reason
    return ""


def verification_cost(repeat: int = 5) -> dict[str, float]:
    """Median wall time (ms) of a warm-started solve with and without verify (dome, tube)."""
    out = {}
    for name in ("dome", "tube"):
        p = STATES[name]
        for verified in (False, True):
            st = SolverSettings(tol=1e-3, verify=verified)
            g = equilibrium(p.with_(lambda0=p.lambda0 * 1.05), settings=st)
            times = []
            for _ in range(repeat):
                t0 = time.perf_counter()
                solve(p, guess=g, settings=st)
                times.append(1e3 * (time.perf_counter() - t0))
            out[f"{name}_{'verified' if verified else 'plain'}_ms"] = float(np.median(times))
    return out


# ---------------------------------------------------------------- plot

MESH_COLORS = {250: "tab:blue", 400: "k", 1000: "tab:orange", 4000: "tab:green", 10000: "tab:red"}
#: The marker of each solver tolerance: every point of the figure says its tolerance.
TOL_MARKERS = {1e-2: "o", 1e-3: "s", 1e-4: "^", 1e-5: "D", 1e-6: "v", 1e-7: "*"}


def plot(data: FigureData):
    """Error against the final mesh size (nodes), log-log: rows = states, columns =
    quantities, a line per initial mesh (colour) through its tolerances (marker). The cost axis
    is the node count, not the run time, so that the figure is the same on every run (the run
    times are in the run record, ``data/accuracy.run.json``)."""
    from matplotlib.lines import Line2D

    from .. import drawing

    table = data.table
    states = list(dict.fromkeys(table["state"]))
    fig, axes = drawing.figure(len(states), len(QUANTITIES), (3.4 * len(QUANTITIES),
                                                            2.7 * len(states) + 0.6))
    meshes, tols = set(), set()
    for i, st in enumerate(states):
        sub = table[(table["state"] == st) & (table["converged"])]
        for j, q in enumerate(QUANTITIES):
            ax = axes[i, j]
            for n, g in sub.groupby("n_initial"):
                g = g.sort_values("tol")
                err = np.maximum(g[f"relerr_{q}"].astype(float), 1e-16)
                nodes = g["nodes"].astype(float)
                ax.loglog(nodes, err, "-", lw=0.9, color=MESH_COLORS.get(int(n)))
                for tol, x, e in zip(g["tol"], nodes, err, strict=True):
                    ax.plot(x, e, TOL_MARKERS.get(float(tol), "."), ms=4, mfc="none",
                            color=MESH_COLORS.get(int(n)))
                    tols.add(float(tol))
                meshes.add(int(n))
            spread = float(table.loc[table["state"] == st, f"ref_spread_{q}"].iloc[0])
            if spread > 0:
                ax.axhline(spread, color="0.6", lw=0.8, ls=":")
            drawing.panel_title(ax, f"{st}: {drawing.label(q)}", fontsize=8)
            ax.set_xlabel(drawing.label("nodes"))
            ax.set_ylabel("relative error")
    handles = [Line2D([], [], color=MESH_COLORS.get(n), lw=0.9) for n in sorted(meshes)]
    labels = [f"{n} initial nodes" for n in sorted(meshes)]
    handles += [Line2D([], [], color="0.3", ls="none", marker=TOL_MARKERS.get(t, "."),
                       mfc="none") for t in sorted(tols, reverse=True)]
    labels += [f"tol {t:g}" for t in sorted(tols, reverse=True)]
    fig.legend(handles, labels, loc="outside lower center", ncols=(len(labels) + 1) // 2)
    fig.suptitle(f"Relative error against a reference at tol {REF_TOL:g} (dotted: the spread "
                 "of the reference solutions)", fontsize=8)
    return fig


def compute(cfg: RunConfig) -> FigureData:
    """The whole study: the accuracy table, the spurious-solution sweeps (``_spurious``), and
    in the sidecar the summary, orders, spurious counts, verification cost and what the
    tolerance measures."""
    quick = cfg.quick
    table, summary = study(quick)
    spurious, counts = spurious_sweeps(quick)
    cost = verification_cost(3 if quick else 7)
    measures = {f"{name}_tol{tol:g}": residual_measures(
        equilibrium(STATES[name], settings=SolverSettings(tol=tol)), a_min=POLE_LAYER)
        for name in STATES for tol in (1e-3, 1e-4)}
    meta = {"states": summary, "spurious": counts, "verification_cost_ms": cost,
            "residual_measures": {"a_min": POLE_LAYER, **measures},
            "reference": {"tol": REF_TOL, "n_initial": list(REF_MESHES)},
            "grid": {"tols": list(QUICK_TOLS if quick else TOLS),
                     "n_initial": list(QUICK_MESHES if quick else MESHES),
                     "max_nodes": MAX_NODES, "max_seconds": MAX_SECONDS}}
    return FigureData(table, meta, {"spurious": spurious})


# ---------------------------------------------------------------- what tol measures


#: Dimensionless area of the pole layer left out of :func:`residual_measures` (0.25 nm^2).
POLE_LAYER = 1e-4


def residual_measures(sol: Solution, a_min: float = 0.0, per_interval: int = 4
                      ) -> dict[str, float]:
    """Collocation residual r = dy/da - f(a, y) of a solution, measured three ways (max over
    sample points inside every mesh interval and over components):

    - ``scipy_t``: |r_t| / (1 + |f_t|) in t = (a/A)^(1/4), f_t = 4 A t^3 f: what our tol bounds
      (solve_bvp bounds its rms over each interval);
    - ``scipy_a``: |r| / (1 + |f|), the same criterion had the BVP been solved in a;
    - ``bvp4c``: |r| / max(|f|, AbsTol / RelTol) with bvp4c's default AbsTol 1e-6, RelTol 1e-3
      (the authors' setting), i.e. nearly a pure relative residual.

    Only samples with a >= ``a_min`` count (the pole layer a ~ r_pole^2 dominates the measures
    in a). dy/da comes from a central difference of the solver's C1 cubic interpolant in t.
    """
    from ..bvp import area_and_rate, area_of_t, t_of_area
    from ..model import rhs

    total = sol.dimensionless.a_total
    t_nodes = t_of_area(sol.a, total)
    frac = (np.arange(per_interval) + 0.5) / per_interval
    t = (t_nodes[:-1, None] + np.diff(t_nodes)[:, None] * frac[None, :]).ravel()
    h = 1e-6 * np.repeat(np.diff(t_nodes), per_interval)
    a, jac = area_and_rate(t, total)
    y = sol(a)
    dydt = (sol(area_of_t(t + h, total)) - sol(area_of_t(t - h, total))) / (2 * h)
    f = rhs(a, y, sol.dimensionless)
    r_t = dydt - f * jac
    r_a = r_t / jac
    keep = a >= a_min
    r_t, r_a, f, jac = r_t[:, keep], r_a[:, keep], f[:, keep], jac[keep]
    return {
        "scipy_t": float(np.max(np.abs(r_t) / (1 + np.abs(f * jac)))),
        "scipy_a": float(np.max(np.abs(r_a) / (1 + np.abs(f)))),
        "bvp4c": float(np.max(np.abs(r_a) / np.maximum(np.abs(f), 1e-3))),
    }


SPEC = FigureSpec(
    name="accuracy",
    alias="",
    title="Errors of l, R, E against tolerance, mesh and run time",
    summary="Accuracy study: errors of l, R, E against tolerance, mesh and run time for a dome, "
            "a state next to a fold and a long tube; spurious solutions past a fold with and "
            "without verification (--quick: tolerances 1e-2..1e-4, meshes 400 and 1000 only).",
    compute=compute,
    plot=plot,
    accuracy=f"errors against a reference at tol {REF_TOL:g} on two initial meshes (their "
             "difference, ref_spread, is the reference's own uncertainty).",
    in_all=False,
)
