"""Readings of Figs 2-4: the coat input and the shapes against tension and rigidity.

Published values come from the figures' summaries (one converged state per panel and value,
with ``overhang``, the paper's tube criterion). Variational ones from the variational grid
(:func:`replicate.studies.variational_grid`: Fig 3's panels at kappa 42 over a lambda0 grid);
Fig 4's kappa map onto lambda0 at kappa 42 by the lambda-tilde scaling (lambda0 R0^2 / kappa
is the only way the two enter), so kappa 21 / 42 / 168 at lambda0 0.01 are the grid's lambda0
0.02 / 0.01 / 0.0025.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd

from ... import studies
from ...figures.shapes import SHAPE_PANELS
from ...model import Params, coat_profiles
from ..evidence import Missing
from ..rules import Curve, Judgement, checks, threshold, trend
from ..sources import Reader, flag
from . import ReadingFn, reading, register

COLUMN = {"fig3": "lambda0_pN_per_nm", "fig4": "kappa_pN_nm"}
#: Per figure, whether the tube end of its parameter is the low end (fig3: low tension) or the
#: high one (fig4: high rigidity).
TUBE_AT_LOW = {"fig3": True, "fig4": False}


def shape_states(r: Reader, name: str) -> pd.DataFrame:
    """Per panel and value of the swept parameter of ``name`` (fig3: lambda0, fig4: kappa):
    length, radius, overhang, D0, coat; the published figure's converged states or the
    variational grid's."""
    col = COLUMN[name]
    if r.published:
        summ = r.csv(name, "summary", ["panel", col, "length_nm", "radius_nm", "overhang",
                                       "converged"], "converged == True")
        summ = summ[flag(summ["converged"])].copy()
        summ["overhang"] = flag(summ["overhang"])
        return summ
    grid = r.src.variational_grid()
    r.table("variational", ["d0_per_nm", "coat_area_nm2", "lambda0_pN_per_nm", "length_nm",
                            "radius_nm", "overhang"])
    values = figure_values(r, name)
    rows = []
    for panel, d0, coat in SHAPE_PANELS:
        for v in values:
            lam = v if name == "fig3" else 0.01 * studies.GRID_KAPPA / v
            hit = grid[np.isclose(grid["d0_per_nm"], d0) & np.isclose(grid["coat_area_nm2"], coat)
                       & np.isclose(grid["lambda0_pN_per_nm"], lam)]
            if hit.empty:
                raise Missing(f"the variational grid has no state at {col} = {v:g}")
            rows.append({**hit.iloc[0].to_dict(), "panel": panel, col: v})
    t = pd.DataFrame(rows)
    t["overhang"] = flag(t["overhang"])
    return t


def figure_values(r: Reader, name: str) -> list[float]:
    """The values of the swept parameter the published figure shows (its summary)."""
    col = COLUMN[name]
    summ = r.as_published().csv(name, "summary", ["panel", col])
    return sorted(float(v) for v in summ[col].unique())


def _value(x: float) -> str:
    return f"{x:.3g}"


def _overhangs(t: pd.DataFrame, name: str, panels: str) -> str:
    """``(a) 0.001: dome, 0.01: tube, ...`` per panel."""
    col = COLUMN[name]
    parts = []
    for panel in panels:
        g = t[t["panel"] == panel].sort_values(col)
        parts.append(f"({panel}) " + ", ".join(
            f"{_value(v)}: {'tube' if o else 'dome'}" for v, o in zip(g[col], g["overhang"],
                                                                       strict=True)))
    return "; ".join(parts)


def domes_throughout(name: str, panel: str) -> ReadingFn:
    """Reading: no state of ``panel`` overhangs."""

    def fn(r: Reader) -> tuple[str, Judgement]:
        t = shape_states(r, name)
        g = t[t["panel"] == panel]
        if g.empty:
            raise Missing(f"no panel ({panel}) states")
        col = COLUMN[name]
        return _overhangs(t, name, panel), checks(
            [(f"({panel}) dome at {_value(v)}", not o) for v, o in
             zip(g.sort_values(col)[col], g.sort_values(col)["overhang"], strict=True)])

    return fn


def tubes_at_the_tube_end(name: str, panels: str, dome_end_too: bool) -> ReadingFn:
    """Reading: in each of ``panels`` the state at the tube end of the parameter overhangs
    (and, with ``dome_end_too``, the one at the other end does not)."""

    def fn(r: Reader) -> tuple[str, Judgement]:
        t = shape_states(r, name)
        col = COLUMN[name]
        named = []
        for panel in panels:
            g = t[t["panel"] == panel].sort_values(col)
            if g.empty:
                raise Missing(f"no panel ({panel}) states")
            tube, dome = (g.iloc[0], g.iloc[-1]) if TUBE_AT_LOW[name] else (g.iloc[-1], g.iloc[0])
            named.append((f"({panel}) tube at {_value(tube[col])}", bool(tube["overhang"])))
            if dome_end_too:
                named.append((f"({panel}) dome at {_value(dome[col])}", not dome["overhang"]))
        return _overhangs(t, name, panels), checks(named)

    return fn


