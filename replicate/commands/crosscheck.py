"""``replicate crosscheck``: the project's folds against AUTO-07p's limit points.

AUTO-07p, the field's standard continuation package, continues the same BVP in lambda0 from a
converged ``replicate`` dome (:mod:`replicate.autocheck`: 7 equations in t with a = A t^4,
analytic Jacobians, NTST 400, NCOL 4); its limit points are compared with the folds of the
project's one-parameter trace (:func:`replicate.membrane.curve`) over the same range.

Why a command and not a script under ``bench/``: it is a check of results, not of speed. It
answers for any parameters a reader chooses, and writes its table, sidecar and figure through
the same pipeline as every result (provenance, solver settings; AUTO's and the project's
times in the run record), so the agreement that the README and the issue notes quote can be
reproduced with one command and read back; ``bench/`` holds timings whose numbers depend on
the machine.

Without ``--kappa``, ``--d0``, ``--from``, ``--to`` it runs the three standard cases of
:data:`replicate.autocheck.CASES` (each with its own model variant: the variational pair at
kappa 42 / D0 0.015, the published pair at kappa 168 / D0 0.017, and published kappa 168 /
D0 0.015 without a fold); with any of them, one case at those parameters (the rest: kappa 42
pN nm, D0 0.015 1/nm, coat 37,700 nm^2, lambda0 0.005-0.1 pN/nm) and ``--model``.

Table ``data/crosscheck.csv``: one row per fold (a case without folds: one row, fold
``none``, its fold columns empty): case, model, kappa, D0, coat area, fold number, the
project's and AUTO's lambda0 at the fold, their relative difference, the tip heights (the
seconds of each go to the run record ``data/crosscheck.run.json`` and the final lines).
Where AUTO-07p or gfortran is missing or fails the command says so in one line and exits with
status 1; so does a disagreement beyond the tolerance (after writing the set that shows it).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from .. import drawing, markdown
from ..autocheck import (
    CASES,
    LAMBDA_RANGE,
    AutoError,
    Case,
    CrossCheck,
    auto_unavailable,
    cross_check,
)
from ..model import Params
from ..parameters import parameter, value_range
from ..pipeline import FigureData, FigureError, FigureSpec, Option, RunConfig
from ..schemas import BOOLEAN, NUMBER, STRING, array, obj

#: The agreement asked for: every fold's lambda0 within this relative difference of AUTO's
#: (AUTO-07p's own accuracy at NTST 400, NCOL 4 is ~1e-9; the project's folds, solved tight at
#: the fold, are within 5e-9 of a trace at tol 1e-7 at the default tol 1e-4 and at --quick's
#: 1e-3 alike: measured 1.8e-9 ... 3.1e-9 against AUTO at either). One tolerance for both:
#: --quick's settings meet it too.
RTOL = 1e-7

#: Columns that are empty on the row of a case without folds.
FOLD_COLUMNS = ("project_lambda0_pN_per_nm", "auto_lambda0_pN_per_nm", "rel_diff",
                "project_length_nm", "auto_length_nm", "length_diff_nm")


def cases(cfg: RunConfig) -> tuple[Case, ...]:
    """The standard cases, or the one case the options ask for (module docstring)."""
    o = cfg.options
    if all(o.get(k) is None for k in ("kappa", "d0", "lo", "hi")):
        return CASES
    lo = LAMBDA_RANGE[0] if o.get("lo") is None else o["lo"]
    hi = LAMBDA_RANGE[1] if o.get("hi") is None else o["hi"]
    lo, hi = value_range("lambda0", lo, hi, ends=("--from", "--to"))
    base = Params(kappa=42.0 if o.get("kappa") is None else o["kappa"],
                  d0=0.015 if o.get("d0") is None else o["d0"], coat_area=37700.0,
                  model=cfg.model)
    name = f"{base.model}-k{base.kappa:g}-d{base.d0:g}"
    return (Case(name, base, lo, hi, -1),)


def check(cfg: RunConfig) -> None:
    """The one case's lambda0 range and parameters, before any work (ParameterError)."""
    cases(cfg)


