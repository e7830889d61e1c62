"""Fig S1 (hysteresis): forward and backward natural sweeps of lambda0 across the snapthrough.

D0 = 0.017 1/nm, kappa = 168 pN nm, two coat areas. For each coat the curve l(lambda0) is traced
through its folds first; then two natural warm-started sweeps run over the same values, forward
(lambda0 increasing, from the tube) and backward (decreasing, from the dome), each point warm-
started from the previous one. Coarse log spacing elsewhere, a fine uniform step
(``FINE_STEP``) across the fold pair, so each direction jumps within one fine step past the fold
where its branch ends: forward at the upper fold (the end of the tube branch), backward at the
lower fold (the end of the dome branch). The sidecar checks that both jumps fall inside the fold
pair and that forward jumps above backward. A step that fails past a fold jumps to the other
stable branch (:func:`replicate.membrane.natural_sweep`), flagged ``restarted``.
"""

from __future__ import annotations

import numpy as np

from .. import drawing, membrane
from ..membrane import natural_sweep
from ..model import Params
from ..parameters import parameter
from ..pipeline import FigureData, FigureSpec, RunConfig
from ..rows import curve_rows, curve_summary, sweep_rows, tidy
from ..series import jump, range_ends, start_guess

KAPPA, D0 = 168.0, 0.017
COATS, QUICK_COATS = (37700.0, 62832.0), (37700.0,)
LAMBDA_RANGE = (0.001, 0.1)  # pN/nm
FINE_STEP, QUICK_FINE_STEP = 1e-4, 2e-4  # pN/nm, across the fold pair
MARGIN = 1e-3  # pN/nm: the fine grid extends this far either side of the fold pair
PANELS = ("ab", "cd")


def grid(an, quick: bool) -> list[float]:
    """Increasing lambda0 values: log-spaced over the range plus the fine grid over the fold
    pair (or around the steepest point when the curve does not fold)."""
    coarse = np.geomspace(*LAMBDA_RANGE, 9 if quick else 17)
    step = QUICK_FINE_STEP if quick else FINE_STEP
    if an.bistable is not None:
        lo, hi = an.bistable
    elif an.transition is not None:
        lo = hi = an.transition.value
    else:
        return [float(v) for v in coarse]
    fine = np.arange(np.floor((lo - MARGIN) / step) * step, hi + MARGIN + step / 2, step)
    return sorted(set(np.round(np.concatenate([coarse, fine]), 7).tolist()))


def check(an, forward: dict | None, backward: dict | None) -> dict:
    """Where each direction jumps against the fold pair (values in pN/nm)."""
    out = {"fold_pair": list(an.bistable) if an.bistable else None,
           "forward_jump": forward, "backward_jump": backward}
    if an.bistable is None or forward is None or backward is None:
        out["consistent"] = None
        return out
    lo, hi = an.bistable
    out["forward_inside"] = bool(lo <= forward["value_before"] <= hi < forward["value_after"])
    out["backward_inside"] = bool(backward["value_after"] < lo <= backward["value_before"] <= hi)
    out["forward_above_backward"] = bool(forward["value_before"] > backward["value_before"])
    out["hysteresis_window"] = [backward["value_before"], forward["value_before"]]
    out["consistent"] = out["forward_inside"] and out["backward_inside"] \
        and out["forward_above_backward"]
    return out


def compute(cfg: RunConfig) -> FigureData:
    rows, per_coat = [], []
    for panel, coat in zip(PANELS, QUICK_COATS if cfg.quick else COATS, strict=False):
        base = Params(kappa=KAPPA, d0=D0, coat_area=coat, model=cfg.model)
        an = membrane.curve(base, "lambda0", *LAMBDA_RANGE, cfg.settings)
        values = grid(an, cfg.quick)
        rows += curve_rows(an, panel, "traced curve", range_ends(an, cfg.settings))
        jumps = {}
        for name, vals in (("forward", values), ("backward", values[::-1])):
            points = natural_sweep(base, "lambda0", vals, cfg.settings,
                                  start_guess(an, vals), an)
            rows += sweep_rows(points, base, "lambda0", panel, f"{name} sweep", an)
            jumps[name] = jump(points)
            jumps[f"{name}_restarted"] = sum(p.restarted for p in points)
            jumps[f"{name}_failed"] = sum(not p.converged for p in points)
        per_coat.append({"panel": panel, "coat_area_nm2": coat, "curve": curve_summary(an),
                         "n_sweep_values": len(values),
                         "fine_step_pN_per_nm": QUICK_FINE_STEP if cfg.quick else FINE_STEP,
                         **check(an, jumps["forward"], jumps["backward"]),
                         **{k: v for k, v in jumps.items() if k.endswith(("_restarted",
                                                                          "_failed"))}})
    meta = {"conditions": {"kappa_pN_nm": KAPPA, "d0_per_nm": D0, "model": cfg.model},
            "coats": per_coat}
    return FigureData(tidy(rows), meta)


