"""Fig 6 (snapthrough): the dome-to-tube transition in lambda0 and in kappa.

Coat 37,700 nm^2, D0 0.015 1/nm. Panels: (a) shapes either side of the transition on
decreasing lambda0 at kappa = 168 pN nm; (b) length and (c) E against lambda0 for several kappa;
(d) shapes either side of the transition on increasing kappa at lambda0 = 0.01 pN/nm; (e) length
and (f) E against kappa for several lambda0 (low: long tubes, high: domes, between: the
transition). Every curve is traced through its folds (tip-height control) and drawn with its
unstable branch dashed; the points on top come from a natural warm-started sweep in the paper's
direction (lambda0 decreasing, kappa increasing).

Where the curve folds (the variational model), (a)/(d) show the dome at the fold and the tube
the sweep jumps to; where it does not (the published model at D0 = 0.015), the states at the
ends of the paper's brackets of the transition (lambda0 0.023 / 0.017 pN/nm at kappa 168;
kappa 77.7 / 88.2 pN nm at lambda0 0.01), dome side first. Stability is the fold rule's; the
published states are not equilibria of the energy (docs/model.md, section 8).
kappa enters the dimensionless problem only through lambda0 R0^2 / kappa, so at fixed D0 and coat
all of these curves are one curve in that variable: a fold in kappa exists at some lambda0 exactly
when the lambda0 curve folds (the sidecar checks this on the computed curves).
"""

from __future__ import annotations

import numpy as np

from .. import drawing, paper
from ..branches import behaviour
from ..model import Params
from ..parameters import parameter
from ..pipeline import FigureData, FigureSpec, RunConfig
from ..rows import concat_shapes, jump_shape_rows, tidy
from ..series import Series, jump_reading, jump_states, run_series, shape_note

COAT, D0 = 37700.0, 0.015
LAMBDA_RANGE = (0.001, 0.1)  # pN/nm
KAPPA_RANGE = (21.0, 336.0)  # pN nm
KAPPAS, QUICK_KAPPAS = (42.0, 84.0, 168.0, 336.0), (42.0, 168.0)
LAMBDAS, QUICK_LAMBDAS = (0.001, 0.01, 0.02, 0.1), (0.001, 0.01, 0.1)
SHAPE_KAPPA, SHAPE_LAMBDA = 168.0, 0.01
#: The paper's brackets of the transition (replicate.paper): lambda0 (pN/nm) on decreasing
#: lambda0 (kappa unstated; here 168 pN nm), and kappa (pN nm) on increasing kappa at lambda0
#: 0.01 pN/nm. Where a curve does not fold, panels (a, d) show the states at the bracket ends.
LAMBDA0_BRACKET, KAPPA_BRACKET = paper.LAMBDA0_BRACKET, paper.KAPPA_BRACKET


