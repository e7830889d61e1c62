"""Readings of Figs 6, 7 and S1: the transitions in lambda0, kappa, D0 and coat area.

Every reading here is the same for both models: the published values come from the figures'
outputs, the variational ones from the figures' own compute run by the ledger (Figs 6, S1) or
from :func:`replicate.studies.fig7_curves` (Fig 7: traced curves, no natural sweeps), which
have the same records and columns (:class:`replicate.ledger.sources.Sources.other_model`).

A *series* is one curve of a panel: its sidecar record (folds, transition, behaviour and, with
a natural sweep, ``sweep_jump``) with the value of the parameter held fixed along it.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pandas as pd

from ... import paper
from ...parameters import parameter
from ..evidence import Missing
from ..rules import Curve, Judgement, bracket, checks, collapse, fold, share, threshold, trend
from ..sources import Reader, flag
from . import ReadingFn, reading, register

#: Per figure and panel: (swept parameter, the parameter fixed along each series).
PANELS = {("fig6", "bc"): ("lambda0", "kappa"), ("fig6", "ef"): ("kappa", "lambda0"),
          ("fig7", "bc"): ("d0", "kappa"), ("fig7", "ef"): ("coat_area", "d0")}


def series(r: Reader, name: str, panel: str) -> list[dict[str, Any]]:
    """The series records of ``panel`` of figure ``name``, each with ``fixed`` (the value of
    the parameter held fixed, read from the CSV rows of that series), in increasing
    ``fixed``."""
    swept, held = PANELS[(name, panel)]
    col = parameter(held).column
    recs = r.json(name, f"series[panel={panel}]", many=True)
    t = r.csv(name, "", ["panel", "series", col], f"panel == '{panel}'")
    value = t[t["panel"] == panel].groupby("series")[col].first().to_dict()
    return sorted(({**s, "fixed": float(value[s["series"]]), "swept": swept} for s in recs),
                  key=lambda s: s["fixed"])


def one_series(r: Reader, name: str, panel: str, fixed: float) -> dict[str, Any]:
    """The series of ``panel`` whose fixed parameter equals ``fixed``."""
    for s in series(r, name, panel):
        if math.isclose(s["fixed"], fixed, rel_tol=1e-9):
            return s
    held = parameter(PANELS[(name, panel)][1])
    raise Missing(f"data/{name}: no ({panel}) curve at {held.symbol} = {fixed:g} {held.unit}")


def folds(s: dict[str, Any]) -> bool:
    """Whether the series has a fold in its range (a snapthrough)."""
    return s["behaviour"] == "snapthrough"


def curve_rows(r: Reader, name: str, s: dict[str, Any], kinds: tuple[str, ...] = ("curve",)
               ) -> pd.DataFrame:
    """The rows of series ``s`` of kind in ``kinds`` (its traced curve by default)."""
    col = parameter(s["swept"]).column
    t = r.csv(name, "", ["panel", "series", "kind", "branch", "stable", col, "length_nm",
                         "energy_pN_nm"], f"series == '{s['series']}'")
    return t[(t["series"] == s["series"]) & t["kind"].isin(kinds)]


def natural_sweep(r: Reader, name: str, s: dict[str, Any]) -> str:
    """What a natural sweep through a curve without a fold shows: its largest length step
    between sampled points and the steepest slope of the traced curve."""
    q = parameter(s["swept"])
    jump = s.get("sweep_jump")
    parts = []
    if jump:
        r.json(name, f"series[panel={s['panel']}]/sweep_jump")  # the evidence (names hold '/')
        parts.append(f"a natural sweep jumps {abs(jump['jump_nm']):.0f} nm "
                     f"({jump['length_before_nm']:.0f} -> {jump['length_after_nm']:.0f} nm) "
                     f"between {q.symbol} {jump['value_before']:.4g} and "
                     f"{jump['value_after']:.4g} {q.unit}")
    c = curve_rows(r, name, s).sort_values(q.column)
    x, y = c[q.column].to_numpy(float), c["length_nm"].to_numpy(float)
    if x.size > 1:
        slope = np.abs(np.diff(y) / np.diff(x))
        k = int(np.nanargmax(slope))
        parts.append(f"the traced curve's steepest slope {slope[k]:.3g} nm per {q.unit} at "
                     f"{q.symbol} {0.5 * (x[k] + x[k + 1]):.4g}")
    return "; ".join(parts) or "no sweep"


def describe(r: Reader, name: str, s: dict[str, Any]) -> str:
    """``fold at 0.0167`` or ``no fold (steepest at ...; what a natural sweep shows)``."""
    t = s.get("transition")
    if folds(s):
        return f"fold at {t['value']:.5g}"
    where = f"steepest at {t['value']:.4g}; " if t else ""
    return f"no fold ({s['behaviour']}; {where}{natural_sweep(r, name, s)})"


def _label(s: dict[str, Any]) -> str:
    return parameter(PANELS_HELD[s["swept"]]).legend(s["fixed"])


PANELS_HELD = {swept: held for (swept, held) in PANELS.values()}


def fold_reading(name: str, panel: str, fixed: float | None = None) -> ReadingFn:
    """Reading: each series of ``panel`` (or the one at ``fixed``) folds; the value describes
    each, with what a natural sweep shows where it does not fold."""

    def fn(r: Reader) -> tuple[str, Judgement]:
        ss = series(r, name, panel) if fixed is None else [one_series(r, name, panel, fixed)]
        text = "; ".join(f"{_label(s)}: {describe(r, name, s)}" for s in ss)
        return text, fold([folds(s) for s in ss], "curves")

    return fn


register("fig6b-discontinuity-every-kappa", fold_reading("fig6", "bc"))
register("fig6e-kappa-snapthrough", fold_reading("fig6", "ef", 0.01))
register("fig7a-d0-snapthrough", fold_reading("fig7", "bc", 42.0))
register("fig7bc-every-kappa", fold_reading("fig7", "bc"))
register("fig7e-coat-snapthrough-d0-017", fold_reading("fig7", "ef", 0.017))


# ---------------------------------------------------------------- energy across a transition


def energy_change(r: Reader, name: str, s: dict[str, Any]) -> tuple[float, str]:
    """E after minus E before the transition of series ``s`` in its sweep direction (pN nm)
    and how it was taken: at a fold, the tube-branch state at the dome-side fold's value
    against the fold state; without one, the natural sweep's points either side of its
    largest length step."""
    q = parameter(s["swept"])
    t = s.get("transition")
    if folds(s):
        rows = curve_rows(r, name, s, ("curve", "fold"))
        at = rows[rows["kind"] == "fold"]
        before = at.iloc[int(np.argmin(np.abs(at[q.column].to_numpy(float) - t["value"])))]
        tube = rows[(rows["kind"] == "curve") & (rows["branch"] == "tube")].sort_values(q.column)
        x, e = tube[q.column].to_numpy(float), tube["energy_pN_nm"].to_numpy(float)
        if x.size < 2 or not x.min() <= t["value"] <= x.max():
            raise Missing(f"{s['series']}: the tube branch does not reach the fold's value")
        after = float(np.interp(t["value"], x, e))
        return after - float(before["energy_pN_nm"]), f"jump at the fold {t['value']:.4g}"
    jump = s.get("sweep_jump")
    if not jump:
        raise Missing(f"{s['series']}: no fold and no natural sweep to read the energy from")
    rows = curve_rows(r, name, s, ("sweep",))
    e = {}
    for key in ("value_before", "value_after"):
        hit = rows[np.isclose(rows[q.column].to_numpy(float), jump[key], rtol=1e-9)]
        if hit.empty:
            raise Missing(f"{s['series']}: no sweep point at {jump[key]:g}")
        e[key] = float(hit["energy_pN_nm"].iloc[0])
    return (e["value_after"] - e["value_before"],
            f"sweep step {jump['value_before']:.4g} -> {jump['value_after']:.4g}")


#: Behaviours of a curve that has a dome-to-tube transition in its range.
TRANSITIONS = ("snapthrough", "continuous")


def drop_reading(name: str, panel: str, fixed: float | None = None) -> ReadingFn:
    """Reading: E falls across the transition of each series of ``panel`` (or the one at
    ``fixed``)."""

    def fn(r: Reader) -> tuple[str, Judgement]:
        ss = series(r, name, panel) if fixed is None else [one_series(r, name, panel, fixed)]
        ss = [s for s in ss if s["behaviour"] in TRANSITIONS]
        untraced = [_label(s) for s in ss if not s.get("traced", True)]
        ss = [s for s in ss if s.get("traced", True)]
        if not ss:
            raise Missing("no transition in range" + (" traced" if untraced else ""))
        changes = [(s, *energy_change(r, name, s)) for s in ss]
        text = "; ".join(f"{_label(s)}: dE {de:+.0f} pN nm ({how})" for s, de, how in changes)
        if untraced:  # their folds come from a fold curve, which holds no tube branch
            text += f"; not traced: {', '.join(untraced)}"
        return text, share(sum(de < 0 for _, de, _ in changes), len(changes),
                           "transitions with E falling")

    return fn


register("fig6c-energy-drop", drop_reading("fig6", "bc"))
register("fig6f-energy-drop", drop_reading("fig6", "ef", 0.01))
register("fig7c-energy-drop", drop_reading("fig7", "bc"))
register("fig7f-energy-drop", drop_reading("fig7", "ef", 0.017))


# ---------------------------------------------------------------- brackets, trends, shapes


def transition(r: Reader, which: str) -> dict[str, Any]:
    """The transition record of Fig 6's lambda0 curve at kappa 168 or kappa curve at lambda0
    0.01 (value, kind, length; and behaviour)."""
    key = {"lambda0": "transition_lambda0_at_kappa_168",
           "kappa": "transition_kappa_at_lambda0_0.01"}[which]
    rec = r.json("fig6", key)
    if not rec.get("transition"):
        raise Missing(f"data/fig6: {key} has no transition")
    return {**rec["transition"], "behaviour": rec["behaviour"]}


def bracket_reading(which: str, limits: tuple[float, float], unit: str) -> ReadingFn:
    def fn(r: Reader) -> tuple[str, Judgement]:
        t = transition(r, which)
        kind = "fold" if t["kind"] == "fold" else "steepest, no fold"
        return f"{t['value']:.5g} {unit} ({kind})", bracket(float(t["value"]), *limits)

    return fn


register("fig6-lambda0-bracket", bracket_reading("lambda0", paper.LAMBDA0_BRACKET, "pN/nm"))
register("fig6-kappa-bracket", bracket_reading("kappa", paper.KAPPA_BRACKET, "pN nm"))


def transition_trend(name: str, direction: str) -> ReadingFn:
    """Reading: the transition value of the (b, c) series is monotone in the fixed
    parameter (kappa)."""

    def fn(r: Reader) -> tuple[str, Judgement]:
        pts = [(s["fixed"], float(s["transition"]["value"])) for s in series(r, name, "bc")
               if s.get("transition")]
        if len(pts) < 2:
            raise Missing("fewer than two transitions")
        x, y = (np.array(v) for v in zip(*pts, strict=True))
        q = parameter(PANELS[(name, "bc")][0])
        text = ", ".join(f"{v:.4g}" for v in y) + f" {q.unit} at kappa " + \
            ", ".join(f"{k:g}" for k in x)
        return text, trend([Curve(x, y)], direction)

    return fn


register("fig6-transition-tension-vs-kappa", transition_trend("fig6", "increasing"))
register("fig7-d0-transition-vs-kappa", transition_trend("fig7", "decreasing"))


@reading("fig6e-three-behaviours")
def _three_behaviours(r: Reader) -> tuple[str, Judgement]:
    ss = series(r, "fig6", "ef")
    if len(ss) < 3:
        raise Missing("fewer than three lambda0 curves")
    low, high = ss[0], ss[-1]
    text = "; ".join(f"{s['fixed']:g}: {s['behaviour']}" for s in ss)
    return text, checks([
        (f"long tubes reached smoothly at lambda0 {low['fixed']:g}",
         low["behaviour"] in ("tubes throughout", "continuous", "gradual")),
        (f"domes throughout at lambda0 {high['fixed']:g}", high["behaviour"] ==
         "domes throughout"),
        ("a snapthrough in between", any(folds(s) for s in ss[1:-1]))])


def shapes_reading(name: str, keys: dict[str, str]) -> ReadingFn:
    """Reading: the shapes shown either side of each transition (panel -> sidecar key): no
    overhang before, an overhang after."""

    def fn(r: Reader) -> tuple[str, Judgement]:
        named, text = [], []
        for panel, key in keys.items():
            behaviour = r.json(name, f"{key}/behaviour")
            if behaviour not in TRANSITIONS:
                raise Missing(f"({panel}): no transition in range ({behaviour})")
            roles = {s["role"]: s for s in r.json(name, f"{key}/shapes[*]", many=True)}
            for role, want in (("before", False), ("after", True)):
                s = roles.get(role)
                named.append((f"({panel}) {'an overhang' if want else 'no overhang'} {role}",
                              s is not None and bool(s["overhang"]) == want))
                if s is not None:
                    text.append(f"({panel}) {role} {s['value']:.4g}: "
                                f"{'tube' if s['overhang'] else 'dome'}")
        return ", ".join(text), checks(named)

    return fn


register("fig6-shapes-before-after", shapes_reading(
    "fig6", {"a": "transition_lambda0_at_kappa_168", "d": "transition_kappa_at_lambda0_0.01"}))
register("fig7a-shapes", shapes_reading("fig7", {"a": "transition_d0_at_kappa_42"}))
register("fig7d-shapes-d0-017", shapes_reading("fig7", {"d": "transition_coat_area_at_d0_0.017"}))


@reading("fig7e-other-d0-no-transition")
def _other_d0(r: Reader) -> tuple[str, Judgement]:
    ss = [s for s in series(r, "fig7", "ef") if not math.isclose(s["fixed"], 0.017)]
    named, text = [], []
    for s in ss:
        e = curve_rows(r, "fig7", s).sort_values("coat_area_nm2")["energy_pN_nm"]
        mono = bool(e.is_monotonic_increasing or e.is_monotonic_decreasing)
        named += [(f"D0 {s['fixed']:g}: no transition", s["behaviour"] in
                   ("domes throughout", "tubes throughout")),
                  (f"D0 {s['fixed']:g}: E monotonic", mono)]
        text.append(f"D0 {s['fixed']:g}: {describe(r, 'fig7', s)}, E "
                    f"{'monotonic' if mono else 'not monotonic'}")
    return "; ".join(text), checks(named)


@reading("results-rigidity-like-tension")
def _rigidity_like_tension(r: Reader) -> tuple[str, Judgement]:
    spread = r.json("fig6", "lambda_tilde_of_transitions/relative_spread")
    per = r.json("fig6", "lambda_tilde_of_transitions/per_curve")
    if spread is None or len(per) < 2:
        raise Missing("fewer than two transitions")
    return (f"{len(per)} transitions at lambda0 R0^2/kappa within {spread:.1e} (relative)",
            collapse([float(spread)], threshold("collapse_exact"), "curve sets"))


# ---------------------------------------------------------------- Fig S1


def coats(r: Reader) -> list[dict[str, Any]]:
    """The Fig S1 records, one per coat area (a --quick run has one)."""
    return r.json("figS1", "coats[*]", many=True)


def lags(r: Reader) -> list[tuple[dict[str, Any], float]]:
    """Per Fig S1 coat: its record and the largest difference (nm) between the forward and
    the backward sweep's lengths at the same lambda0 (two solutions at one tension: the lag)."""
    t = r.csv("figS1", "", ["panel", "kind", "series", "lambda0_pN_per_nm", "length_nm",
                            "converged"], "kind == 'sweep'")
    t = t[(t["kind"] == "sweep") & flag(t["converged"])]
    out = []
    for c in coats(r):
        g = t[t["panel"] == c["panel"]]
        fwd, bwd = (g[g["series"] == f"{d} sweep"].set_index("lambda0_pN_per_nm")["length_nm"]
                    for d in ("forward", "backward"))
        both = fwd.index.intersection(bwd.index)
        out.append((c, float((fwd[both] - bwd[both]).abs().max()) if len(both) else 0.0))
    return out