def _window(table, panel: str) -> tuple[float, float] | None:
    f = table[(table["panel"] == panel) & (table["kind"] == "fold")]
    if f.empty:
        return None
    v = f[parameter("lambda0").column].astype(float)
    return float(v.min()), float(v.max())


#: Lower-left corners (axes fractions) an inset may take, in order of preference.
INSET_CORNERS = ((0.10, 0.10), (0.10, 0.58), (0.58, 0.58), (0.58, 0.10), (0.34, 0.58),
                 (0.34, 0.10))
INSET_SIZE = (0.38, 0.36)


def plot(data: FigureData):
    t = data.table
    panels = [p for p in PANELS if (t["panel"] == p).any()]
    fig, axes = drawing.figure(len(panels), 2, (9.0, 3.6 * len(panels)))
    markers = {1: "^", -1: "v", 0: "o"}
    x = parameter("lambda0").column
    drawn: set[str] = set()
    for row, panel in enumerate(panels):
        coat = float(t.loc[t["panel"] == panel, parameter("coat_area").column].iloc[0])
        win = _window(t, panel)
        for col, y in enumerate(("length_nm", "energy_pN_nm")):
            ax = axes[row, col]
            drawn |= drawing.curve_panel(ax, t, panel, y, log_x=True, markers=markers,
                                         legend_loc=None)
            drawing.panel_title(ax, drawing.value("coat_area", coat))
            if win is not None:
                _fold_inset(ax, t[t["panel"] == panel], x, y, win, markers)
    model = data.meta.get("conditions", {}).get("model", "")
    fig.suptitle("Fig S1: " + drawing.fixed({"kappa": KAPPA, "d0": D0}, model)
                 + r": forward (▲, $\lambda_0$ increasing) and backward (▼, decreasing) natural "
                 "sweeps\n" + drawing.stability_note([model]), fontsize=8)
    # one legend for all panels (the same series and symbols), below them
    drawing.figure_legend(fig, drawn, *axes[0, 0].get_legend_handles_labels())
    return fig


def _fold_inset(ax, sub, x: str, y: str, win: tuple[float, float], markers: dict) -> None:
    """A zoom on the fold pair (dotted), placed where it covers no data of ``ax``."""
    from matplotlib.ticker import MaxNLocator

    ins = ax.inset_axes(drawing.free_box(ax, INSET_SIZE, INSET_CORNERS))
    ins.set_zorder(10)  # above the main panel's markers
    for i, (_, g) in enumerate(sub.groupby("series", sort=False)):
        drawing.draw_series(ins, g, x, y, f"C{i}", "", markers=markers)
    pad = 0.6 * (win[1] - win[0]) + 2e-4
    ins.set_xlim(win[0] - pad, win[1] + pad)
    inside = sub[sub[x].astype(float).between(*ins.get_xlim()) & sub[y].notna()]
    if not inside.empty:
        ys = inside[y].astype(float)
        ins.set_ylim(ys.min() - 0.05 * np.ptp(ys), ys.max() + 0.05 * np.ptp(ys))
    for v in win:
        ins.axvline(v, color="0.6", lw=0.5, ls=":")
    ins.tick_params(labelsize=drawing.MIN_FONT_PT)
    ins.xaxis.set_major_locator(MaxNLocator(3))
    ins.yaxis.set_major_locator(MaxNLocator(4))
    ins.set_title("fold pair (dotted)", fontsize=drawing.MIN_FONT_PT, pad=1)


SPEC = FigureSpec(
    name="figS1",
    alias="hysteresis",
    title="Fig S1: hysteresis of the lambda0 sweeps",
    summary="Hysteresis (D0 0.017, kappa 168, two coat areas): l and E along forward and "
            "backward natural lambda0 sweeps, fine step across the fold pair, over the traced "
            "curve.",
    compute=compute,
    plot=plot,
    accuracy="Jumps are located to one fine step (1e-4 pN/nm; 2e-4 with --quick); fold values "
             "to ~1e-6 pN/nm (stationary points, tol 1e-4 vs 1e-5 compared in "
             "tests/test_figures_6_7.py). Lengths/energies ~1e-4 relative at tol 1e-4. At the "
             "--quick tolerance 1e-3 solve_bvp may accept states slightly past a fold; the "
             "sidecar's 'consistent' flag reports whether the jumps fell inside the fold pair.",
)
