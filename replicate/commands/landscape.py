"""Energy landscape of the snapthrough (issue 14): pulling force, force-extension, barriers.

At fixed kappa, D0, coat and boundary tension lambda0 the tip height l is prescribed and the
point force f at the pole solved for (:mod:`replicate.pulling`); zeros of f(l) are the free
states (dome, saddle, tube) and f = dG0/dl, so G0(l) - G0(dome) is the energy landscape along
the path. Panels: (a) f(l) for several lambda0 across the bistable window, zeros marked;
(b) G0(l) - G0(dome) in kBT; (c) the barriers dome->saddle and tube->saddle in kBT against
lambda0 (G0 differences at refined zeros as lines, int f dl as markers) for kappa 168 and 42
(top axis: lambda0 at kappa 42, the same lambda0 R0^2 / kappa); (d) bare-membrane
force-extension against the Derenyi plateau 2 pi sqrt(2 kappa lambda).

Tables: ``data/landscape.csv`` (the f(l), G0(l) traces of panels a, b), ``_zeros`` (their
zeros), ``_barriers`` (panel c), ``_bare`` (panel d). The plot reads only these and the sidecar.

Conditions: coat 37,700 nm^2; D0 0.015 1/nm for ``variational`` (folds at lambda0 0.0439 /
0.0487 pN/nm at kappa 168), 0.017 for ``published`` (at 0.015 it has no fold). Natural edge
condition throughout (docs/landscape.md).
"""

from __future__ import annotations

import time

import numpy as np
import pandas as pd
from matplotlib.ticker import MaxNLocator
from scipy.interpolate import CubicHermiteSpline

from .. import drawing, membrane, progress
from ..continuation import CurveAnalysis
from ..continuation.analysis import dense
from ..model import Params
from ..pipeline import FigureData, FigureSpec, RunConfig
from ..pulling import (
    KBT_PN_NM,
    PUBLISHED_WARNING,
    PullFamily,
    barrier_at,
    derenyi_force_pN,
    edge_tension_pN_per_nm,
    first_peak,
    force_pN,
    landscape,
    trace_pulled,
)
from ..schemas import NUMBER, OBJECT, array, mapping, obj
from ..solver import SolveError, SolverSettings

COAT = 37700.0  # nm^2
D0 = {"variational": 0.015, "published": 0.017}  # 1/nm
KAPPA, KAPPA_SMALL = 168.0, 42.0  # pN nm
LAMBDA_RANGE = (0.03, 0.06)  # pN/nm at kappa 168 (scaled by kappa / 168 for other kappa)
#: lambda0 of the f(l) / G0(l) panels, as fractions of the bistable window (outside: < 0, > 1)
PROFILE_FRACTIONS, QUICK_PROFILE_FRACTIONS = (-0.25, 0.1, 0.5, 0.9, 1.25), (-0.25, 0.5, 1.25)
#: lambda0 of the barrier curves, fractions of the window (the first three fit the 3/2 law)
BARRIER_FRACTIONS = (0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9,
                     0.95, 0.98, 0.99, 0.995)
QUICK_BARRIER_FRACTIONS = (0.05, 0.3, 0.5, 0.7, 0.95)
#: bare-membrane force-extension: (lambda0 pN/nm, l at which the plateau is read, nm)
BARE = ((0.01, 1000.0), (0.1, 500.0))
BARE_KAPPA = 42.0
#: largest continuation steps (nm) of panels a/b and of panel d over the overshoot (full,
#: --quick; the latter also on the plateau and for the model not drawn)
PROFILE_STEP, BARE_STEP, QUICK_BARE_STEP = 4.0, 10.0, 20.0

ZERO_COLUMNS = ["series", "lambda0_pN_per_nm", "window_fraction", "kind", "length_nm",
                "force_pN", "slope_pN_per_nm", "landscape_kBT"]


def _conditions(model: str, kappa: float) -> Params:
    return Params(kappa=kappa, lambda0=0.046 * kappa / KAPPA, d0=D0[model], coat_area=COAT,
                  model=model)


def _fit_exponent(x: list[float], y: list[float]) -> float | None:
    x, y = np.asarray(x), np.asarray(y)
    ok = (x > 0) & (y > 0)
    return float(np.polyfit(np.log(x[ok]), np.log(y[ok]), 1)[0]) if ok.sum() >= 3 else None


