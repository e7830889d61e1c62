"""``replicate folds``: the phase boundary of the snapthrough in two parameters.

The folds of the one-parameter curves in ``--param`` (p1) are followed as ``--second`` (p2)
varies, by continuation of the extended fold BVP (:func:`replicate.foldcurve.fold_curve`): each
point is an exact fold, not a grid line's refined one, and the cusp where a fold pair is born
is a point of the curve.

Table ``data/folds_<p1>_<p2>.csv``: one row per point in order along each fold, ``fold``
naming which fold of the pair (``lower`` / ``upper`` by tip height; ``fold1``, ... when a curve
has one or more than two), the four parameters with units, tip height ``length_nm``,
``energy_pN_nm``, ``radius_nm``, ``energy_over_kappa`` and ``cusp`` (True on the cusp point,
which ends both folds and so appears under each). No fold in the range: the table is empty,
with these columns, the sidecar and the final line say so, and the exit status is 0.
Sidecar ``result``: folds found, cusp(s), solves, wall and CPU time, and how the curve was
computed (``message``). Figure: the fold curves in the (p1, p2) plane with the bistable region
between them shaded and the cusp marked, and the tip height along each fold.
"""

from __future__ import annotations

import numpy as np

from .. import drawing
from ..foldcurve import fold_curve
from ..model import ParameterError
from ..parameters import NAMES, Parameter, parameter, value_range
from ..pipeline import (
    FigureData,
    FigureSpec,
    Option,
    RunConfig,
    physics_options,
    physics_params,
)
from ..schemas import BOOLEAN, INTEGER, NUMBER, OBJECT, STRING, array, obj


def ranges(cfg: RunConfig) -> tuple[tuple[float, float], tuple[float, float]]:
    """The ranges of --second and of --param, checked at the other parameters
    (ParameterError): the spec's check, before any work, and compute's."""
    o = cfg.options
    p1, p2 = o["param"], o["second"]
    if p1 == p2:
        raise ParameterError(f"--second must differ from --param (both {p1})")
    base = physics_params(cfg)
    return (value_range(p2, o.get("lo"), o.get("hi"), base, ("--from", "--to")),
            value_range(p1, o.get("param_lo"), o.get("param_hi"), base,
                        ("--param-from", "--param-to")))


def compute(cfg: RunConfig) -> FigureData:
    o = cfg.options
    p1, p2 = o["param"], o["second"]
    base = physics_params(cfg)
    second, first = ranges(cfg)
    fc = fold_curve(base, p1, p2, second, cfg.settings, first)
    result = {**fc.summary(), "model": base.model, "found": fc.has_folds}
    meta = {"parameters": base.as_dict(), "solver": cfg.settings.as_dict(), "result": result}
    return FigureData(fc.table, meta)



def plot(data: FigureData):
    """(a) the fold curves in the (p1, p2) plane, bistable region between them, cusp marked;
    (b) the tip height along each fold against p2. The title says what is held fixed (so a
    cusp can be compared with Fig 8's: lambda0 enters only as lambda0 R0^2 / kappa)."""
    df, r, p = data.table, data.meta["result"], data.meta["parameters"]
    q1, q2 = parameter(r["p1"]), parameter(r["p2"])
    fig, axes = drawing.figure(1, 2, (8.4, 3.6))
    plane, height = axes[0, 0], axes[0, 1]
    if df.empty:
        for ax in (plane, height):
            ax.text(0.5, 0.5, "no fold in this range", transform=ax.transAxes, ha="center")
    folds = sorted(dict.fromkeys(df["fold"]), key=lambda n: (n != "lower", n != "upper", n)) \
        if not df.empty else []
    colors = {name: f"C{i}" for i, name in enumerate(folds)}
    cusp = df[df["cusp"]] if not df.empty else df
    cusp_text = "" if cusp.empty else drawing.value(r["p2"], float(cusp[q2.column].iloc[0]))
    if folds:
        drawing.draw_folds(plane, df, q1.column, q2.column, q2.log, colors=colors,
                           cusp_label=f"cusp, {cusp_text}")
    for name in folds:
        g = df[df["fold"] == name]
        height.plot(g[q2.column], g["length_nm"], "-", color=colors[name], lw=1.3,
                    label=f"{name} fold")
    if not cusp.empty:
        height.plot(cusp[q2.column], cusp["length_nm"], "*", color="w", mec="k", ms=10,
                    zorder=5, label="cusp")
    p1_lo, p1_hi = _zoom(df[q1.column].to_numpy(float), r["p1_range"], q1.log)
    p2_lo, p2_hi = r["p2_range"]
    plane.set_xlim(p1_lo, p1_hi)
    plane.set_ylim(p2_lo, p2_hi)
    height.set_xlim(p2_lo, p2_hi)
    _scale(plane, "x", q1, p1_lo, p1_hi)
    _scale(plane, "y", q2, p2_lo, p2_hi)
    _scale(height, "x", q2, p2_lo, p2_hi)
    plane.set_xlabel(q1.label)
    plane.set_ylabel(q2.label)
    height.set_xlabel(q2.label)
    height.set_ylabel(drawing.label("tip_height") + " at the fold")
    if folds:
        plane.legend()
        height.legend()
    drawing.panel_title(plane, f"folds in {q1.tex}")
    drawing.panel_title(height, "tip height along the folds")
    held = {k: p[k] for k in NAMES if k not in (r["p1"], r["p2"])}
    note = ""
    if "lambda0" in (r["p1"], r["p2"]) and "kappa" in held:
        note = (r"; $\lambda_0$ enters as $\lambda_0 R_0^2/\kappa$: at $\kappa$ = 42 pN nm "
                r"(Fig 8 g-i) the same folds lie at $\lambda_0 \times$ "
                f"{42 / held['kappa']:.3g}")
    fig.suptitle("Fold curves: " + drawing.fixed(held, r["model"]) + note, fontsize=8)
    drawing.place_legends(fig)
    return fig


