"""Figures 2-5 at --quick settings: outputs, physics checks and regression of key numbers.

The figures come from the session's one `replicate all --quick` run (conftest.quick_all).
Regression tolerances are the measured solver accuracy at the quick tolerance 1e-3 (the
largest change of that number between tol 1e-3 and tol 1e-5 on the same sweep, rounded up);
a change beyond them is a change of the result, not solver noise. See ACCURACY below.
"""

from __future__ import annotations

import re

import numpy as np
import pandas as pd
import pytest

from replicate.membrane import natural_sweep
from replicate.model import Params
from replicate.pipeline import QUICK_TOL, load
from replicate.registry import registry
from replicate.solver import SolverSettings

#: rtol per quantity, from tol 1e-3 vs tol 1e-5 on the quick sweeps (see the module docstring).
ACCURACY = {
    "length_nm": 1e-4,          # measured <= 5.1e-5 (fig3/4: 3.2e-5)
    "energy_pN_nm": 1e-4,       # measured <= 4.4e-5
    "radius_nm": 1e-4,          # measured <= 2.9e-5
    "R_rel_dev_boundary": 1e-4,  # absolute; measured <= 3.2e-5
    "R_rel_dev_tube": 3e-3,     # absolute; measured <= 1.6e-3 (band mean of lambda)
    "arclength_nm": 1e-3,       # coat/cap edge on the solved shape; measured <= 6.4e-4
    "regime_x": 1e-9,           # the knee is an interval of grid values: exact unless the
}                               # state reached changes

UNITLESS = {
    "panel", "state", "converged", "reason", "restarted", "tube", "overhang", "n_nodes",
    "energy_over_kappa", "lambda0_over_kappa_d0sq", "sqrt_coat_area_times_d0",
}
UNIT = re.compile(r".*_(nm|nm2|pN_nm|pN_per_nm|per_nm)$")


def _outputs(quick_all, name):
    return {"out": quick_all.out, "csv": quick_all.csv(name), "json": quick_all.sidecar(name)}


@pytest.fixture(scope="module")
def f2(quick_all):
    return _outputs(quick_all, "fig2")


@pytest.fixture(scope="module")
def f3(quick_all):
    return _outputs(quick_all, "fig3")


@pytest.fixture(scope="module")
def f4(quick_all):
    return _outputs(quick_all, "fig4")


@pytest.fixture(scope="module")
def f5(quick_all):
    return _outputs(quick_all, "fig5")


@pytest.fixture(scope="module")
def figs(f2, f3, f4, f5):
    return {"fig2": f2, "fig3": f3, "fig4": f4, "fig5": f5}


def _summary(f, name):
    return pd.read_csv(f["out"] / "data" / f"{name}_summary.csv")


# ---------------------------------------------------------------- outputs


def test_registered_in_order():
    names = [s.name for s in registry()]
    mine = [n for n in names if n in {"fig2", "fig3", "fig4", "fig5"}]
    assert mine == ["fig2", "fig3", "fig4", "fig5"]
    aliases = {s.name: s.alias for s in registry()}
    assert [aliases[n] for n in mine] == ["inputs", "tension", "rigidity", "scaling"]


@pytest.mark.parametrize("name", ["fig2", "fig3", "fig4", "fig5"])
def test_csv_headers_carry_units_and_sidecar_parses(figs, name):
    f = figs[name]
    tables = [f["csv"]] + [pd.read_csv(p) for p in (f["out"] / "data").glob(f"{name}_*.csv")]
    for df in tables:
        no_unit = [c for c in df.columns
                   if c not in UNITLESS and not UNIT.match(c) and not c.startswith("R_rel_dev")]
        assert not no_unit, f"columns without a unit: {no_unit}"
        assert "panel" in df.columns
    side = f["json"]
    assert side["figure"] == name and side["config"]["quick"] is True
    assert side["config"]["solver"]["tol"] == QUICK_TOL
    assert "tol" in side["accuracy"] or "1e-" in side["accuracy"]
    assert (f["out"] / "figures" / f"{name}.png").stat().st_size > 10_000


def test_a_failed_point_keeps_its_row_with_the_reason():
    """A sweep whose solves cannot converge (a node cap far too small) records every failed
    point with where and why, and goes on."""
    starved = SolverSettings(tol=1e-3, n_initial=30, max_nodes=40)
    points = natural_sweep(Params(), "lambda0", [0.05, 0.04, 0.03], starved)
    assert len(points) == 3 and not any(p.converged for p in points)
    for p in points:
        assert p.state is None
        assert p.reason.startswith("failed at lambda0=") and "mesh nodes" in p.reason


# ---------------------------------------------------------------- physics