def lambda0_curve(model: str, kappa: float, settings: SolverSettings) -> CurveAnalysis:
    """The traced lambda0 curve of these conditions at ``kappa`` over LAMBDA_RANGE (scaled by
    kappa / 168), kept for the process (:func:`replicate.membrane.traced`): ``thermal`` draws
    the same curve after ``landscape`` when they run in one process."""
    scale = kappa / KAPPA
    return membrane.traced(_conditions(model, kappa), "lambda0", LAMBDA_RANGE[0] * scale,
                           LAMBDA_RANGE[1] * scale, settings)


def barrier_series(model: str, kappa: float, fractions, settings: SolverSettings
                   ) -> tuple[list[dict], dict, CurveAnalysis]:
    """Barrier rows across the bistable window at ``kappa``, the window's summary and the
    traced lambda0 curve."""
    t0 = time.perf_counter()
    an = lambda0_curve(model, kappa, settings)
    info = {"kappa_pN_nm": kappa, "folds": [{"lambda0_pN_per_nm": f.value,
                                             "length_nm": f.height} for f in an.folds],
            "bistable": list(an.bistable) if an.bistable else None, "maxwell": an.maxwell}
    rows: list[dict] = []
    failures = []
    if an.bistable is None:
        info["seconds"] = time.perf_counter() - t0
        return rows, info | {"note": "the lambda0 curve does not fold: no barrier"}, an
    lo, hi = an.bistable
    with progress.stage(f"barriers at kappa = {kappa:g} pN nm", total=len(fractions),
                        unit="lambda0") as line:
        for frac in fractions:
            lam = lo + frac * (hi - lo)
            line.show(f"lambda0 = {lam:.5g} pN/nm")
            try:
                b = barrier_at(an, lam, settings)
            except (SolveError, ValueError) as exc:
                failures.append({"lambda0_pN_per_nm": lam, "reason": str(exc)})
                continue
            finally:
                line.advance()
            rows.append({"window_fraction": frac, **b.record(), "d0_per_nm": D0[model],
                         "coat_area_nm2": COAT, "model": model})
    info["failed"] = failures
    near = [r for r in rows if r["window_fraction"] <= 0.021]
    far = [r for r in rows if r["window_fraction"] >= 0.979]
    info["exponent_low_fold"] = _fit_exponent(
        [r["lambda0_pN_per_nm"] - lo for r in near],
        [r["barrier_dome_saddle_int_pN_nm"] for r in near])
    info["exponent_high_fold"] = _fit_exponent(
        [hi - r["lambda0_pN_per_nm"] for r in far],
        [r["barrier_tube_saddle_int_pN_nm"] for r in far])
    diffs = [max(abs(r["barrier_dome_saddle_pN_nm"] - r["barrier_dome_saddle_int_pN_nm"]),
                 abs(r["barrier_tube_saddle_pN_nm"] - r["barrier_tube_saddle_int_pN_nm"]))
             for r in rows]
    info["max_abs_difference_G0_vs_integral_kBT"] = max(diffs) / KBT_PN_NM if diffs else None
    info["maxwell_from_barriers"] = _maxwell_from(rows)
    info["seconds"] = time.perf_counter() - t0
    return rows, info, an


def _maxwell_from(rows: list[dict]) -> float | None:
    """lambda0 where G0(dome) = G0(tube), i.e. the two barriers are equal (linear
    interpolation of their difference); compare with the Maxwell point of the lambda0 curve."""
    lam = np.array([r["lambda0_pN_per_nm"] for r in rows])
    diff = np.array([r["barrier_dome_saddle_int_pN_nm"] - r["barrier_tube_saddle_int_pN_nm"]
                     for r in rows])
    k = np.where(np.diff(np.sign(diff)) != 0)[0]
    if not k.size:
        return None
    i = int(k[0])
    return float(lam[i] - diff[i] * (lam[i + 1] - lam[i]) / (diff[i + 1] - diff[i]))


