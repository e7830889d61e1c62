"""Fig 7 (coat): the dome-to-tube transition in D0 and in the coat area (kappa 42, lambda0 0.01).

Panels: (a) shapes either side of the transition on increasing D0 (kappa = 42 pN nm, coat
37,700 nm^2); (b) length and (c) E against D0 for four kappa; (d) shapes either side of the
transition on increasing coat area at D0 = 0.017 1/nm, the paper's case (the one D0 for which
the paper reports a discontinuity in the coat area); (e) length and (f) E against the coat area
for several D0. Points: natural warm-started sweeps of increasing D0 / coat area (the paper's
direction). Curves: traced through the folds by tip-height control, unstable branch dashed (the
fold rule), folds marked.

Parameters. The paper has four kappa curves in (b, c); its list was not retrieved, and we read
them as kappa = 21, 42, 84, 168 pN nm (the doubling series of Table 2's 21-336 around the
reference 42). D0 runs over Table 2's 0.010-0.020 1/nm. The coat area runs over the paper's
coat areas 25,312-62,832 nm^2 (the lowest and highest of its Figs 3, 4); Table 2 gives
2.5e4-5e4 nm^2, so like Figs 3/4 this figure extends past it, to 62,832. The CSV's rows span
exactly these ranges (the traced curves are cut at the range ends, where a state is solved).

Every curve is traced over the whole range (D0 0.010-0.020 takes 50-90 traced points per
kappa). ``--quick`` traces each D0 curve only over a window around the jump its sweep shows
(``QUICK_D0_WINDOW`` either side), which the figure's caption states; the traced ranges are in
the sidecar (``d0_trace_windows_per_nm``), and the curve rows of (b, c) span them.
"""

from __future__ import annotations

import numpy as np

from .. import drawing, membrane
from ..branches import behaviour, unstable_length
from ..continuation import SweepPoint
from ..membrane import natural_sweep
from ..model import Params
from ..parameters import parameter
from ..pipeline import FigureData, FigureSpec, RunConfig
from ..rows import concat_shapes, jump_shape_rows, tidy
from ..series import Series, jump, jump_reading, jump_states, range_ends, run_series, shape_note

KAPPA, LAMBDA0 = 42.0, 0.01
D0_RANGE = (0.010, 0.020)  # 1/nm, Table 2
#: The paper's lowest and highest coat areas (Figs 3, 4), nm^2; Table 2 says 2.5e4-5e4.
COAT_RANGE = (25312.0, 62832.0)
#: Our reading of the paper's four kappa (pN nm) of (b, c): its list was not retrieved.
KAPPAS = QUICK_KAPPAS = (21.0, 42.0, 84.0, 168.0)
D0S, QUICK_D0S = (0.010, 0.0125, 0.015, 0.017), (0.010, 0.015, 0.017)
N_COATS, QUICK_N_COATS = 14, 10  # sweep values over COAT_RANGE, evenly spaced
SHAPE_KAPPA, SHAPE_D0 = 42.0, 0.017
#: Half width (1/nm) of the D0 window traced around the sweep's jump with --quick (the default
#: traces the whole range); D0_WINDOW: the window :mod:`replicate.studies` traces around a fold
#: pair of its variational curves.
D0_WINDOW, QUICK_D0_WINDOW = 0.0006, 0.0002
KAPPA_READING = ("kappa = 21, 42, 84, 168 pN nm: our reading of the paper's four kappa "
                 "curves (its list was not retrieved)")
COAT_NOTE = ("coat areas 25,312-62,832 nm^2, the paper's lowest and highest (Figs 3, 4); "
             "Table 2 gives 2.5e4-5e4 nm^2: like Figs 3/4 the figure extends to 62,832")


def d0_series(base: Params, cfg: RunConfig) -> tuple[Series, list[float]]:
    """Trace the curve over the whole range, then sweep D0 knowing it (``--quick``: sweep
    first, then trace over a window around the sweep's jump)."""
    values = d0_values(cfg.quick)
    start = base.with_(d0=values[0])
    if cfg.quick:
        visited, window = quick_window(start, values, cfg)
        an = membrane.curve(base, "d0", *window, cfg.settings)
        if any(v.state is not None and unstable_length(an, v.state.length_nm)
               for v in visited):  # a long step landed on the middle branch: redo with it
            visited = natural_sweep(start, "d0", values, cfg.settings, curve=an)
    else:  # the sweep jumps from the traced points, without marching across the folds
        window = list(D0_RANGE)
        an = membrane.curve(base, "d0", *window, cfg.settings)
        visited = natural_sweep(start, "d0", values, cfg.settings, curve=an)
    return Series(parameter("kappa").legend(base.kappa), "bc", an, tuple(visited),
                  range_ends(an, cfg.settings)), window


