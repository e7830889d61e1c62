"""Two-parameter fold continuation (replicate.foldcurve): fold curves, the cusp, Jacobians, the
Fig 8 helper and ``replicate folds`` / ``replicate cusp``.

Measured (tol 1e-4, published model, kappa 168, coat 37,700 nm^2):
- the fold curve in (lambda0, D0) passes through the folds that the one-parameter trace
  (membrane.curve: continuation.trace + analyse) finds, both solved tight at the fold
  (foldsystem.refine): lambda0 agrees to 1e-8 relative, the tip height to < 1e-3 nm;
- the cusp of the lambda0 folds lies at D0 = 0.0154561677 1/nm (solved tight: tol 1e-4
  0.01545616768, a search at tol 1e-7 0.01545616768, 3e-10 apart). The
  bisection over nine traced curves that it replaces (its regression fixture
  tests/test_continuation/test_cusp_between_non_folding_and_folding_d0.csv: 0.0154550564,
  brentq rtol 1e-5) lies 7.2e-5 below: the root of its fold indicator, a spline slope through
  points 6 nm apart, carries that interpolation error, ~100x the fold curve's spread.
"""

import json

import numpy as np
import pandas as pd
import pytest
from click.testing import CliRunner

from replicate import Params, SolverSettings
from replicate.cli import cli
from replicate.foldcurve import (
    beside_fold,
    extended_jacobian_check,
    find_cusp,
    fold_curve,
    folds_along,
    folds_at,
)
from replicate.membrane import curve as analyse_curve
from replicate.parameters import NAMES, parameter
from replicate.solver import Solution, solve

BASE = Params(kappa=168, coat_area=37700)
LAMBDA_RANGE = (0.005, 0.1)
CUSP_D0 = 0.0154561677
COLUMNS = ["fold", *(parameter(p).column for p in NAMES), "length_nm", "energy_pN_nm",
           "radius_nm", "energy_over_kappa", "cusp"]


@pytest.fixture(scope="module")
def curve():
    """The lambda0 fold pair for D0 in [0.016, 0.018] (above the cusp: two separate folds)."""
    return fold_curve(BASE, "lambda0", "d0", (0.016, 0.018), p1_range=LAMBDA_RANGE)


@pytest.fixture(scope="module")
def traced():
    """The folds of the one-parameter traces at three values of D0."""
    return {d0: analyse_curve(BASE.with_(d0=d0), "lambda0", *LAMBDA_RANGE).folds
            for d0 in (0.016, 0.017, 0.018)}


@pytest.fixture(scope="module")
def cusp_curve():
    return find_cusp(BASE, "lambda0", "d0", (0.015, 0.017), p1_range=LAMBDA_RANGE)


def test_curve_table(curve):
    t = curve.table
    assert list(t.columns) == COLUMNS
    assert set(t["fold"]) == {"lower", "upper"} and not t["cusp"].any()
    assert np.all(np.isfinite(t[COLUMNS[1:-1]].to_numpy(float)))
    assert t["d0_per_nm"].between(0.016, 0.018).all()
    for _, g in t.groupby("fold"):
        assert g["d0_per_nm"].min() == pytest.approx(0.016, abs=1e-12)  # exact ends
        assert g["d0_per_nm"].max() == pytest.approx(0.018, abs=1e-12)
    lower, upper = t[t.fold == "lower"], t[t.fold == "upper"]
    assert lower["length_nm"].max() < upper["length_nm"].min()
    assert curve.cusp is None and curve.n_solves > 0
    summary = json.loads(json.dumps(curve.summary()))  # JSON as the sidecar holds it
    assert summary["folds"] == ["lower", "upper"] and summary["n_points"] == len(t)
    assert summary["p2_range"] == [0.016, 0.018] and summary["cusps"] == []
    assert summary["p1_range"] == list(LAMBDA_RANGE)


@pytest.mark.parametrize("d0", [0.016, 0.017, 0.018])
def test_curve_passes_through_traced_folds(curve, traced, d0):
    folds = traced[d0]
    assert len(folds) == 2
    direct = folds_at(curve, d0)
    for name, fold in zip(("lower", "upper"), sorted(folds, key=lambda f: f.height),
                          strict=True):
        p = direct[name]
        assert p.value2 == pytest.approx(d0, rel=1e-12)
        assert p.value1 == pytest.approx(fold.value, rel=2e-8)
        assert p.length_nm == pytest.approx(fold.height, abs=1e-3)