def profile_rows(an: CurveAnalysis, fractions, settings: SolverSettings
                 ) -> tuple[list[dict], list[dict], list[dict]]:
    """f(l) and G0(l) traces at lambda0 across (and just outside) the window of the lambda0
    curve ``an``, each started from the traced state nearest in lambda0."""
    rows, zero_rows, timing = [], [], []
    if an.bistable is None or len(an.folds) < 2:
        return rows, zero_rows, timing
    lo, hi = an.bistable
    f1, f2 = an.folds[0].height, an.folds[1].height
    span = f2 - f1
    l_lo, l_hi = f1 - 1.5 * span, f2 + 1.5 * span
    base = an.problem.base
    with progress.stage("(ab) f(l) and G0(l)", total=len(fractions), unit="lambda0") as line:
        for frac in fractions:
            lam = lo + frac * (hi - lo)
            line.show(f"lambda0 = {lam:.5g} pN/nm")
            land = _profile(base.with_(lambda0=lam), an, l_lo, l_hi, settings, timing)
            line.advance()
            series = f"lambda0={lam:.5f}"
            head = {"lambda0_pN_per_nm": lam, "window_fraction": frac}
            rows += [{"panel": "ab", "series": series, "kappa_pN_nm": base.kappa, **head, **r}
                     for r in land.table().to_dict("records")]
            zero_rows += [{"series": series, **head, **r}
                          for r in land.zero_table().to_dict("records")]
    return rows, zero_rows, timing


def _profile(params: Params, an: CurveAnalysis, l_lo: float, l_hi: float,
             settings: SolverSettings, timing: list[dict]):
    """The landscape at ``params`` over [l_lo, l_hi] (nm), started from the state of ``an``
    nearest in lambda0; its run time appended to ``timing``."""
    lam = params.lambda0
    start = min(an.branch.points, key=lambda pt: abs(pt.value - lam)).state
    t0 = time.perf_counter()
    land = landscape(params, l_lo, l_hi, settings, start=start, free_start=False,
                     max_step_nm=PROFILE_STEP, barriers=False)  # panel c has its own
    timing.append({"lambda0_pN_per_nm": lam, "seconds": time.perf_counter() - t0,
                   "n_points": len(land.points)})
    return land


def bare_rows(model: str, settings: SolverSettings, max_step_nm: float,
              plateau_step_nm: float) -> tuple[list[dict], list[dict]]:
    """Bare membrane (D0 = 0) force-extension at kappa 42 and the plateau readings: steps of
    at most ``max_step_nm`` (nm) over the overshoot, up to half the reading's tip height, and
    of ``plateau_step_nm`` on the plateau beyond."""
    rows, checks = [], []
    for lam, l_read in BARE:
        t0 = time.perf_counter()
        p = Params(kappa=BARE_KAPPA, lambda0=lam, d0=0.0, coat_area=COAT, model=model)
        family = PullFamily(p, settings)
        pts = trace_pulled(family, membrane.equilibrium(p, settings=settings), 0.5 * l_read,
                           step_nm=2.0, max_step_nm=max_step_nm)
        pts += trace_pulled(family, pts[-1], l_read, step_nm=plateau_step_nm,
                            max_step_nm=plateau_step_nm)[1:]
        f0 = derenyi_force_pN(BARE_KAPPA, lam)
        for s in pts:
            lam_s = edge_tension_pN_per_nm(s)
            rows.append({"model": model, "kappa_pN_nm": BARE_KAPPA, "lambda0_pN_per_nm": lam,
                         "length_nm": s.length_nm, "force_pN": force_pN(s),
                         "derenyi_pN": f0,
                         "derenyi_tube_tension_pN": derenyi_force_pN(BARE_KAPPA, lam_s),
                         "force_over_derenyi": force_pN(s) / f0,
                         "edge_tension_pN_per_nm": lam_s, "radius_nm": s.radius_nm})
        end = pts[-1]
        f_end, lam_t = force_pN(end), edge_tension_pN_per_nm(end)
        peak_f, peak_l = first_peak(family, pts)
        checks.append({
            "model": model, "kappa_pN_nm": BARE_KAPPA, "lambda0_pN_per_nm": lam,
            "read_at_length_nm": end.length_nm, "force_pN": f_end,
            "derenyi_lambda0_pN": f0, "tube_tension_pN_per_nm": lam_t,
            "derenyi_tube_tension_pN": derenyi_force_pN(BARE_KAPPA, lam_t),
            "relative_to_lambda0": f_end / f0 - 1.0,
            "relative_to_tube_tension": f_end / derenyi_force_pN(BARE_KAPPA, lam_t) - 1.0,
            "overshoot_peak_pN": peak_f, "overshoot_at_length_nm": peak_l,
            "seconds": time.perf_counter() - t0})
    return rows, checks


