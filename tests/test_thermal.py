"""Thermal fluctuations of the tip height (replicate.thermal, ``replicate thermal``): the
Boltzmann distribution on model landscapes, the Gaussian limit at a free state, <l> on the
stable branch outside the bistable window, the envelope theorem and kappa scaling behind the
interpolation, independence of the l grid and of the trace step, and the command's outputs."""

import json
import math

import numpy as np
import pytest
from click.testing import CliRunner

from replicate import SolverSettings, equilibrium
from replicate.cli import cli
from replicate.commands.landscape import lambda0_curve
from replicate.energy import excess_area_nm2, grand_potential_pN_nm
from replicate.pulling import PullFamily, barrier_at, zeros_of
from replicate.thermal import (
    TAIL_RATIO,
    PathLandscape,
    ThermalPath,
    boltzmann,
    core_nm,
    gaussian_sigma_nm,
    kappa_for_barrier_pN_nm,
    kbt_pN_nm,
    trace_landscape,
    trace_path,
)

SETTINGS = SolverSettings()
KBT = kbt_pN_nm(310.0)
SPAN = (25.0, 270.0)
STEP, GRID = 16.0, 0.2  # the command's (tip heights 16 nm apart, 4 nm in the core)
#: traced window fractions of the fixture (the Maxwell point is added)
FRACTIONS = (-1.0, 0.0, 0.5, 1.0, 2.0)


@pytest.fixture(scope="module")
def curve():
    """The landscape's lambda0 curve (variational, kappa 168, D0 0.015, coat 37,700 nm^2)."""
    return lambda0_curve("variational", 168.0, SETTINGS)


def _lambda0(an, fraction: float) -> float:
    lo, hi = an.bistable
    return lo + fraction * (hi - lo)


@pytest.fixture(scope="module")
def traced(curve):
    """Traces at a few lambda0 across the window (kappa 168), tails checked for kappa 42."""
    lams = sorted({*(_lambda0(curve, f) for f in FRACTIONS), curve.maxwell})
    land, traces = trace_landscape(curve, lams, SPAN, SETTINGS, max_step_nm=STEP,
                                   step_nm=GRID, kappa_min=42.0, kbt=KBT)
    return land, {t.family.params.lambda0: t for t in traces}


def _between(an) -> tuple[float, float]:
    return an.folds[0].height, an.folds[1].height


# ---------------------------------------------------------------- model landscapes


def test_harmonic_well_gives_the_gaussian_moments():
    """G = k (l - l0)^2 / 2: mean l0, sigma^2 = kBT / k; with G monotonic between the fold
    heights the divide is the end of higher G (where a saddle would have merged with a
    well), and the side beyond it has no well."""
    x = np.linspace(0.0, 300.0, 3001)
    k, l0 = 0.05, 140.0
    d = boltzmann(x, 0.5 * k * (x - l0) ** 2, KBT, (100.0, 120.0))
    assert d.mean_nm == pytest.approx(l0, abs=1e-9)
    assert d.std_nm == pytest.approx(gaussian_sigma_nm(k, KBT), rel=1e-9)
    assert d.divide_nm == 100.0 and d.dome.minimum_nm is None and d.dome.depth_kBT is None
    assert d.tube.minimum_nm == pytest.approx(l0, abs=1e-9)
    assert d.dome.probability == pytest.approx(
        0.5 * math.erfc((l0 - 100.0) / (math.sqrt(2) * d.std_nm)), rel=1e-3)
    assert d.tail_ratio < TAIL_RATIO