def test_folds_along_for_fig8(traced):
    """Per D0 the folds as continuation.Fold: value, tip height, kind as the trace finds it and
    a Solution at the fold that warm-starts a natural solve; empty below the cusp."""
    along = folds_along(BASE, "lambda0", "d0", [0.015, 0.016, 0.017, 0.018],
                        p1_range=LAMBDA_RANGE)
    assert along[0.015] == []
    for d0 in (0.016, 0.017, 0.018):
        got, want = along[d0], sorted(traced[d0], key=lambda f: f.height)
        assert [f.kind for f in got] == [f.kind for f in want] == ["min", "max"]
        for f, w in zip(got, want, strict=True):
            assert f.value == pytest.approx(w.value, rel=2e-8)
            assert isinstance(f.state, Solution) and f.state.params.d0 == pytest.approx(d0)
            assert f.state.params.lambda0 == pytest.approx(f.value, rel=1e-12)
    fold = along[0.017][0]  # the lower fold, a minimum of lambda0: the dome exists above it
    dome, middle = beside_fold(fold, "lambda0")
    assert dome.length_nm == pytest.approx(fold.height - 0.5, abs=1e-9)
    assert dome.params.lambda0 > fold.value and middle.params.lambda0 > fold.value
    warm = solve(dome.params.with_(lambda0=1.001 * fold.value), guess=dome)
    assert fold.height - 5.0 < warm.length_nm < fold.height  # on the dome branch


def test_cusp_between_traces_without_and_with_folds(cusp_curve):
    """The cusp is the extremum (minimum) of D0 along the fold curve, both folds end there, and
    the one-parameter traces agree: 0.5 % below it the curve in lambda0 has no fold, 0.5 %
    above it a pair."""
    c = cusp_curve.cusp
    assert c is not None
    t = cusp_curve.table
    assert set(t["fold"]) >= {"lower"} and t["cusp"].sum() >= 1
    assert t["d0_per_nm"].min() == pytest.approx(c.value2, rel=1e-12)
    assert t.loc[t["cusp"], "d0_per_nm"].to_numpy() == pytest.approx(c.value2, rel=1e-12)
    assert c.value2 == pytest.approx(CUSP_D0, rel=1e-8)
    assert c.rel_error < 1e-6
    below, above = (analyse_curve(BASE.with_(d0=c.value2 * f), "lambda0", *LAMBDA_RANGE)
                    for f in (0.995, 1.005))
    assert below.folds == () and len(above.folds) == 2


def test_cusp_converged_in_tolerance(cusp_curve):
    tight = find_cusp(BASE, "lambda0", "d0", (0.015, 0.017), SolverSettings(tol=1e-5),
                      p1_range=LAMBDA_RANGE)
    assert tight.cusp.value2 == pytest.approx(cusp_curve.cusp.value2, rel=1e-8)
    assert tight.cusp.value1 == pytest.approx(cusp_curve.cusp.value1, rel=1e-7)
    assert tight.cusp.length_nm == pytest.approx(cusp_curve.cusp.length_nm, abs=0.05)


def test_extended_jacobian(curve):
    for p1, p2 in (("lambda0", "d0"), ("coat_area", "d0"), ("coat_area", "kappa")):
        err = extended_jacobian_check(curve.points[0], p1, p2)
        assert err["dfdy"] < 1e-6, (p1, p2)
        assert err["dfdp"] < 1e-6, (p1, p2)
        assert err["bc"] < 1e-8, (p1, p2)


def test_lambda_kappa_published_has_no_fold():
    fc = fold_curve(Params(d0=0.015, coat_area=37700), "lambda0", "kappa", (21.0, 336.0))
    assert not fc.has_folds and fc.cusp is None
    assert fc.message.startswith("no fold")
    assert list(fc.table.columns) == COLUMNS and fc.table.empty
    assert folds_at(fc, 42.0) == {}


def test_lambda_kappa_variational_lines():
    """Fold lines lambda0/kappa = const; at kappa 168 they hit the traced variational folds
    (continuation regression fixture: 0.0438958 / 0.0487384 pN/nm)."""
    base = Params(d0=0.015, coat_area=37700, model="variational", kappa=168)
    fc = fold_curve(base, "lambda0", "kappa", (21.0, 336.0))
    t = fc.table
    assert set(t["fold"]) == {"lower", "upper"}
    for name, want in (("lower", 0.0438957867), ("upper", 0.0487383775)):
        g = t[t.fold == name]
        ratio = g["lambda0_pN_per_nm"] / g["kappa_pN_nm"]
        assert np.ptp(ratio) < 1e-15
        assert ratio.iloc[0] * 168 == pytest.approx(want, rel=2e-8)
        assert np.ptp(g["length_nm"]) == 0
        at = folds_at(fc, 168.0)[name]
        assert at.value1 == pytest.approx(want, rel=2e-8)
        assert at.solution.params.kappa == 168.0


