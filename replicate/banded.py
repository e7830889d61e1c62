"""A banded LU for the Newton steps of :func:`scipy.integrate.solve_bvp`.

solve_bvp builds its collocation Jacobian as a sparse matrix (``n m + k`` square: ``m - 1``
blocks of ``n`` collocation residuals, then ``n + k`` boundary conditions; the unknowns ``y``
node by node, then the ``k`` parameters) and factors it with SuperLU: about 5 ms of each
Newton step on this package's 600-node meshes, 40 % of a solve. When every boundary condition
involves one end only (and the parameters) the same linear system is a band matrix once

- the parameters are carried at every node, with ``k`` rows ``p_{i+1} - p_i = 0`` per
  interval (the collocation rows of interval ``i`` take their ``p`` derivatives at node ``i``'s
  copy, the conditions at an end at that end's copy), and
- the ``n_a`` conditions at ``a`` come first and those at ``b`` last,

with ``n + n_a - 1`` diagonals below and ``2 n + k - n_a - 1`` above the main one (9 and 8 for
the height-controlled membrane BVP). LAPACK's ``gbtrf`` (Gaussian elimination with partial
pivoting, which stays inside the band: the same pivots as a dense LU) and ``gbtrs`` solve it;
built straight into band storage and factored, a Newton matrix costs about 1.7 ms. This is the
classical treatment of the almost-block-diagonal collocation system (colsys/COLNEW; Ascher,
Mattheij & Russell, *Numerical Solution of Boundary Value Problems for ODEs*, SIAM 1995, ch.
7).

solve_bvp has no hook for its linear algebra, so :func:`install` wraps two names of its module,
``construct_global_jac`` and ``splu``. Inside :func:`banded_solves` (per thread) the Jacobian's
blocks, the derivatives of solve_bvp's collocation residual (Kierzenka & Shampine, ACM TOMS 27,
2001, p. 306), are written into band storage and factored by LAPACK; outside it, or for
conditions that couple the two ends, scipy's matrix and SuperLU are used unchanged. Before the
first use the band matrix of a small random problem is compared with the matrix scipy builds;
if they differ (a scipy whose collocation changed) or scipy's module does not have the
expected shape, nothing is installed and every solve uses SuperLU (:func:`available`).
"""

from __future__ import annotations

import inspect
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from functools import lru_cache

import numpy as np
import scipy.integrate._bvp as _bvp
from scipy.linalg import lapack

#: The arguments of scipy's ``construct_global_jac`` the wrapper takes (scipy >= 1.0).
_EXPECTED_ARGS = ("n", "m", "k", "i_jac", "j_jac", "h", "df_dy", "df_dy_middle", "df_dp",
                  "df_dp_middle", "dbc_dya", "dbc_dyb", "dbc_dp")

_ORIGINAL_JAC = getattr(_bvp, "construct_global_jac", None)
_ORIGINAL_SPLU = getattr(_bvp, "splu", None)
_local = threading.local()


class _Layout:
    """Where each entry of the collocation Jacobian sits in the band system's storage.

    LAPACK's band storage ``ab`` (``2 kl + ku + 1`` rows) holds ``A[r, c]`` at
    ``ab[kl + ku + r - c, c]``; it is kept here transposed, C-ordered, so ``ab.T`` is the
    Fortran array LAPACK takes and ``flat = c * ldab + kl + ku + r - c``. Row and column both
    move by ``n + k`` from one interval to the next, so the bandwidths are those of the first
    interval and the two ends; the collocation blocks are written by slices
    (:class:`BandSystem`), the conditions at ``flat``.
    """

    def __init__(self, n: int, m: int, k: int, at_a: tuple[bool, ...]):
        w = n + k  # band unknowns per node: y_i, then node i's copies of p
        bc = np.asarray(at_a, dtype=bool)
        n_a = int(bc.sum())
        self.n, self.m, self.k, self.size = n, m, k, w * m
        row = n_a + np.arange(n)[:, None]  # interval 0's collocation rows
        first = {"y0": (row, np.arange(n)[None, :]), "y1": (row, w + np.arange(n)[None, :]),
                 "p": (row, n + np.arange(k)[None, :])}
        # p_1 - p_0 = 0: the rows after interval 0's collocation rows
        cont_row = n_a + n + np.arange(k)
        first["cont_lo"] = (cont_row, n + np.arange(k))
        first["cont_hi"] = (cont_row, w + n + np.arange(k))
        # the conditions: those at a on the first rows (node 0), those at b on the last
        bc_row = np.where(bc, np.cumsum(bc) - 1, n_a + w * (m - 1) + np.cumsum(~bc) - 1)
        bc_col = np.where(bc, 0, w * (m - 1))[:, None]
        ends = {"bc_y": (bc_row[:, None], bc_col + np.arange(n)),
                "bc_p": (bc_row[:, None], bc_col + n + np.arange(k))}
        offsets = [np.ravel(c - r) for r, c in (*first.values(), *ends.values())]
        offsets = np.concatenate(offsets)
        self.kl = int(np.max(-offsets))
        self.ku = int(np.max(offsets))
        self.ldab = 2 * self.kl + self.ku + 1
        self.n_a = n_a
        self.flat = {name: self._flat(*np.broadcast_arrays(r, c)) for name, (r, c) in ends.items()}
        # scipy's ordering of rows (collocation interval by interval, then the conditions) and
        # of unknowns (y node by node, then p), in the band system
        self.row = np.concatenate([(row.T + w * np.arange(m - 1)[:, None]).ravel(), bc_row])
        self.unknowns = np.concatenate([(w * np.arange(m)[:, None] + np.arange(n)).ravel(),
                                        n + np.arange(k)])

    def _flat(self, r: np.ndarray, c: np.ndarray) -> np.ndarray:
        return c * self.ldab + self.kl + self.ku + r - c