def _kappa_ratio(rows: list[dict]) -> dict | None:
    """Barrier(kappa 168) / barrier(kappa 42) at equal window fraction (equal lambda~0): 4."""
    by = {(r["kappa_pN_nm"], r["window_fraction"]): r for r in rows}
    ratios = [by[(KAPPA, f)]["barrier_dome_saddle_pN_nm"]
              / by[(KAPPA_SMALL, f)]["barrier_dome_saddle_pN_nm"]
              for (k, f) in by if k == KAPPA and (KAPPA_SMALL, f) in by]
    if not ratios:
        return None
    return {"expected": KAPPA / KAPPA_SMALL, "min": min(ratios), "max": max(ratios)}


def _frame(rows: list[dict], columns: list[str]) -> pd.DataFrame:
    """Rows as a table; with no rows, an empty table with its header (``columns``)."""
    return pd.DataFrame(rows) if rows else pd.DataFrame(columns=columns)


def compute(cfg: RunConfig) -> FigureData:
    settings, model = cfg.settings, cfg.model
    barriers, windows = [], {}
    curves = {}
    for kappa in (KAPPA, KAPPA_SMALL):
        # at kappa 42 the barriers are those of kappa 168 scaled by the rigidity (one
        # dimensionless problem): a few points check that, the full set is drawn at kappa 168
        fractions = QUICK_BARRIER_FRACTIONS if cfg.quick or kappa != KAPPA else BARRIER_FRACTIONS
        rows, info, curves[kappa] = barrier_series(model, kappa, fractions, settings)
        barriers += rows
        windows[f"kappa={kappa:g}"] = info
    prof, zeros, timing = profile_rows(
        curves[KAPPA], QUICK_PROFILE_FRACTIONS if cfg.quick else PROFILE_FRACTIONS, settings)
    step = QUICK_BARE_STEP if cfg.quick else BARE_STEP
    checks = []
    bare = []
    for m in (model, "published" if model == "variational" else "variational"):
        # the other model's curve is not drawn, only its plateau and overshoot are read: the
        # coarse steps (the end state and the refined peak do not depend on the path's steps)
        rows, c = bare_rows(m, settings, step if m == model else QUICK_BARE_STEP,
                            QUICK_BARE_STEP)
        checks += c
        bare += rows if m == model else []
    meta = {
        "conditions": {"coat_area_nm2": COAT, "d0_per_nm": D0[model], "model": model,
                       "kappa_pN_nm": [KAPPA, KAPPA_SMALL], "edge": "natural",
                       "kBT_pN_nm": KBT_PN_NM, "r0_nm": Params().r0,
                       "lambda0_range_at_kappa_168_pN_per_nm": list(LAMBDA_RANGE)},
        "parameters": _conditions(model, KAPPA).as_dict(),
        "solver": settings.as_dict(),
        "windows": windows,
        "kappa_scaling_barrier_ratio_168_over_42": _kappa_ratio(barriers),
        "profiles": timing,
        "derenyi": checks,
        "warning": PUBLISHED_WARNING if model == "published" else None,
    }
    return FigureData(_frame(prof, ["panel", "series", "length_nm", "force_pN"]), meta,
                      {"zeros": _frame(zeros, ZERO_COLUMNS),
                       "barriers": _frame(barriers, ["kappa_pN_nm", "lambda0_pN_per_nm"]),
                       "bare": _frame(bare, ["lambda0_pN_per_nm", "length_nm", "force_pN"])})


#: Marker of each kind of zero of f(l) (a free state): the dome, the saddle between, the tube.
ZERO_MARKERS = {"dome": "o", "saddle": "x", "tube": "s"}

#: What the edge condition ``natural`` means, for a title.
NATURAL_EDGE = "natural edge: its radial traction is the applied tension"


def zero_kind(kind: str, window_fraction: float) -> str:
    """The free state a zero of f(l) is: its own kind where the trace has a dome, a saddle and
    a tube; a lone minimum of G0(l) (outside the bistable window) is the tube below the window
    (lambda0 under the lower fold: only the tube exists) and the dome above it."""
    if kind != "minimum":
        return "saddle" if kind == "maximum" else kind
    return "tube" if window_fraction < 0 else "dome"


