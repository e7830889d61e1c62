"""``replicate continue``: the whole solution curve in one parameter, traced through its folds.

Table ``data/continue_<param>.csv``: every traced point (the refined fold states included,
labelled ``fold``) with length, radius, E, E/kappa, grand potential, stability (fold rule) and,
with ``--stability``, the smallest eigenvalue of the second variation. Sidecar: folds,
transition, bistable window, Maxwell point, and whether the trace reached the end of the range
(``complete``; if not, ``stopped_at`` and ``reason``, also in ``--json``). A trace that stops
short is an error (exit 1, nothing written) unless ``--allow-partial``, which writes it and says
so on stderr.
"""

from __future__ import annotations

from .. import drawing, membrane, output
from ..parameters import NAMES, parameter, value_range
from ..pipeline import (
    FigureData,
    FigureError,
    FigureSpec,
    Option,
    RunConfig,
    physics_options,
    physics_params,
)
from ..rows import curve_summary, curve_table
from ..schemas import BOOLEAN, INTEGER, NUMBER, STRING, array, nullable, obj


def trace_range(cfg: RunConfig) -> tuple[float, float]:
    """The range of the traced parameter (--from, --to; default the paper's), checked at the
    other parameters (ParameterError): the spec's check, before any work, and compute's."""
    return value_range(cfg.options["param"], cfg.options.get("lo"), cfg.options.get("hi"),
                       physics_params(cfg), ("--from", "--to"))


def compute(cfg: RunConfig) -> FigureData:
    param, base = cfg.options["param"], physics_params(cfg)
    lo, hi = trace_range(cfg)
    an = membrane.curve(base, param, lo, hi, cfg.settings, stability=cfg.options["stability"])
    summary = curve_summary(an)
    stopped = None if an.branch.complete else an.branch.points[-1].value
    unit = parameter(param).unit
    why = "" if an.branch.complete else (
        f"the trace stopped short of the range at {param} = {stopped:.6g} {unit} "
        f"({an.branch.stop_reason}; range {lo:g}..{hi:g} {unit})")
    if why and not cfg.options.get("allow_partial"):
        raise FigureError(f"{why}; --allow-partial keeps the partial curve")
    # --json prints ``result``: what the curve does; the curve itself, every traced point with
    # its stability, is the table (``curve_csv``, relative to --out)
    meta = {"parameters": base.as_dict(), "range": [lo, hi], "solver": cfg.settings.as_dict(),
            "result": {**summary, "model": base.model, "stopped_at": stopped,
                       "reason": an.branch.stop_reason if why else "",
                       "curve_csv": f"data/continue_{param}.csv"},
            "warnings": [why] if why else []}
    return FigureData(curve_table(an), meta)


def plot(data: FigureData):
    """Length and E/kappa against the parameter: stable solid, unstable dashed, folds marked;
    the title says what is held fixed and the model."""
    df, result, p = data.table, data.meta["result"], data.meta["parameters"]
    q = parameter(result["param"])
    fig, axes = drawing.figure(1, 2, (8.4, 3.4))
    folds = df[df["branch"] == "fold"]
    for ax, ycol in ((axes[0, 0], "length_nm"), (axes[0, 1], "energy_over_kappa")):
        drawing.draw_curve(ax, df[q.column].to_numpy(), df[ycol].to_numpy(),
                          df["stable"].to_numpy(bool), color="k",
                          label="traced curve (dashed: unstable)")
        if not folds.empty:
            ax.plot(folds[q.column], folds[ycol], "o", color="C3", ms=4, label="fold")
        t = result["transition"]
        if t is not None and t["kind"] == "steepest":
            ax.axvline(t["value"], color="C0", ls=":", label="steepest change")
        if result["maxwell"] is not None:
            ax.axvline(result["maxwell"], color="C2", ls="-.", label="Maxwell point")
        ax.set_xlabel(q.label)
        ax.set_ylabel(drawing.label(ycol))
        drawing.panel_title(ax, f"traced in {q.tex}")
        if q.log:
            ax.set_xscale("log")
    axes[0, 0].legend()
    fig.suptitle("Solution curve: " + drawing.fixed(
        {k: p[k] for k in NAMES if k != result["param"]}, p["model"]) + "\n"
        + drawing.stability_note([p["model"]]), fontsize=8)
    drawing.place_legends(fig, shared=[axes[0]])
    return fig


def report(record: dict) -> str:
    r = record["result"]
    folds = ", ".join(f"{f['value']:.6g} (l = {output.number_text(f['length_nm'], 1)} nm)"
                      for f in r["folds"])
    t, m = r["transition"], r["maxwell"]
    transition = "none in range" if t is None else f"{t['value']:.6g} ({t['kind']})"
    partial = "" if r["complete"] else f"; INCOMPLETE: {r['stop_reason']}"
    return (f"{r['param']}: folds [{folds or 'none'}]; transition {transition}; "
            f"Maxwell {'none' if m is None else f'{m:.6g}'}; {r['n_points']} points, "
            f"{r['n_solves']} solves, {record['seconds']:.1f} s -> {record['outputs']['csv']}"
            + partial)


SPEC = FigureSpec(
    name="continue",
    alias="",
    title="The whole solution curve in one parameter",
    summary="Trace the whole solution curve in one parameter through its folds (tip-height "
            "control): data/continue_<param>.csv (every point), data/continue_<param>.json "
            "(folds, transition, bistable window, Maxwell point), figures/continue_<param>.png.",
    compute=compute,
    plot=plot,
    accuracy="fold values within 1e-8 (relative) of a trace at tol 1e-7, at tol 1e-4 and "
             "--quick's 1e-3 alike (each fold solved on the extended BVP, then at its tip height "
             "at tol 1e-6; measured <= 5e-9; AUTO-07p agrees to <= 3.1e-9); steepest points "
             "~1e-3 relative; the second variation (--stability) at the ends of each segment "
             "between folds, from the exact Hessian of the discretised energy.",
    options=(
        Option("param", "choice", "lambda0", "Parameter to continue in.", choices=NAMES),
        Option("lo", "float", None, "Low end of the range (units of the parameter) "
               "[default: the paper's range].", cli_name="--from"),
        Option("hi", "float", None, "High end of the range (units of the parameter) "
               "[default: the paper's range].", cli_name="--to"),
        *physics_options(),
        Option("stability", "flag", True, "Also compute the second variation of the energy "
               "(its smallest eigenvalue) at the ends of each segment between folds, bisected "
               "where they differ in sign (--no-stability: skip it).",
               cli_name="--stability/--no-stability"),
        Option("allow_partial", "flag", False, "Keep a curve that stopped short of the range "
               "(otherwise an error, exit status 1)."),
    ),
    in_all=False,
    output_name=lambda cfg: f"continue_{cfg.options['param']}",
    sparse=("second_variation_min",),
    report=report,
    json_result="result",
    check=trace_range,
    record={"result": obj(
        param=STRING, complete=BOOLEAN, n_points=INTEGER, n_solves=INTEGER,
        maxwell=nullable(NUMBER),
        transition=nullable(obj(value=NUMBER, kind=STRING)),
        folds=array(obj(value=NUMBER, length_nm=nullable(NUMBER))))},
)
