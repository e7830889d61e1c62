"""The energy functional of docs/model.md and its first variation (the Euler–Lagrange check).

The functional, in the area parametrisation (dimensionless, units of 2 pi kappa):

    F[psi] = int_0^A W da - lam0 r(A)^2 / 2,
    r(a)^2 = r_pole^2 + 2 int_0^a cos(psi) da,   psi_s = r psi',
    H = (psi_s + sin(psi)/r) / 2,   D = sin(psi)/r - H,   W = (H - C0)^2 + (D - D0)^2.

z is free and drops out. A solution of the BVP is an equilibrium of this energy exactly when
the first variation dF[psi; phi] vanishes for every admissible phi (phi(0) = phi(A) = 0).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.linalg import eigh

from . import model
from .bvp import refined_mesh, t_of_area
from .model import PSI, Dimensionless
from .solver import Solution


def _cumtrapz(f: np.ndarray, a: np.ndarray) -> np.ndarray:
    """Cumulative trapezoid along the last axis (starting at 0)."""
    steps = 0.5 * (f[..., 1:] + f[..., :-1]) * np.diff(a)
    return np.concatenate([np.zeros(f.shape[:-1] + (1,)), np.cumsum(steps, axis=-1)], axis=-1)


def functional_parts(
    a: np.ndarray, psi: np.ndarray, dpsi: np.ndarray, d: Dimensionless
) -> tuple[np.ndarray, np.ndarray]:
    """(int W da, lam0 r(A)^2 / 2) for meridians given by psi and psi' = dpsi/da on grid ``a``.

    ``psi`` and ``dpsi`` have shape (m,) or (batch, m); the results have shape () or (batch,).
    """
    w, r = _density(a, psi, dpsi, d)
    return _trapz(w, a), 0.5 * d.lam * r[..., -1] ** 2


def _density(a: np.ndarray, psi: np.ndarray, dpsi: np.ndarray,
             d: Dimensionless) -> tuple[np.ndarray, np.ndarray]:
    """Energy density W and radius r of a meridian (psi, psi') on grid ``a``."""
    r = np.sqrt(d.r_pole**2 + 2.0 * _cumtrapz(np.cos(psi), a))
    c0, d0, _, _ = model.coat_profiles(a, d)
    h = 0.5 * (r * dpsi + np.sin(psi) / r)
    dev = np.sin(psi) / r - h
    return (h - c0) ** 2 + (dev - d0) ** 2, r


def _trapz(f: np.ndarray, a: np.ndarray) -> np.ndarray:
    return np.sum(0.5 * (f[..., 1:] + f[..., :-1]) * np.diff(a), axis=-1)


def _excess(sol: Solution) -> float:
    """(A - pi R^2) / (2 pi R0^2): the membrane area not covering the frame (dimensionless)."""
    return sol.dimensionless.a_total - 0.5 * float(sol.y[model.R, -1]) ** 2


def excess_area_nm2(sol: Solution) -> float:
    """A - pi R^2 (nm^2), R the edge radius: the area the tension works on; at fixed tip height
    it is dG/dlambda0 along states stationary at that height (docs/thermal.md)."""
    return 2.0 * np.pi * sol.params.r0**2 * _excess(sol)


def grand_potential_pN_nm(sol: Solution) -> float:
    """Energy under tension control, G = E + lambda0 (A - pi R^2) with R the edge radius (pN nm):
    bending energy plus the work against the boundary tension (its Maxwell construction uses G).
    """
    return sol.energy_pN_nm + 2.0 * np.pi * sol.params.kappa * sol.dimensionless.lam * _excess(sol)


def bump(a1: float, a2: float) -> Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]:
    """Smooth bump sin^2 on [a1, a2] (zero with its slope at both ends), and its derivative."""
    width = a2 - a1

    def phi(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        u = np.clip((a - a1) / width, 0.0, 1.0)
        inside = (a > a1) & (a < a2)
        return np.sin(np.pi * u) ** 2 * inside, np.pi / width * np.sin(2 * np.pi * u) * inside

    return phi


def standard_bumps(d: Dimensionless) -> dict[str, tuple[float, float]]:
    """Test-function supports (dimensionless area) in the cap, the coat, across the coat edge
    and outside the coat."""
    cap, coat = d.a_cap, d.a_coat
    return {
        "cap": (0.2 * cap, 0.8 * cap),
        "coat": (cap + 0.2 * (coat - cap), cap + 0.8 * (coat - cap)),
        "coat_edge": (coat - 1.0, coat + 1.0),
        "outside": (coat + 5.0, min(coat + 60.0, 0.5 * (coat + d.a_total))),
    }


@dataclass(frozen=True)
class FirstVariation:
    """First variation along one bump.

    Attributes:
        name: where the bump sits.
        value: dF[psi; phi] (dimensionless, units of 2 pi kappa).
        scale: int |dW| da + |d (lam0 r(A)^2/2)| along the same bump: the size of the
            contributions that must cancel (pointwise, so it does not vanish where the bending
            terms cancel among themselves, as on long tubes at low tension).
    """

    name: str
    value: float
    scale: float

    @property
    def relative(self) -> float:
        """|dF| / scale: 0 at an equilibrium of F, of order 1 far from one."""
        return abs(self.value) / self.scale if self.scale > 0 else 0.0


def first_variation(sol: Solution, eps: float = 1e-5, refine: int = 32) -> list[FirstVariation]:
    """dF along each of :func:`standard_bumps`, by central differences in the bump amplitude."""
    d = sol.dimensionless
    a = refined_mesh(sol.a, refine)
    y = sol(a)
    psi = y[PSI]
    dpsi = model.rhs(a, y, d)[PSI]
    out = []
    for name, (a1, a2) in standard_bumps(d).items():
        phi, dphi = bump(a1, a2)(a)
        (wp, rp), (wm, rm) = (_density(a, psi + s * eps * phi, dpsi + s * eps * dphi, d)
                              for s in (1.0, -1.0))
        dw = (wp - wm) / (2 * eps)
        dt = 0.5 * d.lam * float(rp[-1] ** 2 - rm[-1] ** 2) / (2 * eps)
        out.append(FirstVariation(name, float(_trapz(dw, a)) - dt,
                                  float(_trapz(np.abs(dw), a)) + abs(dt)))
    return out


def max_relative_first_variation(sol: Solution) -> float:
    """Largest |dF| / scale over the standard bumps."""
    return max(fv.relative for fv in first_variation(sol))


# ---------------------------------------------------------------- second variation


def smooth_basis(a: np.ndarray, a_total: float, n_modes: int) -> tuple[np.ndarray, np.ndarray]:
    """``n_modes`` overlapping sin^2 bumps, equally spaced in t = (a/A)^(1/4) (the mesh variable,
    fine at the pole and across the coat), each vanishing at both ends of the domain, and their
    a-derivatives; shapes (n_modes, m)."""
    t = t_of_area(a, a_total)
    centres = np.linspace(0.0, 1.0, n_modes + 2)[1:-1]
    width = 2.0 * (centres[1] - centres[0]) if n_modes > 1 else 0.5
    u = (t[None, :] - centres[:, None]) / width + 0.5  # each bump is sin^2(pi u), u in [0, 1]
    inside = (u > 0) & (u < 1)
    phi = np.where(inside, np.sin(np.pi * u) ** 2, 0.0)
    dphi_dt = np.where(inside, np.pi / width * np.sin(2 * np.pi * u), 0.0)
    dt_da = np.where(a > 0, 0.25 * t / np.maximum(a, 1e-300), 0.0)
    return phi, dphi_dt * dt_da


def _meridian(sol: Solution, a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """psi and psi' = dpsi/da of a solution on grid ``a``."""
    y = sol(a)
    return y[PSI], model.rhs(a, y, sol.dimensionless)[PSI]


def directions(
    sol: Solution, a: np.ndarray, n_modes: int, neighbours: tuple[Solution, Solution] | None
) -> tuple[np.ndarray, np.ndarray]:
    """Test directions on grid ``a``: the smooth basis plus, given two neighbouring solutions on
    the same branch, the branch tangent d psi / d l (the direction that becomes the null mode of
    the second variation at a fold under tension control)."""
    phi, dphi = smooth_basis(a, sol.dimensionless.a_total, n_modes)
    if neighbours is None:
        return phi, dphi
    (p0, dp0), (p1, dp1) = (_meridian(n, a) for n in neighbours)
    dl = neighbours[1].length_nm - neighbours[0].length_nm
    tangent, dtangent = (p1 - p0) / dl, (dp1 - dp0) / dl
    scale = np.max(np.abs(tangent))
    return np.vstack([phi, tangent / scale]), np.vstack([dphi, dtangent / scale])


def _trapz_weights(a: np.ndarray) -> np.ndarray:
    """Weights w of the trapezoid rule on grid ``a``: int f da = sum w f."""
    h = np.diff(a)
    return 0.5 * (np.concatenate([h, [0.0]]) + np.concatenate([[0.0], h]))


def _cumtrapz_adjoint(beta: np.ndarray, a: np.ndarray) -> np.ndarray:
    """gamma with sum_i beta_i (cumtrapz g)_i = sum_l gamma_l g_l for every g on grid ``a``
    (the transpose of the cumulative trapezoid, by suffix sums)."""
    h = np.diff(a)
    suffix = np.cumsum(beta[::-1])[::-1]  # S_l = sum_{i >= l} beta_i
    gamma = np.zeros_like(beta)
    gamma[:-1] += 0.5 * h * suffix[1:]  # g_l in the interval (l, l + 1), felt for i > l
    gamma[1:] += 0.5 * h * suffix[1:]  # g_l in the interval (l - 1, l), felt for i >= l
    return gamma


def _density_derivatives(a: np.ndarray, psi: np.ndarray, dpsi: np.ndarray, d: Dimensionless
                         ) -> tuple[np.ndarray, np.ndarray]:
    """First and second partial derivatives of the energy density W(u, p, R) of
    :func:`_density` in u = psi, p = psi' and R = r^2 at the meridian (psi, psi') on grid
    ``a``: shapes (3, m) and (3, 3, m), in the order (u, p, R). With r = sqrt(R),
    H = (r p + sin u / r) / 2 and D = (sin u / r - r p) / 2."""
    r = np.sqrt(d.r_pole**2 + 2.0 * _cumtrapz(np.cos(psi), a))
    c0, d0, _, _ = model.coat_profiles(a, d)
    s, c, p = np.sin(psi), np.cos(psi), dpsi
    zero = np.zeros_like(r)
    # g1 = r p and g2 = sin(u) / r, their gradients and Hessians in (u, p, R)
    g1 = [zero, r, p / (2 * r)]
    g2 = [c / r, zero, -s / (2 * r**3)]
    g1xy = np.zeros((3, 3, r.size))
    g2xy = np.zeros((3, 3, r.size))
    g1xy[1, 2] = g1xy[2, 1] = 1.0 / (2 * r)
    g1xy[2, 2] = -p / (4 * r**3)
    g2xy[0, 0] = -s / r
    g2xy[0, 2] = g2xy[2, 0] = -c / (2 * r**3)
    g2xy[2, 2] = 3 * s / (4 * r**5)
    hx = 0.5 * (np.array(g1) + np.array(g2))
    dx = 0.5 * (np.array(g2) - np.array(g1))
    hxy, dxy = 0.5 * (g1xy + g2xy), 0.5 * (g2xy - g1xy)
    ah = 0.5 * (r * p + s / r) - c0  # H - C0
    ad = 0.5 * (s / r - r * p) - d0  # D - D0
    grad = 2 * ah * hx + 2 * ad * dx
    hess = 2 * (hx[:, None] * hx[None, :] + dx[:, None] * dx[None, :] + ah * hxy + ad * dxy)
    return grad, hess


def hessian(sol: Solution, phi: np.ndarray, dphi: np.ndarray, a: np.ndarray) -> np.ndarray:
    """Hessian of F[psi] (units of 2 pi kappa) in the directions ``phi`` (with a-derivatives
    ``dphi``, shape (n, m) on grid ``a``), shape (n, n): the exact second derivative of the
    discretised F of :func:`functional_parts` (trapezoid rule, r^2 by the cumulative
    trapezoid) in the amplitudes, from the partial derivatives of W in (psi, psi', r^2)
    (:func:`_density_derivatives`) and the linearisation of r^2 = r_pole^2 + 2 int cos psi.
    Agrees with the central differences of :func:`hessian_fd` to their own error (~1e-6
    relative); costs a few matrix products instead of ~1,300 functional evaluations."""
    d = sol.dimensionless
    psi, dpsi = _meridian(sol, a)
    grad, hess = _density_derivatives(a, psi, dpsi, d)
    w = _trapz_weights(a)
    # d(r^2)/d eps_j = -2 cumtrapz(sin psi phi_j); the second derivative -2 cumtrapz(cos psi
    # phi_j phi_k) enters through W_R and the tension term: sum_l gamma_l cos psi phi_j phi_k
    q = -2.0 * _cumtrapz(np.sin(psi) * phi, a)
    beta = -2.0 * w * grad[2]
    beta[-1] += d.lam
    gamma = _cumtrapz_adjoint(beta, a)
    x = (phi, dphi, q)
    h = (phi * (gamma * np.cos(psi))) @ phi.T
    for i in range(3):
        for j in range(3):
            h += (x[i] * (w * hess[i, j])) @ x[j].T
    return 0.5 * (h + h.T)


def hessian_fd(
    sol: Solution, phi: np.ndarray, dphi: np.ndarray, a: np.ndarray, eps: float = 1e-3
) -> np.ndarray:
    """Hessian of F[psi] (units of 2 pi kappa) in the directions ``phi`` (with a-derivatives
    ``dphi``, shape (n, m) on grid ``a``), by central differences of F in pairs of amplitudes;
    shape (n, n). The independent check of :func:`hessian` (and ~10x its cost)."""
    d = sol.dimensionless
    psi, dpsi = _meridian(sol, a)
    n = phi.shape[0]
    j, k = np.triu_indices(n)
    values = []
    for sj, sk in ((1, 1), (1, -1), (-1, 1), (-1, -1)):
        bend, tens = functional_parts(a, psi + eps * (sj * phi[j] + sk * phi[k]),
                                      dpsi + eps * (sj * dphi[j] + sk * dphi[k]), d)
        values.append(bend - tens)
    hjk = (values[0] - values[1] - values[2] + values[3]) / (4 * eps**2)
    h = np.zeros((n, n))
    h[j, k] = hjk
    h[k, j] = hjk
    return h


def min_second_variation(
    sol: Solution,
    n_modes: int = 24,
    neighbours: tuple[Solution, Solution] | None = None,
    refine: int = 4,
    finite_differences: bool = False,
) -> float:
    """Smallest eigenvalue of the second variation of F under tension control (Rayleigh-Ritz in
    :func:`directions`, generalised eigenproblem H v = mu M v with the L2 mass matrix M):
    negative means unstable. Its sign does not depend on the metric (Sylvester's law of
    inertia); the Ritz value is an upper bound of the true smallest eigenvalue. H is
    :func:`hessian` (``finite_differences``: :func:`hessian_fd`, the check)."""
    a = refined_mesh(sol.a, refine)
    phi, dphi = directions(sol, a, n_modes, neighbours)
    h = (hessian_fd if finite_differences else hessian)(sol, phi, dphi, a)
    mass = (phi * _trapz_weights(a)) @ phi.T
    return float(eigh(h, mass, eigvals_only=True)[0])