def test_symmetric_double_well_splits_evenly_with_its_barrier():
    """G = a ((l - c)^2 - w^2)^2: the saddle at c, half on each side, barrier a w^4 / kBT."""
    x = np.linspace(0.0, 300.0, 6001)
    a, c, w = 2e-6, 150.0, 30.0
    d = boltzmann(x, a * ((x - c) ** 2 - w**2) ** 2, KBT, (120.0, 180.0))
    assert d.divide_nm == pytest.approx(c, abs=1e-9)
    assert d.tube_probability == pytest.approx(0.5, abs=1e-9)
    for side, well in ((d.dome, c - w), (d.tube, c + w)):
        assert side.minimum_nm == pytest.approx(well, abs=1e-3)  # parabola on a 0.05 nm grid
        assert side.depth_kBT == pytest.approx(a * w**4 / KBT, rel=1e-6)
        assert side.std_nm == pytest.approx(d.tube.std_nm, rel=1e-9)
        # law of total variance for an even split about c
        assert d.std_nm**2 == pytest.approx(side.std_nm**2 + (side.mean_nm - c) ** 2, rel=1e-9)


def test_kappa_for_barrier_scales_linearly():
    assert kbt_pN_nm(298.0) == pytest.approx(4.114, abs=5e-4)
    assert kappa_for_barrier_pN_nm(2.0 * KBT, 100.0, 10.0, KBT) == pytest.approx(500.0)
    with pytest.raises(ValueError, match="not a well"):
        gaussian_sigma_nm(-0.1, KBT)


# ---------------------------------------------------------------- physics of the interpolation


def test_excess_area_is_the_tension_derivative_at_fixed_height(curve):
    """Envelope theorem: at fixed l, dG0/dlambda0 = A - pi R_edge^2 (force-controlled states,
    natural edge), to 1e-4 relative: the derivative the lambda0 interpolation uses."""
    lam, height, dlam = curve.maxwell, 125.0, 1e-5
    start = min(curve.branch.points, key=lambda p: abs(p.height - height)).state
    base = curve.problem.base

    def state(value):
        return PullFamily(base.with_(lambda0=value), SETTINGS).solve_at_height(height, start)

    fd = (grand_potential_pN_nm(state(lam + dlam))
          - grand_potential_pN_nm(state(lam - dlam))) / (2 * dlam)
    assert fd == pytest.approx(excess_area_nm2(state(lam)), rel=1e-4)


def test_kappa_42_is_kappa_168_scaled(curve, traced):
    """At equal lambda0 R0^2 / kappa, G0 at kappa 42 is a quarter of kappa 168's at each l
    (direct solves at both rigidities, to solver accuracy), which the landscape builds in."""
    land, _ = traced
    lam = curve.maxwell
    start = min(curve.branch.points, key=lambda p: abs(p.value - lam)).state
    g = {}
    for kappa in (168.0, 42.0):
        base = curve.problem.base.with_(kappa=kappa, lambda0=lam * kappa / 168)
        family = PullFamily(base, SETTINGS)
        g[kappa] = np.array([grand_potential_pN_nm(family.solve_at_height(h, start))
                             for h in (110.0, 131.0, 160.0)])
    np.testing.assert_allclose(g[42.0], g[168.0] / 4, rtol=1e-7)
    assert np.abs(np.diff(g[42.0]) - np.diff(g[168.0]) / 4).max() < 1e-5 * KBT
    np.testing.assert_array_equal(land.grand_potential_pN_nm(42.0, lam / 4),
                                  land.grand_potential_pN_nm(168.0, lam) / 4)


def test_lambda0_interpolation_matches_a_direct_trace(curve, traced):
    """Between traced lambda0 (here a quarter-window apart), the Hermite interpolation in
    lambda0 gives the distribution of a direct trace."""
    land, _ = traced
    lam = _lambda0(curve, 0.25)
    direct = PathLandscape.from_traces(
        [trace_path(curve, lam, SPAN, SETTINGS, STEP, core_nm(curve))], GRID)
    for kappa in (168.0, 42.0):
        a = ThermalPath(land, kappa, KBT, _between(curve)).at(lam * kappa / 168)
        b = ThermalPath(direct, kappa, KBT, _between(curve)).at(lam * kappa / 168)
        assert abs(a.mean_nm - b.mean_nm) < 0.02 and abs(a.std_nm - b.std_nm) < 0.02
        assert abs(a.tube_probability - b.tube_probability) < 2e-3
        assert abs(a.dome.depth_kBT - b.dome.depth_kBT) < 2e-3