def rows(case: Case, check: CrossCheck, rtol: float = RTOL) -> list[dict]:
    """The table rows of one case (one per fold; one row ``none`` without folds)."""
    b = case.base
    head = {"case": case.name, "model": b.model, parameter("kappa").column: b.kappa,
            parameter("d0").column: b.d0, parameter("coat_area").column: b.coat_area}
    tail = {"project_seconds": check.project_seconds, "auto_seconds": check.auto_seconds,
            "project_cpu_seconds": check.project_cpu_seconds,
            "auto_cpu_seconds": check.auto_cpu_seconds,
            "agrees": check.agrees(rtol), "project_folds": len(check.project),
            "auto_limit_points": len(check.auto), "lambda0_lo_pN_per_nm": case.lo,
            "lambda0_hi_pN_per_nm": case.hi}
    pairs = list(zip(check.project, check.auto, check.rel_diff, check.length_diff_nm,
                     strict=False)) if check.same_count else []
    folds = [{"fold": str(k + 1), "project_lambda0_pN_per_nm": p.lambda0,
              "auto_lambda0_pN_per_nm": a.lambda0, "rel_diff": rel,
              "project_length_nm": p.length_nm, "auto_length_nm": a.length_nm,
              "length_diff_nm": dl} for k, (p, a, rel, dl) in enumerate(pairs)]
    folds = folds or [{"fold": "none", **dict.fromkeys(FOLD_COLUMNS, float("nan"))}]
    return [{**head, **fold, **tail} for fold in folds]


def compute(cfg: RunConfig) -> FigureData:
    reason = auto_unavailable()
    if reason:
        raise FigureError(f"AUTO cross-check unavailable: {reason}")
    table, summaries = [], []
    for case in cases(cfg):
        try:
            check = cross_check(case.base, case.lo, case.hi, cfg.settings)
        except AutoError as exc:
            raise FigureError(f"AUTO cross-check of {case.name} failed: {exc}") from None
        table += rows(case, check)
        summaries.append({"case": case.name, "agrees": check.agrees(RTOL),
                          "project_seconds": check.project_seconds,
                          "auto_seconds": check.auto_seconds,
                          "project_cpu_seconds": check.project_cpu_seconds,
                          "auto_cpu_seconds": check.auto_cpu_seconds,
                          "project_folds": len(check.project),
                          "auto_limit_points": len(check.auto),
                          "rel_diff": list(check.rel_diff), "text": check.summary(times=False)})
    df = pd.DataFrame(table)
    why = (f"--quick (tol {cfg.settings.tol:g}): its folds are solved tight at the fold too"
           if cfg.quick else f"tol {cfg.settings.tol:g}")
    result = {"rtol": RTOL, "rtol_reason": why,
              "agree": all(s["agrees"] for s in summaries), "cases": summaries,
              "table": table_markdown(df)}
    return FigureData(df, {"solver": cfg.settings.as_dict(), "result": result})


def table_markdown(df: pd.DataFrame) -> str:
    """The comparison as a Markdown table, one row per fold (no run times, so that it is the
    same on every run): docs/computing.md quotes it, ``--json`` and the final lines print it."""
    rows = []
    for _, r in df.iterrows():
        if r["fold"] == "none":
            n = int(r["auto_limit_points"])
            auto = "no limit point" if n == 0 else f"{n} limit points (DISAGREE)"
            rows.append([r["case"], r["model"], "none", "no fold", auto, "", "", ""])
        else:
            rows.append([r["case"], r["model"], r["fold"], f"{r['project_lambda0_pN_per_nm']:.9f}",
                         f"{r['auto_lambda0_pN_per_nm']:.9f}", f"{r['rel_diff']:.1e}",
                         f"{r['project_length_nm']:.3f}", f"{r['auto_length_nm']:.3f}"])
    return "\n".join(markdown.table(
        ["case", "model", "fold", "project lambda0 (pN/nm)", "AUTO-07p lambda0 (pN/nm)",
         "relative difference", "project l (nm)", "AUTO-07p l (nm)"], rows))


def _case_text(row) -> str:
    """A case for a figure: its model, kappa and D0 in mathtext."""
    return (f"{row['model']}, " + drawing.value("kappa", float(row["kappa_pN_nm"])) + ", "
            + drawing.value("d0", float(row["d0_per_nm"])))


