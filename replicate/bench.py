"""Solver benchmark: cold and warm-started solve times, analytic vs finite-difference Jacobian,
the banded LU against solve_bvp's SuperLU, and the cost of one sweep step in each parameter.

Speed numbers belong here, never in timed tests. Times are wall-clock medians (ms) on whatever
machine runs it; the targets are a warm-started solve at tol 1e-4 <= 30 ms (7-8 ms with the
banded LU, 15-18 ms with SuperLU on the project's machine) and a warm step in the coat area
<= 1.5x a warm step in the tension (issue 12). Issue 2 asked for the analytic Jacobian to be
>= 3x faster than solve_bvp's finite differences; it measures ~1.1x: solve_bvp's finite
differences are vectorised over the mesh (n + k extra right-hand sides per Jacobian), so the
Jacobian is a small part of a solve either way.
"""

from __future__ import annotations

import statistics
import time
from dataclasses import replace

from .membrane import Family, equilibrium
from .model import Params
from .solver import Guess, SolveError, SolverSettings, solve

#: Benchmark states (kappa 42 pN nm, D0 0.015 1/nm, coat 37,700 nm^2).
STATES: dict[str, Params] = {
    "dome": Params(kappa=42.0, lambda0=0.05),
    "tube": Params(kappa=42.0, lambda0=0.002),
}

#: Relative lambda0 offset of the warm-start guess.
WARM_OFFSET = 0.05


def _median_ms(fn, repeat: int) -> tuple[float, object]:
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(1e3 * (time.perf_counter() - t0))
    return statistics.median(times), out


def _warm_ms(params: Params, settings: SolverSettings, repeat: int) -> tuple[float, object]:
    """Median time (ms) of a solve of ``params`` warm-started from the state
    :data:`WARM_OFFSET` away in lambda0, and the solution."""
    guess = equilibrium(params.with_(lambda0=params.lambda0 * (1 + WARM_OFFSET)),
                        settings=settings)
    return _median_ms(lambda: solve(params, guess=guess, settings=settings), repeat)


