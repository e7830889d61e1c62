"""The banded LU of solve_bvp's Newton steps (replicate.banded) against scipy's own matrix and
SuperLU: the same matrix, the same steps, the same solutions."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.integrate._bvp as _bvp
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_bvp
from scipy.sparse.linalg import splu

from replicate import banded
from replicate.model import ParameterError
from replicate.solver import SolverSettings, solve_controlled

pytestmark = pytest.mark.skipif(not banded.available(), reason="scipy's solve_bvp has changed")


def _problem(n: int, m: int, k: int, n_a: int, seed: int):
    rng = np.random.default_rng(seed)
    h = rng.uniform(0.01, 0.5, m - 1)
    pieces = (rng.normal(size=(n, n, m)), rng.normal(size=(n, n, m - 1)),
              rng.normal(size=(n, k, m)), rng.normal(size=(n, k, m - 1)))
    at_a = np.zeros(n + k, dtype=bool)
    at_a[rng.permutation(n + k)[:n_a]] = True  # the conditions at a in any order
    dya = rng.normal(size=(n + k, n)) * at_a[:, None]
    dyb = rng.normal(size=(n + k, n)) * ~at_a[:, None]
    dp = rng.normal(size=(n + k, k))
    return h, pieces, dya, dyb, dp


@settings(max_examples=40, deadline=None)
@given(n=st.integers(1, 12), m=st.integers(2, 12), k=st.integers(0, 2),
       split=st.floats(0, 1), seed=st.integers(0, 2**32 - 1))
def test_band_matrix_is_scipys_and_solves_as_superlu(n, m, k, split, seed):
    n_a = round(split * (n + k))
    h, pieces, dya, dyb, dp = _problem(n, m, k, n_a, seed)
    i_jac, j_jac = _bvp.compute_jac_indices(n, m, k)
    args = [x.copy() if x is not None else None for x in pieces]
    if k == 0:
        args[2] = args[3] = None
    theirs = banded._ORIGINAL_JAC(n, m, k, i_jac, j_jac, h, *[
        x.copy() if x is not None else None for x in args], dya, dyb, dp if k else None)
    blocks = banded.collocation_blocks(h, *args)
    ours = banded.BandSystem(n, m, k, blocks, dya, dyb, dp if k else None)
    dense = theirs.toarray()
    assert np.allclose(ours.dense(), dense, rtol=1e-13, atol=1e-13)
    rhs = np.random.default_rng(seed + 1).normal(size=n * m + k)
    if np.linalg.cond(dense) > 1e10:
        return  # an ill-conditioned draw says nothing about the solve
    x = ours.factor().solve(rhs)
    assert np.allclose(x, splu(theirs).solve(rhs), rtol=1e-8, atol=1e-10)


def test_coupled_conditions_use_scipys_matrix():
    n, m, k = 2, 4, 0
    h, pieces, dya, dyb, _ = _problem(n, m, k, 1, 3)
    dya[1] = dyb[1] = 1.0  # a periodic-like condition touches both ends
    with banded.banded_solves():
        J = _bvp.construct_global_jac(n, m, k, *_bvp.compute_jac_indices(n, m, k), h,
                                      pieces[0], pieces[1], None, None, dya, dyb, None)
    assert not isinstance(J, banded.BandSystem)


def test_outside_the_block_scipy_is_unchanged():
    n, m, k = 2, 4, 1
    h, pieces, dya, dyb, dp = _problem(n, m, k, 1, 4)
    with banded.banded_solves():
        pass
    J = _bvp.construct_global_jac(n, m, k, *_bvp.compute_jac_indices(n, m, k), h, *pieces,
                                  dya, dyb, dp)
    assert not isinstance(J, banded.BandSystem)


def test_a_singular_matrix_reads_as_singular():
    # y'' = 0 with y(a) = 0 twice: solve_bvp must report a singular Jacobian (status 2)
    def fun(x, y):
        return np.vstack([y[1], np.zeros_like(x)])

    def bc(ya, yb):
        return np.array([ya[0], 2 * ya[0]])

    x = np.linspace(0, 1, 5)
    with banded.banded_solves():
        res = solve_bvp(fun, bc, x, np.zeros((2, x.size)))
    assert res.status == 2


def test_toy_problem_matches_superlu():
    """An eigenvalue problem with an unknown parameter: same iterations, same answer."""
    def fun(x, y, p):
        return np.vstack([y[1], -p[0] ** 2 * y[0]])

    def bc(ya, yb, p):
        return np.array([ya[0], yb[0], ya[1] - p[0]])

    x = np.linspace(0, 1, 5)
    y = np.zeros((2, x.size))
    y[0, 1:3] = 1
    plain = solve_bvp(fun, bc, x, y, p=[6])
    with banded.banded_solves():
        fast = solve_bvp(fun, bc, x, y, p=[6])
    assert fast.status == plain.status == 0
    assert fast.niter == plain.niter and fast.x.size == plain.x.size
    assert abs(fast.p[0] - 2 * np.pi) < 1e-3
    assert np.max(np.abs(fast.y - plain.y)) < 1e-10


@pytest.mark.parametrize("state", ["dome", "tube"])
def test_membrane_solve_matches_superlu(state, request):
    """A height-controlled membrane solve (lambda0 unknown) from a solved state, 10 nm higher:
    the same mesh and the same state to rounding with either factorisation."""
    start = request.getfixturevalue(state)
    out = {use: solve_controlled(start, start.length_nm + 10.0, "lambda0",
                                 SolverSettings(banded_lu=use)) for use in (True, False)}
    a, b = out[True], out[False]
    assert a.y.shape == b.y.shape
    assert abs(a.params.lambda0 - b.params.lambda0) <= 1e-10 * abs(b.params.lambda0)
    assert np.max(np.abs(a.y - b.y)) < 1e-8


def test_settings_record_the_choice():
    assert SolverSettings().as_dict()["banded_lu"] is True
    assert SolverSettings(banded_lu=False).as_dict()["banded_lu"] is False
    with pytest.raises(ParameterError, match="banded_lu"):
        SolverSettings(banded_lu="yes")