# ---------------------------------------------------------------- the distribution on the path


@pytest.mark.parametrize("fraction, branch", [(-1.0, "tube"), (2.0, "dome")])
def test_mean_follows_the_stable_branch_outside_the_window(curve, traced, fraction, branch):
    """A window's width below it only the tube exists, a window's width above only the dome:
    <l> sits within a tenth of sigma_l of that free state and the other side is empty."""
    land, _ = traced
    lam = _lambda0(curve, fraction)
    free = equilibrium(curve.problem.base.with_(lambda0=lam), settings=SETTINGS)
    d = ThermalPath(land, 168.0, KBT, _between(curve)).at(lam)
    assert abs(d.mean_nm - free.length_nm) < 0.1 * d.std_nm
    side = d.tube if branch == "tube" else d.dome
    assert side.minimum_nm == pytest.approx(free.length_nm, abs=0.05)
    assert side.probability > 1 - 1e-3


@pytest.mark.parametrize("fraction", [-1.0, 2.0])
def test_gaussian_limit_at_a_free_state(curve, traced, fraction):
    """A window's width below (tube only) and above (dome only): sigma^2 = kBT / (df/dl) with
    the slope the zeros of f report (as ``replicate pull`` does) to 4 % at 310 K (measured
    1.7 % and 2.7 %); the anharmonic excess is proportional to T (about ten times smaller at
    31 K)."""
    land, traces = traced
    lam = _lambda0(curve, fraction)
    (well,) = zeros_of(traces[lam].family, list(traces[lam].states))
    excess = []
    for temperature in (310.0, 31.0):
        kbt = kbt_pN_nm(temperature)
        d = ThermalPath(land, 168.0, kbt, _between(curve)).at(lam)
        excess.append(d.std_nm**2 / gaussian_sigma_nm(well.slope_pN_per_nm, kbt) ** 2 - 1)
        assert abs(d.mean_nm - well.length_nm) < 0.1 * d.std_nm
    assert abs(excess[0]) < 0.04
    assert abs(excess[1]) < 0.15 * abs(excess[0])


def test_halving_the_l_grid_changes_nothing(curve, traced):
    land, traces = traced
    fine = PathLandscape.from_traces(list(traces.values()), GRID / 2)
    for kappa in (168.0, 42.0):
        for frac in (0.25, 0.75):
            lam = _lambda0(curve, frac) * kappa / 168
            a = ThermalPath(land, kappa, KBT, _between(curve)).at(lam)
            b = ThermalPath(fine, kappa, KBT, _between(curve)).at(lam)
            assert abs(a.mean_nm - b.mean_nm) < 1e-5 and abs(a.std_nm - b.std_nm) < 1e-5
            assert abs(a.tube_probability - b.tube_probability) < 1e-5
            assert abs(a.dome.depth_kBT - b.dome.depth_kBT) < 1e-5
            assert abs(a.tube.depth_kBT - b.tube.depth_kBT) < 1e-5


def test_halving_the_trace_step_changes_little(curve):
    """At the Maxwell point (the broadest, bimodal distribution) tip heights twice as dense (8
    nm apart, 2 nm in the core, instead of 16 and 4 nm) move <l> and sigma_l by < 1e-3 nm, the
    tube side by < 2e-4, barriers by < 2e-4 kBT (measured <= 3.2e-4 nm, 2.2e-5, 1.8e-5 kBT)."""
    lam = curve.maxwell
    out = []
    for step in (STEP, STEP / 2):
        land = PathLandscape.from_traces(
            [trace_path(curve, lam, SPAN, SETTINGS, step, core_nm(curve))], GRID)
        out.append([ThermalPath(land, k, KBT, _between(curve)).at(lam * k / 168)
                    for k in (168.0, 42.0)])
    for a, b in zip(*out, strict=True):
        assert abs(a.mean_nm - b.mean_nm) < 1e-3 and abs(a.std_nm - b.std_nm) < 1e-3
        assert abs(a.tube_probability - b.tube_probability) < 2e-4
        assert abs(a.dome.depth_kBT - b.dome.depth_kBT) < 2e-4
        assert abs(a.tube.depth_kBT - b.tube.depth_kBT) < 2e-4