def _profile_panels(ax_f, ax_g, t: pd.DataFrame, zeros: pd.DataFrame, kappa: float) -> None:
    """(a) f(l) and (b) G0(l) - G0(dome) at several lambda0, their zeros marked by kind."""
    from matplotlib.lines import Line2D

    kinds: set[str] = set()
    for k, (series, g) in enumerate(t.groupby("series", sort=False)):
        c = f"C{k}"
        lam = g["lambda0_pN_per_nm"].iloc[0]
        g = g.sort_values("length_nm")
        length, force = g["length_nm"].to_numpy(), g["force_pN"].to_numpy()
        ax_f.plot(*dense(length, force), color=c)
        fine = np.linspace(length[0], length[-1], 400)  # G0' = f: a Hermite cubic through both
        ax_g.plot(fine, CubicHermiteSpline(length, g["landscape_kBT"].to_numpy(),
                                           force / KBT_PN_NM)(fine), color=c,
                  label=rf"$\lambda_0$ = {lam:.4f} pN/nm")
        z = zeros[zeros["series"] == series]
        for kind, zz in z.groupby(z.apply(lambda r: zero_kind(r["kind"], r["window_fraction"]),
                                          axis=1)):
            for ax, y in ((ax_f, "force_pN"), (ax_g, "landscape_kBT")):
                ax.plot(zz["length_nm"], zz[y], ZERO_MARKERS[kind], color=c, mfc="none")
            kinds.add(kind)
    ax_f.axhline(0.0, color="0.6", lw=0.6)
    kinds_shown = [k for k in ZERO_MARKERS if k in kinds]
    ax_f.legend([Line2D([], [], color="k", ls="none", marker=ZERO_MARKERS[k], mfc="none")
                 for k in kinds_shown], kinds_shown, loc="upper left", title="free states")
    ax_g.legend(loc="upper center")
    drawing.panel_title(ax_f, "force at prescribed tip height, " + drawing.value("kappa", kappa))
    drawing.panel_title(ax_g, "energy landscape along the path")
    ax_f.set(xlabel=drawing.label("tip_height"), ylabel=drawing.label("force_pN"))
    ax_g.set(xlabel=drawing.label("tip_height"), ylabel=drawing.label("landscape_kBT"))


def _barrier_panel(ax, barriers: pd.DataFrame, meta: dict) -> None:
    """(c) the barriers dome -> saddle and tube -> saddle against lambda0 at the larger kappa
    (top axis: lambda0 at the smaller kappa, the same lambda0 R0^2 / kappa)."""
    cond = meta["conditions"]
    k_big, k_small = cond["kappa_pN_nm"]
    for kappa, style in ((k_big, "-"), (k_small, "--")):
        g = barriers[barriers["kappa_pN_nm"] == kappa].sort_values("lambda0_pN_per_nm")
        x = g["lambda_tilde"] * k_big / cond["r0_nm"] ** 2  # lambda0 at the larger kappa
        for which, color in (("dome", "C0"), ("tube", "C3")):
            ax.plot(x, g[f"barrier_{which}_saddle_kBT"], style, color=color,
                    label=f"{which} → saddle, " + drawing.value("kappa", kappa))
            ax.plot(x, g[f"barrier_{which}_saddle_int_kBT"], ".", color=color, ms=3)
    ax.axhline(1.0, color="0.6", lw=0.6, ls=":")
    for f in meta["windows"].get(f"kappa={k_big:g}", {}).get("folds", []):
        ax.axvline(f["lambda0_pN_per_nm"], color="0.5", lw=0.6)
    ratio = k_small / k_big
    top = ax.secondary_xaxis("top", functions=(lambda v: v * ratio, lambda v: v / ratio))
    top.set_xlabel(drawing.label("lambda0") + r" at $\kappa$ = " + f"{k_small:g} pN nm")
    ax.xaxis.set_major_locator(MaxNLocator(4))
    top.xaxis.set_major_locator(MaxNLocator(4))
    ax.legend(loc="upper center")
    if cond["model"] == "published":
        ax.text(0.02, 0.02, r"published: $f \neq dG_0/dl$, so lines and dots disagree"
                "\n(no energy landscape; see docs/landscape.md)", transform=ax.transAxes,
                fontsize=7, va="bottom")
    ax.set(xlabel=drawing.label("lambda0") + r" at $\kappa$ = " + f"{k_big:g} pN nm",
           ylabel=drawing.label("barrier_kBT"))
    drawing.panel_title(ax, r"barriers (lines: $G_0$ differences; dots: $\int f\,dl$)")


