"""Extreme cases from the stress map: some must converge, others must fail cleanly."""

import math

import pytest

from replicate import Params, SolveError, SolverSettings, equilibrium, solve
from replicate.commands import stress
from replicate.solver import TimeLimit, verify

QUICK = SolverSettings(tol=1e-3, max_nodes=10000, max_seconds=20.0)


@pytest.mark.parametrize("changes", [
    dict(lambda0=1e-5),
    dict(lambda0=1.0),
    dict(kappa=5.0),
    dict(coat_area=1e3),
    dict(pole_offset=1e-7),
    dict(pole_offset=1e-3),  # the largest allowed at r0 = 20 nm (1e-2 is refused, below)
    dict(sharpness=200.0),
    # a pathological case until the fail-fast solver (issue 26): its cold solve now diverges
    # detectably at once and the homotopy converges in ~0.9 s (verified 1.6e-7)
    dict(sharpness=1000.0),
    dict(domain_area=1e5),
    stress.CORNERS["paper stiff-low-tension"],
], ids=lambda c: ",".join(f"{k}={v:g}" for k, v in c.items()))
def test_extreme_case_converges(changes):
    row = stress.run_case(stress.Case("test", "", changes), QUICK)
    assert row["status"] == "converged", row["reason"]
    assert all(math.isfinite(row[q]) for q in ("length_nm", "radius_nm", "energy_pN_nm"))
    assert row["max_residual"] <= QUICK.tol
    assert row["verification"].startswith("passed")


@pytest.mark.parametrize("changes,settings", [
    (dict(lambda0=0.0), SolverSettings(tol=1e-3, max_seconds=1.0)),
    (dict(d0=0.08), SolverSettings(tol=1e-3, max_seconds=1.0)),
    (dict(lambda0=0.05), SolverSettings(tol=1e-4, n_initial=30, max_nodes=40)),
])
def test_pathological_case_fails_with_solve_error(changes, settings):
    params = stress.BASE.with_(**changes)
    with pytest.raises(SolveError) as err:
        equilibrium(params, settings=settings)
    assert err.value.reason and "nan" not in err.value.reason.lower()
    assert err.value.params == params
    row = stress.run_case(stress.Case("test", "", changes), settings)
    assert row["status"] == "failed"  # recorded as a failure with a reason, not a traceback


def test_time_limit_caps_the_whole_solve():
    import time

    t0 = time.perf_counter()
    # lambda0 = 0 fails on its own after ~0.5 s since the fail-fast solver (issue 26): a cap
    # well below that
    with pytest.raises(TimeLimit):
        equilibrium(stress.BASE.with_(lambda0=0.0),
                    settings=SolverSettings(tol=1e-3, max_seconds=0.2))
    assert time.perf_counter() - t0 < 3.0


@pytest.mark.parametrize("changes, name", [(dict(coat_area=2e6), "coat_area"),
                                           (dict(pole_offset=1e-2), "pole_offset")])
def test_invalid_parameters_are_recorded_not_raised(changes, name):
    row = stress.run_case(stress.Case("test", "", changes), QUICK)
    assert row["status"] == "invalid" and name in row["reason"]


def test_pole_offset_does_not_change_results():
    """Inside the paper's ranges l, R, E change by < 1e-6 between pole offsets 1e-5 and 1e-3."""
    s = SolverSettings(tol=1e-4)
    a = solve(Params(lambda0=0.05, pole_offset=1e-5), settings=s)
    b = solve(Params(lambda0=0.05, pole_offset=1e-3), settings=s)
    for q in ("length_nm", "radius_nm", "energy_pN_nm"):
        assert getattr(a, q) == pytest.approx(getattr(b, q), rel=1e-6)


# ---------------------------------------------------------------- verification

FOLD = Params(kappa=168.0, lambda0=0.05, d0=0.017)  # dome branch ends at lambda0 ~ 0.04344


def test_verification_accepts_a_good_solution(dome):
    sol = verify(solve(dome.params, settings=SolverSettings(tol=1e-3)))
    assert sol.verified is not None and sol.verified < 1e-3


def test_verification_rejects_a_state_beyond_the_fold():
    """The dome state at lambda0 0.0436 relabelled to lambda0 0.0425 (past the fold, where the
    dome branch does not exist) must not pass."""
    near = solve(FOLD.with_(lambda0=0.0436), settings=SolverSettings(tol=1e-3))
    fake = type(near)(FOLD.with_(lambda0=0.0425), near.settings, near.a, near.y,
                      near.max_residual, near.max_bc_residual, 0.0, near.interpolant)
    with pytest.raises(SolveError, match="verification failed"):
        verify(fake)


def test_sweep_past_the_fold_never_returns_a_dome_state_when_verified():
    """Natural sweep lambda0 = 0.05 * 0.995^k at tol 1e-2 (n_initial 1000): without verification
    solve_bvp accepts a dome-branch state beyond the fold (on this machine at k = 29,
    lambda0 = 0.04324, l ~ 148 nm); verification must reject every such state."""
    plain = SolverSettings(tol=1e-2, n_initial=1000, max_nodes=5000)
    sol = equilibrium(FOLD, settings=plain)
    spurious = []
    for k in range(1, 30):
        lam = 0.05 * 0.995**k
        try:
            sol = solve(FOLD.with_(lambda0=lam), guess=sol, settings=plain)
        except SolveError:
            break
        if lam < 0.0434 and sol.length_nm < 170:  # dome side, past the fold
            spurious.append(sol)
    assert spurious, "the loose sweep no longer accepts a state past the fold: nothing to check"
    for s in spurious:
        with pytest.raises(SolveError, match="verification failed"):
            verify(s)
