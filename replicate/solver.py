"""Solve the membrane BVP with :func:`scipy.integrate.solve_bvp`.

The public entry points are :func:`solve` (one equilibrium at given parameters, warm from a
guess or cold from the flat membrane) and :func:`solve_controlled` (tip height z(0)
prescribed, one parameter solved for as an unknown: the building block of continuation
through folds) and :func:`solve_pulled` (tip height prescribed, the point force at the pole
solved for: the energy landscape, :mod:`replicate.pulling`). All return a :class:`Solution` or
raise :class:`SolveError`; a returned
solution has passed every check (solver status, collocation residual, boundary residual,
finite values, r > 0). A cold solve that must succeed where the flat guess is too far
(long tubes) is :func:`replicate.membrane.equilibrium`, which adds a homotopy.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace
from functools import cached_property

import numpy as np
from scipy.integrate import solve_bvp

from . import model
from .banded import banded_solves
from .bvp import (
    AreaInterpolant,
    MeshTerms,
    UnknownsCache,
    area_of_t,
    initial_mesh,
    mesh_in_t,
    moved_nodes,
    refined_mesh,
    shifted_unknown,
)
from .model import LAM, PSI, Dimensionless, L, Params, R, Z
from .parameters import parameter

_STATUS = {
    1: "the maximum number of mesh nodes was exceeded",
    2: "a singular Jacobian was encountered",
    3: "the solver could not reach the requested tolerance",
}


@dataclass(frozen=True)
class SolverSettings:
    """Numerical settings.

    Attributes:
        tol: solve_bvp collocation tolerance (relative residual, see the README's accuracy notes),
            0 < tol < 1.
        bc_tol: boundary-condition tolerance, 0 < bc_tol < 1; ``None`` means equal to ``tol``.
        n_initial: nodes of the initial pole-refined mesh a = A t^4 (cold solves), an integer
            >= 10.
        max_nodes: largest mesh solve_bvp may build (an integer >= n_initial).
        analytic_jacobian: pass the analytic Jacobians of model.py to solve_bvp (``False``: its
            finite-difference default; for benchmarks).
        banded_lu: factor solve_bvp's Newton matrix with LAPACK's banded LU
            (:mod:`replicate.banded`; ``False``: solve_bvp's SuperLU, the same steps to
            rounding at about 1.8x the solve time; for benchmarks and checks).
        verify: re-solve every accepted solution at ``tol / 10`` from itself and reject it
            (SolveError) unless that converges to the same state (see :func:`verify`). Costs
            about one warm-started solve; catches spurious solutions beyond folds.
        max_seconds: wall-time cap (s) of one :func:`solve` including its homotopy fallback
            (SolveError when exceeded); ``None``: no cap.
    """

    tol: float = 1e-4
    bc_tol: float | None = None
    n_initial: int = 400
    max_nodes: int = 20000
    analytic_jacobian: bool = True
    banded_lu: bool = True
    verify: bool = False
    max_seconds: float | None = None

    def __post_init__(self) -> None:
        check, put = model.check_number, object.__setattr__
        put(self, "tol", check("tol", self.tol, 0.0, 1.0, low_open=True, high_open=True))
        if self.bc_tol is not None:
            put(self, "bc_tol", check("bc_tol", self.bc_tol, 0.0, 1.0, low_open=True,
                                      high_open=True))
        put(self, "n_initial", check("n_initial", self.n_initial, 10, integer=True))
        put(self, "max_nodes", check("max_nodes", self.max_nodes, self.n_initial, integer=True))
        for name in ("analytic_jacobian", "banded_lu", "verify"):
            if not isinstance(getattr(self, name), (bool, np.bool_)):
                raise model.ParameterError(f"{name} = {getattr(self, name)!r} is not a bool; "
                                           "allowed: True or False")
            put(self, name, bool(getattr(self, name)))
        if self.max_seconds is not None:
            put(self, "max_seconds", check("max_seconds", self.max_seconds, 0.0,
                                           low_open=True, unit="s"))

    @property
    def boundary_tol(self) -> float:
        return self.tol if self.bc_tol is None else self.bc_tol

    def as_dict(self) -> dict[str, float | int | None]:
        return {"tol": self.tol, "bc_tol": self.boundary_tol, "n_initial": self.n_initial,
                "max_nodes": self.max_nodes, "analytic_jacobian": self.analytic_jacobian,
                "banded_lu": self.banded_lu, "verify": self.verify, "max_seconds": self.max_seconds}


class SolveError(RuntimeError):
    """A solve did not produce a trustworthy solution.

    Attributes:
        params: the physical parameters of the failed solve.
        reason: one-line reason.
    """

    def __init__(self, params: Params, reason: str):
        self.params = params
        self.reason = reason
        super().__init__(f"solve failed ({reason}) at {_describe(params)}")


def _describe(p: Params) -> str:
    return (f"kappa={p.kappa:g} pN nm, lambda0={p.lambda0:g} pN/nm, d0={p.d0:g} 1/nm, "
            f"coat_area={p.coat_area:g} nm^2, model={p.model}")


#: The derived quantities a solution reports (attribute names; units in the names).
DERIVED = ("length_nm", "radius_nm", "energy_pN_nm", "energy_over_kappa")
#: Those of :data:`DERIVED` a solution may lack (NaN; empty cells in every CSV that has them).
OPTIONAL_DERIVED = ("radius_nm",)

#: A shape has a radius only if its meridian is steeper than this somewhere (max |sin psi|,
#: i.e. a slope of 5.7 degrees). Every state in the paper's ranges is far steeper (the
#: shallowest, lambda0 0.1 pN/nm with D0 0.01 1/nm or kappa 21 pN nm, reach 0.33-0.37), and so
#: is every converged stress case but the flat ones; below it the shape is in the linear regime
#: where the "steepest ring" sits at the coat edge whatever the amplitude (R = 109.4 nm for D0
#: from 1e-20 to 1e-3 1/nm), and a flat membrane has no steepest ring at all (docs/model.md).
RADIUS_MIN_STEEPNESS = 0.1


@dataclass(frozen=True)
class Guess:
    """A starting state for solve_bvp (not a solution).

    Attributes:
        params: the parameters it is a guess for (under tip-height control, the traced
            parameter's value is the starting value of the unknown).
        a: mesh of dimensionless area, shape (m,).
        y: state on the mesh, shape (6, m).
    """

    params: Params
    a: np.ndarray
    y: np.ndarray

    @property
    def n_nodes(self) -> int:
        return int(self.a.size)


@dataclass(frozen=True)
class Solution:
    """A converged, checked equilibrium.

    Attributes:
        params: physical parameters (for a controlled solve, with the solved-for value filled in).
        settings: solver settings used.
        a: mesh of dimensionless area, shape (m,).
        y: dimensionless state [r, z, psi, H, L, lam] on the mesh, shape (6, m).
        max_residual: largest relative collocation residual (solve_bvp's rms_residuals).
        max_bc_residual: largest absolute boundary residual.
        seconds: wall time of the solve (s).
    """

    params: Params
    settings: SolverSettings
    a: np.ndarray
    y: np.ndarray
    max_residual: float
    max_bc_residual: float
    seconds: float
    interpolant: object = field(repr=False, compare=False)
    #: state deviation found by the verification re-solve (see :func:`verify`); None: not run
    verified: float | None = None

    @property
    def n_nodes(self) -> int:
        return int(self.a.size)

    @property
    def dimensionless(self) -> Dimensionless:
        return self.params.dimensionless()

    def __call__(self, a: np.ndarray) -> np.ndarray:
        """The state at areas ``a`` from solve_bvp's C1 cubic interpolant, shape (6, len(a))."""
        return self.interpolant(a)

    # ---- shape in physical units
    @property
    def r_nm(self) -> np.ndarray:
        return self.params.r0 * self.y[R]

    @property
    def z_nm(self) -> np.ndarray:
        """Height above the clamped edge (nm), positive towards the tip: -R0 z of the BVP."""
        return -self.params.r0 * self.y[Z]

    @property
    def arclength_nm(self) -> np.ndarray:
        """Meridian arclength from the pole (nm): ds = da / r."""
        integrand = 1.0 / self.y[R]
        ds = 0.5 * (integrand[1:] + integrand[:-1]) * np.diff(self.a)
        return self.params.r0 * np.concatenate([[0.0], np.cumsum(ds)])

    # ---- derived quantities (docs/model.md, section 9)
    @property
    def length_nm(self) -> float:
        """Tube length l = -R0 z(0): height of the tip above the clamped edge (nm); never -0."""
        return float(-self.params.r0 * self.y[Z, 0]) + 0.0

    def as_guess(self, params: Params | None = None) -> Guess:
        """This state as a starting guess (for ``params``, default its own)."""
        return Guess(params or self.params, self.a, self.y)

    def thinned(self, above: int) -> Guess:
        """This solution as a warm start, on every other node (the last kept) if it has more
        than ``above`` nodes: solve_bvp only ever adds nodes, so meshes inherited along a
        path grow without bound; the next solve re-refines where the new state needs it."""
        if self.n_nodes <= above:
            return self.as_guess()
        a = np.append(self.a[:-1:2], self.a[-1])
        return Guess(self.params, a, self(a))

    def band_mean(self, component: int) -> float:
        """Arclength-weighted mean of state component ``component`` (dimensionless) over the
        near-vertical band: the part of the meridian whose steepness |sin psi| is within 1 %
        of its maximum (the cylinder of a tube; the steepest part of a dome). The band edges
        are located by linear interpolation on an 8x refined mesh, so the value does not jump
        with the mesh (converges like l and E: 1e-9 relative at tol 1e-8)."""
        a = refined_mesh(self.a, 8)
        y = self(a)
        steep = np.abs(np.sin(y[PSI]))
        frac = _fraction_above(steep, 0.99 * steep.max())
        r, f = y[R], y[component]
        ds = np.diff(a) / (0.5 * (r[1:] + r[:-1]))  # ds = da / r
        # f at the middle of the part of each interval inside the band (linear in the interval)
        lo_in = steep[:-1] >= steep[1:]
        pos = np.where(lo_in, 0.5 * frac, 1.0 - 0.5 * frac)
        f_mid = f[:-1] + (f[1:] - f[:-1]) * pos
        w = frac * ds
        return float((f_mid * w).sum() / w.sum())

    @property
    def max_steepness(self) -> float:
        """max |sin psi| over the mesh: 1 where the meridian turns vertical, 0 if flat."""
        return float(np.abs(np.sin(self.y[PSI])).max())

    @cached_property
    def radius_nm(self) -> float:
        """Tube radius (nm): the arclength-weighted mean of r over the near-vertical band
        (:meth:`band_mean`); NaN (no radius: ``null`` in JSON, empty in CSV) for a shape whose
        steepest slope is below :data:`RADIUS_MIN_STEEPNESS`, where there is no such band."""
        if self.max_steepness < RADIUS_MIN_STEEPNESS:
            return math.nan
        return self.params.r0 * self.band_mean(R)

    @cached_property
    def overhang(self) -> bool:
        """Whether the meridian overhangs, the paper's criterion for a tube: r(s) decreases
        somewhere along it (dr/ds = cos psi < 0, i.e. |psi| > pi/2), so that some r is met at
        several heights z. Evaluated on the 8x refined mesh of :meth:`band_mean`."""
        return bool((np.cos(self(refined_mesh(self.a, 8))[PSI]) < 0.0).any())

    @cached_property
    def energy_over_kappa(self) -> float:
        """Bending energy divided by kappa: E / kappa = 2 pi int W da (dimensionless)."""
        return 2.0 * math.pi * integrate_mesh(self, model.energy_density)

    @property
    def energy_pN_nm(self) -> float:
        """Bending energy E = 2 pi kappa int W da (pN nm)."""
        return self.params.kappa * self.energy_over_kappa

    @property
    def pole_force_tilde(self) -> float:
        """Dimensionless point force at the pole, f~ = -L(0) = f R0 / (2 pi kappa): the unknown
        of a force-controlled solve (:func:`solve_pulled`; exact by its pole condition), 0 to
        the boundary tolerance for every other state."""
        return -float(self.y[L, 0])

    @property
    def tension_tip(self) -> float:
        """Dimensionless tension lam at the pole (inside the tube)."""
        return float(self.y[LAM, 0])

    def derived(self) -> dict[str, float]:
        """The derived quantities (docs/model.md), keyed by :data:`DERIVED` (units in names)."""
        return {k: getattr(self, k) for k in DERIVED}

    def summary(self) -> dict[str, float | int | str | bool]:
        """Derived quantities as a flat dict (the keys of ``replicate solve --json``)."""
        return {
            **self.derived(),
            "n_nodes": self.n_nodes,
            "max_residual": self.max_residual,
            "max_bc_residual": self.max_bc_residual,
            "seconds": self.seconds,
            "converged": True,
            "model": self.params.model,
        }


def _fraction_above(s: np.ndarray, level: float) -> np.ndarray:
    """Fraction of each interval [s_i, s_i+1] where the linear interpolant of s is >= level."""
    hi, lo = np.maximum(s[1:], s[:-1]), np.minimum(s[1:], s[:-1])
    span = hi - lo
    with np.errstate(divide="ignore", invalid="ignore"):
        part = np.where(span > 0, (hi - level) / span, 1.0)
    return np.where(lo >= level, 1.0, np.where(hi < level, 0.0, np.clip(part, 0.0, 1.0)))


def integrate_mesh(sol: Solution, density) -> float:
    """Integral over the domain of ``density(a, y, dimensionless)``, by Simpson's rule on each
    mesh interval with the midpoint value from the solver's cubic interpolant (4th order)."""
    a = sol.a
    mid = 0.5 * (a[1:] + a[:-1])
    d = sol.dimensionless
    f0 = density(a, sol.y, d)
    fm = density(mid, sol(mid), d)
    return float(np.sum(np.diff(a) * (f0[:-1] + 4.0 * fm + f0[1:]) / 6.0))


# ---------------------------------------------------------------- the flat guess


def flat_guess(d: Dimensionless, a: np.ndarray) -> np.ndarray:
    """The flat membrane: r = sqrt(r_pole^2 + 2a), z = psi = H = L = 0, lam = lam0."""
    y = np.zeros((model.N_STATE, a.size))
    y[R] = np.sqrt(d.r_pole**2 + 2.0 * a)
    y[LAM] = d.lam
    return y


# ---------------------------------------------------------------- the core call


#: Edge conditions of the force-controlled BVP: ``natural`` (radial traction = lambda0, see
#: :func:`replicate.model.edge_traction_residual`) or ``tension`` (lambda(A) = lambda0).
EDGES = ("natural", "tension")


class BVP:
    """The membrane BVP as solve_bvp takes it, in t with a = A t^4 (the authors' mesh map:
    dy/dt = 4 A t^3 dy/da, :mod:`replicate.bvp`).

    Three variants, the ODEs always those of :func:`replicate.model.rhs`:

    * free (neither ``param`` nor ``edge``): six boundary conditions, no unknown parameter;
    * controlled (``param``, a registered parameter): the BVP unknown that carries it is the
      unknown parameter ``p`` of solve_bvp and z(0) = -height is a seventh condition;
    * force-controlled (``edge``): the unknown is the dimensionless pole force
      f~ = f R0 / (2 pi kappa), the pole condition L(0) = 0 becomes L(0) + f~ = 0, the edge
      condition is ``natural`` (:func:`replicate.model.edge_traction_residual`) or ``tension``
      (lam(A) = lam0), and z(0) = -height is the seventh condition.

    Args:
        params: the physical parameters (under control: the unknown's starting value).
        param: the parameter solved for, or None.
        height: the prescribed tip height / R0 under (force) control.
        watch: called with every state evaluated (divergence and time guard).
        edge: the edge condition of the force-controlled variant (None: not force-controlled).
        force: starting value of f~ (force-controlled only).
    """

    def __init__(self, params: Params, param: str | None = None, height: float | None = None,
                 watch=None, edge: str | None = None, force: float = 0.0):
        if param is not None and edge is not None:
            raise ValueError("a BVP is controlled by a parameter or by the force, not both")
        if edge is not None and edge not in EDGES:
            raise model.ParameterError(f"edge = {edge!r} is unknown; allowed: "
                                       f"{', '.join(EDGES)}")
        self.d0 = params.dimensionless()
        self.edge = edge
        self.pulled = edge is not None
        self.controlled = param is not None or self.pulled  # an unknown p and z(0) = -height
        self.unknown = parameter(param).unknown if param is not None else None
        self.p0 = (float(force) if self.pulled else
                   getattr(self.d0, self.unknown) if self.controlled else None)
        self.height = height
        self.total = self.d0.a_total
        self.watch = watch
        self.terms = MeshTerms(self.total)
        self._dims = UnknownsCache(self.d0, (self.unknown,)) if self.unknown else None

    def dims(self, p) -> Dimensionless:
        return self._dims(p[:1]) if self._dims is not None else self.d0

    def fun(self, t: np.ndarray, y: np.ndarray, p=None) -> np.ndarray:
        """dy/dt, shape (6, m)."""
        if self.watch is not None:
            self.watch(y)
        d = self.dims(p)
        a, dadt, profiles = self.terms(t, d)
        return model.rhs(a, y, d, profiles) * dadt

    def jac(self, t: np.ndarray, y: np.ndarray, p=None):
        """df/dy, shape (6, 6, m); under control also df/dp, shape (6, 1, m)."""
        d = self.dims(p)
        x, dadt, profiles = self.terms(t, d)
        dfdy = model.rhs_jac(x, y, d, profiles) * dadt
        if not self.controlled:
            return dfdy
        if self.unknown in (None, "lam"):  # force and tension enter only the boundary conditions
            dfdp = np.zeros((model.N_STATE, 1, t.size))
        else:  # the coat profiles depend on p: central difference in that one parameter
            up, down, h = shifted_unknown(self.d0, (self.unknown,), p[:1], 0)
            fp, fm = model.rhs(x, y, up), model.rhs(x, y, down)
            dfdp = ((fp - fm) * (dadt / (2 * h)))[:, None, :]
        return dfdy, dfdp

    def bc(self, ya: np.ndarray, yb: np.ndarray, p=None) -> np.ndarray:
        """The boundary residuals (6, or 7 under control)."""
        d = self.dims(p)
        res = model.boundary_residual(ya, yb, d)
        if self.pulled:
            res[2] += p[0]  # L(0) + f~ = 0
            if self.edge == "natural":
                res[5] = model.edge_traction_residual(yb, d)
        return res if not self.controlled else np.append(res, ya[Z] + self.height)

    def bc_jac(self, ya: np.ndarray, yb: np.ndarray, p=None):
        """d(bc)/d(ya), d(bc)/d(yb) and under control d(bc)/dp."""
        d = self.dims(p)
        dya, dyb = model.boundary_jac(ya, yb, d)
        if not self.controlled:
            return dya, dyb
        if self.edge == "natural":
            dyb[5] = model.edge_traction_jac(yb, d)
        n = model.N_STATE
        dya = np.vstack([dya, np.eye(n)[Z]])
        dyb = np.vstack([dyb, np.zeros(n)])
        dbp = np.zeros((n + 1, 1))
        if self.pulled:
            dbp[2, 0] = 1.0
        elif self.unknown == "lam":
            dbp[5, 0] = -1.0
        return dya, dyb, dbp


def collocate(fun, bc, t: np.ndarray, y: np.ndarray, p, fun_jac, bc_jac,
              settings: SolverSettings, who, max_nodes: int | None = None):
    """The one checked solve_bvp call, for any first-order system in t (the membrane BVP of
    :class:`BVP` and its extensions, e.g. the 12-state fold system of
    :mod:`replicate.foldcurve`): the divergence, stall and wall-time watch on every evaluated state,
    then solver status, finite values, r > 0 (state 0), collocation residual <= tol and
    boundary residual <= bc_tol.

    Args:
        fun, bc, fun_jac, bc_jac: solve_bvp's callables (jacobians None: finite differences).
        t, y, p: mesh in t, guess on it, unknown parameters (or None).
        settings: tolerances and ``max_seconds``; ``max_nodes`` (default settings.max_nodes).
        who: the Params a failure names, or a callable of solve_bvp's ``p`` giving them.

    Returns:
        solve_bvp's result, its largest collocation and boundary residuals, and the wall time.

    Raises:
        SolveError: the solve failed (TimeLimit when ``max_seconds`` was hit).
    """
    watch = _Watch(settings.max_seconds, settings.tol)

    def watched(x, yy, *pp):
        watch(yy)
        out = fun(x, yy, *pp)
        watch.seen(x, yy, out)
        return out

    def named(pp) -> Params:
        return who(pp) if callable(who) else who

    try:
        with np.errstate(all="ignore"), banded_solves(settings.banded_lu):
            res = solve_bvp(watched, bc, t, y, p=p, fun_jac=fun_jac, bc_jac=bc_jac,
                            tol=settings.tol, bc_tol=settings.boundary_tol,
                            max_nodes=settings.max_nodes if max_nodes is None else max_nodes)
    except _Abort as exc:
        raise (TimeLimit if exc.timeout else SolveError)(named(None), exc.reason) from None
    seconds = watch.elapsed
    finite_p = res.p is None or bool(np.all(np.isfinite(res.p)))
    failing = named(res.p if finite_p else None)
    if res.status != 0:
        raise SolveError(failing, _STATUS.get(res.status, res.message))
    if not (np.all(np.isfinite(res.y)) and np.all(np.isfinite(res.rms_residuals)) and finite_p):
        raise SolveError(failing, "non-finite values in the solution")
    if np.any(res.y[R] <= 0):
        raise SolveError(failing, "the meridian crossed the axis (r <= 0)")
    max_res = float(np.max(res.rms_residuals))
    if max_res > settings.tol:
        raise SolveError(failing, f"collocation residual {max_res:.2e} above tol {settings.tol:g}")
    bcres = float(np.max(np.abs(bc(res.y[:, 0], res.y[:, -1], *([] if p is None else [res.p])))))
    if bcres > settings.boundary_tol:
        raise SolveError(failing, f"boundary residual {bcres:.2e} above {settings.boundary_tol:g}")
    return res, max_res, bcres, seconds


def _run(
    params: Params,
    a: np.ndarray,
    y: np.ndarray,
    settings: SolverSettings,
    param: str | None = None,
    height: float | None = None,
    edge: str | None = None,
    force: float = 0.0,
) -> Solution:
    """One :func:`collocate` of the :class:`BVP`; under control (``param``) the solution's
    params carry the solved physical value; force-controlled (``edge``, starting pole force
    ``force``) they are ``params`` and the solved force is ``-y[L, 0]``
    (:attr:`Solution.pole_force_tilde`)."""
    bvp = BVP(params, param, height, None, edge, force)
    total = bvp.total
    t_mesh = mesh_in_t(a, total)
    analytic = settings.analytic_jacobian

    def who(p) -> Params:
        return params if param is None or p is None else _solved_params(params, param,
                                                                          float(p[0]))

    res, max_res, bcres, seconds = collocate(
        bvp.fun, bvp.bc, t_mesh, y, None if not bvp.controlled else [bvp.p0],
        bvp.jac if analytic else None, bvp.bc_jac if analytic else None, settings, who)
    return Solution(who(res.p), settings, area_of_t(res.x, total), res.y, max_res, bcres, seconds,
                    AreaInterpolant(res.sol, total))


#: A Newton iterate with |state| above DIVERGED in DIVERGED_CALLS consecutive right-hand-side
#: evaluations is abandoned. Real states are O(1)-O(100) (r <= sqrt(2 A), |z| = l / R0);
#: single trial points of the damped Newton method can pass 1e8 and recover, a diverging cold
#: solve from the flat guess stays above it and would otherwise grow its mesh for ~1 s first.
DIVERGED = 1e8
DIVERGED_CALLS = 5


class _Abort(Exception):
    """Raised inside the right-hand side to stop solve_bvp early (diverged, time limit)."""

    def __init__(self, reason: str, timeout: bool = False):
        self.reason = reason
        self.timeout = timeout


class TimeLimit(SolveError):
    """The wall-time cap ``SolverSettings.max_seconds`` was exceeded."""


#: A Newton iteration on a refined mesh (at least STALL_GROWTH times the guess's nodes) whose
#: collocation residual has not halved (STALL_FACTOR) in STALL_EVALUATIONS trial states while
#: it stays above STALL_FLOOR x tol is abandoned: the step is going to fail. On the first
#: meshes a stalling Newton is normal (the mesh refinement then converges): without the growth
#: condition a cold solve of the tube that converges after 16-24 such trials was stopped at 416
#: nodes and the solution taken by another path (tests/test_accuracy.py). Measured on Fig 7
#: (617 solves): every one of its 81 failing solves is stopped by this rule, none reaches the
#: node cap.
STALL_EVALUATIONS = 6
STALL_GROWTH = 1.5
STALL_FACTOR = 2.0
STALL_FLOOR = 10.0


class _Watch:
    """Called with every state solve_bvp evaluates; raises :class:`_Abort` on divergence, a
    Newton iteration that stalls on a refined mesh (:meth:`seen`) or when the wall-time cap
    ``max_seconds`` is exceeded."""

    def __init__(self, max_seconds: float | None, tol: float | None = None):
        self.start = time.perf_counter()
        self.max_seconds = max_seconds
        self.big = 0
        self.tol = tol
        self.last: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
        self.mesh, self.best, self.since = 0, math.inf, 0
        self.first = 0  # the nodes of the guess's mesh

    def seen(self, x: np.ndarray, y: np.ndarray, f: np.ndarray) -> None:
        """After an evaluation f = fun(x, y): where x are the midpoints of the nodes of the
        evaluation before, the collocation residual of that trial state (solve_bvp's, relative
        to h (1 + |f_middle|), the measure of its Newton stopping rule) is tracked per mesh."""
        last, self.last = self.last, (x, y, f)
        if self.tol is None or last is None or last[0].size != x.size + 1:
            return
        x0, y0, f0 = last
        h = np.diff(x0)
        if not np.array_equal(x, x0[:-1] + 0.5 * h):
            return
        if x0.size != self.mesh:  # a new mesh: its first state is the interpolated start
            self.mesh, self.best, self.since = x0.size, math.inf, 0
            self.first = self.first or x0.size
            return
        if x0.size < STALL_GROWTH * self.first:  # the guess's mesh, or not refined far yet
            return
        col = y0[:, 1:] - y0[:, :-1] - h / 6.0 * (f0[:, :-1] + f0[:, 1:] + 4.0 * f)
        rho = float(np.max(np.abs(col) / (h * (1.0 + np.abs(f)))))
        if rho < self.best / STALL_FACTOR:
            self.best, self.since = rho, 0
            return
        self.since += 1
        if self.since >= STALL_EVALUATIONS and self.best > STALL_FLOOR * self.tol:
            raise _Abort(f"the Newton iteration stalled on a refined mesh of {x0.size} nodes "
                         f"(residual {self.best / self.tol:.0f} x tol)")

    def __call__(self, y: np.ndarray) -> None:
        self.big = 0 if np.all(np.abs(y) < DIVERGED) else self.big + 1  # NaN counts as big
        if self.big >= DIVERGED_CALLS:
            raise _Abort(f"the Newton iteration diverged (|y| > {DIVERGED:g})")
        if self.max_seconds is not None and self.elapsed > self.max_seconds:
            raise _Abort(f"the time limit of {self.max_seconds:g} s was exceeded", True)

    @property
    def elapsed(self) -> float:
        return time.perf_counter() - self.start


def _solved_params(params: Params, param: str, value: float) -> Params:
    """``params`` with ``param`` set from the solved value of its BVP unknown."""
    try:
        return parameter(param).from_unknown(params, value)
    except model.ParameterError as exc:
        raise SolveError(params, f"the solved-for parameter left its range: {exc}") from None


# ---------------------------------------------------------------- public API


@dataclass
class SolveCounts:
    """Solves made in this process, by kind (``cold``: from the flat membrane, ``warm``: from
    a guess, ``trace``: tip height prescribed): how many, how many failed, and their CPU time
    (s). For benchmarks (``bench/figures.py``): the next regression shows up as a number."""

    calls: dict[str, int] = field(default_factory=dict)
    failed: dict[str, int] = field(default_factory=dict)
    cpu_seconds: dict[str, float] = field(default_factory=dict)

    def add(self, kind: str, cpu: float, ok: bool) -> None:
        self.calls[kind] = self.calls.get(kind, 0) + 1
        self.failed[kind] = self.failed.get(kind, 0) + (not ok)
        self.cpu_seconds[kind] = self.cpu_seconds.get(kind, 0.0) + cpu

    def reset(self) -> None:
        self.calls.clear()
        self.failed.clear()
        self.cpu_seconds.clear()


#: The counts of this process (see :class:`SolveCounts`).
COUNTS = SolveCounts()


def counted(kind: str, run, *args):
    """``run(*args)`` with its CPU time and outcome added to :data:`COUNTS` under ``kind``."""
    t0 = time.process_time()
    try:
        sol = run(*args)
    except SolveError:
        COUNTS.add(kind, time.process_time() - t0, False)
        raise
    COUNTS.add(kind, time.process_time() - t0, True)
    return sol


def solve(
    params: Params,
    guess: Solution | Guess | None = None,
    settings: SolverSettings | None = None,
) -> Solution:
    """One equilibrium shape at ``params``: warm-started on the mesh of ``guess`` (a nearby
    state) when given, else cold from the flat membrane on the pole-refined mesh.

    A warm start from a state whose coat or cap edge sits elsewhere rides on nodes moved with
    the edges (:func:`moved_nodes`). A cold solve fails for states far from flat (long tubes at
    low tension); :func:`replicate.membrane.equilibrium` then reaches them by a homotopy.

    Raises:
        SolveError: when no checked solution is found (TimeLimit when the cap was hit).
    """
    settings = settings or SolverSettings()
    if guess is not None:
        a = moved_nodes(guess.a, guess.params, params)
        return _checked(counted("warm", _run, params, a, guess.y, settings))
    d = params.dimensionless()
    a = initial_mesh(d, settings.n_initial)
    try:
        return _checked(counted("cold", _run, params, a, flat_guess(d, a), settings))
    except TimeLimit:
        raise TimeLimit(params, f"the time limit of {settings.max_seconds:g} s was exceeded "
                                "(cold solve)") from None


def _checked(sol: Solution) -> Solution:
    return verify(sol) if sol.settings.verify else sol


#: verify() accepts a solution whose state moves by at most VERIFY_FACTOR * tol (relative to
#: each component's magnitude, at least 1) when re-solved at tol / 10. Genuine solutions move
#: by <= 0.05 tol typically, at most 0.64 tol measured next to a fold (see replicate accuracy).
VERIFY_FACTOR = 10.0


def state_deviation(sol: Solution, other: Solution) -> float:
    """max over components i and nodes of |y_other - y_sol| / max(1, max |y_sol,i|), on the mesh
    of ``sol`` (``other`` evaluated with its interpolant)."""
    scale = np.maximum(1.0, np.max(np.abs(sol.y), axis=1))
    return float(np.max(np.abs(other(sol.a) - sol.y).max(axis=1) / scale))


def verify(sol: Solution) -> Solution:
    """Check that ``sol`` is a solution of the BVP and not an artefact of its mesh.

    It is re-solved at tolerance ``tol / 10`` (boundary tolerance too), warm-started from itself
    on its own mesh. solve_bvp at a loose tolerance can accept, past a fold, a state that the
    collocation equations admit on a coarse mesh but the BVP does not; refined, such a state
    either fails to converge or moves to the other branch. Returns ``sol`` with
    ``verified`` = the state deviation; raises SolveError when the re-solve fails or the state
    moved by more than ``VERIFY_FACTOR * tol``.
    """
    s = sol.settings
    tight = replace(s, tol=max(s.tol / 10, 1e-8), bc_tol=max(s.boundary_tol / 10, 1e-8),
                    verify=False)
    try:
        fine = _run(sol.params, sol.a, sol.y, tight)
    except SolveError as exc:
        raise SolveError(sol.params, f"verification failed: no solution nearby at tol "
                                     f"{tight.tol:g} ({exc.reason})") from None
    dev = state_deviation(sol, fine)
    if dev > VERIFY_FACTOR * s.tol:
        raise SolveError(sol.params, f"verification failed: at tol {tight.tol:g} the state "
                                     f"moved by {dev:.1e} (> {VERIFY_FACTOR * s.tol:g})")
    return replace(sol, verified=dev)


def solve_controlled(
    guess: Solution | Guess,
    height_nm: float,
    param: str,
    settings: SolverSettings | None = None,
) -> Solution:
    """Equilibrium with tip height ``-z(0) = height_nm`` prescribed and the registered
    parameter ``param`` (lambda0, kappa, d0 or coat_area) solved for, starting from its value in
    ``guess.params``; every other parameter is that of ``guess.params``.

    lambda0 and kappa are carried by the dimensionless tension lam = lambda0 R0^2 / kappa, D0 by
    the coat curvature c = R0 D0, the coat area by a_coat. The returned solution's ``params``
    carries the solved-for physical value.
    """
    settings = settings or SolverSettings()
    return counted("trace", _run, guess.params, guess.a, guess.y, settings, param,
                    height_nm / guess.params.r0)


def solve_pulled(
    guess: Solution | Guess,
    height_nm: float,
    settings: SolverSettings | None = None,
    edge: str = "natural",
    force_guess: float | None = None,
) -> Solution:
    """Equilibrium under a point force at the pole: tip height ``-z(0) = height_nm`` prescribed
    and the force solved for, at the parameters ``guess.params`` (all fixed).

    The pole condition is L(0) + f~ = 0 with f~ = f R0 / (2 pi kappa) the unknown (f in pN,
    > 0 pulling the tip out); the edge condition is ``edge`` (see :data:`EDGES` and
    docs/landscape.md). ``force_guess`` is the starting f~ (default: ``-guess.y[L, 0]``, the
    guess's own force, 0 for a free state). The solved force is the returned solution's
    :attr:`Solution.pole_force_tilde`. Like :func:`solve_controlled`, no verification re-solve.

    Raises:
        SolveError: when no checked solution is found (TimeLimit when the cap was hit).
        ParameterError: for an unknown ``edge``.
    """
    settings = settings or SolverSettings()
    force = -float(guess.y[L, 0]) if force_guess is None else float(force_guess)
    return counted("pulled", _run, guess.params, guess.a, guess.y, settings, None,
                    height_nm / guess.params.r0, edge, force)
