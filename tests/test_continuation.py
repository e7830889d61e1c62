"""Continuation: the core on a problem with a known answer, then the membrane's folds,
transitions, hysteresis and stability (the cusp: tests/test_foldcurve.py).

Measured accuracy of located values (lambda0 curves at kappa 168): fold values, solved tight
at the fold (replicate.foldsystem.refine), differ from those of a trace at tol 1e-7 by <= 5e-9
(relative) at tol 1e-4 and 1e-3 alike; the steepest point by 1e-7 between tolerances and ~1e-4
with the trace step (spline through points <= 6 nm apart). Regression tolerances below are set
from these numbers.
"""

import json
from dataclasses import dataclass, replace

import numpy as np
import pytest
from click.testing import CliRunner

from replicate import Params, SolverSettings
from replicate.cli import cli
from replicate.continuation import (
    StepSize,
    analyse,
    known_folds,
    march,
    steepest_point,
    sweep,
    trace,
)
from replicate.energy import grand_potential_pN_nm, min_second_variation
from replicate.membrane import curve as analyse_curve
from replicate.membrane import natural_sweep

FOLD_RTOL = 2e-8
FOLD_ACCURACY = 1e-8  # relative accuracy of a fold value (against a trace at tol 1e-7)
STEEPEST_RTOL = 5e-4
BASE = Params(kappa=168, coat_area=37700)


# ---------------------------------------------------------------- the core, on a cubic


class Failed(Exception):
    pass


@dataclass(frozen=True)
class Cubic:
    """Equilibria of V(h; p) = h^4/4 - 3 s h^2 / 2 + p h: p(h) = 3 s h - h^3 (an S-curve
    for s = 1: folds at h = -1, p = -2 and h = 1, p = 2; Maxwell point p = 0 by symmetry; no
    fold for s = -1, steepest at p = 0). The state is h itself; natural solves by Newton."""

    s: float = 1.0
    errors = (Failed,)
    dome_side = +1

    def p(self, h: float) -> float:
        return 3 * self.s * h - h**3

    def solve(self, value, guess=None):
        h = -3.0 if guess is None else float(guess)
        for _ in range(60):
            f, df = self.p(h) - value, 3 * self.s - 3 * h**2
            if df == 0:
                raise Failed("singular")
            h -= f / df
            if abs(f) < 1e-14:
                return h
        raise Failed("no convergence")

    def step(self, state, value):
        h = self.solve(value, state)
        if abs(h - state) > 0.5:  # a natural step that jumped branches: a failure here
            raise Failed("jumped")
        return h

    def solve_at_height(self, height, guess):
        return float(height)

    def predict(self, previous, last, height):
        return height

    def value(self, state):
        return self.p(state)

    def height(self, state):
        return float(state)

    def potential(self, state):
        h = float(state)
        return 1.5 * self.s * h**2 - 0.75 * h**4

    def stability(self, state, neighbours):
        return 3 * state**2 - 3 * self.s

    def failure(self, state, reason):
        return Failed(reason)

    def describe(self, error):
        return f"failed: {error}"


@pytest.fixture(scope="module")
def cubic():
    return analyse(trace(Cubic(), -10.0, 10.0, step=0.05, max_step=0.05, max_points=2000),
                   stability=True, xatol=1e-7)


def test_core_finds_the_folds_window_and_maxwell_point_of_a_cubic(cubic):
    assert [f.kind for f in cubic.folds] == ["min", "max"]
    np.testing.assert_allclose([f.value for f in cubic.folds], [-2.0, 2.0], atol=1e-10)
    np.testing.assert_allclose([f.height for f in cubic.folds], [-1.0, 1.0], atol=1e-6)
    assert cubic.bistable == pytest.approx((-2.0, 2.0), abs=1e-10)
    assert cubic.maxwell == pytest.approx(0.0, abs=1e-3)
    assert cubic.transition.kind == "fold" and cubic.transition.fold is cubic.folds[0]
    h = cubic.branch.heights
    away = np.abs(np.abs(h) - 1) > 1e-3  # off the fold states, which end two segments
    assert np.all(cubic.stable[away] == (np.abs(h[away]) > 1))  # the fold rule
    # the second variation, computed at the two ends of each segment, agrees with the fold rule
    done = ~np.isnan(cubic.second_variation)
    for seg in range(3):
        on = np.flatnonzero((cubic.segment == seg) & away)
        assert done[on[0]] and done[on[-1]] and done[on].sum() == 2
    assert np.all((cubic.second_variation[done] > 0) == cubic.stable[done])