def _scale(ax, which: str, q: Parameter, lo: float, hi: float) -> None:
    """Axis ``which`` (x or y) over [lo, hi] of parameter ``q``: linear, or logarithmic where
    the registry says so, with plain-number ticks: doubling ones (21, 42, ... pN nm) when it
    spans the paper's range and that is short (< 50x), else at 1, 2, 3, 4, 5, 6, 8 per decade."""
    from matplotlib.ticker import LogLocator

    getattr(ax, f"set_{which}scale")("log" if q.log else "linear")
    if not q.log:
        return
    if (lo, hi) == tuple(q.paper_range) and hi / lo < 50:
        drawing.paper_ticks(ax, which, [t for t in drawing.ticks(lo, hi) if lo <= t <= hi])
    else:
        ticks = LogLocator(subs=(1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0)).tick_values(lo, hi)
        drawing.paper_ticks(ax, which, [float(f"{t:.3g}") for t in ticks if lo <= t <= hi])


def _zoom(x: np.ndarray, box: list[float], log: bool, pad: float = 0.08) -> tuple[float, float]:
    """Axis limits around the values ``x`` (padded by ``pad`` of their span, on a log scale
    when ``log``), within ``box``; ``box`` itself without values."""
    if x.size == 0:
        return box[0], box[1]
    f = np.log if log else (lambda v: v)
    g = np.exp if log else (lambda v: v)
    lo, hi = f(x.min()), f(x.max())
    span = max(hi - lo, 0.05 * abs(hi) if not log else 0.05)
    return max(box[0], float(g(lo - pad * span))), min(box[1], float(g(hi + pad * span)))




def report(record: dict) -> str:
    r = record["result"]
    where = record["outputs"]["csv"]
    took = f"{r['n_solves']} solves, {record['seconds']:.1f} s -> {where}"
    if not r["found"]:
        return f"{record['figure']}: no fold in this range ({r['message']}); {took}"
    q1, q2 = parameter(r["p1"]), parameter(r["p2"])
    cusps = "; ".join(f"cusp {q2.symbol} = {c[q2.column]:.7g} {q2.unit} at {q1.symbol} = "
                      f"{c[q1.column]:.6g} {q1.unit}" for c in r["cusps"]) or "no cusp"
    return (f"{record['figure']}: folds {', '.join(r['folds'])} ({r['n_points']} points); "
            f"{cusps}; {took}")


SPEC = FigureSpec(
    name="folds",
    alias="",
    title="Fold curves and cusp in two parameters",
    summary="Fold curves (the snapthrough's phase boundary) in two parameters by fold "
            "continuation, with the cusp: data/folds_<param>_<second>.csv (one row per point), "
            "data/folds_<param>_<second>.json, figures/folds_<param>_<second>.png.",
    compute=compute,
    plot=plot,
    accuracy="fold values within 1e-8 (relative) of the tight fold at that --second (every "
             "point solved again at its tip height at tol 1e-6), tip heights within "
             "1e-3 nm, as the one-parameter trace's folds; the cusp from three tight solves "
             "0.05 nm apart and one at their vertex: within 3e-10 of a search at tol 1e-7.",
    options=(
        Option("param", "choice", "lambda0", "Parameter whose folds are followed (x axis).",
               choices=NAMES),
        Option("second", "choice", "d0", "Parameter varied along the fold curves (y axis).",
               choices=NAMES),
        Option("lo", "float", None, "Low end of the range of --second (its units) "
               "[default: the paper's range].", cli_name="--from"),
        Option("hi", "float", None, "High end of the range of --second (its units) "
               "[default: the paper's range].", cli_name="--to"),
        Option("param_lo", "float", None, "Low end of the range of --param (its units), where "
               "the folds are searched and the curves clipped [default: the paper's range].",
               cli_name="--param-from"),
        Option("param_hi", "float", None, "High end of the range of --param (its units) "
               "[default: the paper's range].", cli_name="--param-to"),
        *physics_options(),
    ),
    in_all=False,
    output_name=lambda cfg: f"folds_{cfg.options['param']}_{cfg.options['second']}",
    report=report,
    json_result="result",
    check=ranges,
    record={"result": obj(p1=STRING, p2=STRING, model=STRING, found=BOOLEAN,
                          n_solves=INTEGER, message=STRING, folds=array(STRING),
                          cusps=array(OBJECT), p1_range=array(NUMBER, 2),
                          p2_range=array(NUMBER, 2), n_points=INTEGER)},
)