def test_fig2_inputs(f2):
    df, meta = f2["csv"], f2["json"]
    solved = df[df["state"] == "solved"]
    # cap C0 = 2 D0 = 0.03, D0 = 0; coat C0 = D0 = 0.015; outside both 0 (1/nm)
    assert solved["C0_per_nm"].iloc[0] == pytest.approx(0.030, rel=1e-9)
    assert solved["D0_per_nm"].iloc[0] == pytest.approx(0.0, abs=1e-12)
    mid = solved[solved["arclength_nm"].between(meta["solved_cap_edge_arclength_nm"] + 10,
                                                meta["solved_coat_edge_arclength_nm"] - 10)]
    assert np.allclose(mid[["C0_per_nm", "D0_per_nm"]], 0.015, rtol=1e-6)
    assert solved["C0_per_nm"].iloc[-1] == pytest.approx(0.0, abs=1e-12)
    # the same coat area on a curved shape spans more arclength than on the flat patch
    assert meta["solved_coat_edge_arclength_nm"] > meta["flat_coat_radius_nm"]
    assert meta["flat_coat_radius_nm"] == pytest.approx(np.sqrt(37700 / np.pi), rel=1e-12)


@pytest.mark.parametrize("name,param,sign", [("fig3", "lambda0_pN_per_nm", -1),
                                             ("fig4", "kappa_pN_nm", +1)])
def test_length_monotone_in_swept_parameter(f3, f4, name, param, sign):
    s = _summary({"fig3": f3, "fig4": f4}[name], name)
    assert s["converged"].all()
    for _, g in s.groupby("panel"):
        lengths = g.sort_values(param)["length_nm"].to_numpy()
        assert np.all(sign * np.diff(lengths) > 0)


def test_fig3_low_tension_gives_tubes(f3):
    s = _summary(f3, "fig3").set_index(["panel", "lambda0_pN_per_nm"])
    for panel in ("b", "c", "f"):  # D0 >= 0.015 at lambda0 = 0.001: long tubes
        row = s.loc[(panel, 0.001)]
        assert row["length_nm"] > 5 * row["radius_nm"]


def test_fig5_tube_tension_explains_the_radius_trend(f5):
    a = f5["csv"][f5["csv"]["panel"] == "a"]
    # along each (kappa, D0) curve: with lambda_tube the deviation is a near-constant offset,
    # with lambda0 it drifts with lambda0
    for _, g in a.groupby(["kappa_pN_nm", "d0_per_nm"]):
        assert g["R_rel_dev_tube"].std() < 0.2 * g["R_rel_dev_boundary"].std()
        assert np.all(g["R_rel_dev_tube"].between(-0.15, 0.0))
    dev = f5["json"]["radius_deviation"]
    assert dev["tube"]["within_curve_std"] < 0.2 * dev["boundary"]["within_curve_std"]
    assert f5["json"]["radius_explained_best_by"] == "tube"


def test_fig5_regime_change_is_a_jump_to_long_tubes(f5):
    regime = f5["json"]["regime_change_c"]
    for k in regime["per_curve"]:
        assert k["slope"] > 3 * k["median_slope"]  # a jump, not the general rise
        assert 80 < k["y_low"] < 175 < k["y_high"]  # from domes to tubes across l ~ 175 nm
        assert k["y_high"] > 1.5 * k["y_low"]


# ---------------------------------------------------------------- overhang (the paper's tube test)


def _turns_back_nm(meridian: pd.DataFrame) -> float:
    """How far (nm) r falls back along the meridian below its running maximum: > 0 exactly
    when some r is met at several heights."""
    r = meridian.sort_values("arclength_nm")["r_nm"].to_numpy()
    return float((np.maximum.accumulate(r) - r).max())


@pytest.mark.parametrize("name,param", [("fig3", "lambda0_pN_per_nm"), ("fig4", "kappa_pN_nm")])
def test_overhang_agrees_with_the_meridians(f3, f4, name, param):
    """The summary's overhang flag against the written shapes, re-derived from r(s): every
    overhanging meridian turns back by nanometres (2.5-5 nm at --quick), every other one never
    does (r non-decreasing along the arclength)."""
    f = {"fig3": f3, "fig4": f4}[name]
    summary = _summary(f, name).set_index(["panel", param])
    assert summary["overhang"].dtype == bool
    for (panel, value), g in f["csv"].groupby(["panel", param]):
        back = _turns_back_nm(g)
        if summary.loc[(panel, value), "overhang"]:
            assert back > 1.0, (panel, value, back)
        else:
            assert back < 1e-6, (panel, value, back)