def plot(data: FigureData):
    """(a) lambda0 and tip height of every fold, the project's and AUTO-07p's limit points;
    (b) their relative difference in lambda0 against the agreement asked for."""
    from matplotlib.lines import Line2D

    df = data.table
    rtol = data.meta["result"]["rtol"]
    fig, axes = drawing.figure(1, 2, (9.6, 3.8))
    ax, diff = axes[0]
    folds = df[df["fold"] != "none"]
    names = []
    for i, (_, g) in enumerate(folds.groupby("case", sort=False)):
        c = f"C{i}"
        ax.plot(g["project_length_nm"], g["project_lambda0_pN_per_nm"], "o", color=c, ms=8,
                mfc="none", label=_case_text(g.iloc[0]))
        ax.plot(g["auto_length_nm"], g["auto_lambda0_pN_per_nm"], "x", color=c, ms=6)
        names += [(f"fold {r['fold']}", abs(float(r["rel_diff"])), c) for _, r in g.iterrows()]
    handles, labels = ax.get_legend_handles_labels()
    handles += [Line2D([], [], color="k", ls="none", marker="o", mfc="none", ms=8),
                Line2D([], [], color="k", ls="none", marker="x", ms=6)]
    labels += ["the project's fold", "AUTO-07p's limit point"]
    ax.legend(handles, labels, loc="upper left")
    ax.set(xlabel=drawing.label("tip_height") + " at the fold", ylabel=drawing.label("lambda0"))
    drawing.panel_title(ax, "folds in $\\lambda_0$")
    none = df[df["fold"] == "none"]
    if not none.empty:
        ax.text(0.98, 0.02, "\n".join(
            _case_text(r) + ": no fold, "
            + ("no limit point" if int(r["auto_limit_points"]) == 0 else "AUTO finds one")
            for _, r in none.iterrows()), transform=ax.transAxes, ha="right", va="bottom",
            fontsize=7)
    x = np.arange(len(names))
    diff.bar(x, [n[1] for n in names], color=[n[2] for n in names], width=0.6)
    diff.axhline(rtol, color="k", ls="--", lw=0.8, label=f"agreement asked for: {rtol:g}")
    diff.set_yscale("log")
    diff.set_ylim(min([n[1] for n in names] + [rtol]) / 10, rtol * 10)
    diff.set_xticks(x, [n[0] for n in names])
    diff.set_ylabel(r"$|\lambda_0^\mathrm{project}/\lambda_0^\mathrm{AUTO} - 1|$")
    diff.legend(loc="upper right")
    drawing.panel_title(diff, "relative difference")
    ok = data.meta["result"]["agree"]
    fig.suptitle(f"The project's folds against AUTO-07p's limit points: "
                 f"{'all agree' if ok else 'DISAGREE'} to {rtol:g} (table: docs/computing.md)",
                 fontsize=8)
    drawing.place_legends(fig)
    return fig


def failure(record: dict) -> str:
    """A disagreement is a result that fails (exit status 1; the set is written)."""
    r = record["result"]
    if r["agree"]:
        return ""
    cases = ", ".join(c["case"] for c in r["cases"] if not c["agrees"])
    return (f"crosscheck: the folds DISAGREE with AUTO-07p beyond {r['rtol']:g} (relative "
            f"lambda0) in {cases}; see {record['outputs']['csv']}")


def report(record: dict) -> str:
    r = record["result"]
    verdict = "all agree" if r["agree"] else "DISAGREE"
    def seconds(c: dict, key: str) -> str:  # a time not measured is null in the run record
        value = c.get(key)
        return "n/a" if value is None else f"{value:.2f} s"

    times = "\n".join(f"{c['case']:<22} run time: project {seconds(c, 'project_seconds')}, "
                      f"AUTO {seconds(c, 'auto_seconds')}; CPU: project "
                      f"{seconds(c, 'project_cpu_seconds')}, AUTO "
                      f"{seconds(c, 'auto_cpu_seconds')}" for c in r["cases"])
    return (f"{r['table']}\n{times}\ncrosscheck: {verdict} to {r['rtol']:g} ({len(r['cases'])} "
            f"cases), {record['seconds']:.1f} s -> {record['outputs']['csv']}")


SPEC = FigureSpec(
    name="crosscheck",
    alias="",
    title="The folds against AUTO-07p's limit points",
    summary="Cross-check the project's folds in lambda0 with AUTO-07p's limit points (needs "
            "auto-07p and gfortran). Without --kappa, --d0, --from, --to: the three standard "
            "cases, each with its own model; with any of them: one case, with --model.",
    compute=compute,
    plot=plot,
    accuracy="measured: lambda0 agrees to <= 3.1e-9 (relative) and the tip height to <= 1e-4 "
             "nm on every fold of the standard cases at tol 1e-4 (the project's folds are solved "
             "tight at the fold: within 5e-9 of a trace at tol 1e-7); judged at 1e-7, also "
             "with --quick.",
    options=(
        Option("kappa", "float", None, "Bending rigidity (pN nm) of one case [default: the "
               "three standard cases].", bounds=(0.0, None)),
        Option("d0", "float", None, "Coat curvature D0 (1/nm) of one case [default: the "
               "three standard cases].", bounds=(0.0, None)),
        Option("lo", "float", None, "Low end of the lambda0 range (pN/nm) [default: 0.005].",
               cli_name="--from"),
        Option("hi", "float", None, "High end of the lambda0 range (pN/nm) [default: 0.1].",
               cli_name="--to"),
    ),
    in_all=False,
    sparse=FOLD_COLUMNS,
    report=report,
    json_result="result",
    failure=failure,
    check=check,
    record={"result": obj(agree=BOOLEAN, rtol=NUMBER, table=STRING,
                          cases=array(obj(case=STRING, agrees=BOOLEAN)))},
)
