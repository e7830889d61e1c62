"""Figs 6, 7, S1 and compare-models: transitions, folds, hysteresis window, outputs.

Direct curve analyses at tol 1e-4 over short ranges (lambda0 / kappa traces take ~1 s) plus one
--quick run of each figure (tol 1e-3), whose sidecars supply the D0, coat-area and Fig S1
numbers (D0 traces cost ~1 s a point, so they are not repeated here).

Regression tolerances, from comparing solver tolerances once on these very curves (tol 1e-3 /
1e-4 / 1e-5): tol 1e-4 vs 1e-5 moved the published steepest lambda0 (kappa 168) by 5e-8
relative, the steepest kappa by 4e-8, the variational folds by 4e-7, the Maxwell point by 1e-8
and the D0 = 0.017 fold pair by 2e-6; so RTOL_TIGHT = 2e-5 (10x the largest). tol 1e-3 vs 1e-4
moved them by <= 6e-5 (D0 fold 0.0167119 vs 0.0167120 1/nm, coat-area fold 56,270.4 vs
56,270.6 nm^2 too); the --quick regressions use RTOL_QUICK = 1e-3, as a state solved twice at
tol 1e-3 on different meshes may differ by up to the tolerance.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from replicate import drawing
from replicate.branches import behaviour
from replicate.figures import fig6, fig7, figs1
from replicate.membrane import curve as analyse_curve
from replicate.membrane import natural_sweep
from replicate.model import Params
from replicate.parameters import parameter
from replicate.pipeline import load
from replicate.registry import registry
from replicate.series import jump, start_guess
from replicate.solver import SolverSettings

RTOL_TIGHT = 2e-5
RTOL_QUICK = 1e-3
TOL4 = SolverSettings(tol=1e-4)  # max_nodes 5,000: same results, cheaper
PAPER = Params(kappa=168.0, d0=0.015, coat_area=37700.0)


# ---------------------------------------------------------------- direct analyses (tol 1e-4)


@pytest.fixture(scope="module")
def published_lambda0():
    return analyse_curve(PAPER, "lambda0", 0.01, 0.04, TOL4)


def test_lambda0_transition_at_kappa_168_published(published_lambda0, num_regression):
    """Published model: no fold; steepest point inside the paper's bracket 0.017-0.023."""
    an = published_lambda0
    assert an.folds == ()
    assert an.transition is not None and an.transition.kind == "steepest"
    assert 0.017 < an.transition.value < 0.023
    assert behaviour(an) == "continuous"
    num_regression.check({"lambda0_pN_per_nm": np.array([an.transition.value]),
                          "length_nm": np.array([an.transition.height])},
                         default_tolerance={"rtol": RTOL_TIGHT})


def test_kappa_transition_at_lambda0_001_is_the_same_lambda_tilde(published_lambda0,
                                                                  num_regression):
    """kappa enters only through lambda0 R0^2 / kappa: the kappa transition at lambda0 = 0.01
    is the lambda0 transition at kappa = 168 rescaled (no fold either)."""
    an = analyse_curve(PAPER.with_(lambda0=0.01), "kappa", 42.0, 168.0, TOL4)
    assert an.folds == () and an.transition.kind == "steepest"
    k = an.transition.value
    assert 70.0 < k < 100.0
    lam = published_lambda0.transition.value
    assert math.isclose(0.01 / k, lam / 168.0, rel_tol=2e-3)
    num_regression.check({"kappa_pN_nm": np.array([k])},
                         default_tolerance={"rtol": RTOL_TIGHT})


def test_variational_folds_and_maxwell_point(num_regression):
    """Variational model: a genuine fold pair with the Maxwell point between the folds."""
    an = analyse_curve(PAPER.with_(model="variational"), "lambda0", 0.035, 0.06, TOL4)
    assert len(an.folds) == 2 and an.transition.kind == "fold"
    lo, hi = an.bistable
    assert 0.040 < lo < hi < 0.052
    assert lo < an.maxwell < hi
    assert not an.stable[an.segment == 1].any() and an.stable[an.segment != 1].all()
    num_regression.check({"fold_lo": np.array([lo]), "fold_hi": np.array([hi]),
                          "maxwell": np.array([an.maxwell])},
                         default_tolerance={"rtol": RTOL_TIGHT})