def test_core_steepest_point():
    straight = trace(Cubic(s=-1.0), -10.0, 10.0, step=0.05, max_step=0.05, max_points=2000)
    t = steepest_point(straight)
    assert t.kind == "steepest" and t.value == pytest.approx(0.0, abs=1e-3)
    assert t.height == pytest.approx(0.0, abs=1e-2)


def test_core_sweeps_jump_at_the_folds_both_ways(cubic):
    problem = Cubic()
    values = np.linspace(5.1, -5.1, 52)  # steps of 0.2, never exactly at a fold
    down = sweep(problem, values, guess=problem.solve(5.0), curve=cubic)
    up = sweep(problem, values[::-1], guess=down[-1].state, curve=cubic)
    assert all(p.converged for p in down + up)
    h_down, h_up = np.array([p.state for p in down]), np.array([p.state for p in up])
    jump_down = values[np.argmax(np.diff(h_down) > 1) + 1]
    jump_up = values[::-1][np.argmax(np.diff(h_up) < -1) + 1]
    assert -2.2 < jump_down < -2.0  # the branch coming from above ends at the fold p = -2
    assert 2.0 < jump_up < 2.2  # and the other one at p = 2: hysteresis
    assert sum(p.restarted for p in down) == 1 and sum(p.restarted for p in up) == 1


def test_core_sweeps_with_only_the_folds_known_land_on_the_same_branches(cubic):
    """With only the folds' values and heights known (as from fold continuation: no traced
    points, no fold states), sweeps jump at the folds by marching across them."""
    problem = Cubic()
    only = known_folds(problem, tuple(replace(f, state=None) for f in cubic.folds), -10, 10)
    values = np.linspace(5.1, -5.1, 52)
    for vals, start in ((values, 5.0), (values[::-1], -5.0)):
        full = sweep(problem, vals, guess=problem.solve(start), curve=cubic)
        folds_only = sweep(problem, vals, guess=problem.solve(start), curve=only)
        np.testing.assert_allclose([p.state for p in folds_only], [p.state for p in full],
                                   atol=1e-9)
        assert [p.restarted for p in folds_only] == [p.restarted for p in full]


def test_step_controller_and_march_give_up_below_the_minimum():
    step = StepSize(1.0, 0.2)
    assert step.failed() and step.failed() and not step.failed()  # 0.5, 0.25, 0.125
    step = StepSize(-1.0, 0.1, maximum=1.5)
    step.succeeded()
    step.succeeded()
    assert step.size == -1.5  # grows in magnitude, keeps its sign, capped

    class Stuck(Cubic):
        def solve_at_height(self, height, guess):
            raise Failed("no way up")

    run = march(Stuck(), 0.0, StepSize(1.0, 0.3), lambda p: False, 100)
    assert not run.reached and len(run.points) == 1 and "no way up" in run.reason


# ---------------------------------------------------------------- the membrane


@pytest.fixture(scope="module")
def published_015():
    return analyse_curve(BASE.with_(d0=0.015), "lambda0", 0.005, 0.1)


@pytest.fixture(scope="module")
def published_017():
    return analyse_curve(BASE.with_(d0=0.017), "lambda0", 0.005, 0.1)


@pytest.fixture(scope="module")
def variational_015():
    return analyse_curve(BASE.with_(d0=0.015, model="variational"), "lambda0", 0.005, 0.1)


def test_published_transition_in_paper_bracket(published_015, num_regression):
    tr = published_015.transition
    assert not published_015.folds  # at D0 = 0.015 the published curve does not fold
    assert tr.kind == "steepest"
    assert 0.017 < tr.value < 0.023
    num_regression.check({"transition_lambda0": tr.value, "length_nm": tr.height},
                         default_tolerance={"rtol": STEEPEST_RTOL})


