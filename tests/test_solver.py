import math

import numpy as np
import pytest
from scipy.interpolate import CubicSpline

from replicate import Guess, Params, SolveError, SolverSettings, equilibrium, solve
from replicate.commands.accuracy import residual_measures
from replicate.model import PSI, R, Z
from replicate.solver import BVP, Solution, integrate_mesh, solve_controlled


def test_no_coat_curvature_gives_the_flat_membrane():
    sol = solve(Params(d0=0.0))
    assert np.max(np.abs(sol.z_nm)) < 1e-9
    assert sol.energy_pN_nm == pytest.approx(0.0, abs=1e-12)


def test_scaling_invariance_in_kappa_and_lambda0():
    one = solve(Params(kappa=42, lambda0=0.01))
    two = solve(Params(kappa=84, lambda0=0.02))
    assert two.n_nodes == one.n_nodes
    np.testing.assert_allclose(two.y, one.y, rtol=1e-9, atol=1e-12)
    assert two.length_nm == pytest.approx(one.length_nm, rel=1e-9)
    assert two.energy_pN_nm == pytest.approx(2 * one.energy_pN_nm, rel=1e-9)


def test_long_tube_radius_close_to_ideal_cylinder(tube):
    """Measured: R = 30.01 nm against sqrt(kappa / 2 lambda_eff) = 31.72 nm (-5.4 %)."""
    p = tube.params
    lam_eff = p.lambda0 + 2 * p.kappa * p.d0**2
    theory = math.sqrt(p.kappa / (2 * lam_eff))
    assert tube.length_nm > 5 * tube.radius_nm  # it is a long tube
    assert tube.radius_nm / theory - 1 == pytest.approx(-0.054, abs=0.002)


#: Tip heights (nm) of the conftest dome (kappa 42, lambda0 0.05) and tube (lambda0 0.002) at
#: D0 0.015, coat 37,700 nm^2, published model, solved at tol 1e-8 (this project, issue 21):
#: a change of the equations, the parameters or the derived length moves them far more than
#: the default tolerance's error (README: within 0.4 tol relative).
DOME_LENGTH_NM, TUBE_LENGTH_NM = 49.5488538, 265.3873904


def test_dome_and_tube_lengths_at_the_default_tolerance(dome, tube):
    assert dome.length_nm == pytest.approx(DOME_LENGTH_NM, rel=0.4 * dome.settings.tol)
    assert tube.length_nm == pytest.approx(TUBE_LENGTH_NM, rel=0.4 * tube.settings.tol)


@pytest.mark.parametrize("lambda0", [0.05, 0.002])
def test_tol_1e3_within_documented_accuracy(lambda0, tight):
    """README: at tol 1e-3 length and energy are within 1e-4 (relative) of converged values."""
    p = Params(lambda0=lambda0)
    ref = equilibrium(p, settings=tight)
    loose = equilibrium(p, settings=SolverSettings(tol=1e-3))
    assert abs(loose.length_nm / ref.length_nm - 1) < 1e-4
    assert abs(loose.energy_pN_nm / ref.energy_pN_nm - 1) < 1e-4


def test_warm_start_reaches_the_same_state(dome):
    cold = solve(dome.params.with_(lambda0=0.045))
    warm = solve(dome.params.with_(lambda0=0.045), guess=dome)
    assert warm.length_nm == pytest.approx(cold.length_nm, rel=1e-4)


def test_failed_solve_raises_with_parameters_and_reason(dome):
    settings = SolverSettings(tol=1e-4, n_initial=50, max_nodes=60)
    coarse = Guess(dome.params, dome.a[::40], dome.y[:, ::40])
    with pytest.raises(SolveError) as err:
        solve(dome.params.with_(lambda0=0.04), guess=coarse, settings=settings)
    assert err.value.params.lambda0 == 0.04
    assert "mesh nodes" in err.value.reason


