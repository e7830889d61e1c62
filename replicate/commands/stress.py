"""Stress map: where the solver converges, over parameter extremes beyond the paper's ranges.

Every case is a cold :func:`replicate.solver.solve` (as a figure command's first point) with a
node cap and a wall-time cap, so no case can hang; each ends converged (then checked by
:func:`replicate.solver.verify` and for finite derived quantities) or with a SolveError reason.
Anything else (another exception type) is a bug and is recorded as ``unexpected``.
Two further checks: results independent of the pole offset and of the domain size.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np
import pandas as pd

from .. import progress
from ..membrane import equilibrium
from ..model import ParameterError, Params
from ..parameters import label
from ..pipeline import FigureData, FigureSpec, RunConfig
from ..solver import OPTIONAL_DERIVED, Solution, SolveError, SolverSettings, verify
from ..studies import INDEPENDENCE_STATES

BASE = Params()  # kappa 42 pN nm, lambda0 0.01 pN/nm, D0 0.015 1/nm, coat 37,700 nm^2

#: One-at-a-time variations around BASE (physical units of each Params field).
VARIATIONS: dict[str, tuple[float, ...]] = {
    "lambda0": (1e-5, 1e-4, 1e-3, 1e-2, 1e-1, 0.3, 1.0),
    "kappa": (5.0, 10.0, 21.0, 42.0, 168.0, 336.0, 1000.0, 2000.0),
    "d0": (0.0, 0.005, 0.01, 0.015, 0.02, 0.03, 0.04),
    "coat_area": (1e3, 5e3, 2.5e4, 6.3e4, 1e5, 2.5e5, 5e5),
    "pole_offset": (1e-7, 1e-6, 1e-5, 1e-4, 1e-3, 1e-2),
    "domain_area": (1e5, 3e5, 1e6, 3e6, 1e7),
    "sharpness": (5.0, 10.0, 20.0, 50.0, 100.0, 200.0),
}
QUICK_VARIATIONS: dict[str, tuple[float, ...]] = {
    "lambda0": (1e-5, 1e-3, 1.0),
    "kappa": (5.0, 2000.0),
    "d0": (0.0, 0.04),
    "coat_area": (1e3, 5e5),
    "pole_offset": (1e-7, 1e-2),
    "domain_area": (1e5, 1e7),
    "sharpness": (5.0, 200.0),
}
#: Corner combinations: the paper's extreme corners and a few beyond.
CORNERS: dict[str, dict[str, float]] = {
    "paper soft-low-tension": dict(kappa=21, lambda0=0.001, d0=0.02, coat_area=62832),
    "paper stiff-low-tension": dict(kappa=336, lambda0=0.001, d0=0.02, coat_area=62832),
    "paper soft-high-tension": dict(kappa=21, lambda0=0.1, d0=0.01, coat_area=25000),
    "paper stiff-high-tension": dict(kappa=336, lambda0=0.1, d0=0.02, coat_area=62832),
    "floppy tube": dict(kappa=5, lambda0=1e-5, d0=0.04, coat_area=1e5),
    "stiff taut": dict(kappa=2000, lambda0=1.0, d0=0.04, coat_area=1e5),
    "sharp tiny pole": dict(pole_offset=1e-7, sharpness=200, lambda0=0.001),
    "small domain big coat": dict(domain_area=1e5, coat_area=5e4, lambda0=0.001),
}
QUICK_CORNERS = ("paper stiff-low-tension", "floppy tube")

#: Caps of one case (default run / --quick).
SETTINGS = SolverSettings(tol=1e-4, max_nodes=20000, max_seconds=30.0)
QUICK_SETTINGS = SolverSettings(tol=1e-3, max_nodes=10000, max_seconds=5.0)

#: The values compared by the independence checks (of the states
#: :data:`replicate.studies.INDEPENDENCE_STATES`).
POLE_OFFSETS = (1e-6, 1e-5, 1e-4, 1e-3)
DOMAIN_AREAS = (5e5, 1e6, 2e6, 4e6)


@dataclass(frozen=True)
class Case:
    group: str
    label: str
    changes: dict[str, float]


def cases(quick: bool = False) -> list[Case]:
    """The one-at-a-time variations followed by the corner combinations."""
    variations = QUICK_VARIATIONS if quick else VARIATIONS
    out = [Case(name, f"{v:g}", {name: v}) for name, vals in variations.items() for v in vals]
    corners = QUICK_CORNERS if quick else tuple(CORNERS)
    out += [Case("corner", c, CORNERS[c]) for c in corners]
    return out


def _finite_summary(sol: Solution) -> dict[str, float]:
    """l, R, E of a solution; a missing radius (a shape too flat to have one, NaN) is allowed,
    any other non-finite value is a failure."""
    vals = {"length_nm": sol.length_nm, "radius_nm": sol.radius_nm,
            "energy_pN_nm": sol.energy_pN_nm}
    bad = [k for k, v in vals.items() if not math.isfinite(v)
           and not (k in OPTIONAL_DERIVED and math.isnan(v))]
    if bad:
        raise SolveError(sol.params, f"non-finite derived quantity {', '.join(bad)}")
    return vals


def run_case(case: Case, settings: SolverSettings) -> dict[str, object]:
    """Solve one case; a row with status converged / failed / invalid / unexpected."""
    row: dict[str, object] = {"group": case.group, "case": case.label,
                              "changes": ";".join(f"{k}={v:g}" for k, v in case.changes.items())}
    t0 = time.perf_counter()
    try:
        params = BASE.with_(**case.changes)
    except ParameterError as exc:
        return {**row, "status": "invalid", "reason": str(exc), "seconds": 0.0}
    try:
        sol = equilibrium(params, settings=settings)
        vals = _finite_summary(sol)
    except SolveError as exc:
        return {**row, "status": "failed", "reason": exc.reason,
                "seconds": time.perf_counter() - t0}
    except Exception as exc:  # noqa: BLE001 - a bug: recorded, counted, asserted zero in tests
        return {**row, "status": "unexpected", "reason": f"{type(exc).__name__}: {exc}",
                "seconds": time.perf_counter() - t0}
    seconds = time.perf_counter() - t0
    try:
        verification = f"passed ({verify(sol).verified:.1e})"
    except SolveError as exc:
        verification = exc.reason
    return {**row, "status": "converged", "reason": "", "seconds": seconds,
            "nodes": sol.n_nodes, "max_residual": sol.max_residual,
            "max_bc_residual": sol.max_bc_residual, **vals, "verification": verification}


def stress_map(quick: bool = False) -> pd.DataFrame:
    """All cases, one row each (the numbers of failed rows are missing)."""
    settings = QUICK_SETTINGS if quick else SETTINGS
    todo = cases(quick)
    with progress.stage("stress cases", total=len(todo), unit="case") as line:
        rows = []
        for c in todo:
            line.show(f"{c.group} {c.label}")
            rows.append(run_case(c, settings))
            line.advance()
    table = pd.DataFrame(rows)
    table.insert(table.columns.get_loc("status") + 1, "converged",
                 table["status"] == "converged")
    return table


def independence(field: str, values: tuple[float, ...], reference: float,
                 settings: SolverSettings) -> pd.DataFrame:
    """Relative change of l, R, E against ``field = reference`` for the paper-range states."""
    rows = []
    for name, p in INDEPENDENCE_STATES.items():
        ref = _finite_summary(equilibrium(p.with_(**{field: reference}), settings=settings))
        for v in values:
            row: dict[str, object] = {"check": field, "state": name, "value": v}
            try:
                vals = _finite_summary(equilibrium(p.with_(**{field: v}), settings=settings))
            except SolveError as exc:
                rows.append({**row, "converged": False, "reason": exc.reason})
                continue
            row.update(converged=True, reason="")
            for q, x in vals.items():
                row[q] = x
                row[f"relchange_{q}"] = abs(x / ref[q] - 1)
            rows.append(row)
    return pd.DataFrame(rows)


# ---------------------------------------------------------------- plot

STATUS_COLOR = {"converged": "#4daf4a", "unverified": "#ff7f00", "failed": "#e41a1c",
                "invalid": "#999999", "unexpected": "#000000"}


def _status(row: pd.Series) -> str:
    if row["status"] == "converged" and not str(row["verification"]).startswith("passed"):
        return "unverified"
    return str(row["status"])


def _row_label(group: str) -> str:
    """A row of the map: the varied quantity's symbol and unit from the registry."""
    if group == "corner":
        return "corners"
    try:
        return label(group)
    except KeyError:
        return group