@pytest.mark.parametrize("name", ["variational_015", "published_017"])
def test_fold_pairs(name, request, num_regression):
    curve = request.getfixturevalue(name)
    assert len(curve.folds) == 2 and curve.branch.complete
    (lo, hi), tr = curve.bistable, curve.transition
    assert lo < hi and tr.kind == "fold"
    for f in curve.folds:  # a fold carries its refined state
        assert f.state.length_nm == pytest.approx(f.height, abs=1e-9)
        assert f.state.params.lambda0 == pytest.approx(f.value, rel=1e-12)
    # fold values are good to 1e-8 relative (solved tight at the fold); the window is their
    # difference (absolute tolerance); the tip height at a fold is poorly determined (the
    # parameter is stationary there): 1e-3 nm
    num_regression.check(
        {"fold_low": lo, "fold_high": hi, "window": hi - lo,
         "fold1_length_nm": curve.folds[0].height, "fold2_length_nm": curve.folds[1].height},
        default_tolerance={"rtol": FOLD_RTOL, "atol": 0.0},
        tolerances={"window": {"atol": 4 * FOLD_ACCURACY * hi},
                    "fold1_length_nm": {"atol": 1e-3}, "fold2_length_nm": {"atol": 1e-3}})


@pytest.mark.slow
@pytest.mark.parametrize("base", [BASE.with_(d0=0.017), BASE.with_(kappa=42, d0=0.015,
                                                                   model="variational")],
                         ids=["published-k168-d017", "variational-k42-d015"])
def test_folds_within_1e8_of_a_trace_at_tol_1e7(base):
    """The folds of the default (tol 1e-4) and the --quick (1e-3) trace agree with those of a
    trace at tol 1e-7 (AUTO-07p's accuracy) to 1e-8 relative: each is solved tight at the
    fold, whatever the tolerance of the trace that found it."""
    ref = analyse_curve(base, "lambda0", 0.005, 0.1, SolverSettings(tol=1e-7))
    assert len(ref.folds) == 2
    # the tip height is that of the extended solve at the trace's tolerance (measured
    # 1.5e-5 nm off at tol 1e-4, 1.3e-3 nm at 1e-3): the value's error is quadratic in it
    for tol, height_atol in ((1e-4, 1e-4), (1e-3, 5e-3)):
        got = analyse_curve(base, "lambda0", 0.005, 0.1, SolverSettings(tol=tol))
        np.testing.assert_allclose([f.value for f in got.folds], [f.value for f in ref.folds],
                                   rtol=1e-8, atol=0)
        np.testing.assert_allclose([f.height for f in got.folds],
                                   [f.height for f in ref.folds], atol=height_atol)


def _jump(points):
    lengths = np.array([p.state.length_nm for p in points])
    k = int(np.argmax(np.abs(np.diff(lengths))))
    return points[k].value, points[k + 1].value


@pytest.mark.slow
def test_folds_bracket_the_jumps_of_natural_sweeps(published_017):
    lo, hi = published_017.bistable
    step = 2e-4
    down = natural_sweep(BASE.with_(d0=0.017), "lambda0", np.arange(0.0452, 0.0426 - 1e-12, -step))
    up = natural_sweep(BASE.with_(d0=0.017), "lambda0", np.arange(0.0426, 0.0452 + 1e-12, step),
                       guess=down[-1].state)
    assert all(p.converged for p in down + up)
    before, after = _jump(down)  # downward: the dome survives down to the low fold
    assert after < lo <= before + 1e-12 and before - lo < step
    before, after = _jump(up)  # upward: the tube survives up to the high fold
    assert before <= hi < after and hi - before < step
    assert _jump(up)[0] > _jump(down)[1]  # hysteresis