def quick_window(start: Params, values: list[float], cfg: RunConfig
                 ) -> tuple[list[SweepPoint], list[float]]:
    """The D0 sweep without a curve (a failed step is solved cold; a landing on the unstable
    branch is found once the curve is traced) and the window (1/nm) around its jump that
    ``--quick`` traces."""
    visited = natural_sweep(start, "d0", values, cfg.settings)
    window = list(D0_RANGE)
    jmp = jump(visited)
    if jmp:
        centre = (jmp["value_before"], jmp["value_after"])
        window = [max(D0_RANGE[0], min(centre) - QUICK_D0_WINDOW),
                  min(D0_RANGE[1], max(centre) + QUICK_D0_WINDOW)]
    return visited, window


def d0_values(quick: bool) -> list[float]:
    """The D0 sweep over ``D0_RANGE`` (1/nm); quick: finer, so the traced window is narrower."""
    step = 0.0005 if quick else 0.001
    return [float(v) for v in np.round(np.arange(D0_RANGE[0], D0_RANGE[1] + step / 2, step), 6)]


def compute(cfg: RunConfig) -> FigureData:
    base = Params(kappa=KAPPA, lambda0=LAMBDA0, coat_area=37700.0, model=cfg.model)
    found: dict[str, Series] = {}
    windows = {}
    for k in QUICK_KAPPAS if cfg.quick else KAPPAS:
        found[f"kappa={k:g}"], windows[f"kappa={k:g}"] = d0_series(base.with_(kappa=k), cfg)
    coats = np.linspace(*COAT_RANGE, QUICK_N_COATS if cfg.quick else N_COATS).round(3)
    for d0 in QUICK_D0S if cfg.quick else D0S:
        found[f"d0={d0:g}"] = run_series(base.with_(d0=d0), "coat_area", *COAT_RANGE,
                                                coats, cfg.settings, "ef",
                                                parameter("d0").legend(d0))
    rows = [r for s in found.values() for r in s.rows()]
    shapes, readings = [], {}
    for panel, key, param in (("a", f"kappa={SHAPE_KAPPA:g}", "d0"),
                              ("d", f"d0={SHAPE_D0:g}", "coat_area")):
        an = found[key].analysis
        states = jump_states(an, cfg.settings, factor=1.03)
        shapes.append(jump_shape_rows(states, panel, param, shape_note(an, 1.03),
                                             200 if cfg.quick else 400))
        readings[param] = {"at": key, **jump_reading(an, states)}
    coat_folds = {k: behaviour(s.analysis) for k, s in found.items()
                  if k.startswith("d0=")}
    meta = {
        "conditions": {"kappa_pN_nm": KAPPA, "lambda0_pN_per_nm": LAMBDA0,
                       "coat_area_nm2 (D0 panels)": 37700.0, "model": cfg.model},
        "kappas": KAPPA_READING,
        "sweeps": {
            "d0": {"direction": "increasing", "range_per_nm": list(D0_RANGE),
                   "values_per_nm": d0_values(cfg.quick),
                   "note": "sweep rows span the range; curve rows span the trace window"},
            "coat_area": {"direction": "increasing", "range_nm2": list(COAT_RANGE),
                          "values_nm2": [float(c) for c in coats], "note": COAT_NOTE},
        },
        "d0_trace_windows_per_nm": windows,
        "transition_d0_at_kappa_42": readings["d0"],
        f"transition_coat_area_at_d0_{SHAPE_D0:g}": readings["coat_area"],
        "coat_area_behaviour_per_d0": coat_folds,
        "series": [s.meta() for s in found.values()],
    }
    return FigureData(tidy(rows), meta, {"shapes": concat_shapes(shapes)})


def plot(data: FigureData):
    model = data.meta.get("conditions", {}).get("model", "")
    return drawing.transition_figure(
        data, [("a", r"increasing $D_0$, " + drawing.value("kappa", SHAPE_KAPPA), "bc",
                r"$D_0$ swept at four $\kappa$ (our reading)"),
               ("d", r"increasing $a_\mathrm{coat}$, " + drawing.value("d0", SHAPE_D0), "ef",
                r"$a_\mathrm{coat}$ swept at several $D_0$, " + drawing.value("kappa", KAPPA))],
        log_x=False,
        title="Fig 7: " + drawing.fixed({"lambda0": LAMBDA0}, model) + "; (a-c) "
              + drawing.value("coat_area", 37700.0) + r"; sweep points: $D_0$ / $a_\mathrm{coat}$"
              " increasing (▲)")


SPEC = FigureSpec(
    name="fig7",
    alias="coat",
    title="Fig 7: snapthrough in D0 and coat area",
    summary="Snapthrough in D0 and in coat area (kappa 42, lambda0 0.01): shapes either side of "
            "the transition (coat area at D0 0.017), l and E against D0 (kappa 21, 42, 84, 168) "
            "and coat area 25,312-62,832 nm^2 (several D0), traced curves with folds under "
            "natural-sweep points.",
    compute=compute,
    plot=plot,
    accuracy="Lengths and energies to ~1e-4 relative at tol 1e-4 (1e-3 with --quick). Fold "
             "values are solved on the extended (fold) BVP and then at their tip height at tol "
             "1e-6: within 1e-8 (relative) of a trace at tol 1e-7 (measured <= 5e-9 for D0 and "
             "coat-area folds). With --quick the D0 curves are traced only in a window around "
             "the sweep's jump.",
)