@lru_cache(maxsize=4)  # a mesh's layout serves its Newton steps; meshes change each solve
def _layout(n: int, m: int, k: int, at_a: tuple[bool, ...]) -> _Layout:
    return _Layout(n, m, k, at_a)


def collocation_blocks(h: np.ndarray, df_dy: np.ndarray, df_dy_middle: np.ndarray,
                       df_dp: np.ndarray | None, df_dp_middle: np.ndarray | None):
    """The derivatives of solve_bvp's collocation residuals of each interval (the blocks of
    scipy's ``construct_global_jac``): with respect to ``y_i``, ``y_{i+1}`` (shape
    (m - 1, n, n)) and ``p`` (shape (m - 1, n, k), or None)."""
    n = df_dy.shape[0]
    f = np.moveaxis(df_dy, 2, 0)
    fm = np.moveaxis(df_dy_middle, 2, 0)
    hh = h[:, None, None]
    eye = np.identity(n)
    d0 = -eye - hh / 6 * (f[:-1] + 2 * fm) - hh**2 / 12 * (fm @ f[:-1])
    d1 = eye - hh / 6 * (f[1:] + 2 * fm) + hh**2 / 12 * (fm @ f[1:])
    if df_dp is None:
        return d0, d1, None
    fp = np.moveaxis(df_dp, 2, 0)
    fpm = np.moveaxis(df_dp_middle, 2, 0) + 0.125 * hh * (fm @ (fp[:-1] - fp[1:]))
    return d0, d1, -hh / 6 * (fp[:-1] + fp[1:] + 4 * fpm)


class BandSystem:
    """The collocation Jacobian in band storage, factored by :meth:`factor`.

    Args:
        n, m, k: states, nodes, unknown parameters.
        blocks: :func:`collocation_blocks`.
        dbc_dya, dbc_dyb, dbc_dp: the conditions' derivatives, shapes (n + k, n), (n + k, n),
            (n + k, k); each row is zero in ``dbc_dya`` or in ``dbc_dyb``.
    """

    def __init__(self, n: int, m: int, k: int, blocks, dbc_dya: np.ndarray,
                 dbc_dyb: np.ndarray, dbc_dp: np.ndarray | None):
        at_a = ~np.any(dbc_dyb != 0, axis=1)
        lay = _layout(n, m, k, tuple(bool(s) for s in at_a))
        self.layout = lay
        band = np.zeros((m, n + k, lay.ldab))  # [node, unknown of the node, band row]
        d0, d1, dp = blocks
        # interval i's rows r = n_a + (n + k) i + a: the entry of unknown u of node i + s sits
        # at band row diag + a - u - (n + k) s, the same for every i (a slice per unknown)
        diag = lay.kl + lay.ku + lay.n_a
        for b in range(n):
            band[:-1, b, diag - b: diag - b + n] = d0[:, :, b]
            band[1:, b, diag - b - n - k: diag - b - k] = d1[:, :, b]
        for j in range(k):
            band[:-1, n + j, diag - n - j: diag - j] = dp[:, :, j]
            band[:-1, n + j, diag] = -1.0  # p_{i+1} - p_i = 0, the row after the collocation
            band[1:, n + j, diag - n - k] = 1.0
        flat = band.reshape(-1)
        flat[lay.flat["bc_y"]] = np.where(at_a[:, None], dbc_dya, dbc_dyb)
        if k:
            flat[lay.flat["bc_p"]] = dbc_dp
        self.band = band.reshape(lay.size, lay.ldab)
        self.lu = self.piv = None

    def factor(self) -> BandSystem:
        """LU-factor in place (RuntimeError if exactly singular, as scipy's ``splu``)."""
        lay = self.layout
        self.lu, self.piv, info = lapack.dgbtrf(self.band.T, lay.kl, lay.ku, overwrite_ab=1)
        if info > 0:
            raise RuntimeError("Factor is exactly singular")
        if info < 0:
            raise ValueError(f"dgbtrf: argument {-info} is invalid")
        return self

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        """``J^-1 rhs`` with ``rhs`` and the result in scipy's ordering, shape (n m + k,)."""
        lay = self.layout
        n, m, k, n_a = lay.n, lay.m, lay.k, lay.n_a
        ncol = n * (m - 1)
        b = np.zeros(lay.size)
        b[n_a: n_a + (n + k) * (m - 1)].reshape(m - 1, n + k)[:, :n] = \
            rhs[:ncol].reshape(m - 1, n)
        b[lay.row[ncol:]] = rhs[ncol:]
        x, info = lapack.dgbtrs(self.lu, lay.kl, lay.ku, b, self.piv, overwrite_b=1)
        if info != 0:
            raise ValueError(f"dgbtrs: argument {-info} is invalid")
        return np.concatenate([x.reshape(m, n + k)[:, :n].ravel(), x[n: n + k]])

    def dense(self) -> np.ndarray:
        """The matrix in scipy's ordering, dense (for checks; before :meth:`factor`)."""
        lay = self.layout
        full = np.zeros((lay.size, lay.size))
        c, d = np.nonzero(self.band)
        full[d + c - lay.kl - lay.ku, c] = self.band[c, d]
        rows = lay.row
        # the copies of p: add the columns of every node's copy to the one unknown
        n, m, k = lay.n, lay.m, lay.k
        cols = full[:, lay.unknowns[: n * m]]
        if k:
            w = n + k
            p_cols = sum(full[:, w * j + n: w * j + w] for j in range(m))
            cols = np.hstack([cols, p_cols])
        return cols[rows]