def _bare_panel(ax, bare: pd.DataFrame, checks: list[dict], model: str) -> None:
    """(d) a bare membrane pulled into a tube: f over Derenyi's force at the tension the tube
    feels, 1 on the plateau; the legend gives the plateau against the applied tension's."""
    read = {c["lambda0_pN_per_nm"]: c for c in checks if c["model"] == model}
    for k, (lam, g) in enumerate(bare.groupby("lambda0_pN_per_nm")):
        c = read.get(lam)
        note = "" if c is None else f" (plateau {1 + c['relative_to_lambda0']:.4f} " \
            r"$f_0(\lambda_0)$)"
        g = g.sort_values("length_nm")
        ax.plot(*dense(g["length_nm"].to_numpy(),
                       (g["force_pN"] / g["derenyi_tube_tension_pN"]).to_numpy(), 800),
                color=f"C{k}",
                label=drawing.value("lambda0", lam) + note)
    ax.axhline(1.0, color="0.4", lw=0.8, ls=":")
    ax.legend(loc="lower right")
    drawing.panel_title(ax, "bare membrane, " + drawing.value(
        "kappa", float(bare["kappa_pN_nm"].iloc[0])))
    ax.set(xlabel=drawing.label("tip_height"),
           ylabel=r"$f / f_0$, $f_0 = 2\pi\sqrt{2\kappa\lambda_\mathrm{tube}}$")


def plot(data: FigureData):
    """The four panels, from the tables and the sidecar only."""
    t, zeros = data.table, data.extra["zeros"]
    barriers, bare = data.extra["barriers"], data.extra["bare"]
    cond = data.meta["conditions"]
    fig, axes = drawing.figure(2, 2, (9.6, 7.6))
    (ax_f, ax_g), (ax_b, ax_d) = axes
    if not t.empty:
        _profile_panels(ax_f, ax_g, t, zeros, cond["kappa_pN_nm"][0])
    if not barriers.empty:
        _barrier_panel(ax_b, barriers, data.meta)
    if not bare.empty:
        _bare_panel(ax_d, bare, data.meta.get("derenyi", []), cond["model"])
    edge = NATURAL_EDGE if cond["edge"] == "natural" else f"{cond['edge']} edge"
    fig.suptitle("Energy landscape: " + drawing.fixed(
        {"coat_area": cond["coat_area_nm2"], "d0": cond["d0_per_nm"]}, cond["model"])
        + f"; {edge}\n" r"(d): $\lambda_\mathrm{tube}$, the tension inside the tube, is within "
        r"1 % of $\lambda_0$", fontsize=8)
    drawing.place_legends(fig)
    return fig


SPEC = FigureSpec(
    default_model="variational",
    name="landscape",
    alias="barrier",
    summary="Energy landscape of the snapthrough: pole force f(l) at prescribed tip height, "
            "G0(l) - G0(dome), dome/tube barriers in kBT across the bistable window (kappa "
            "168 and 42), bare-membrane force-extension against the Derenyi plateau.",
    compute=compute,
    plot=plot,
    accuracy="Zeros of f agree with the lambda0 family's free states to <= 1e-6 relative; "
             "f = dG0/dl to ~1e-5 relative (variational); barriers from G0 differences and "
             "int f dl (12-point Gauss-Legendre) agree to <= 4e-5 kBT at tol 1e-4; within 1 % "
             "of the window of a fold the integral is the accurate one (G0 differences carry "
             "~1e-5 pN nm noise). The bare plateau equals 2 pi sqrt(2 kappa lambda_tube) to "
             "~1e-6 at the stated l (variational).",
    record={"conditions": obj(kappa_pN_nm=array(NUMBER, 2), r0_nm=NUMBER),
            "windows": mapping(OBJECT)},
)
