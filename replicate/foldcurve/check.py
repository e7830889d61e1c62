"""The check of the extended system's Jacobians (analytic, and central differences where
docs/foldcurve.md says) against finite differences of its residuals, at a fold point."""

from __future__ import annotations

import numpy as np

from ..bvp import t_of_area
from ..foldsystem.extended import Arclength, ExtendedProblem
from ..foldsystem.points import FoldPoint
from ..parameters import parameter


def extended_jacobian_check(point: FoldPoint, p1: str, p2: str, n_sample: int = 60,
                            rel_step: float = 1e-7) -> dict[str, float]:
    """Compare the analytic/semi-analytic Jacobians of the extended BVP (14 BCs, pseudo-
    arclength row included) at a fold point of the curve of ``p1`` along ``p2`` with central
    finite differences of its residuals.

    Returns the largest relative errors ``{"dfdy", "dfdp", "bc"}``, each max |J - J_fd| /
    max(|J_fd|) per block, on ``n_sample`` mesh nodes spread over the domain."""
    d = point.solution.dimensionless
    tangent = np.array([0.6, 0.64, 0.48])
    unknowns = (parameter(p1).unknown, parameter(p2).unknown)
    problem = ExtendedProblem(d, unknowns, arc=Arclength(tangent, point.x, 0.01))
    idx = np.unique(np.linspace(1, point.solution.n_nodes - 1, n_sample).astype(int))
    t = t_of_area(point.solution.a[idx], d.a_total)
    yy = np.vstack([point.solution.y[:, idx], point.null[:, idx]])
    p = problem.p0
    dfdy, dfdp = problem.fun_jac(t, yy, p)
    fd_y = np.zeros_like(dfdy)
    for j in range(yy.shape[0]):
        h = rel_step * np.maximum(1e-3, np.abs(yy[j]))
        up, dn = yy.copy(), yy.copy()
        up[j] += h
        dn[j] -= h
        fd_y[:, j] = (problem.fun(t, up, p) - problem.fun(t, dn, p)) / (2 * h)
    fd_p = np.zeros_like(dfdp)
    for k in range(p.size):
        h = rel_step * abs(p[k])
        up, dn = p.copy(), p.copy()
        up[k] += h
        dn[k] -= h
        fd_p[:, k] = (problem.fun(t, yy, up) - problem.fun(t, yy, dn)) / (2 * h)
    ya, yb = yy[:, 0], yy[:, -1]
    ja, jb, jp = problem.bc_jac(ya, yb, p)
    fa, fb, fq = np.zeros_like(ja), np.zeros_like(jb), np.zeros_like(jp)
    for j in range(ya.size):
        e = np.zeros(ya.size)
        e[j] = 1e-6
        fa[:, j] = (problem.bc(ya + e, yb, p) - problem.bc(ya - e, yb, p)) / 2e-6
        fb[:, j] = (problem.bc(ya, yb + e, p) - problem.bc(ya, yb - e, p)) / 2e-6
    for k in range(p.size):
        e = np.zeros(p.size)
        e[k] = rel_step * abs(p[k])
        fq[:, k] = (problem.bc(ya, yb, p + e) - problem.bc(ya, yb, p - e)) / (2 * e[k])

    def rel(jac: np.ndarray, ref: np.ndarray) -> float:
        return float(np.max(np.abs(jac - ref)) / max(np.max(np.abs(ref)), 1e-300))

    def rel_rows(jac: np.ndarray, ref: np.ndarray) -> float:  # per equation (row)
        scale = np.maximum(np.max(np.abs(ref), axis=(1, 2), keepdims=True), 1e-300)
        return float(np.max(np.abs(jac - ref) / scale))

    return {"dfdy": rel_rows(dfdy, fd_y), "dfdp": rel_rows(dfdp, fd_p),
            "bc": max(rel(ja, fa), rel(jb, fb), rel(jp, fq))}