def test_solutions_satisfy_the_equations_between_the_nodes(dome, tube):
    """Independently of solve_bvp's own residual check: at four points inside every mesh
    interval the interpolant's derivative matches the right-hand side, |dy/dt - f| / (1 + |f|)
    in t (what tol bounds as an rms per interval: pointwise 1.5-1.8 tol measured), and the
    derived quantities are finite."""
    for sol in (dome, tube):
        assert residual_measures(sol)["scipy_t"] < 3 * sol.settings.tol
        s = sol.summary()
        assert all(math.isfinite(s[k]) for k in ("length_nm", "radius_nm", "energy_pN_nm"))


@pytest.mark.parametrize("param", ["lambda0", "kappa", "d0", "coat_area"])
def test_controlled_solve_round_trip(dome, param):
    """Prescribe a tip height 0.5 % above a natural state's with ``param`` solved for, then solve
    naturally at the parameter found: the tip height comes back (to the tolerance), and the
    other parameters were never touched."""
    height = 1.005 * dome.length_nm
    up = solve_controlled(dome, height, param)
    assert up.length_nm == pytest.approx(height, rel=1e-9)
    assert getattr(up.params, param) != getattr(dome.params, param)
    others = [k for k in ("lambda0", "kappa", "d0", "coat_area") if k != param]
    assert all(getattr(up.params, k) == getattr(dome.params, k) for k in others)
    back = solve(up.params, guess=dome)
    assert back.length_nm == pytest.approx(height, rel=2e-4)
    assert back.energy_pN_nm == pytest.approx(up.energy_pN_nm, rel=2e-4)


@pytest.mark.parametrize("param", [None, "lambda0", "d0", "coat_area"])
def test_bvp_jacobians_match_finite_differences(dome, param):
    """The analytic df/dy, the parameter derivative df/dp and the controlled boundary Jacobian
    against central differences of the residuals they differentiate."""
    bvp = BVP(dome.params, param, height=dome.length_nm / dome.params.r0 if param else None)
    t = (dome.a / bvp.total) ** 0.25
    idx = np.linspace(5, t.size - 2, 40).astype(int)
    t, y = t[idx], dome.y[:, idx]
    p = None if param is None else np.array([1.01 * bvp.p0])
    jac = bvp.jac(t, y, p)
    dfdy = jac if param is None else jac[0]
    for k in range(6):
        h = 1e-6 * np.maximum(1e-2, np.abs(y[k]))  # relative: r is small near the pole
        yp, ym = y.copy(), y.copy()
        yp[k] += h
        ym[k] -= h
        fd = (bvp.fun(t, yp, p) - bvp.fun(t, ym, p)) / (2 * h)
        np.testing.assert_allclose(dfdy[:, k, :], fd, rtol=1e-5, atol=1e-7 * np.abs(fd).max())
    ya, yb = dome.y[:, 0], dome.y[:, -1]
    bj = bvp.bc_jac(ya, yb, p)
    for side, dy in enumerate(bj[:2]):
        for k in range(6):
            e = np.zeros(6)
            e[k] = 1e-7
            args = (ya + e, yb, p) if side == 0 else (ya, yb + e, p)
            args_m = (ya - e, yb, p) if side == 0 else (ya, yb - e, p)
            fd = (bvp.bc(*args) - bvp.bc(*args_m)) / 2e-7
            np.testing.assert_allclose(dy[:, k], fd, atol=1e-7)
    if param is not None:
        hp = 1e-6 * abs(p[0])
        fd_p = (bvp.fun(t, y, p + hp) - bvp.fun(t, y, p - hp)) / (2 * hp)
        np.testing.assert_allclose(jac[1][:, 0, :], fd_p, rtol=1e-4,
                                   atol=1e-6 * max(1.0, np.abs(fd_p).max()))
        fd_bp = (bvp.bc(ya, yb, p + hp) - bvp.bc(ya, yb, p - hp)) / (2 * hp)
        np.testing.assert_allclose(bj[2][:, 0], fd_bp, atol=1e-8)
        assert bj[0].shape == (7, 6) and bj[0][6, Z] == 1.0  # the tip-height condition


# ---------------------------------------------------------------- derived quantities