def compute(cfg: RunConfig) -> FigureData:
    base = Params(coat_area=COAT, d0=D0, model=cfg.model)
    n = 7 if cfg.quick else 17
    lam_sweep = np.geomspace(LAMBDA_RANGE[1], LAMBDA_RANGE[0], n)  # decreasing
    kap_sweep = np.geomspace(*KAPPA_RANGE, n)  # increasing
    rows, shapes, meta_series = [], [], []
    found: dict[str, Series] = {}
    for k in QUICK_KAPPAS if cfg.quick else KAPPAS:
        s = run_series(base.with_(kappa=k), "lambda0", *LAMBDA_RANGE, lam_sweep,
                              cfg.settings, "bc", parameter("kappa").legend(k))
        found[f"kappa={k:g}"] = s
    for lam in QUICK_LAMBDAS if cfg.quick else LAMBDAS:
        s = run_series(base.with_(lambda0=lam), "kappa", *KAPPA_RANGE, kap_sweep,
                              cfg.settings, "ef", parameter("lambda0").legend(lam))
        found[f"lambda0={lam:g}"] = s
    for s in found.values():
        rows += s.rows()
        meta_series.append(s.meta())
    readings = {}
    for panel, key, param, bracket in (
            ("a", f"kappa={SHAPE_KAPPA:g}", "lambda0", LAMBDA0_BRACKET),
            ("d", f"lambda0={SHAPE_LAMBDA:g}", "kappa", KAPPA_BRACKET)):
        an = found[key].analysis
        states = jump_states(an, cfg.settings, bracket=bracket)
        shapes.append(jump_shape_rows(states, panel, param,
                                             shape_note(an, bracket=bracket),
                                             200 if cfg.quick else 400))
        readings[param] = {"at": key, "paper_bracket": list(bracket),
                           **jump_reading(an, states)}
    meta = {
        "conditions": {"coat_area_nm2": COAT, "d0_per_nm": D0, "model": cfg.model},
        "sweeps": {"lambda0": "decreasing, log-spaced 0.1 -> 0.001 pN/nm",
                   "kappa": "increasing, log-spaced 21 -> 336 pN nm", "points": n},
        "transition_lambda0_at_kappa_168": readings["lambda0"],
        "transition_kappa_at_lambda0_0.01": readings["kappa"],
        "lambda_tilde_of_transitions": lambda_tilde_check(found),
        "series": meta_series,
    }
    return FigureData(tidy(rows), meta, {"shapes": concat_shapes(shapes)})


def lambda_tilde_check(found: dict[str, Series]) -> dict:
    """The transition of every curve in lambda_tilde = lambda0 R0^2 / kappa: one curve, so the
    values must agree (spread = max - min, relative to the mean)."""
    values = {}
    for key, s in found.items():
        t = s.analysis.transition
        if t is None or behaviour(s.analysis) not in ("snapthrough", "continuous"):
            continue
        p = s.analysis.problem.at(t.value)
        values[key] = {"lambda_tilde": p.lambda_tilde, "kind": t.kind}
    lt = np.array([v["lambda_tilde"] for v in values.values()])
    spread = float((lt.max() - lt.min()) / lt.mean()) if lt.size else None
    return {"per_curve": values, "relative_spread": spread}


def plot(data: FigureData):
    model = data.meta.get("conditions", {}).get("model", "")
    return drawing.transition_figure(
        data, [("a", r"decreasing $\lambda_0$, " + drawing.value("kappa", 168.0), "bc",
                r"$\lambda_0$ swept at several $\kappa$"),
               ("d", r"increasing $\kappa$, " + drawing.value("lambda0", 0.01), "ef",
                r"$\kappa$ swept at several $\lambda_0$")], log_x=True,
        title="Fig 6: " + drawing.fixed({"coat_area": COAT, "d0": D0}, model)
              + r"; sweep points: $\lambda_0$ decreasing (▼), $\kappa$ increasing (▲)")


SPEC = FigureSpec(
    name="fig6",
    alias="snapthrough",
    title="Fig 6: snapthrough in lambda0 and kappa",
    summary="Snapthrough in lambda0 and kappa (coat 37,700 nm^2, D0 0.015): shapes either side "
            "of the transition, l and E against lambda0 (several kappa) and kappa (several "
            "lambda0), traced curves with folds under natural-sweep points.",
    compute=compute,
    plot=plot,
    accuracy="Lengths and energies to ~1e-4 relative at the default tol 1e-4 (1e-3 with "
             "--quick). Folds are solved on the extended (fold) BVP and then at their tip "
             "height at tol 1e-6: fold values within 1e-8 of a trace at tol 1e-7 (tests/"
             "test_continuation.py), at --quick too. Steepest points come "
             "from a cubic spline of the parameter against length on the traced points "
             "(~6 nm apart): good to ~1e-3 relative where the curve turns; on a curve of "
             "tubes throughout (kappa at lambda0 0.001, 10 points) the slope's maximum is "
             "broad and its place moves with the sampling by ~5 % (86.0 or 90.1 pN nm).",
)