register("fig3a-domes", domes_throughout("fig3", "a"))
register("fig3d-domes-small-coat", domes_throughout("fig3", "d"))
register("fig3bc-tubes-low-tension", tubes_at_the_tube_end("fig3", "bc", True))
register("fig3ef-tubes-large-coat", tubes_at_the_tube_end("fig3", "ef", False))
register("fig4a-domes", domes_throughout("fig4", "a"))
register("fig4d-domes-small-coat", domes_throughout("fig4", "d"))
register("fig4bc-tubes-high-kappa", tubes_at_the_tube_end("fig4", "bc", True))
register("fig4ef-tubes-high-kappa", tubes_at_the_tube_end("fig4", "ef", True))


def _curves(t: pd.DataFrame, x: str, panels: str, by: str) -> list[Curve]:
    sub = t[t["panel"].isin(list(panels))]
    return [Curve(g[x].to_numpy(float), g["length_nm"].to_numpy(float), f"{by} {k}")
            for k, g in sub.groupby(by)]


def length_trend(name: str, x: str, panels: str, by: str, direction: str) -> ReadingFn:
    """Reading: l is monotone in ``x`` along each curve of ``panels`` grouped by ``by``; the
    value lists panel (b)'s (or the first panel's) lengths."""

    def fn(r: Reader) -> tuple[str, Judgement]:
        t = shape_states(r, name)
        curves = _curves(t, x, panels, by)
        ex = t[t["panel"].isin(list(panels))]
        first = ex[by].iloc[0] if by != "panel" else ("b" if "b" in panels else panels[0])
        ex = ex[ex[by] == first].sort_values(x)
        text = ", ".join(f"{_value(v)}: {length:.0f} nm"
                         for v, length in zip(ex[x], ex["length_nm"], strict=True))
        where = f"panel {first}" if by == "panel" else f"{by} {_value(first)}"
        return f"{where}: {text}", trend(curves, direction)

    return fn


register("fig3-length-vs-tension",
         length_trend("fig3", "lambda0_pN_per_nm", "abcdef", "panel", "decreasing"))
register("fig4-length-vs-kappa",
         length_trend("fig4", "kappa_pN_nm", "abcdef", "panel", "increasing"))
register("fig4-length-vs-d0", length_trend("fig4", "d0_per_nm", "abc", "kappa_pN_nm",
                                           "increasing"))
register("fig4-length-vs-coat", length_trend("fig4", "coat_area_nm2", "def", "kappa_pN_nm",
                                             "increasing"))


@reading("sig-force-free-tubes")
def _force_free(r: Reader) -> tuple[str, Judgement]:
    t = shape_states(r, "fig3")
    n = int(t["overhang"].sum())
    return f"{n} of {len(t)} Fig 3 states overhang", checks(
        [("a state with L(0) = 0 (every solve) overhangs", n > 0)])


# ---------------------------------------------------------------- Fig 2


def coat_profile_at_zones(p: Params) -> dict[str, list[float]]:
    """C0 and D0 (1/nm) of the coat input at the middle of the cap, of the rest of the coat and
    of the bare membrane (model.coat_profiles, the same for either model)."""
    d = p.dimensionless()
    a = np.array([0.5 * d.a_cap, 0.5 * (d.a_cap + d.a_coat), 0.5 * (d.a_coat + d.a_total)])
    c0, d0, _, _ = coat_profiles(a, d)
    return {z: [float(c0[i] / p.r0), float(d0[i] / p.r0)] for i, z in
            enumerate(("cap", "coat", "bare"))}


def _profile_checks(values: dict[str, Sequence[float]], d0: float) -> Judgement:
    want = {"cap": (2 * d0, 0.0), "coat": (d0, d0), "bare": (0.0, 0.0)}
    tol = threshold("profile") * d0
    return checks([(f"{z} C0, D0 = {w[0]:g}, {w[1]:g}",
                    abs(values[z][0] - w[0]) <= tol and abs(values[z][1] - w[1]) <= tol)
                   for z, w in want.items()])


@reading("fig2-coat-profile")
def _fig2_profile(r: Reader) -> tuple[str, Judgement]:
    if r.published:
        d0 = r.json("fig2", "parameters/d0")
        cap = r.json("fig2", "cap_area_nm2")
        coat = r.json("fig2", "parameters/coat_area")
        domain = r.json("fig2", "parameters/domain_area")
        t = r.csv("fig2", "", ["state", "area_nm2", "C0_per_nm", "D0_per_nm"],
                  "state == 'solved'")
        t = t[t["state"] == "solved"]
        values = {}
        for z, a in (("cap", cap / 2), ("coat", (cap + coat) / 2), ("bare", (coat + domain) / 2)):
            row = t.iloc[int(np.argmin(np.abs(t["area_nm2"].to_numpy() - a)))]
            values[z] = [float(row["C0_per_nm"]), float(row["D0_per_nm"])]
    else:
        p = Params(model="variational")
        r.src.record("coat_profile_variational", coat_profile_at_zones(p))
        values, d0 = r.computed("coat_profile_variational"), p.d0
    text = "; ".join(f"{z} {v[0]:.4g}, {v[1]:.4g}" for z, v in values.items())
    return f"C0, D0 (1/nm): {text}", _profile_checks(values, d0)

__all__ = ["flag", "shape_states", "figure_values", "coat_profile_at_zones"]