def test_natural_sweeps_jump_at_the_folds():
    """Fig S1 protocol on a short grid: forward jumps at the upper fold, backward at the
    lower, so forward jumps above backward and both lie inside the fold pair."""
    base = PAPER.with_(d0=0.017)
    an = analyse_curve(base, "lambda0", 0.042, 0.046, TOL4)
    lo, hi = an.bistable
    assert hi - lo > 5e-4
    values = list(np.round(np.arange(0.0428, 0.04501, 2e-4), 6))
    fwd, bwd = (jump(natural_sweep(base, "lambda0", v, TOL4, start_guess(an, v), an))
                for v in (values, values[::-1]))
    rep = figs1.check(an, fwd, bwd)
    assert rep["forward_inside"] and rep["backward_inside"] and rep["forward_above_backward"]
    assert fwd["jump_nm"] < -20 and bwd["jump_nm"] > 20  # tube -> dome and dome -> tube


# ---------------------------------------------------------------- each figure once, --quick


@pytest.fixture(scope="module")
def quick_runs(quick_all):
    """The sidecars of the session's `replicate all --quick` run (conftest.quick_all)."""
    return quick_all.out, {name: quick_all.sidecar(name)
                           for name in ("fig6", "fig7", "figS1", "models")}


@pytest.mark.parametrize("name", ["fig6", "fig7", "figS1", "models"])
def test_quick_outputs(quick_runs, name):
    out, records = quick_runs
    rec = records[name]
    for key, path in rec["outputs"].items():
        assert Path(path).exists() and Path(path).stat().st_size > 0, key
    raw = pd.read_csv(rec["outputs"]["csv"], dtype=str, keep_default_na=False)
    assert not {"nan", "inf", "-inf"} & {v.lower() for v in raw.to_numpy().ravel()}
    for col in ("length_nm", "radius_nm", "energy_pN_nm", "energy_over_kappa"):
        assert np.isfinite(pd.to_numeric(raw.loc[raw["converged"] == "True", col])).all()
    states = raw[(raw["kind"] != "steepest") & (raw["converged"] == "True")]
    assert set(states["branch"]) <= {"dome", "unstable", "intermediate", "tube", "fold"}
    assert set(raw.loc[raw["kind"] == "steepest", "branch"]) <= {""}  # a point, not a state
    df = pd.read_csv(rec["outputs"]["csv"])
    assert {"panel", "kind", "series", "swept", "length_nm", "energy_pN_nm"} <= set(df.columns)
    assert {"sweep", "curve"} <= set(df["kind"])
    assert df["converged"].all(), df.loc[~df["converged"], "reason"].tolist()
    side = json.loads((out / "data" / f"{name}.json").read_text())
    assert side["accuracy"] and side["config"]["quick"] is True


def test_fig6_quick_findings(quick_runs):
    rec = quick_runs[1]["fig6"]
    t = rec["transition_lambda0_at_kappa_168"]["transition"]
    assert t["kind"] == "steepest" and 0.017 < t["value"] < 0.023
    beh = {s["series"]: s["behaviour"] for s in rec["series"]}
    assert beh["lambda0 = 0.001 pN/nm"] == "tubes throughout"
    assert beh["lambda0 = 0.1 pN/nm"] == "domes throughout"
    assert beh["lambda0 = 0.01 pN/nm"] == "continuous"
    assert rec["lambda_tilde_of_transitions"]["relative_spread"] < 2e-3
    shapes = pd.read_csv(rec["outputs"]["csv_shapes"])
    assert set(shapes["role"]) == {"before", "after"}
    a = shapes[shapes["panel"] == "a"].groupby("role")["length_nm"].first()
    assert a["after"] > a["before"] + 30  # the tube side is longer


