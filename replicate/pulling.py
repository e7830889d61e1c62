"""Force-controlled membrane: the tip height is prescribed, the point force at the pole solved for.

This is the energy landscape of the dome-to-tube snapthrough (docs/landscape.md). At fixed
boundary tension lambda0 the tip height l = -R0 z(0) is held by a point force f at the pole
(f > 0 pulls the tip out). The solve is the force-controlled variant of the solver's BVP
(:func:`replicate.solver.solve_pulled`): the ODEs are those of the free problem, the pole
condition L(0) = 0 becomes

    L~(0) = -f~,   f~ = f R0 / (2 pi kappa)        (f in pN, kappa in pN nm, R0 in nm),

and f~ is the extra unknown fixed by z(0) = -l / R0. Along such a family of constrained states
f = dG0/dl with the grand potential G0 = E + lambda0 (A - pi R_edge^2)
(:func:`replicate.energy.grand_potential_pN_nm`), provided the clamped edge carries its natural
boundary condition (``edge="natural"``, :func:`replicate.model.edge_traction_residual`) instead
of lambda(A) = lambda~0 (``edge="tension"``, the free problem's condition). The two are the
same at f = 0 up to exponentially small terms (a free state is flat at the edge). Zeros of
f(l) are the free equilibria (dome, saddle, tube); G0 differences between them are the
snapthrough barriers.

A pulled state is a plain :class:`~replicate.solver.Solution`; its force is
:attr:`~replicate.solver.Solution.pole_force_tilde` (:func:`force_pN` in pN). :class:`PullFamily`
is the path in l as the continuation core sees it, traced by
:func:`replicate.continuation.march` (:func:`trace_pulled`).

Only the ``variational`` model (f_L = 1) is an Euler-Lagrange system of the energy; for
``published`` (f_L = 1/2) the identity f = dG0/dl fails and -L(0) is not the axial force.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Literal

import numpy as np
import pandas as pd
from scipy.interpolate import CubicSpline
from scipy.optimize import brentq, minimize_scalar, newton

from . import model, progress
from .continuation import CurveAnalysis, StepSize, march
from .energy import grand_potential_pN_nm
from .membrane import Family, equilibrium, warm_start
from .model import LAM, PSI, H, Params, R
from .solver import Guess, Solution, SolveError, SolverSettings, solve_pulled

#: Thermal energy k_B T at 298 K (pN nm).
KBT_PN_NM = 4.114

#: Edge condition of the force-controlled problem (:data:`replicate.solver.EDGES`).
Edge = Literal["natural", "tension"]

#: Mesh cap of one force-controlled solve (converged states have 500-3000 nodes).
PULL_MAX_NODES = 8000

#: What a force of the ``published`` model is not (reports and sidecars say it).
PUBLISHED_WARNING = ("published model (f_L = 1/2): -L(0) is not the axial force and f != dG0/dl "
                     "(no energy landscape); use --model variational for physical forces")


# ---------------------------------------------------------------- per-state quantities


def force_scale_pN(params: Params) -> float:
    """Force unit of the dimensionless problem, 2 pi kappa / R0 (pN): f = f~ * force_scale."""
    return 2.0 * math.pi * params.kappa / params.r0


def derenyi_force_pN(kappa: float, tension: float) -> float:
    """Derenyi et al. tether force f0 = 2 pi sqrt(2 kappa lambda) (pN; kappa pN nm, lambda
    pN/nm) of a long bare tube of radius sqrt(kappa / (2 lambda))."""
    return 2.0 * math.pi * math.sqrt(2.0 * kappa * tension)


def max_tip_height_nm(params: Params) -> float:
    """The largest tip height (nm) the patch can give a pulled tube: a bare tube of length l at
    the boundary tension lambda0 has radius sqrt(kappa / (2 lambda0)) and area 2 pi r l, and
    past A_domain / (2 pi r) it would hold the whole patch (3,473 nm at the defaults), where a
    patch of a larger membrane under tension lambda0 is no longer the model. 0 at lambda0 = 0
    (no tube of finite radius)."""
    if params.lambda0 <= 0.0:
        return 0.0
    radius = math.sqrt(params.kappa / (2.0 * params.lambda0))
    return params.domain_area / (2.0 * math.pi * radius)


def check_tip_heights(params: Params, l_max_nm: float, l_min_nm: float | None = None) -> None:
    """ParameterError unless ``l_max_nm`` and ``l_min_nm`` (nm) lie within the patch's reach,
    -:func:`max_tip_height_nm` .. +:func:`max_tip_height_nm` (checked before any solve; that
    l_max is above the free state and l_min below it is known only after solving it)."""
    reach = max_tip_height_nm(params)
    why = (f"|l| <= {reach:.6g} nm, the length of a tube at lambda0 = {params.lambda0:g} "
           f"pN/nm that holds the whole patch of {params.domain_area:g} nm^2" if reach else
           "none: at lambda0 = 0 a tube has no finite radius (pull needs lambda0 > 0)")
    for name, value in (("l_max", l_max_nm), ("l_min", l_min_nm)):
        if value is not None and not abs(value) <= reach:
            raise _range_error(name, value, why)


def force_pN(sol: Solution) -> float:
    """Pole force f (pN) of a state, positive when it pulls the tip out (0 for a free state)."""
    return sol.pole_force_tilde * force_scale_pN(sol.params)


def edge_tension_pN_per_nm(sol: Solution) -> float:
    """The tension field lambda at the clamped edge (pN/nm); with no coat there it is the
    tension of the whole bare membrane, tube included (lambda' = 0 off the coat)."""
    return sol.params.tension_pN_per_nm(float(sol.y[LAM, -1]))


def edge_curvature_per_nm(sol: Solution) -> float:
    """Mean curvature H at the clamped edge (1/nm)."""
    return float(sol.y[H, -1]) / sol.params.r0


def state_record(sol: Solution) -> dict[str, float]:
    """One pulled state as a flat row (units in the names)."""
    return {"length_nm": sol.length_nm, "force_pN": force_pN(sol),
            "grand_potential_pN_nm": grand_potential_pN_nm(sol),
            "energy_pN_nm": sol.energy_pN_nm, "radius_nm": sol.radius_nm,
            "edge_tension_pN_per_nm": edge_tension_pN_per_nm(sol),
            "edge_curvature_per_nm": edge_curvature_per_nm(sol), "n_nodes": sol.n_nodes}


def axial_force_tilde(sol: Solution) -> np.ndarray:
    """The conserved axial force along the meridian (dimensionless, units 2 pi kappa / R0):
    eta = r sin(psi) (lam + W - psi' r W_H / 2) - L cos(psi), W_H = dW/dH at fixed (r, psi).
    For the variational model it is constant and equal to f~ = -L(0); for ``published`` not."""
    a, y, d = sol.a, sol.y, sol.dimensionless
    r, psi, h, ell, lam = y[R], y[PSI], y[H], y[model.L], y[LAM]
    c0, d0, _, _ = model.coat_profiles(a, d)
    dev = np.sin(psi) / r - h
    w = (h - c0) ** 2 + (dev - d0) ** 2
    w_h = 2.0 * (h - c0) - 2.0 * (dev - d0)
    dpsi = (2.0 * r * h - np.sin(psi)) / r**2
    return r * np.sin(psi) * (lam + w - 0.5 * dpsi * r * w_h) - ell * np.cos(psi)


# ---------------------------------------------------------------- the path in l


@dataclass(frozen=True)
class PullFamily:
    """Force-controlled states at fixed ``params`` along the tip height, as the continuation
    core sees them (the part of :class:`~replicate.continuation.Problem` that
    :func:`~replicate.continuation.march` uses): height = tip height l (nm), value = pole
    force f (pN), potential = G0 (pN nm).

    Attributes:
        params: the fixed parameters (lambda0 included).
        settings: solver settings of every solve (mesh capped at ``max_nodes``).
        edge: the edge condition.
        max_nodes: mesh cap of one solve.
    """

    params: Params
    settings: SolverSettings = SolverSettings()
    edge: Edge = "natural"
    max_nodes: int = PULL_MAX_NODES

    errors = (SolveError,)

    def solve_at_height(self, height: float, guess: Solution | Guess) -> Solution:
        """The state of tip height ``height`` (nm), warm from ``guess`` (its mesh and state,
        any parameters; its -L(0) is the starting force)."""
        s = self.settings
        s = replace(s, max_nodes=min(s.max_nodes, self.max_nodes))
        return solve_pulled(Guess(self.params, guess.a, guess.y), height, s, self.edge)

    def predict(self, previous: Solution | None, last: Solution, height: float
                ) -> Solution | Guess:
        """Secant predictor in (l, y) on the thinned mesh of ``last``, f~ = -L(0) included:
        the membrane family's (:meth:`replicate.membrane.Family.predict`) at fixed
        parameters, whose value does not move along this path."""
        return Family(self.params, "lambda0", self.settings).predict(previous, last, height)

    def value(self, state: Solution) -> float:
        return force_pN(state)

    def height(self, state: Solution) -> float:
        return state.length_nm

    def potential(self, state: Solution) -> float:
        return grand_potential_pN_nm(state)

    def failure(self, state: Solution, reason: str) -> SolveError:
        return SolveError(state.params, reason)

    def describe(self, error: Exception) -> str:
        return f"failed: {getattr(error, 'reason', error)}"

    def near(self, height: float, states: Sequence[Solution]) -> Solution:
        """The state at ``height`` (nm), warm from the nearest in l of ``states`` (thinned)."""
        return self.solve_at_height(
            height, warm_start(min(states, key=lambda s: abs(s.length_nm - height))))


def trace_pulled(family: PullFamily, start: Solution, to_nm: float, step_nm: float = 2.0,
                 max_step_nm: float = 8.0, min_step_nm: float = 1e-3,
                 max_points: int = 2000) -> list[Solution]:
    """Force-controlled states from the tip height of ``start`` (any nearby state, re-solved
    under force control at ``family.params``) to exactly ``to_nm`` (either direction), ordered
    by l: :func:`~replicate.continuation.march` with the secant predictor, steps from
    ``step_nm`` growing x1.3 after a success up to ``max_step_nm``, halving after a failure.
    f(l) is single-valued along the dome-saddle-tube path, so l needs no arclength equation.
    Raises SolveError if the step falls below ``min_step_nm`` or after ``max_points``."""
    first = family.solve_at_height(start.length_nm, warm_start(start))
    sign = 1.0 if to_nm >= first.length_nm else -1.0
    total = max(1, round(abs(to_nm - first.length_nm)))
    with progress.stage(f"force trace to l = {to_nm:.0f} nm", total=total, unit="nm") as line:
        shown = [0]

        def seen(p) -> None:
            k = min(round(abs(p.height - first.length_nm)), total)
            line.advance(k - shown[0], f"l = {p.height:.1f} nm, f = {force_pN(p.state):.3g} pN")
            shown[0] = k

        run = march(family, first, StepSize(sign * step_nm, min_step_nm, max_step_nm), None,
                    max_points, on_point=seen, until=to_nm)
    if not run.reached:
        raise SolveError(family.params, f"force trace {run.reason}")
    states = [p.state for p in run.points]
    return states if sign > 0 else states[::-1]


def trace_between(family: PullFamily, start: Solution, l_lo_nm: float, l_hi_nm: float,
                  step_nm: float = 2.0, max_step_nm: float = 8.0) -> list[Solution]:
    """Force-controlled states over exactly [l_lo_nm, l_hi_nm] (nm), ordered by l: solved at
    the tip height of ``start`` (any nearby state; clamped into the range), then traced down and
    up from there (:func:`trace_pulled`)."""
    l0 = min(max(start.length_nm, l_lo_nm), l_hi_nm)
    first = family.solve_at_height(l0, start)
    down = trace_pulled(family, first, l_lo_nm, step_nm, max_step_nm)
    up = trace_pulled(family, first, l_hi_nm, step_nm, max_step_nm)
    return down[:-1] + up


# ---------------------------------------------------------------- zeros of f: the free states


@dataclass(frozen=True)
class Zero:
    """A zero of f(l): a free equilibrium on the force-controlled path.

    Attributes:
        kind: ``"dome"``, ``"saddle"``, ``"tube"`` (three zeros, in order of l) or
            ``"minimum"`` / ``"maximum"`` of G0(l) otherwise.
        state: the force-controlled state at the refined zero (|f| at solver accuracy).
        slope_pN_per_nm: df/dl there (> 0: a minimum of G0(l), < 0: its maximum).
    """

    kind: str
    state: Solution
    slope_pN_per_nm: float

    @property
    def length_nm(self) -> float:
        return self.state.length_nm

    @property
    def grand_potential_pN_nm(self) -> float:
        return grand_potential_pN_nm(self.state)


class _LeftBracket(Exception):
    """A secant step of :func:`refine_zero` left the bracket."""


def refine_zero(family: PullFamily, lo: Solution, hi: Solution, rtol: float = 1e-8
                ) -> Solution:
    """The state at the zero of f(l) between two states of opposite force, to ``rtol`` x l in
    the tip height: secant steps from the two (:func:`scipy.optimize.newton`; f is nearly
    linear across a bracket), Brent's method in the bracket where a step leaves it. Each
    evaluation is a force-controlled solve warm-started from the nearest state so far; the
    two ends are not solved again."""
    if lo.pole_force_tilde * hi.pole_force_tilde > 0:
        raise ValueError("refine_zero needs a bracket with a sign change of f")
    a, b = sorted((lo.length_nm, hi.length_nm))
    cache: dict[float, Solution] = {lo.length_nm: lo, hi.length_nm: hi}

    def f(height: float) -> float:
        if not a <= height <= b:
            raise _LeftBracket
        if height not in cache:
            cache[height] = family.near(height, list(cache.values()))
        return cache[height].pole_force_tilde

    tol = rtol * max(abs(a), abs(b), 1.0)
    try:  # the secant's last step is below tol: the state before it is within tol too
        root = newton(f, lo.length_nm, x1=hi.length_nm, tol=tol, maxiter=30)
    except (_LeftBracket, RuntimeError):
        root = brentq(f, a, b, xtol=1e-12, rtol=max(rtol, 4.5e-16))
    nearest = min(cache, key=lambda h: abs(h - root))
    return cache[nearest] if abs(nearest - root) <= tol else family.near(root, [*cache.values()])


def _slope(family: PullFamily, z: Solution, dl_nm: float = 0.05) -> float:
    """df/dl (pN/nm) at a state by a central difference of +-dl_nm."""
    fp = force_pN(family.solve_at_height(z.length_nm + dl_nm, z))
    fm = force_pN(family.solve_at_height(z.length_nm - dl_nm, z))
    return (fp - fm) / (2 * dl_nm)


def _classify(states: list[Solution], slopes: list[float]) -> list[Zero]:
    if len(states) == 3 and slopes[0] > 0 > slopes[1] and slopes[2] > 0:
        kinds = ["dome", "saddle", "tube"]
    else:
        kinds = ["minimum" if s > 0 else "maximum" for s in slopes]
    return [Zero(k, s, sl) for k, s, sl in zip(kinds, states, slopes, strict=True)]


def zeros_of(family: PullFamily, points: Sequence[Solution], known: Sequence[float] = ()
             ) -> list[Zero]:
    """Refined zeros of f along traced ``points`` (ordered by l): one per sign change, plus the
    points at the tip heights ``known`` (nm), which are free states by construction (e.g. the
    free start of a trace; their f is solver noise, so sign changes next to them are not
    refined again). Zeros closer together than the trace's step are missed; use
    :func:`refine_zero` with brackets from the lambda0 family there (:func:`family_zeros`)."""

    def is_known(s: Solution) -> bool:
        return any(abs(s.length_nm - k) <= 1e-9 * max(1.0, abs(k)) for k in known)

    found: list[Solution] = []
    for i, s in enumerate(points):
        if is_known(s):
            found.append(s)
            continue
        if i + 1 < len(points):
            nxt = points[i + 1]
            if not is_known(nxt) and s.pole_force_tilde * nxt.pole_force_tilde < 0:
                found.append(refine_zero(family, s, nxt))
    return _classify(found, [_slope(family, z) for z in found])


# ---------------------------------------------------------------- barriers


def gauss_integral_pN_nm(family: PullFamily, a: Solution, b: Solution, n: int = 12) -> float:
    """int_a^b f dl (pN nm) by n-point Gauss-Legendre quadrature in l (f(l) is smooth between
    zeros); each node is a force-controlled solve warm-started from the nearest of the ends and
    the nodes solved before it, visited from ``a`` to ``b`` (a node's neighbour is a few nm
    away, an end up to half the interval)."""
    x, w = np.polynomial.legendre.leggauss(n)
    la, lb = a.length_nm, b.length_nm
    mid, half = 0.5 * (la + lb), 0.5 * (lb - la)
    known = [a, b]
    total = 0.0
    for xi, wi in zip(x, w, strict=True):  # x increases: from a to b
        s = family.near(mid + half * xi, known)
        known.append(s)
        total += wi * force_pN(s)
    return float(half * total)


@dataclass(frozen=True)
class Barrier:
    """Snapthrough barriers at one lambda0 (pN nm unless named kBT).

    Attributes:
        params: the parameters; zeros: dome, saddle, tube.
        dome_saddle_pN_nm / tube_saddle_pN_nm: G0(saddle) - G0(dome) and G0(saddle) - G0(tube)
            from grand potentials at the refined zeros of f.
        dome_saddle_int_pN_nm / tube_saddle_int_pN_nm: the same as int f dl (Gauss-Legendre).
    """

    params: Params
    zeros: tuple[Zero, ...]
    dome_saddle_pN_nm: float
    tube_saddle_pN_nm: float
    dome_saddle_int_pN_nm: float
    tube_saddle_int_pN_nm: float

    def record(self) -> dict[str, float]:
        """Flat row: parameters, the three tip heights, barriers in pN nm and kBT."""
        dome, saddle, tube = self.zeros
        values = {"dome_saddle": self.dome_saddle_pN_nm, "tube_saddle": self.tube_saddle_pN_nm,
                  "dome_saddle_int": self.dome_saddle_int_pN_nm,
                  "tube_saddle_int": self.tube_saddle_int_pN_nm}
        return {
            "lambda0_pN_per_nm": self.params.lambda0,
            "kappa_pN_nm": self.params.kappa,
            "lambda_tilde": self.params.lambda_tilde,
            "dome_length_nm": dome.length_nm, "saddle_length_nm": saddle.length_nm,
            "tube_length_nm": tube.length_nm,
            **{f"barrier_{k}_pN_nm": v for k, v in values.items()},
            **{f"barrier_{k}_kBT": v / KBT_PN_NM for k, v in values.items()},
        }


def barrier_from_zeros(family: PullFamily, zeros: Sequence[Zero], n_gauss: int = 12
                       ) -> Barrier:
    """Barriers from the three zeros (dome, saddle, tube): G0 differences and int f dl."""
    if [z.kind for z in zeros] != ["dome", "saddle", "tube"]:
        raise ValueError(f"need zeros dome, saddle, tube; got {[z.kind for z in zeros]}")
    dome, saddle, tube = (z.state for z in zeros)
    g = [z.grand_potential_pN_nm for z in zeros]
    ds_int = gauss_integral_pN_nm(family, dome, saddle, n_gauss)
    st_int = gauss_integral_pN_nm(family, saddle, tube, n_gauss)
    return Barrier(family.params, tuple(zeros), g[1] - g[0], g[1] - g[2], ds_int, -st_int)


def family_zeros(curve: CurveAnalysis, lambda0: float, settings: SolverSettings | None = None,
                 rtol: float = 1e-10, xtol_nm: float = 1e-12) -> list[Solution]:
    """Free states at ``lambda0`` (pN/nm) on a traced lambda0 curve (:func:`membrane.curve`):
    the tip heights where lambda0(l) crosses ``lambda0``, refined by Brent's method on the
    tip-height-controlled problem with the tension solved for (the curve's own family, with
    ``settings`` when given). This is the lambda0 family, independent of the force-controlled
    solve. A bracket whose re-solved ends lose the sign change (within solver accuracy of a
    fold) is skipped. Brent stops at ``xtol_nm`` + ``rtol`` x l in the tip height."""
    family = curve.problem
    if getattr(family, "param", None) != "lambda0":
        raise ValueError("family_zeros needs a curve traced in lambda0")
    if settings is not None:
        family = replace(family, settings=settings)
    pts = curve.branch.points
    out = []
    for p0, p1 in zip(pts[:-1], pts[1:], strict=True):
        if (p0.value - lambda0) * (p1.value - lambda0) > 0 or p0.value == p1.value:
            continue
        cache: dict[float, Solution] = {}

        def g(height: float, p0=p0, p1=p1, cache=cache) -> float:
            near = p0 if abs(height - p0.height) < abs(height - p1.height) else p1
            s = family.solve_at_height(height, warm_start(near.state))
            cache[height] = s
            return s.params.lambda0 - lambda0

        try:
            root = brentq(g, p0.height, p1.height, xtol=xtol_nm, rtol=rtol)
        except ValueError:  # next to a fold the re-solved ends can lose the sign change
            continue
        out.append(cache.get(root) or family.solve_at_height(root, warm_start(p0.state)))
    return out


def free_heights_nm(curve: CurveAnalysis, lambda0: float) -> list[float]:
    """Estimated tip heights (nm) of the free states at ``lambda0`` (pN/nm) on a traced lambda0
    curve, without a solve: where a cubic spline of lambda0 in l through the curve's points
    (its refined folds included) crosses ``lambda0``, in order of l."""
    h, v = curve.branch.heights, curve.branch.values
    keep = np.concatenate([[True], np.diff(h) > 1e-9])  # a fold merged onto a traced point
    roots = CubicSpline(h[keep], v[keep] - lambda0).roots(extrapolate=False)
    return sorted({float(r) for r in roots})


def _bracket(family: PullFamily, centre_nm: float, delta_nm: float, warm: Solution
             ) -> tuple[Solution, Solution]:
    """Force-controlled states at ``centre_nm`` -+ ``delta_nm`` (nm), warm from ``warm``.

    Raises:
        SolveError: when f does not change sign between them."""
    lo = family.solve_at_height(centre_nm - delta_nm, warm)
    hi = family.solve_at_height(centre_nm + delta_nm, lo)
    if lo.pole_force_tilde * hi.pole_force_tilde > 0:
        raise SolveError(family.params, f"no sign change of f within {delta_nm:.3g} nm of the "
                                        f"free state at l = {centre_nm:.4f} nm")
    return lo, hi


def _brackets(family: PullFamily, centres: Sequence[float], warm: Sequence[Solution]
              ) -> list[tuple[Solution, Solution]]:
    """A bracket of the zero of f about each of three free-state heights ``centres`` (nm):
    min(1e-3 l, 0.3 x the gap to the next free state) to each side."""
    out = []
    for k, (centre, state) in enumerate(zip(centres, warm, strict=True)):
        gap = min(abs(centre - centres[j]) for j in range(3) if j != k)
        out.append(_bracket(family, centre, min(1e-3 * centre, 0.3 * gap), state))
    return out


#: Tip-height accuracy (nm) of the lambda0 family's free states when they centre the brackets
#: of the zeros of f in :func:`barrier_at` (the brackets are +-0.1 nm and more wide).
BRACKET_XTOL_NM = 1e-3


def barrier_at(curve: CurveAnalysis, lambda0: float, settings: SolverSettings | None = None,
               edge: Edge = "natural", n_gauss: int = 12) -> Barrier:
    """Barriers at ``lambda0`` (pN/nm) inside the bistable window of a traced lambda0 ``curve``
    (settings: the curve's unless given): the three free states, estimated on the curve
    (:func:`free_heights_nm`), bracket the zeros of f, which are refined by Brent's method on
    f(l); then :func:`barrier_from_zeros`. Where an estimate's bracket holds no sign change
    of f, the free states of the lambda0 family (:func:`family_zeros`) centre the brackets.

    Raises:
        ValueError: when there are not three free states (outside the window).
        SolveError: when a solve fails or f does not change sign next to a free state.
    """
    settings = settings or curve.problem.settings
    family = PullFamily(curve.problem.base.with_(lambda0=lambda0), settings, edge)

    def three(found: Sequence) -> Sequence:
        if len(found) != 3:
            raise ValueError(f"lambda0 = {lambda0:g} pN/nm: {len(found)} free states, not 3 "
                             "(outside the bistable window?)")
        return found

    centres = three(free_heights_nm(curve, lambda0))
    nearest = [min(curve.branch.points, key=lambda p, c=c: abs(p.height - c)).state
               for c in centres]
    try:
        brackets = _brackets(family, centres, [warm_start(s) for s in nearest])
    except SolveError:
        brackets = None  # the estimates missed: the lambda0 family's free states centre them
    if brackets is None:
        free = three(family_zeros(curve, lambda0, settings, rtol=1e-9, xtol_nm=BRACKET_XTOL_NM))
        brackets = _brackets(family, [s.length_nm for s in free],
                             [family.solve_at_height(s.length_nm, s) for s in free])
    states = [refine_zero(family, lo, hi) for lo, hi in brackets]
    slopes = [(force_pN(hi) - force_pN(lo)) / (hi.length_nm - lo.length_nm)
              for lo, hi in brackets]
    return barrier_from_zeros(family, _classify(states, slopes), n_gauss)


# ---------------------------------------------------------------- landscapes


@dataclass(frozen=True)
class ForcePath:
    """Traced force-controlled states at fixed parameters with the zeros of f met on the way.

    Attributes:
        params: the fixed parameters; edge: the edge condition.
        points: traced states, ordered by l.
        zeros: refined zeros of f (free equilibria).
        seconds: wall time (s).
    """

    params: Params
    edge: str
    points: tuple[Solution, ...]
    zeros: tuple[Zero, ...]
    seconds: float

    @property
    def reference_pN_nm(self) -> float:
        """G0 of the first zero of f (the dome when there is one), else of the first point."""
        return (self.zeros[0].grand_potential_pN_nm if self.zeros
                else grand_potential_pN_nm(self.points[0]))

    def table(self) -> pd.DataFrame:
        """Every traced point (:func:`state_record`) with the landscape G0 - G0(reference) in
        pN nm and kBT."""
        df = pd.DataFrame([state_record(s) for s in self.points])
        df["landscape_pN_nm"] = df["grand_potential_pN_nm"] - self.reference_pN_nm
        df["landscape_kBT"] = df["landscape_pN_nm"] / KBT_PN_NM
        return df

    def zero_table(self) -> pd.DataFrame:
        """The zeros: kind, l, f (solver noise), df/dl and the landscape there."""
        ref = self.reference_pN_nm
        columns = ["kind", "length_nm", "force_pN", "slope_pN_per_nm", "landscape_kBT"]
        return pd.DataFrame([{"kind": z.kind, "length_nm": z.length_nm,
                              "force_pN": force_pN(z.state), "slope_pN_per_nm": z.slope_pN_per_nm,
                              "landscape_kBT": (z.grand_potential_pN_nm - ref) / KBT_PN_NM}
                             for z in self.zeros], columns=columns)


@dataclass(frozen=True)
class Landscape(ForcePath):
    """f(l) and G0(l) at fixed parameters, with the zeros of f and (if bistable) the barriers
    (``barrier``, else ``None``)."""

    barrier: Barrier | None = None


def landscape(params: Params, l_lo_nm: float, l_hi_nm: float,
              settings: SolverSettings | None = None, edge: Edge = "natural",
              start: Solution | None = None, free_start: bool = True, step_nm: float = 2.0,
              max_step_nm: float = 6.0, n_gauss: int = 12, barriers: bool = True
              ) -> Landscape:
    """Trace f(l) over [l_lo_nm, l_hi_nm] (nm), refine the zeros of f and, when they are dome,
    saddle and tube and ``barriers`` is true, compute the barriers (2 x ``n_gauss`` solves).

    The trace starts from ``start`` (default: the free state at ``params``,
    :func:`replicate.membrane.equilibrium`), re-solved under force control at its tip height;
    ``free_start=False`` says that ``start`` is only a nearby state (e.g. from another
    lambda0), not a free state at ``params``, so the trace does not count it as a zero of f."""
    settings = settings or SolverSettings()
    t0 = time.perf_counter()
    family = PullFamily(params, settings, edge)
    if start is None:
        start, free_start = equilibrium(params, settings=settings), True
    points = trace_between(family, start, l_lo_nm, l_hi_nm, step_nm, max_step_nm)
    zeros = zeros_of(family, points, known=[start.length_nm] if free_start else [])
    barrier = None
    if barriers and [z.kind for z in zeros] == ["dome", "saddle", "tube"]:
        barrier = barrier_from_zeros(family, zeros, n_gauss)
    return Landscape(params, edge, tuple(points), tuple(zeros), time.perf_counter() - t0,
                     barrier)


# ---------------------------------------------------------------- pulling a tube


@dataclass(frozen=True)
class PullResult(ForcePath):
    """Force-extension curve from the free state to ``l_max`` (a :class:`ForcePath`).

    Attributes:
        peak_force_pN, peak_length_nm: the first local maximum of f(l) beyond the free start,
            refined (the force needed to pull a tube out of the dome); ``None`` if f rises up
            to l_max.
        max_force_pN: the largest force on the traced range (traced points and the refined
            first peak).
        plateau_pN: Derenyi force 2 pi sqrt(2 kappa lambda0) of a long bare tube.
        plateau_tube_pN: the same at the tension the bare membrane actually carries at l_max
            (the edge tension, equal to lambda0 + 2 kappa H_A^2 with the natural edge).
    """

    peak_force_pN: float | None = None
    peak_length_nm: float | None = None
    max_force_pN: float = math.nan
    plateau_pN: float = math.nan
    plateau_tube_pN: float = math.nan

    def summary(self) -> dict:
        """JSON-ready summary (units in the keys; ``warning`` for the published model)."""
        return {
            "params": self.params.as_dict(),
            "edge": self.edge,
            "free_states": [{"kind": z.kind, "length_nm": z.length_nm,
                             "slope_pN_per_nm": z.slope_pN_per_nm} for z in self.zeros],
            "peak_force_pN": self.peak_force_pN,
            "peak_length_nm": self.peak_length_nm,
            "max_force_pN": self.max_force_pN,
            "plateau_pN": self.plateau_pN,
            "plateau_tube_pN": self.plateau_tube_pN,
            "force_at_l_max_pN": force_pN(self.points[-1]),
            "l_max_nm": self.points[-1].length_nm,
            "n_points": len(self.points),
            "seconds": self.seconds,
            "warning": PUBLISHED_WARNING if self.params.model == "published" else None,
        }


def first_peak(family: PullFamily, points: Sequence[Solution]
               ) -> tuple[float | None, float | None]:
    """The first local maximum of f(l) along traced ``points`` (refined by a bounded scalar
    search to 1e-3 nm): (force pN, tip height nm), or (None, None) if f has none."""
    f = np.array([force_pN(s) for s in points])
    for i in range(1, len(f) - 1):
        if f[i] > 0 and f[i] >= f[i - 1] and f[i] > f[i + 1]:
            near = list(points[i - 1:i + 2])
            res = minimize_scalar(lambda h, near=near: -force_pN(family.near(h, near)),
                                  bounds=(points[i - 1].length_nm, points[i + 1].length_nm),
                                  method="bounded", options={"xatol": 1e-3})
            return float(-res.fun), float(res.x)
    return None, None


def pull(params: Params, l_max_nm: float, *, l_min_nm: float | None = None,
         settings: SolverSettings | None = None, edge: Edge = "natural", step_nm: float = 2.0,
         max_step_nm: float = 8.0) -> PullResult:
    """Pull a tube: the force-extension curve f(l) at ``params``, from the free state (the
    dome, or the flat membrane at D0 = 0; :func:`replicate.membrane.equilibrium`) to tip height
    ``l_max_nm`` (nm), and down to ``l_min_nm`` (nm) when given (below the free state).

    Only for ``variational`` is f = dG0/dl the force of the energy landscape (for
    ``published`` -L(0) is not the conserved axial force; the summary warns).

    Raises:
        ParameterError: if a tip height is beyond the patch's reach (:func:`check_tip_heights`,
            before any solve), ``l_max_nm`` is not above the free tip height or ``l_min_nm``
            not below it.
    """
    settings = settings or SolverSettings()
    check_tip_heights(params, l_max_nm, l_min_nm)
    t0 = time.perf_counter()
    family = PullFamily(params, settings, edge)
    start = equilibrium(params, settings=settings)
    free = start.length_nm
    if not l_max_nm > free:
        raise _range_error("l_max", l_max_nm, f"> the free tip height {free:.4g} nm")
    if l_min_nm is not None and not l_min_nm < free:
        raise _range_error("l_min", l_min_nm, f"< the free tip height {free:.4g} nm")
    pts = trace_pulled(family, start, l_max_nm, step_nm, max_step_nm)
    if l_min_nm is not None:
        pts = trace_pulled(family, start, l_min_nm, step_nm, max_step_nm)[:-1] + pts
    zeros = zeros_of(family, pts, known=[free])
    peak, where = first_peak(family, [s for s in pts if s.length_nm >= free - 1e-9])
    largest = max([force_pN(s) for s in pts] + ([peak] if peak is not None else []))
    return PullResult(params, edge, tuple(pts), tuple(zeros), time.perf_counter() - t0,
                      peak, where, largest, derenyi_force_pN(params.kappa, params.lambda0),
                      derenyi_force_pN(params.kappa, edge_tension_pN_per_nm(pts[-1])))


def _range_error(name: str, value: float, allowed: str) -> model.ParameterError:
    return model.ParameterError(f"{name} = {value!r} nm is out of range; allowed: {allowed}")