def _case_text(group: str, case: str) -> str:
    """A cell's value: a corner's name, or the varied value (thousands separated for areas)."""
    if group == "corner":
        return case.replace("paper ", "paper\n") if len(case) > 16 else case
    v = float(case)
    return f"{v:,.0f}" if group in ("coat_area", "domain_area") and v >= 1000 else case


def plot(data: FigureData):
    """The map: a row per varied parameter (corners last), a cell per case, coloured by status,
    labelled with its value and the mesh size of the solution (run times are in the run
    record, ``data/stress.run.json``: the figure is the same on every run); the legend lists
    the statuses that occur."""
    from matplotlib.patches import Patch

    from .. import drawing

    table = data.table
    groups = list(dict.fromkeys(table["group"]))
    width = max(int((table["group"] == g).sum()) for g in groups)
    fig, axes = drawing.figure(1, 1, (1.25 * width + 2.4, 0.62 * len(groups) + 1.4))
    ax = axes[0, 0]
    seen: set[str] = set()
    for i, g in enumerate(groups):
        sub = table[table["group"] == g].reset_index(drop=True)
        for j, row in sub.iterrows():
            st = _status(row)
            seen.add(st)
            ax.add_patch(plt_rect(j, i, STATUS_COLOR[st]))
            extra = f"{int(row['nodes'])} nodes" if pd.notna(row["nodes"]) else st
            ax.text(j + 0.5, i + 0.36, _case_text(g, str(row["case"])), ha="center",
                    va="center", fontsize=7, linespacing=0.95)
            ax.text(j + 0.5, i + 0.74, extra, ha="center", va="center", fontsize=7,
                    color="0.25")
    ax.set_xlim(0, width)
    ax.set_ylim(len(groups), 0)
    ax.set_yticks([i + 0.5 for i in range(len(groups))], [_row_label(g) for g in groups])
    ax.set_xticks([])
    ax.set_aspect("auto")
    ax.spines[["left", "bottom"]].set_visible(False)
    ax.tick_params(axis="y", length=0)
    fig.legend(handles=[Patch(color=c, alpha=0.75, label=k) for k, c in STATUS_COLOR.items()
                        if k in seen], loc="outside lower center", ncols=len(STATUS_COLOR))
    base = drawing.fixed({k: getattr(BASE, k) for k in ("kappa", "lambda0", "d0",
                                                        "coat_area")}, BASE.model)
    drawing.panel_title(ax, "cold solves, one quantity varied from " + base, fontsize=8)
    return fig


