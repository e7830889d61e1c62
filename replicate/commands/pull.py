"""``replicate pull``: pull a tube out of the free state with a point force at the pole.

The force-extension curve f(l) at the user's parameters (:func:`replicate.pulling.pull`): from
the free state (the dome, or the flat membrane at D0 = 0) the tip height l is raised to
``--l-max`` (and lowered to ``--l-min`` when given) with the pole force solved for. Table
``data/pull.csv``: every traced state (l, f, G0, the landscape G0 - G0(free) in pN nm and kBT,
E, radius, edge tension and curvature). Sidecar: parameters, solver settings and ``result``
(the free states met, the peak force to pull a tube out of the dome, the Derenyi plateau and,
for the ``published`` model, the warning that its -L(0) is not the axial force).
"""

from __future__ import annotations

from .. import drawing
from ..parameters import NAMES
from ..pipeline import FigureData, FigureSpec, Option, RunConfig, physics_options, physics_params
from ..pulling import check_tip_heights, pull
from ..schemas import INTEGER, NUMBER, PARAMETERS_RECORD, STRING, array, nullable, obj
from ..solver import EDGES
from .landscape import NATURAL_EDGE

#: Default largest tip height (nm): well past the dome at the default parameters (l ~ 110 nm).
L_MAX_NM = 500.0


def compute(cfg: RunConfig) -> FigureData:
    params = physics_params(cfg)
    o = cfg.options
    r = pull(params, o["l_max"], l_min_nm=o.get("l_min"), settings=cfg.settings,
             edge=o["edge"])
    meta = {"parameters": params.as_dict(), "solver": cfg.settings.as_dict(), "edge": o["edge"],
            "result": r.summary()}
    return FigureData(r.table(), meta)


def check(cfg: RunConfig) -> None:
    """The parameters and the tip heights within the patch's reach, before any work."""
    check_tip_heights(physics_params(cfg), cfg.options["l_max"], cfg.options.get("l_min"))


def plot(data: FigureData):
    """f(l) with the peak, the free states and the Derenyi plateau; the landscape in kBT."""
    t, r, p = data.table, data.meta["result"], data.meta["parameters"]
    fig, axes = drawing.figure(1, 2, (9.0, 3.6))
    ax_f, ax_g = axes[0]
    ax_f.plot(t["length_nm"], t["force_pN"], color="k", label="$f(l)$")
    ax_f.axhline(r["plateau_pN"], color="C0", ls=":", label=r"$2\pi\sqrt{2\kappa\lambda_0}$")
    ax_f.axhline(r["plateau_tube_pN"], color="C2", ls="--", lw=0.8,
                 label="the same at the tube's tension")
    if r["peak_force_pN"] is not None:
        ax_f.plot(r["peak_length_nm"], r["peak_force_pN"], "v", color="C3",
                  label=f"peak {r['peak_force_pN']:.3g} pN")
    for z in r["free_states"]:
        ax_f.plot(z["length_nm"], 0.0, "o", mfc="white", color="C1")
    ax_f.axhline(0.0, color="0.6", lw=0.6)
    ax_f.set(xlabel=drawing.label("tip_height"), ylabel=drawing.label("force_pN"))
    ax_f.legend(loc="lower right")
    drawing.panel_title(ax_f, "force-extension")
    ax_g.plot(t["length_nm"], t["landscape_kBT"], color="k")
    ax_g.set(xlabel=drawing.label("tip_height"),
             ylabel=r"$G_0(l) - G_0(\mathrm{free})$ ($k_BT$)")
    drawing.panel_title(ax_g, "energy along the path")
    edge = NATURAL_EDGE if data.meta["edge"] == "natural" else f"{data.meta['edge']} edge"
    title = "Pulled tip: " + drawing.fixed({k: p[k] for k in NAMES}, p["model"]) + f"; {edge}"
    if r.get("warning"):
        title += "\nWARNING: " + drawing.wrap(r["warning"], 140)
    fig.suptitle(title, fontsize=8)
    drawing.place_legends(fig)
    return fig


def report(record: dict) -> str:
    r = record["result"]
    kinds = {"minimum": "G0 minimum", "maximum": "G0 maximum"}
    free = ", ".join(f"{kinds.get(z['kind'], z['kind'])} at {z['length_nm']:.2f} nm"
                     for z in r["free_states"])
    peak = ("none (f rises to l_max)" if r["peak_force_pN"] is None else
            f"{r['peak_force_pN']:.4g} pN at l = {r['peak_length_nm']:.1f} nm")
    warn = f"; WARNING: {r['warning']}" if r.get("warning") else ""
    return (f"pull: free states [{free or 'none'}]; peak force {peak}; max {r['max_force_pN']:.4g}"
            f" pN; plateau f0 = {r['plateau_pN']:.4g} pN ({r['plateau_tube_pN']:.4g} at the "
            f"tube's tension), f(l_max = {r['l_max_nm']:g} nm) = {r['force_at_l_max_pN']:.4g} pN; "
            f"{r['n_points']} points, {record['seconds']:.1f} s -> {record['outputs']['csv']}"
            + warn)


SPEC = FigureSpec(
    default_model="variational",
    name="pull",
    alias="",
    title="Force-extension curve of a tube pulled out",
    summary="Pull a tube out of the free state: the force-extension curve f(l) with the pole "
            "force solved for at prescribed tip height, the peak force, the Derenyi plateau "
            "2 pi sqrt(2 kappa lambda0): data/pull.csv, data/pull.json, figures/pull.png. "
            "Use --model variational for physical forces (published: -L(0) is not the axial "
            "force).",
    compute=compute,
    plot=plot,
    accuracy="f = dG0/dl to ~1e-5 relative (variational, natural edge); the peak is refined to "
             "1e-3 nm in l; a long bare tube's force equals 2 pi sqrt(2 kappa lambda_tube) to "
             "~1e-6 (docs/landscape.md).",
    options=(
        *physics_options(),
        Option("l_max", "float", L_MAX_NM, "Largest tip height l (nm); must exceed the free "
               "state's, and stay within the patch's reach (the length of a tube at lambda0 "
               "holding the whole patch: 3,473 nm at the defaults).", bounds=(0.0, None)),
        Option("l_min", "float", None, "Also trace down to this tip height (nm, below the free "
               "state's) [default: start at the free state]."),
        Option("edge", "choice", "natural", "Edge condition: 'natural' (radial traction = "
               "lambda0; f = dG0/dl) or 'tension' (lambda = lambda0 at the edge, the free "
               "problem's).", choices=EDGES),
    ),
    in_all=False,
    report=report,
    json_result="result",
    check=check,
    record={"parameters": PARAMETERS_RECORD, "edge": STRING,
            "result": obj({"warning": nullable(STRING)},
                          plateau_pN=NUMBER, plateau_tube_pN=NUMBER,
                          peak_force_pN=nullable(NUMBER), peak_length_nm=nullable(NUMBER),
                          max_force_pN=NUMBER, force_at_l_max_pN=NUMBER, l_max_nm=NUMBER,
                          n_points=INTEGER,
                          free_states=array(obj(kind=STRING, length_nm=NUMBER)))},
)