def test_fig7_quick_transitions(quick_runs, num_regression):
    rec = quick_runs[1]["fig7"]
    d0 = rec["transition_d0_at_kappa_42"]["transition"]
    coat = {s["series"]: s for s in rec["series"]}["D0 = 0.015 1/nm"]["transition"]
    assert d0["kind"] == "fold" and 0.0165 < d0["value"] < 0.0169
    assert coat["kind"] == "fold" and 54000 < coat["value"] < 58000
    assert rec["coat_area_behaviour_per_d0"]["d0=0.01"] == "domes throughout"
    folds = {s["series"]: s["folds"] for s in rec["series"]}
    d0_lo, d0_hi = sorted(f["value"] for f in folds["kappa = 42 pN nm"])
    c_lo, c_hi = sorted(f["value"] for f in folds["D0 = 0.015 1/nm"])
    num_regression.check({"d0_fold_lo": np.array([d0_lo]), "d0_fold_hi": np.array([d0_hi]),
                          "coat_fold_lo": np.array([c_lo]), "coat_fold_hi": np.array([c_hi])},
                         default_tolerance={"rtol": RTOL_QUICK})


def test_figS1_quick_hysteresis(quick_runs, num_regression):
    coat = quick_runs[1]["figS1"]["coats"][0]
    assert coat["coat_area_nm2"] == 37700.0
    assert coat["consistent"] is True
    lo, hi = coat["fold_pair"]
    b, f = coat["hysteresis_window"]
    assert lo <= b < f <= hi
    num_regression.check({"fold_lo": np.array([lo]), "fold_hi": np.array([hi]),
                          "backward_last_dome": np.array([b]),
                          "forward_last_tube": np.array([f])},
                         default_tolerance={"rtol": RTOL_QUICK})


def test_models_quick_readings(quick_runs):
    rec = quick_runs[1]["models"]
    pub, var = rec["models"]["published"], rec["models"]["variational"]
    assert rec["published_in_paper_bracket"] is True
    assert pub["transition_lambda0_at_kappa_168"]["kind"] == "steepest"
    assert var["transition_lambda0_at_kappa_168"]["kind"] == "fold"
    # the same lambda_tilde reading from the lambda0 and the kappa curves
    for m in (pub, var):
        a = m["transition_lambda0_at_kappa_168"]["lambda_tilde"]
        b = m["transition_kappa_at_lambda0_0.01"]["lambda_tilde"]
        assert math.isclose(a, b, rel_tol=2e-3)
    # only the variational states are equilibria of the energy
    # (relative first variation |dF| / (int |dW| + |dT|): measured, --quick, variational
    # max ~2e-4 at tol 1e-3, published min ~0.05 anywhere along the curve)
    var_max = var["first_variation_max_relative"]["max"]
    assert var_max < 1e-3
    assert pub["first_variation_max_relative"]["min"] > 30 * var_max


@pytest.mark.parametrize("name", ["fig6", "fig7", "figS1"])
def test_branch_labels_agree_with_the_folds(quick_runs, name):
    """On every traced curve: folds -> dome before the first, tube beyond the last, unstable
    between (fold rule), fold states labelled fold; no fold -> by the shape (l >= 4 R: tube).
    Re-derived from the rows of the CSV, independently of the labelling code."""
    out, records = quick_runs
    df = pd.read_csv(records[name]["outputs"]["csv"])
    checked = 0
    for (_, _), g in df.groupby(["panel", "series"], sort=False):
        curve = g[g["kind"] == "curve"].sort_values("length_nm")
        if curve.empty:
            continue
        folds = np.sort(g.loc[g["kind"] == "fold", "length_nm"].to_numpy())
        for length, radius, branch in zip(curve["length_nm"], curve["radius_nm"],
                                          curve["branch"], strict=True):
            if branch == "fold":
                assert np.min(np.abs(folds - length)) < 1e-6
                continue
            if folds.size:
                k = int((length > folds + 1e-9).sum())
                want = "dome" if k == 0 else "tube" if k == folds.size else "unstable"
            else:  # no fold: a tube is at least 4 radii long
                want = "tube" if length >= 4 * radius else "dome"
            assert branch == want, (name, length, branch, want)
            checked += 1
        if folds.size:  # a row beyond the last fold on the tube side is a tube
            assert curve["branch"].iloc[-1] == "tube"
    assert checked > 30