def _synthetic(params: Params, psi_of_a, r_of_a) -> Solution:
    """A Solution-shaped object from given psi(a) and r(a) (not a solution of anything): for
    testing the derived quantities on states with a known answer."""
    d = params.dimensionless()
    a = d.a_total * np.linspace(0.0, 1.0, 2001) ** 2
    y = np.zeros((6, a.size))
    y[R], y[PSI] = r_of_a(a), psi_of_a(a)
    spline = CubicSpline(a, y, axis=1)
    return Solution(params, SolverSettings(), a, y, 0.0, 0.0, 0.0, spline)


def test_band_mean_is_the_arclength_mean_over_the_near_vertical_band():
    """psi rises linearly to pi/2 on [0, 100] and stays there up to a = 200, then falls: the
    band |sin psi| >= 0.99 starts where psi = asin(0.99); with r = 2 + a/100 and ds = da / r,
    the arclength-weighted mean of r over the band is (band length in a) / int da / r."""
    s99 = math.asin(0.99)

    def psi(a):
        return np.where(a < 100, a / 100 * math.pi / 2,
                        np.where(a < 200, math.pi / 2, math.pi / 2 * np.exp(-(a - 200) / 5)))

    def r(a):
        return 2.0 + a / 100

    sol = _synthetic(Params(), psi, r)
    a1 = 100 * s99 / (math.pi / 2)
    a2 = 200 + 5 * math.log(1 / (s99 / (math.pi / 2)))
    expected = (a2 - a1) / (100 * math.log(r(a2) / r(a1)))  # int r ds / int ds, ds = da / r
    assert sol.band_mean(R) == pytest.approx(expected, rel=2e-4)


def test_integrate_mesh_is_exact_for_cubics_and_thinning_keeps_the_ends(dome):
    def density(a, y, d):
        return 1.0 + a - 3e-3 * a**2 + 1e-6 * a**3

    total = dome.dimensionless.a_total
    exact = total + total**2 / 2 - 1e-3 * total**3 + 0.25e-6 * total**4
    assert integrate_mesh(dome, density) == pytest.approx(exact, rel=1e-12)
    thin = dome.thinned(10)
    kept = [*range(0, dome.n_nodes - 1, 2), dome.n_nodes - 1]  # every other node, the last
    np.testing.assert_array_equal(thin.a, dome.a[kept])
    # the solution's own nodal values (the interpolant passes through them)
    np.testing.assert_allclose(thin.y, dome.y[:, kept], rtol=1e-10, atol=1e-12)
    assert dome.thinned(10**6).a is dome.a  # nothing to thin


def test_moved_nodes_follow_the_coat_edge_and_reach_the_same_state():
    """A coat-area step warm from nodes moved with the edges (bvp.moved_nodes) lands on the
    state the same step reaches from the unmoved nodes, on no more nodes; a tension step moves
    no node."""
    from replicate.bvp import edge_knots, moved_nodes

    settings = SolverSettings(tol=1e-5)
    old = Params(kappa=42.0, lambda0=0.01, coat_area=37700.0)
    new = old.with_(coat_area=39276.0)
    start = solve(old, settings=settings)
    assert moved_nodes(start.a, old, old.with_(lambda0=0.009)) is start.a
    a = moved_nodes(start.a, old, new)
    assert a[0] == start.a[0] and a[-1] == start.a[-1] and np.all(np.diff(a) > 0)
    k_old, k_new = edge_knots(old.dimensionless()), edge_knots(new.dimensionless())
    at_edge = np.isin(start.a, k_old[1:-1])  # nodes sitting on a knot land on the new knot
    np.testing.assert_allclose(a[at_edge], k_new[np.searchsorted(k_old, start.a[at_edge])])
    moved = solve(new, guess=start, settings=settings)  # solve moves the guess's nodes
    unmoved = solve(new, guess=Guess(new, start.a, start.y), settings=settings)
    assert moved.length_nm == pytest.approx(unmoved.length_nm, rel=1e-5)
    assert moved.energy_pN_nm == pytest.approx(unmoved.energy_pN_nm, rel=1e-5)
    assert moved.n_nodes <= unmoved.n_nodes
