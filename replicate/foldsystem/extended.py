"""The extended (fold) BVP: the membrane BVP, its linearisation along a null vector v with
v_z(0) = 1, and one or two unknown parameters (docs/foldcurve.md), and its checked solve.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .. import model
from ..bvp import (
    FD_STEP,
    AreaInterpolant,
    MeshTerms,
    UnknownsCache,
    area_of_t,
    mesh_in_t,
    shifted_unknown,
    with_unknowns,
)
from ..model import N_STATE, Dimensionless, Params, Z
from ..solver import SolverSettings, collocate, counted

#: Mesh cap of one extended solve (per component; converged fold states need 600-2000 nodes).
MAX_NODES = 5000


#: Normalisation of the null vector: v_z(0) = NULL_NORM.
NULL_NORM = 1.0


def _jv(j: np.ndarray, v: np.ndarray) -> np.ndarray:
    return np.einsum("ijm,jm->im", j, v)


@dataclass(frozen=True)
class Arclength:
    """Pseudo-arclength condition ``tangent . (weights * (x - origin)) = ds`` on the
    coordinates x = (-z(0), log u1, log u2) of the fold curve (tip height in R0 units, the
    logarithms of the two unknowns), weighted."""

    tangent: np.ndarray
    origin: np.ndarray
    ds: float
    weights: np.ndarray = field(default_factory=lambda: np.ones(3))


def curve_coordinates(ya: np.ndarray, p: np.ndarray) -> np.ndarray:
    """The scaled coordinates x = (-z(0), log u1, log u2) of a point of the fold curve."""
    return np.concatenate([[-ya[Z]], np.log(np.asarray(p, float))])


@dataclass(frozen=True)
class ExtendedProblem:
    """The extended (fold) BVP in t, a = A t^4, for solve_bvp.

    Attributes:
        d: dimensionless problem (values of the unknowns are the starting values).
        unknowns: dimensionless parameters solved for: one (13 BCs), or two with a prescribed
            tip height or a pseudo-arclength condition (14 BCs).
        height: prescribed tip height -z(0) (dimensionless, R0 units), or ``None``.
        arc: pseudo-arclength condition instead of the height, or ``None``.
    """

    d: Dimensionless
    unknowns: tuple[str, ...]
    height: float | None = None
    arc: Arclength | None = None
    #: the nodes' areas and coat profiles, and the problem at the last unknowns (caches)
    terms: MeshTerms = field(init=False, repr=False, compare=False)
    dims: UnknownsCache = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        extra = (self.height is not None) + (self.arc is not None)
        if extra > 1 or len(self.unknowns) != 1 + extra:
            raise ValueError("one unknown alone, or two with a prescribed height or arclength")
        if len(set(self.unknowns)) != len(self.unknowns):
            raise ValueError(f"unknowns must differ, got {self.unknowns}")
        object.__setattr__(self, "terms", MeshTerms(self.d.a_total))
        object.__setattr__(self, "dims", UnknownsCache(self.d, self.unknowns))

    @property
    def n_extra(self) -> int:
        return len(self.unknowns) - 1

    @property
    def p0(self) -> np.ndarray:
        return np.array([getattr(self.d, u) for u in self.unknowns])

    def fun(self, t: np.ndarray, yy: np.ndarray, p: np.ndarray) -> np.ndarray:
        """dY/dt for Y = [y, v], shape (12, m)."""
        d = self.dims(p)
        a, dadt, prof = self.terms(t, d)
        y, v = yy[:N_STATE], yy[N_STATE:]
        f = model.rhs(a, y, d, prof)
        jv = _jv(model.rhs_jac(a, y, d, prof), v)
        return np.vstack([f, jv]) * dadt

    def fun_jac(self, t: np.ndarray, yy: np.ndarray,
                p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """dfdy (12, 12, m) and dfdp (12, k, m); see docs/foldcurve.md."""
        d = self.dims(p)
        a, dadt, prof = self.terms(t, d)
        y, v = yy[:N_STATE], yy[N_STATE:]
        n, m = N_STATE, t.size
        j = model.rhs_jac(a, y, d, prof)
        eps = FD_STEP * max(1.0, float(np.max(np.abs(y)))) / max(1e-300, float(np.max(np.abs(v))))
        dj = (model.rhs_jac(a, y + eps * v, d, prof)
              - model.rhs_jac(a, y - eps * v, d, prof)) / (2.0 * eps)
        dfdy = np.zeros((2 * n, 2 * n, m))
        dfdy[:n, :n] = j
        dfdy[n:, n:] = j
        dfdy[n:, :n] = dj
        dfdp = np.zeros((2 * n, len(self.unknowns), m))
        for k, u in enumerate(self.unknowns):
            if u == "lam":
                continue  # the tension enters only the boundary condition lam(A) = lam0
            dp, dm, h = shifted_unknown(self.d, self.unknowns, p, k)
            dfdp[:n, k] = (model.rhs(a, y, dp) - model.rhs(a, y, dm)) / (2 * h)
            dfdp[n:, k] = _jv(model.rhs_jac(a, y, dp) - model.rhs_jac(a, y, dm), v) / (2 * h)
        return dfdy * dadt, dfdp * dadt

    def bc(self, ya: np.ndarray, yb: np.ndarray, p: np.ndarray) -> np.ndarray:
        """6 membrane BCs, 6 linearised BCs, v_z(0) = 1 and the height or arclength condition."""
        n = N_STATE
        d = self.dims(p)
        res = model.boundary_residual(ya[:n], yb[:n], d)
        dya, dyb = model.boundary_jac(ya[:n], yb[:n], d)
        lin = dya @ ya[n:] + dyb @ yb[n:]
        out = [res, lin, [ya[n + Z] - NULL_NORM]]
        if self.height is not None:
            out.append([ya[Z] + self.height])
        if self.arc is not None:
            x = curve_coordinates(ya, p)
            arc = self.arc
            out.append([arc.tangent @ (arc.weights * (x - arc.origin)) - arc.ds])
        return np.concatenate(out)

    def bc_jac(self, ya: np.ndarray, yb: np.ndarray,
               p: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Exact Jacobians of :meth:`bc` with respect to ya, yb and p."""
        n, k = N_STATE, len(self.unknowns)
        nbc = 2 * n + 1 + self.n_extra
        d = self.dims(p)
        dya, dyb = model.boundary_jac(ya[:n], yb[:n], d)
        ja, jb = np.zeros((nbc, 2 * n)), np.zeros((nbc, 2 * n))
        ja[:n, :n], jb[:n, :n] = dya, dyb
        ja[n:2 * n, n:], jb[n:2 * n, n:] = dya, dyb
        ja[2 * n, n + Z] = 1.0
        jp = np.zeros((nbc, k))
        for i in range(k):  # the membrane BCs are linear in the parameters: exact differences
            pp = np.array(p, float)
            pp[i] += 1.0
            shifted = with_unknowns(self.d, self.unknowns, pp)
            jp[:n, i] = (model.boundary_residual(ya[:n], yb[:n], shifted)
                         - model.boundary_residual(ya[:n], yb[:n], d))
        if self.height is not None:
            ja[2 * n + 1, Z] = 1.0
        if self.arc is not None:
            tw = self.arc.tangent * self.arc.weights
            ja[2 * n + 1, Z] = -tw[0]
            jp[2 * n + 1] = tw[1:] / np.asarray(p, float)
        return ja, jb, jp