# ---------------------------------------------------------------- the paper's parameters


def test_fig7_has_the_papers_parameters(quick_runs):
    """Four kappa in (b, c) (our reading 21, 42, 84, 168, said in the sidecar); the D0 = 0.017
    coat-area curve folds and (d) shows it: the dome at the fold and the overhanging tube at
    the same coat area; the coat axis is the paper's 25,312-62,832 nm^2."""
    out, records = quick_runs
    rec = records["fig7"]
    df = pd.read_csv(rec["outputs"]["csv"])
    kappas = [f"kappa = {k:g} pN nm" for k in (21, 42, 84, 168)]
    assert list(df.loc[df["panel"] == "bc", "series"].unique()) == kappas
    assert "our reading" in rec["kappas"]
    assert rec["coat_area_behaviour_per_d0"]["d0=0.017"] == "snapthrough"
    coat = df[(df["panel"] == "ef") & (df["series"] == "D0 = 0.017 1/nm")]
    assert (coat["kind"] == "fold").sum() == 2 and (coat["branch"] == "unstable").any()
    reading = rec["transition_coat_area_at_d0_0.017"]
    assert reading["transition"]["kind"] == "fold"
    assert [(s["role"], s["overhang"]) for s in reading["shapes"]] == [("before", False),
                                                                       ("after", True)]
    shapes = pd.read_csv(rec["outputs"]["csv_shapes"])
    assert set(shapes.loc[shapes["panel"] == "d", "d0_per_nm"]) == {0.017}
    assert rec["sweeps"]["coat_area"]["range_nm2"] == [25312.0, 62832.0] == list(fig7.COAT_RANGE)
    assert "Table 2" in rec["sweeps"]["coat_area"]["note"]


@pytest.mark.parametrize("name", ["fig6", "fig7", "figS1", "models"])
def test_csv_rows_span_the_stated_ranges(quick_runs, name):
    """Every row of a traced series lies in the range the figure states, and the traced curve
    reaches both ends (states solved at the range ends): the sidecar's range is the CSV's.
    Fig 7's D0 curves are traced over the windows its sidecar lists."""
    out, records = quick_runs
    rec = records[name]
    df = pd.read_csv(rec["outputs"]["csv"])
    windows = rec.get("d0_trace_windows_per_nm", {})
    for (panel, series), g in df.groupby(["panel", "series"], sort=False):
        col = parameter(g["swept"].iloc[0]).column
        if name == "fig7" and panel == "ef":
            lo, hi = rec["sweeps"]["coat_area"]["range_nm2"]
        elif name == "fig7":
            lo, hi = windows[series.replace(" = ", "=").replace(" pN nm", "")]
        elif name == "figS1":
            lo, hi = figs1.LAMBDA_RANGE
        else:
            sweep_values = df.loc[(df["panel"] == panel) & (df["kind"] == "sweep"), col]
            lo, hi = sweep_values.min(), sweep_values.max()
        curve = g.loc[g["kind"].isin(["curve", "fold", "steepest"]), col]
        if curve.empty:
            continue
        assert curve.min() >= lo * (1 - 1e-9) and curve.max() <= hi * (1 + 1e-9), (panel, series)
        assert math.isclose(curve.min(), lo, rel_tol=1e-9), (panel, series)
        assert math.isclose(curve.max(), hi, rel_tol=1e-9), (panel, series)


