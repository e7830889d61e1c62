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
Where AUTO-07p or gfortran is missing the command says so in one line and exits with status
1.
"""

from __future__ import annotations

import pandas as pd

from .. import drawing
from ..autocheck import CASES, LAMBDA_RANGE, Case, CrossCheck, auto_unavailable, cross_check
from ..model import Params
from ..parameters import parameter, value_range
from ..pipeline import FigureData, FigureError, FigureSpec, Option, RunConfig

#: The agreement asked for: every fold's lambda0 within this relative difference of AUTO's
#: (AUTO-07p's own accuracy at NTST 400, NCOL 4 is ~1e-9; the project's folds, solved tight at
#: the fold, are within 5e-9 of a trace at tol 1e-7 at the default tol 1e-4 and at --quick's
#: 1e-3 alike: measured 1.8e-9 ... 3.1e-9 against AUTO at either).
RTOL = 1e-7
#: The same for ``--quick`` (its folds are solved tight too: the tolerance its settings meet).
QUICK_RTOL = 1e-7


def rtol_of(cfg: RunConfig) -> float:
    """The agreement a run is judged at: :data:`QUICK_RTOL` with ``--quick``, else
    :data:`RTOL`."""
    return QUICK_RTOL if cfg.quick else RTOL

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
    rtol = rtol_of(cfg)
    for case in cases(cfg):
        check = cross_check(case.base, case.lo, case.hi, cfg.settings)
        table += rows(case, check, rtol)
        summaries.append({"case": case.name, "agrees": check.agrees(rtol),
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
    result = {"rtol": rtol, "rtol_reason": why,
              "agree": all(s["agrees"] for s in summaries), "cases": summaries,
              "table": table_text(df)}
    return FigureData(df, {"solver": cfg.settings.as_dict(), "result": result})


def table_text(df: pd.DataFrame) -> str:
    """The comparison as fixed-width text (one line per fold; no run times, so that the text
    and the figure are the same on every run)."""
    lines = ["lambda0 in pN/nm, tip height l in nm",
             f"{'case':<22} {'fold':>4} {'project lambda0':>16} {'AUTO lambda0':>14} "
             f"{'rel diff':>9} {'l project':>10} {'l AUTO':>9}"]
    for _, r in df.iterrows():
        if r["fold"] == "none":
            nums = (f"{'no fold':>16} {'no LP' if r['auto_limit_points'] == 0 else 'LP!':>14} "
                    f"{'':>9} {'':>10} {'':>9}")
        else:
            nums = (f"{r['project_lambda0_pN_per_nm']:>16.9f} {r['auto_lambda0_pN_per_nm']:>14.9f} "
                    f"{r['rel_diff']:>9.1e} {r['project_length_nm']:>10.3f} "
                    f"{r['auto_length_nm']:>9.3f}")
        lines.append(f"{r['case']:<22} {r['fold']:>4} {nums}")
    return "\n".join(lines)


def plot(data: FigureData):
    """The comparison as a table figure."""
    df = data.table
    fig, axes = drawing.figure(1, 1, (6.5, 0.4 + 0.15 * (len(df) + 2)))
    ax = axes[0, 0]
    ax.axis("off")
    ax.set_title("", loc="left")
    ok = data.meta["result"]["agree"]
    verdict = (f"AUTO-07p vs replicate: {'agree' if ok else 'DISAGREE'} to "
               f"{data.meta['result']['rtol']:g} (relative lambda0 at every fold)")
    ax.text(0.0, 1.0, f"{verdict}\n\n{table_text(df)}", family="monospace", fontsize=6.5,
            va="top", transform=ax.transAxes)
    return fig


def report(record: dict) -> str:
    r = record["result"]
    verdict = "all agree" if r["agree"] else "DISAGREE"
    times = "\n".join(f"{c['case']:<22} run time: project {c['project_seconds']:.2f} s, "
                      f"AUTO {c['auto_seconds']:.2f} s; CPU: project "
                      f"{c.get('project_cpu_seconds', float('nan')):.2f} s, AUTO "
                      f"{c.get('auto_cpu_seconds', float('nan')):.2f} s" for c in r["cases"])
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
)