def bench_state(params: Params, settings: SolverSettings, repeat: int = 7) -> dict[str, float]:
    """Cold and warm times (ms, medians) and node counts, analytic and FD Jacobian; the warm
    time with SuperLU instead of the banded LU."""
    row: dict[str, float] = {}
    for label, analytic in (("analytic", True), ("fd", False)):
        s = replace(settings, analytic_jacobian=analytic)
        cold_ms, cold = _median_ms(lambda s=s: equilibrium(params, settings=s),
                                   max(1, repeat // 2))
        warm_ms, warm = _warm_ms(params, s, repeat)
        row[f"cold_ms_{label}"] = cold_ms
        row[f"cold_nodes_{label}"] = cold.n_nodes
        row[f"warm_ms_{label}"] = warm_ms
        row[f"warm_nodes_{label}"] = warm.n_nodes
    row["fd_over_analytic_warm"] = row["warm_ms_fd"] / row["warm_ms_analytic"]
    row["fd_over_analytic_cold"] = row["cold_ms_fd"] / row["cold_ms_analytic"]
    # the same warm solve with solve_bvp's SuperLU instead of the banded LU (replicate.banded)
    row["warm_ms_superlu"], _ = _warm_ms(params, replace(settings, banded_lu=False), repeat)
    row["superlu_over_banded_warm"] = row["warm_ms_superlu"] / row["warm_ms_analytic"]
    return row


def run(tols: tuple[float, ...] = (1e-4, 1e-3), repeat: int = 7) -> list[dict[str, object]]:
    """One row per state and tolerance (see :func:`bench_state`)."""
    rows = []
    for tol in tols:
        for name, params in STATES.items():
            try:
                row = bench_state(params, SolverSettings(tol=tol), repeat)
            except SolveError as exc:  # a benchmark state must converge; report, don't crash
                row = {"error": exc.reason}
            rows.append({"state": name, "lambda0_pN_per_nm": params.lambda0, "tol": tol, **row})
    return rows


#: Sweep steps as Fig 8's default grid takes them from the base state (kappa 42, lambda0 0.01,
#: D0 0.015, coat 37,700): lambda0 by one log step of 0.001-0.1 in 25 points, the coat area
#: and D0 by one linear step of 25,000-62,832 nm^2 and 0.01-0.02 1/nm in 25 points.
STEP_BASE = Params(kappa=42.0, lambda0=0.01, d0=0.015, coat_area=37700.0)
STEPS: dict[str, float] = {"lambda0": 0.01 * 100 ** (-1 / 24),
                           "coat_area": 37700.0 + (62832.0 - 25000.0) / 24,
                           "d0": 0.015 + 0.01 / 24}


def step_costs(tol: float = 1e-4, repeat: int = 7) -> list[dict[str, object]]:
    """One warm sweep step per parameter of :data:`STEPS` as the sweeps take it
    (:meth:`replicate.membrane.Family.step`, nodes moved with the coat and cap edges), and the
    same step from the unmoved nodes: medians (ms) and the nodes of the result."""
    settings = SolverSettings(tol=tol)
    start = solve(STEP_BASE, settings=settings)
    rows = []
    for param, value in STEPS.items():
        family = Family(STEP_BASE, param, settings)
        target = STEP_BASE.with_(**{param: value})
        fixed = Guess(target, start.a, start.y)  # the same values on the old nodes
        row: dict[str, object] = {"param": param, "from": getattr(STEP_BASE, param),
                                  "to": value, "tol": tol}
        for label, step in (("moved", lambda f=family, v=value: f.step(start, v)),
                            ("unmoved", lambda g=fixed, p=target: solve(p, guess=g,
                                                                          settings=settings))):
            try:
                row[f"{label}_ms"], sol = _median_ms(step, repeat)
                row[f"{label}_nodes"] = sol.n_nodes
            except SolveError as exc:  # a step that fails is a number too: report it
                row[f"{label}_error"] = exc.reason
        rows.append(row)
    lam = rows[0].get("moved_ms")
    for r in rows:
        if lam and "moved_ms" in r:
            r["over_lambda0"] = r["moved_ms"] / lam
    return rows


def format_steps(rows: list[dict[str, object]]) -> str:
    """Fixed-width table of :func:`step_costs` rows."""
    head = (f"{'step in':<10} {'from':>9} {'to':>10} | {'ms':>7} {'nodes':>6} {'x lambda0':>9}"
            f" | {'unmoved ms':>10} {'nodes':>6}")
    lines = [head, "-" * len(head)]
    for r in rows:
        moved = (f"{r['moved_ms']:7.1f} {r['moved_nodes']:6d} {r.get('over_lambda0', 0):9.2f}"
                 if "moved_ms" in r else f"failed: {r['moved_error']}")
        unmoved = (f"{r['unmoved_ms']:10.1f} {r['unmoved_nodes']:6d}" if "unmoved_ms" in r
                   else f"failed: {r['unmoved_error']}")
        lines.append(f"{r['param']:<10} {r['from']:>9.4g} {r['to']:>10.5g} | {moved} | "
                     f"{unmoved}")
    return "\n".join(lines)


def format_table(rows: list[dict[str, object]]) -> str:
    """Fixed-width table of :func:`run` rows."""
    head = (f"{'state':<5} {'tol':>6} | {'cold ms':>8} {'warm ms':>8} {'nodes':>6} | "
            f"{'FD cold':>8} {'FD warm':>8} {'nodes':>6} | {'FD/an warm':>10} {'cold':>6} | "
            f"{'SuperLU warm':>12} {'x':>5}")
    lines = [head, "-" * len(head)]
    for r in rows:
        if "error" in r:
            lines.append(f"{r['state']:<5} {r['tol']:>6.0e} | failed: {r['error']}")
            continue
        lines.append(
            f"{r['state']:<5} {r['tol']:>6.0e} | {r['cold_ms_analytic']:8.1f} "
            f"{r['warm_ms_analytic']:8.1f} {r['warm_nodes_analytic']:6d} | "
            f"{r['cold_ms_fd']:8.1f} {r['warm_ms_fd']:8.1f} {r['warm_nodes_fd']:6d} | "
            f"{r['fd_over_analytic_warm']:10.1f} {r['fd_over_analytic_cold']:6.1f} | "
            f"{r['warm_ms_superlu']:12.1f} {r['superlu_over_banded_warm']:5.2f}")
    return "\n".join(lines)