def _global_jac(n, m, k, i_jac, j_jac, h, df_dy, df_dy_middle, df_dp, df_dp_middle,
                dbc_dya, dbc_dyb, dbc_dp):
    if getattr(_local, "active", False) and _separated(dbc_dya, dbc_dyb):
        blocks = collocation_blocks(h, df_dy, df_dy_middle, df_dp if k else None,
                                    df_dp_middle if k else None)
        return BandSystem(n, m, k, blocks, dbc_dya, dbc_dyb, dbc_dp if k else None)
    return _ORIGINAL_JAC(n, m, k, i_jac, j_jac, h, df_dy, df_dy_middle, df_dp, df_dp_middle,
                         dbc_dya, dbc_dyb, dbc_dp)


def _separated(dbc_dya: np.ndarray, dbc_dyb: np.ndarray) -> bool:
    return bool(np.all(~np.any(dbc_dya != 0, axis=1) | ~np.any(dbc_dyb != 0, axis=1)))


def _splu(J, *args, **kwargs):
    if isinstance(J, BandSystem):
        return J.factor()
    return _ORIGINAL_SPLU(J, *args, **kwargs)


def _agrees_with_scipy() -> bool:
    """The band matrix of a small random problem (n 3, m 5, k 1) equals scipy's."""
    rng = np.random.default_rng(0)
    n, m, k = 3, 5, 1
    h = rng.uniform(0.1, 0.5, m - 1)
    args = (rng.normal(size=(n, n, m)), rng.normal(size=(n, n, m - 1)),
            rng.normal(size=(n, k, m)), rng.normal(size=(n, k, m - 1)))
    dya = np.zeros((n + k, n))
    dyb = np.zeros((n + k, n))
    dya[:2] = rng.normal(size=(2, n))
    dyb[2:] = rng.normal(size=(2, n))
    dp = rng.normal(size=(n + k, k))
    i_jac, j_jac = _bvp.compute_jac_indices(n, m, k)
    theirs = _ORIGINAL_JAC(n, m, k, i_jac, j_jac, h, *(x.copy() for x in args), dya, dyb, dp)
    ours = BandSystem(n, m, k, collocation_blocks(h, *args), dya, dyb, dp).dense()
    return bool(np.allclose(ours, theirs.toarray(), rtol=1e-13, atol=1e-13))


@lru_cache(maxsize=1)
def available() -> bool:
    """Whether scipy's solve_bvp has the shape the wrapper relies on and builds the same
    matrix (checked once per process)."""
    if _ORIGINAL_JAC is None or _ORIGINAL_SPLU is None:
        return False
    if not hasattr(_bvp, "compute_jac_indices"):
        return False
    try:
        args = tuple(inspect.signature(_ORIGINAL_JAC).parameters)
    except (TypeError, ValueError):
        return False
    if args != _EXPECTED_ARGS or "splu" not in _bvp.solve_newton.__code__.co_names:
        return False
    return _agrees_with_scipy()


def install() -> bool:
    """Wrap scipy's two names once (idempotent); whether the wrappers are in place (False when
    not :func:`available`, or when something else replaced those names)."""
    if not available():
        return False
    if _bvp.construct_global_jac is _ORIGINAL_JAC and _bvp.splu is _ORIGINAL_SPLU:
        _bvp.construct_global_jac = _global_jac
        _bvp.splu = _splu
    return _bvp.construct_global_jac is _global_jac and _bvp.splu is _splu


@contextmanager
def banded_solves(enabled: bool = True) -> Iterator[None]:
    """Within the block, this thread's solve_bvp Newton steps use the banded LU (when
    ``enabled`` and :func:`available`)."""
    before = getattr(_local, "active", False)
    _local.active = enabled and install()
    try:
        yield
    finally:
        _local.active = before