def test_fig6_shapes_at_the_papers_brackets(quick_runs):
    """The published curves do not fold at D0 0.015: (a, d) show the states at the ends of the
    paper's brackets, dome side first (lambda0 0.023 then 0.017; kappa 77.7 then 88.2), and
    the legend title says so; the dome has no overhang, the tube has one."""
    rec = quick_runs[1]["fig6"]
    shapes = pd.read_csv(rec["outputs"]["csv_shapes"])
    first = shapes.groupby(["panel", "role"]).first()
    assert first.loc[("a", "before"), "lambda0_pN_per_nm"] == 0.023
    assert first.loc[("a", "after"), "lambda0_pN_per_nm"] == 0.017
    assert first.loc[("d", "before"), "kappa_pN_nm"] == 77.7
    assert first.loc[("d", "after"), "kappa_pN_nm"] == 88.2
    assert not first.loc[("a", "before"), "overhang"] and first.loc[("a", "after"), "overhang"]
    assert shapes["note"].str.contains("paper's bracket ends").all()
    assert rec["transition_lambda0_at_kappa_168"]["paper_bracket"] == list(fig6.LAMBDA0_BRACKET)
    assert rec["transition_kappa_at_lambda0_0.01"]["paper_bracket"] == list(fig6.KAPPA_BRACKET)


# ---------------------------------------------------------------- overhang


@pytest.mark.parametrize("name", ["fig6", "fig7", "figS1", "models"])
def test_overhang_along_the_curves(quick_runs, name):
    """Every state row carries the overhang flag (the steepest point, not a state, none);
    along each traced curve it switches once at most, from the domes to the tubes."""
    df = pd.read_csv(quick_runs[1][name]["outputs"]["csv"], dtype={"overhang": object})
    assert df.loc[df["kind"] == "steepest", "overhang"].isna().all()
    states = df[df["kind"] != "steepest"]
    assert states["overhang"].isin(["True", "False"]).all()
    for _, g in states.groupby(["panel", "series"], sort=False):
        c = g[g["kind"].isin(["curve", "fold"])].sort_values("length_nm")
        flags = (c["overhang"] == "True").to_numpy(dtype=int)
        assert (np.diff(flags) >= 0).all()


def test_overhang_domes_and_tubes(quick_runs):
    """Fig 6 (e, f) at D0 0.015: every state at lambda0 0.1 pN/nm is a dome without overhang,
    every state at lambda0 0.001 pN/nm an overhanging tube."""
    df = load(next(s for s in registry() if s.name == "fig6"), quick_runs[0]).table
    states = df[df["kind"] != "steepest"]
    assert df["overhang"].dtype == "boolean"  # typed when read: True / False, never strings
    high = states.loc[states["series"] == "lambda0 = 0.1 pN/nm", "overhang"]
    low = states.loc[states["series"] == "lambda0 = 0.001 pN/nm", "overhang"]
    assert len(high) > 3 and len(low) > 3 and high.notna().all() and low.notna().all()
    assert not high.any() and low.all()


# ---------------------------------------------------------------- what a reader sees


def _redrawn(quick_runs, name):
    spec = next(s for s in registry() if s.name == name)
    return spec.plot(load(spec, quick_runs[0]))


@pytest.mark.parametrize("name", ["fig6", "fig7", "figS1", "models"])
def test_the_caption_says_what_the_dashes_mean(quick_runs, name):
    """The caption names the fold rule behind the dashed (unstable) branches and, for the
    published model, that its states are not equilibria of the energy (what every figure
    shares, legends off the data included: tests/test_figure_style.py)."""
    fig = _redrawn(quick_runs, name)
    caption = fig.get_suptitle()
    assert "fold rule" in caption and "not equilibria of the energy" in caption


@pytest.mark.parametrize("name,styles", [
    ("fig6", ["traced, stable", "steepest (no fold)"]),  # published, D0 0.015: no fold
    ("fig7", ["traced, stable", "traced, unstable (fold rule)", "fold"]),
    ("figS1", ["traced, stable", "traced, unstable (fold rule)", "fold"])])
def test_legends_list_the_styles_that_occur(quick_runs, name, styles):
    """The curve symbols in the legend are those drawn in the figure (at --quick the fig7 D0
    windows hold no steepest point), and the figS1 panels hold no legend: one for all, below
    (not on a curve)."""
    fig = _redrawn(quick_runs, name)
    texts = [t.get_text() for leg in fig.legends for t in leg.texts]
    assert [t for t in texts if t in {v[0] for v in drawing.CURVE_STYLES.values()}] == styles
    if name == "figS1":
        assert all(ax.get_legend() is None for ax in fig.axes)