def plt_rect(x: float, y: float, color: str):
    from matplotlib.patches import Rectangle

    return Rectangle((x + 0.04, y + 0.06), 0.92, 0.88, color=color, alpha=0.75, lw=0)


def compute(cfg: RunConfig) -> FigureData:
    """The map and the independence checks (``_independence``), with a summary in the
    sidecar."""
    quick = cfg.quick
    settings = QUICK_SETTINGS if quick else SETTINGS
    table = stress_map(quick)
    checks = [independence("pole_offset", POLE_OFFSETS[1:3] if quick else POLE_OFFSETS,
                           1e-4, settings),
              independence("domain_area", DOMAIN_AREAS[1:3] if quick else DOMAIN_AREAS,
                           1e6, settings)]
    indep = pd.concat(checks, ignore_index=True)
    meta = {"base": BASE.as_dict(), "solver": settings.as_dict(),
            "summary": summarise(table, indep)}
    return FigureData(table, meta, {"independence": indep})


def summarise(table: pd.DataFrame, indep: pd.DataFrame) -> dict[str, object]:
    """Counts by status, the failures with reasons, worst independence changes."""
    fails = table[table["status"] != "converged"]
    unverified = table[(table["status"] == "converged")
                       & ~table["verification"].astype(str).str.startswith("passed")]
    worst = {}
    for (check, value), g in indep[indep["converged"] == True].groupby(["check", "value"]):  # noqa: E712
        worst[f"{check}={value:g}"] = {
            q: float(np.max(g[f"relchange_{q}"].astype(float)))
            for q in ("length_nm", "radius_nm", "energy_pN_nm")}
    return {
        "counts": table["status"].value_counts().to_dict(),
        "failures": [f"{r.group} {r.case}: {r.reason}" for r in fails.itertuples()],
        "unverified": [f"{r.group} {r.case}: {r.verification}" for r in unverified.itertuples()],
        "slowest_seconds": float(table["seconds"].astype(float).max()),
        "independence_max_relchange": worst,
    }


SPEC = FigureSpec(
    name="stress",
    alias="",
    title="Solves at parameter extremes; independence checks",
    summary="Stress map: cold solves over parameter extremes (converged, or the failure "
            "reason), and pole-offset and domain-size independence (--quick: only the extreme "
            "values of each parameter).",
    compute=compute,
    plot=plot,
    accuracy="each converged case passed the solver's checks and a verification re-solve at "
             "tol/10 (column verification); independence as relative changes of l, R, E.",
    in_all=False,
)