@reading("figS1-hysteresis")
def _hysteresis(r: Reader) -> tuple[str, Judgement]:
    named, text = [], []
    lag = threshold("two_solutions_nm")
    for c, dl in lags(r):
        pair = c.get("fold_pair")
        where = f"coat {c['coat_area_nm2']:,.0f}"
        named += [(f"{where}: fold pair", pair is not None),
                  (f"{where}: forward and backward sweeps {lag:g} nm apart at one tension",
                   dl >= lag)]
        text.append(f"{where}: folds " + (" / ".join(f"{v:.5g}" for v in pair) if pair else
                                          "none") + f" pN/nm, sweeps up to {dl:.0f} nm apart")
    return "; ".join(text), checks(named)


@reading("figS1-energy-lag")
def _energy_lag(r: Reader) -> tuple[str, Judgement]:
    t = r.csv("figS1", "", ["panel", "kind", "series", "lambda0_pN_per_nm", "length_nm",
                            "energy_pN_nm", "converged"], "kind == 'sweep'")
    t = t[(t["kind"] == "sweep") & flag(t["converged"])]
    ratios = []
    for _, g in t.groupby(["panel", "series"], sort=False):
        dl = np.abs(np.diff(g["length_nm"].to_numpy(float)))
        de = np.abs(np.diff(g["energy_pN_nm"].to_numpy(float)))
        k = int(np.argmax(dl))
        ratios.append(float(de[k] / max(np.median(np.delete(de, k)), 1e-300)))
    thr = threshold("energy_jump")
    return (f"|dE| at the jump / median |dE|: {', '.join(f'{x:.0f}' for x in ratios)}",
            fold([x >= thr for x in ratios], "sweeps (energy)"))


__all__ = ["PANELS", "series", "one_series", "folds", "curve_rows", "natural_sweep",
           "describe", "energy_change", "transition", "coats"]