def test_folds_cli_json(tmp_path):
    res = CliRunner().invoke(cli, ["folds", "--param", "lambda0", "--second", "d0", "--from",
                                   "0.016", "--to", "0.017", "--kappa", "168", "--param-from",
                                   "0.005", "--json", "--out", str(tmp_path)])
    assert res.exit_code == 0, res.output
    record = json.loads(res.output)
    assert record["folds"] == ["lower", "upper"] and record["cusps"] == []
    assert record["n_solves"] > 0 and record["model"] == "published"
    path = tmp_path / "data" / "folds_lambda0_d0.csv"
    header = path.read_text().splitlines()[0].split(",")
    assert header == COLUMNS
    table = pd.read_csv(path)  # the rows the JSON counts, inside the ranges asked for
    assert len(table) == record["n_points"]
    assert table["d0_per_nm"].between(0.016, 0.017).all()
    assert table["lambda0_pN_per_nm"].between(0.005, 0.1).all()
    assert (tmp_path / "figures" / "folds_lambda0_d0.png").exists()
    sidecar = json.loads((tmp_path / "data" / "folds_lambda0_d0.json").read_text())
    assert sidecar["result"]["p2_range"] == [0.016, 0.017]


def test_cusp_cli(tmp_path):
    res = CliRunner().invoke(cli, ["cusp", "--kappa", "168", "--from", "0.005",
                                   "--second-from", "0.015", "--second-to", "0.017"])
    assert res.exit_code == 0, res.output
    last = res.output.strip().splitlines()[-1]
    assert last.startswith("cusp of the lambda0 folds at d0 = 0.01545") and "1/nm" in last
    assert last.rstrip().endswith("s; nothing written)")
    res = CliRunner().invoke(cli, ["cusp", "--kappa", "168", "--from", "0.005",
                                   "--second-from", "0.016", "--second-to", "0.017"])
    assert res.exit_code == 1 and "no cusp" in res.output  # a result, not bad input


@pytest.mark.slow
def test_whole_curve_through_the_cusp():
    """Started inside the range, one pseudo-arclength curve carries both folds through the
    cusp to the end of the range; the cusp row ends both."""
    fc = fold_curve(BASE, "lambda0", "d0", (0.015, 0.020), p1_range=LAMBDA_RANGE)
    c = fc.cusp
    assert len(fc.cusps) == 1 and c.value2 == pytest.approx(CUSP_D0, rel=1e-8)
    t = fc.table
    assert sorted(t.loc[t["cusp"], "fold"]) == ["lower", "upper"]
    for name in ("lower", "upper"):
        g = t[t.fold == name]
        assert g["d0_per_nm"].min() == pytest.approx(c.value2, rel=1e-12)
        assert g["d0_per_nm"].max() == pytest.approx(0.020, abs=1e-12)
    lo, up = (folds_at(fc, 0.0175)[k] for k in ("lower", "upper"))
    assert lo.length_nm < c.length_nm < up.length_nm and lo.value1 < up.value1


@pytest.mark.slow
def test_coat_area_fold_curve_through_traced_folds():
    """The (coat area, D0) pair at Fig 8's kappa 42 / lambda0 0.01: the curve passes through
    the coat-area folds that the one-parameter trace finds at D0 0.016, and the kinds (maximum
    then minimum of the coat area: the dome is at small coats) agree."""
    base = Params(kappa=42.0, lambda0=0.01)
    along = folds_along(base, "coat_area", "d0", [0.012, 0.0147, 0.016])
    traced = sorted(analyse_curve(base.with_(d0=0.016), "coat_area",
                                  *parameter("coat_area").paper_range).folds,
                    key=lambda f: f.height)
    got = along[0.016]
    assert [f.kind for f in got] == [f.kind for f in traced] == ["max", "min"]
    for f, w in zip(got, traced, strict=True):
        assert f.value == pytest.approx(w.value, rel=2e-8)
        assert f.height == pytest.approx(w.height, abs=1e-3)
    assert len(along[0.0147]) == 2  # near the largest coat (62,832 nm^2) of the range
    assert along[0.012] == []  # the folds have left the coat-area range