def test_tails_are_below_the_limit_at_every_traced_lambda0(traced):
    land, _ = traced
    for kappa in (168.0, 42.0):
        for lt in land.lambda_tilde:
            d = boltzmann(land.length_nm, kappa * land.g[list(land.lambda_tilde).index(lt)], KBT,
                          (118.5, 144.9))
            assert d.tail_ratio < TAIL_RATIO


@pytest.mark.slow
def test_maxwell_barrier_matches_the_landscape(curve, traced):
    """The barriers read off the sampled path at the Maxwell point agree with
    :func:`replicate.pulling.barrier_at` (refined zeros, G0 differences) to 2e-3 kBT."""
    land, _ = traced
    b = barrier_at(curve, curve.maxwell, SETTINGS)
    d = ThermalPath(land, 168.0, KBT, _between(curve)).at(curve.maxwell)
    assert d.dome.depth_kBT == pytest.approx(b.dome_saddle_pN_nm / KBT, abs=2e-3)
    assert d.tube.depth_kBT == pytest.approx(b.tube_saddle_pN_nm / KBT, abs=2e-3)


# ---------------------------------------------------------------- the command


def test_thermal_command_writes_its_set(quick_all):
    """The set `replicate thermal --quick` writes, as the suite's one `replicate all --quick`
    run made it (tests/conftest.py)."""
    tmp_path = quick_all.out
    for name in ("thermal.csv", "thermal_density.csv", "thermal_curve.csv", "thermal.json"):
        assert (tmp_path / "data" / name).stat().st_size > 0
    assert (tmp_path / "figures" / "thermal.png").stat().st_size > 0
    side = json.loads((tmp_path / "data" / "thermal.json").read_text())
    v = side["verdict"]
    assert side["config"]["model"] == "variational" and v["temperature_K"] == 310.0
    assert side["grid"]["largest_tail_ratio"] < TAIL_RATIO
    for k in ("168", "42"):
        assert 0 < v[f"kappa{k}_width_10_90_over_window"]
        assert 0.3 < v[f"kappa{k}_maxwell_tube_probability"] < 0.7
        for side in ("dome", "tube"):  # read off the samples and from the refined zeros
            assert v[f"kappa{k}_maxwell_barrier_{side}_saddle_sampled_kBT"] == pytest.approx(
                v[f"kappa{k}_maxwell_barrier_{side}_saddle_kBT"], abs=5e-3)
    # barriers scale with kappa: the kappa for 20 kBT is twice that for 10 kBT
    assert v["kappa_largest_barrier_20_kBT_pN_nm"] == pytest.approx(
        2 * v["kappa_largest_barrier_10_kBT_pN_nm"])
    import pandas as pd

    t = pd.read_csv(tmp_path / "data" / "thermal.csv")
    assert {"mean_length_nm", "std_length_nm", "tube_probability",
            "barrier_dome_saddle_kBT"} <= set(t.columns)
    for _, g in t.groupby("kappa_pN_nm"):
        p = g.sort_values("lambda0_pN_per_nm")["tube_probability"].to_numpy()
        assert np.all(np.diff(p) < 1e-9)  # more tension, fewer tubes
        assert g.loc[~g["in_window"], "barrier_dome_saddle_kBT"].isna().all()


def test_thermal_refuses_the_published_model(tmp_path):
    res = CliRunner().invoke(cli, ["thermal", "--model", "published", "--out", str(tmp_path)])
    assert res.exit_code == 2
    lines = [ln for ln in res.output.splitlines() if ln.strip()]
    assert len(lines) == 1 and "variational" in lines[0]
    assert not (tmp_path / "data" / "thermal.json").exists()