def test_overhang_tells_domes_from_tubes(f2, f3, f5):
    """Domes (lambda0 0.1 pN/nm, kappa 42) never overhang, the low-tension tube at D0 0.015
    does; Fig 2's shape (lambda0 0.01, l = 110 nm) is a dome. In Fig 5 the overhang and the
    long-tube criterion l >= 6 R pick the same states."""
    s = _summary(f3, "fig3").set_index(["panel", "lambda0_pN_per_nm"])
    assert not s.xs(0.1, level=1)["overhang"].any()
    assert s.loc[("b", 0.001), "overhang"] and s.loc[("e", 0.001), "overhang"]
    assert not s.loc[("a", 0.001), "overhang"]  # D0 0.010: l = 138 nm, R = 62 nm, a dome
    assert f2["json"]["solved_overhang"] is False
    df = f5["csv"][f5["csv"]["converged"]]
    assert (df["overhang"] == df["tube"]).all()


# ---------------------------------------------------------------- what a reader sees


def test_fig5_layout(quick_all):
    """The paper's (a) radius, (b), (c) lengths in its places, and (d) the deviation of (a)
    from the ideal cylinder (a panel of its own, no inset); lambda_tube markers hollow and drawn
    above the filled lambda0 ones. (What every figure shares: tests/test_figure_style.py.)"""
    spec = next(s for s in registry() if s.name == "fig5")
    fig = spec.plot(load(spec, quick_all.out))
    titles = [ax.get_title(loc="left")[:4] for ax in fig.axes]
    assert titles == ["(a) ", "(b) ", "(c) ", "(d) "]
    assert "ideal cylinder" in fig.axes[3].get_title(loc="left")
    assert not any(ax.child_axes for ax in fig.axes)
    filled, hollow = fig.axes[0].collections[:2]
    assert hollow.get_zorder() > filled.get_zorder()
    assert hollow.get_sizes()[0] > filled.get_sizes()[0]


# ---------------------------------------------------------------- regression


def _tolerances(cols):
    return {c: {"rtol": ACCURACY[c]} for c in cols}


@pytest.mark.parametrize("name,param", [("fig3", "lambda0_pN_per_nm"), ("fig4", "kappa_pN_nm")])
def test_regression_curves(f3, f4, name, param, dataframe_regression):
    s = _summary({"fig3": f3, "fig4": f4}[name], name)
    cols = ["length_nm", "energy_pN_nm", "radius_nm"]
    df = s[["panel", param, *cols]].reset_index(drop=True)
    df["panel"] = df["panel"].astype(str)
    dataframe_regression.check(df, basename=f"{name}_curves", default_tolerance={"rtol": 1e-12},
                               tolerances=_tolerances(cols))


def test_regression_fig5(f5, dataframe_regression):
    df = f5["csv"]
    a = df[df["panel"] == "a"][["kappa_pN_nm", "d0_per_nm", "lambda0_pN_per_nm", "radius_nm",
                                "R_rel_dev_boundary", "R_rel_dev_tube"]].reset_index(drop=True)
    tol = {"radius_nm": {"rtol": ACCURACY["radius_nm"]},
           **{c: {"atol": ACCURACY[c]} for c in ("R_rel_dev_boundary", "R_rel_dev_tube")}}
    dataframe_regression.check(a, basename="fig5_radius", tolerances=tol)
    c = df[df["panel"] == "c"][["coat_area_nm2", "d0_per_nm", "length_nm"]]
    dataframe_regression.check(c.reset_index(drop=True), basename="fig5_length_c",
                               tolerances={"length_nm": {"rtol": ACCURACY["length_nm"]}})


def test_regression_fig5_regime(f5, num_regression):
    knees = f5["json"]["regime_change_c"]["per_curve"]
    num_regression.check({"coat_area_nm2": [k["coat_area_nm2"] for k in knees],
                          "x_mid": [k["x_mid"] for k in knees],
                          "l_low_nm": [k["y_low"] for k in knees],
                          "l_high_nm": [k["y_high"] for k in knees]},
                         basename="fig5_regime",
                         tolerances={"x_mid": {"rtol": ACCURACY["regime_x"]},
                                     "l_low_nm": {"rtol": ACCURACY["length_nm"]},
                                     "l_high_nm": {"rtol": ACCURACY["length_nm"]}})


def test_regression_fig2(f2, num_regression):
    m = f2["json"]
    num_regression.check({k: [m[k]] for k in ("cap_area_nm2", "flat_coat_radius_nm",
                                              "solved_cap_edge_arclength_nm",
                                              "solved_coat_edge_arclength_nm",
                                              "solved_length_nm")},
                         basename="fig2_meta",
                         tolerances={"solved_cap_edge_arclength_nm":
                                     {"rtol": ACCURACY["arclength_nm"]},
                                     "solved_coat_edge_arclength_nm":
                                     {"rtol": ACCURACY["arclength_nm"]},
                                     "solved_length_nm": {"rtol": ACCURACY["length_nm"]}})