@dataclass(frozen=True)
class ExtendedResult:
    """A converged extended solve: mesh ``a`` (dimensionless area), state ``y`` (6, m), null
    vector ``v`` (6, m, v_z(0) = 1), solved dimensionless problem ``d``, checks and cost."""

    d: Dimensionless
    a: np.ndarray
    y: np.ndarray
    v: np.ndarray
    max_residual: float
    max_bc_residual: float
    seconds: float
    interpolant: AreaInterpolant = field(repr=False, compare=False)
    #: solve_bvp's outer iterations (1: converged on the guess's mesh without refinement)
    n_iterations: int = 1


def solve_extended(problem: ExtendedProblem, a: np.ndarray, y: np.ndarray, v: np.ndarray,
                   settings: SolverSettings, params: Params | None = None,
                   max_nodes: int | None = None) -> ExtendedResult:
    """One solve of the extended BVP from the guess (y, v) on mesh ``a`` (dimensionless area),
    checked as every solve of solver.py is (:func:`collocate`).

    Raises:
        SolveError: the solve failed (``params``, for the message, defaults to a placeholder).
    """
    total = problem.d.a_total
    t = mesh_in_t(a, total)
    cap = min(settings.max_nodes, MAX_NODES if max_nodes is None else max_nodes)
    res, max_res, bcres, seconds = counted(
        "fold", collocate, problem.fun, problem.bc, t, np.vstack([y, v]), problem.p0,
        problem.fun_jac, problem.bc_jac, settings, params or Params(), cap)
    return ExtendedResult(with_unknowns(problem.d, problem.unknowns, res.p),
                          area_of_t(res.x, total), res.y[:N_STATE], res.y[N_STATE:], max_res,
                          bcres, seconds, AreaInterpolant(res.sol, total), int(res.niter))
