"""The accuracy claims: errors of l, R, E shrink with the tolerance and stay below it."""

import pandas as pd
import pytest

from replicate import equilibrium, output
from replicate.commands import accuracy
from replicate.commands.accuracy import QUANTITIES, Reference
from replicate.solver import SolverSettings

TOLS = (1e-3, 1e-4, 1e-5)


def _reference(params, tol=1e-7):
    sol = equilibrium(params, settings=SolverSettings(tol=tol))
    values = {q: getattr(sol, q) for q in QUANTITIES}
    return Reference(values, {q: 0.0 for q in QUANTITIES}, sol.seconds)


@pytest.fixture(scope="module", params=["dome", "tube"])
def table(request):
    params = accuracy.STATES[request.param]
    ref = _reference(params)
    return pd.DataFrame(accuracy.grid(params, ref, TOLS, (400,)))


def test_every_grid_point_converges(table):
    assert table["converged"].all()
    assert (table["nodes"] > 0).all()


@pytest.mark.parametrize("q", ["length_nm", "energy_pN_nm", "radius_nm"])
def test_error_below_tol_and_shrinking(table, q):
    err = table.set_index("tol")[f"relerr_{q}"].astype(float)
    for tol in TOLS:  # README: at tol t, l, R and E are within 0.4 t (relative)
        assert err[tol] < 0.4 * tol
    # ten times tighter must be better by a clear factor (or already at the 1e-7 reference)
    assert err[1e-4] < max(0.5 * err[1e-3], 1e-7)
    assert err[1e-5] < max(0.5 * err[1e-4], 1e-7)


def test_the_error_falls_at_least_as_fast_as_the_tolerance(table):
    """The slope of log(error of l) against log(tol) over 1e-3..1e-5: at least 0.9 (the error
    follows the tolerance; measured 1.16 for the dome, 1.61 for the tube)."""
    order = accuracy.observed_order(table, "length_nm", floor=1e-9)
    assert order is not None and order >= 0.9


def test_failed_rows_are_written_with_empty_numbers():
    df = pd.DataFrame([{"tol": 1e-3, "converged": False, "reason": "x"},
                       {"tol": 1e-4, "converged": True, "reason": "", "relerr_length_nm": 1e-5}])
    text = output.csv_text(df)
    assert text.splitlines()[1] == "0.001,False,x,"  # the failed row: an empty cell, no NaN
    assert "nan" not in text.lower()