def test_sweep_landing_on_the_unstable_branch_is_corrected(published_017):
    curve = published_017
    unstable = [p for p, s in zip(curve.branch.points, curve.segment, strict=True) if s == 1]
    middle = unstable[len(unstable) // 2]
    # start a "sweep" on the unstable state itself: the check must move it to a stable branch
    (pt,) = natural_sweep(BASE.with_(d0=0.017), "lambda0", [middle.value], guess=middle.state,
                          curve=curve)
    f1, f2 = (f.height for f in curve.folds)
    assert pt.restarted
    assert pt.state.length_nm < f1 or pt.state.length_nm > f2
    assert pt.state.params.lambda0 == pytest.approx(middle.value)


def test_kappa_folds_map_onto_lambda_folds(published_017):
    lam0 = 0.01
    kappa_curve = analyse_curve(Params(lambda0=lam0, d0=0.017), "kappa", 21, 336)
    expected = sorted(lam0 * 168 / f.value for f in published_017.folds)  # same lam tilde
    got = sorted(f.value for f in kappa_curve.folds)
    np.testing.assert_allclose(got, expected, rtol=FOLD_RTOL)
    # the kappa trace's states carry the traced kappa, not a stand-in tension
    for p in kappa_curve.branch.points[:5]:
        assert p.state.params.lambda0 == lam0 and p.state.params.kappa == p.value


def test_stability_flips_at_each_fold(variational_015):
    curve = variational_015
    pts = curve.branch.points
    f1, f2 = (f.height for f in curve.folds)
    lengths = np.array([p.height for p in pts])
    picks = {"dome": np.where(lengths < f1 - 2)[0][-1],
             "unstable": np.argmin(np.abs(lengths - 0.5 * (f1 + f2))),
             "tube": np.where(lengths > f2 + 2)[0][0]}
    sign = {}
    for name, i in picks.items():
        nb = (pts[i - 1].state, pts[i + 1].state)
        sign[name] = np.sign(min_second_variation(pts[i].state, 24, nb))
        assert curve.stable[i] == (name != "unstable")
    assert sign == {"dome": 1.0, "unstable": -1.0, "tube": 1.0}


@pytest.mark.slow
@pytest.mark.parametrize("name", ["variational_015", "published_017"])
def test_segment_stability_against_the_full_hessian_at_every_point(name, request):
    """The second variation of a curve is computed at the ends of each segment between folds
    (and, where they differ in sign, where it changes), with the exact Hessian of the
    discretised energy (energy.hessian). At every point of the curve the finite-difference
    Hessian (energy.hessian_fd) gives the sign of the computed points either side of it in
    its segment, and at the computed points the same eigenvalue (both models; in the
    published one, whose states are not equilibria of the energy, it changes sign on the
    dome branch before the fold)."""
    curve = request.getfixturevalue(name)
    an = analyse_curve(curve.problem.base, "lambda0", 0.005, 0.1, stability=True)
    pts, sv = an.branch.points, an.second_variation
    folds = [f.height for f in an.folds]
    for i, p in enumerate(pts):
        if min(abs(p.height - h) for h in folds) < 1e-6:
            continue  # a fold state: the second variation vanishes there
        nb = (pts[max(i - 1, 0)].state, pts[min(i + 1, len(pts) - 1)].state)
        full = min_second_variation(p.state, 24, nb, finite_differences=True)
        same = np.flatnonzero((an.segment == an.segment[i]) & ~np.isnan(sv))
        left, right = same[same <= i], same[same >= i]
        assert left.size and right.size, (i, "no computed point on a side")
        sides = {np.sign(sv[left[-1]]), np.sign(sv[right[0]])}
        assert sides == {np.sign(full)}, (i, p.height, full, sides)
        if not np.isnan(sv[i]):  # the differences' own error, eps^2 = 1e-6 of O(10) terms
            assert sv[i] == pytest.approx(full, abs=5e-5)


def test_unstable_branch_has_larger_grand_potential(variational_015):
    curve = variational_015
    lo, hi = curve.bistable
    mid = 0.5 * (lo + hi)
    g = {}
    for seg in (0, 1, 2):
        idx = np.where(curve.segment == seg)[0]
        v = curve.branch.values[idx]
        gp = np.array([grand_potential_pN_nm(curve.branch.points[i].state) for i in idx])
        order = np.argsort(v)
        g[seg] = np.interp(mid, v[order], gp[order])
    assert g[1] > g[0] and g[1] > g[2]
    assert lo < curve.maxwell < hi


def test_continue_cli_json(tmp_path):
    res = CliRunner().invoke(cli, ["continue", "--kappa", "168", "--d0", "0.017", "--from", "0.03",
                                   "--to", "0.06", "--no-stability", "--json", "--out",
                                   str(tmp_path)])
    assert res.exit_code == 0, res.output
    record = json.loads(res.output)
    for key in ("folds", "transition", "maxwell", "n_points", "seconds", "complete"):
        assert key in record
    assert len(record["folds"]) == 2 and record["transition"]["kind"] == "fold"
    assert record["complete"] is True
    header = (tmp_path / "data" / "continue_lambda0.csv").read_text().splitlines()[0]
    for col in ("lambda0_pN_per_nm", "length_nm", "radius_nm", "energy_pN_nm",
                "energy_over_kappa", "stable", "branch"):
        assert col in header
    assert (tmp_path / "figures" / "continue_lambda0.png").exists()
