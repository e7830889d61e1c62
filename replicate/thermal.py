"""Thermal fluctuations of the tip height along the pulled path (issue 25, docs/thermal.md).

At fixed boundary tension lambda0 the force-controlled path of :mod:`replicate.pulling` gives
G0(l), the grand potential of the axisymmetric state held at tip height l (the constrained
minimum for ``variational`` with the natural edge). Reduced to this one coordinate, the tip
height at temperature T is distributed as

    p(l) = exp(-[G0(l) - G0min] / kBT) / Z        (1/nm),

with no fluctuation determinant of the other modes and no non-axisymmetric paths (what that
leaves out: docs/thermal.md). From p(l): the mean and standard deviation of l, the probability
of the tube side (l beyond the dividing height, :func:`dividing_height`), the barriers in kBT,
and near a free state the Gaussian limit sigma^2 = kBT / (df/dl).

**kappa scaling.** At equal lambda~0 = lambda0 R0^2 / kappa the dimensionless problem is the
same, so at equal l the grand potential is proportional to kappa: the landscape is stored once
as g = G0 / kappa (dimensionless) and serves every kappa (:class:`PathLandscape`). Between the
traced lambda~0 it is interpolated by cubic Hermite interpolation with the exact derivative
dg/dlambda~0 = (A - pi R_edge^2) / R0^2 (the envelope theorem: at fixed l, dG0/dlambda0 is the
excess area of the stationary state, :func:`replicate.energy.excess_area_nm2`), along l with
dg/dl = f / kappa (f = dG0/dl).

Only the ``variational`` model has an energy landscape along the path (f = dG0/dl); for
``published`` both identities fail, so :func:`trace_landscape` refuses it.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from scipy.integrate import cumulative_trapezoid, trapezoid
from scipy.interpolate import CubicHermiteSpline, CubicSpline
from scipy.optimize import brentq

from . import progress
from .continuation import CurveAnalysis
from .energy import excess_area_nm2, grand_potential_pN_nm
from .membrane import warm_start
from .model import ParameterError
from .pulling import PullFamily, force_pN, trace_pulled
from .solver import Solution, SolveError, SolverSettings

#: Boltzmann's constant (pN nm / K).
BOLTZMANN_PN_NM_PER_K = 1.380649e-2

#: Body temperature (K), the default of ``replicate thermal``.
BODY_TEMPERATURE_K = 310.0

#: Largest density at the ends of the l grid, relative to the peak.
TAIL_RATIO = 1e-6


def kbt_pN_nm(temperature_K: float) -> float:
    """Thermal energy k_B T (pN nm) at ``temperature_K`` (K); 4.114 pN nm at 298 K."""
    return BOLTZMANN_PN_NM_PER_K * temperature_K


def gaussian_sigma_nm(slope_pN_per_nm: float, kbt: float) -> float:
    """Standard deviation (nm) of l in the harmonic well of a free state with stiffness df/dl =
    ``slope_pN_per_nm`` (pN/nm, > 0): sigma^2 = kBT / (df/dl), kBT in pN nm."""
    if not slope_pN_per_nm > 0:
        raise ValueError(f"df/dl = {slope_pN_per_nm:g} pN/nm: not a well (needs > 0)")
    return math.sqrt(kbt / slope_pN_per_nm)


def kappa_for_barrier_pN_nm(barrier_pN_nm: float, kappa: float, target_kBT: float,
                            kbt: float) -> float:
    """The rigidity (pN nm) at which a barrier of ``barrier_pN_nm`` at rigidity ``kappa`` (same
    lambda0 R0^2 / kappa, so the barrier scales with kappa) is ``target_kBT`` kBT."""
    return kappa * target_kBT * kbt / barrier_pN_nm


#: The model variants with an energy landscape along the path, and why only they.
LANDSCAPE_MODELS = ("variational",)
LANDSCAPE_WHY = ("the thermal distribution needs an energy landscape along the path "
                 "(published: f != dG0/dl, docs/landscape.md)")


def require_landscape_model(model: str) -> None:
    """Raise ParameterError unless ``model`` has an energy landscape along the path."""
    if model not in LANDSCAPE_MODELS:
        raise ParameterError(f"{LANDSCAPE_WHY}: use --model {' or '.join(LANDSCAPE_MODELS)}")


# ---------------------------------------------------------------- the landscape on a grid


@dataclass(frozen=True)
class PathTrace:
    """Force-controlled states at one lambda0, ordered by l (a traced path).

    Attributes:
        family: the path's family (its parameters, settings and edge).
        states: the traced states, ordered by l.
        seconds: wall time of the tracing (s).
    """

    family: PullFamily
    states: tuple[Solution, ...]
    seconds: float

    @property
    def lambda_tilde(self) -> float:
        return self.family.params.lambda_tilde

    @property
    def span_nm(self) -> tuple[float, float]:
        return self.states[0].length_nm, self.states[-1].length_nm

    def extended(self, lo_nm: float, hi_nm: float, max_step_nm: float) -> PathTrace:
        """The trace continued from its ends down to ``lo_nm`` and up to ``hi_nm`` (nm)."""
        t0 = time.perf_counter()
        states = list(self.states)
        if lo_nm < states[0].length_nm:
            states = trace_pulled(self.family, states[0], lo_nm, 2.0, max_step_nm)[:-1] + states
        if hi_nm > states[-1].length_nm:
            states = states + trace_pulled(self.family, states[-1], hi_nm, 2.0, max_step_nm)[1:]
        return PathTrace(self.family, tuple(states),
                         self.seconds + time.perf_counter() - t0)

    def on(self, grid_nm: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(g, dg/dlambda~0) on ``grid_nm`` (inside the span): g = G0 / kappa by cubic Hermite
        interpolation in l with dg/dl = f / kappa; dg/dlambda~0 = (A - pi R^2) / R0^2 by a
        cubic spline."""
        kappa, r0 = self.family.params.kappa, self.family.params.r0
        heights = np.array([s.length_nm for s in self.states])
        g = np.array([grand_potential_pN_nm(s) for s in self.states]) / kappa
        slope = np.array([force_pN(s) for s in self.states]) / kappa
        excess = np.array([excess_area_nm2(s) for s in self.states]) / r0**2
        return (CubicHermiteSpline(heights, g, slope)(grid_nm),
                CubicSpline(heights, excess)(grid_nm))


#: How many times denser the traced tip heights are in the core (:func:`core_nm`) than outside.
CORE_DENSITY = 4.0
#: The core: the fold heights widened by this fraction of their distance on each side.
CORE_WIDENING = 1.0


def path_heights_nm(span_nm: tuple[float, float], step_nm: float,
                    core_nm: tuple[float, float] | None = None) -> np.ndarray:
    """Tip heights (nm) over exactly ``span_nm``, evenly spaced at most ``step_nm`` apart, and
    :data:`CORE_DENSITY` times denser inside ``core_nm`` (where the wells and the saddle are)."""
    lo, hi = span_nm
    cuts = [lo, *(min(max(c, lo), hi) for c in core_nm or ()), hi]
    steps = [step_nm, step_nm / CORE_DENSITY, step_nm] if core_nm else [step_nm]
    parts = [np.linspace(a, b, max(1, math.ceil((b - a) / h - 1e-9)) + 1)
             for a, b, h in zip(cuts[:-1], cuts[1:], steps, strict=True) if b > a]
    return np.concatenate([parts[0], *(q[1:] for q in parts[1:])])


def core_nm(curve: CurveAnalysis) -> tuple[float, float] | None:
    """The tip heights (nm) where the wells and the saddle of the traced lambda0 range lie: the
    curve's first two fold heights widened by :data:`CORE_WIDENING` x their distance on each
    side (``None`` without two folds)."""
    if len(curve.folds) < 2:
        return None
    f1, f2 = curve.folds[0].height, curve.folds[1].height
    return f1 - CORE_WIDENING * (f2 - f1), f2 + CORE_WIDENING * (f2 - f1)


def march_heights(family: PullFamily, heights: np.ndarray, start: Solution) -> list[Solution]:
    """Force-controlled states at ``heights`` (nm, increasing), marched from ``start`` (any
    nearby state; first re-solved at the nearest of them) down and up with the secant
    predictor; a step that fails is marched in smaller steps (:func:`trace_pulled`)."""
    k = int(np.argmin(np.abs(heights - start.length_nm)))
    first = family.solve_at_height(float(heights[k]), warm_start(start))
    out = {k: first}
    for order in (range(k + 1, heights.size), range(k - 1, -1, -1)):
        previous, last = None, first
        for i in order:
            try:
                state = family.solve_at_height(float(heights[i]),
                                               family.predict(previous, last, float(heights[i])))
            except SolveError:
                state = trace_pulled(family, last, float(heights[i]), 0.25 * abs(
                    heights[i] - last.length_nm), abs(heights[i] - last.length_nm))[
                    -1 if heights[i] > last.length_nm else 0]
            out[i], previous, last = state, last, state
    return [out[i] for i in range(heights.size)]


def trace_path(curve: CurveAnalysis, lambda0: float, span_nm: tuple[float, float],
               settings: SolverSettings, max_step_nm: float,
               core_nm: tuple[float, float] | None = None) -> PathTrace:
    """The force-controlled path at ``lambda0`` (pN/nm; the other parameters those of the traced
    lambda0 ``curve``) at the tip heights :func:`path_heights_nm` (``span_nm``, ``max_step_nm``,
    ``core_nm``; nm), marched from the curve's state nearest in lambda0."""
    t0 = time.perf_counter()
    family = PullFamily(curve.problem.base.with_(lambda0=lambda0), settings)
    start = min(curve.branch.points, key=lambda pt: abs(pt.value - lambda0)).state
    states = march_heights(family, path_heights_nm(span_nm, max_step_nm, core_nm), start)
    return PathTrace(family, tuple(states), time.perf_counter() - t0)


@dataclass(frozen=True)
class PathLandscape:
    """g = G0 / kappa along the path on a grid of (lambda~0, l).

    Attributes:
        lambda_tilde: the traced lambda0 R0^2 / kappa, increasing, shape (m,).
        length_nm: the l grid (nm), shape (n,).
        g: G0 / kappa (dimensionless), shape (m, n).
        dg_dlambda: dg / dlambda~0 = (A - pi R^2) / R0^2, shape (m, n).
        r0_nm: the length unit R0 (nm).
    """

    lambda_tilde: np.ndarray
    length_nm: np.ndarray
    g: np.ndarray
    dg_dlambda: np.ndarray
    r0_nm: float

    @classmethod
    def from_traces(cls, traces: Sequence[PathTrace], step_nm: float) -> PathLandscape:
        """The landscape of ``traces`` (at distinct lambda0) on an l grid of about ``step_nm``
        (nm) over the span they all cover."""
        traces = sorted(traces, key=lambda t: t.lambda_tilde)
        lo = max(t.span_nm[0] for t in traces)
        hi = min(t.span_nm[1] for t in traces)
        grid = np.linspace(lo, hi, int(round((hi - lo) / step_nm)) + 1)
        g, dg = zip(*(t.on(grid) for t in traces), strict=True)
        return cls(np.array([t.lambda_tilde for t in traces]), grid, np.array(g),
                   np.array(dg), traces[0].family.params.r0)

    def lambda_tilde_of(self, kappa: float, lambda0: float) -> float:
        return lambda0 * self.r0_nm**2 / kappa

    def grand_potential_pN_nm(self, kappa: float, lambda0: float) -> np.ndarray:
        """G0(l) (pN nm) on the grid at rigidity ``kappa`` (pN nm) and tension ``lambda0``
        (pN/nm), whose lambda~0 must lie within the traced range."""
        lt = self.lambda_tilde_of(kappa, lambda0)
        lo, hi = self.lambda_tilde[0], self.lambda_tilde[-1]
        if not lo * (1 - 1e-12) <= lt <= hi * (1 + 1e-12):
            raise ValueError(f"lambda~0 = {lt:.6g} outside the traced [{lo:.6g}, {hi:.6g}]")
        exact = np.isclose(self.lambda_tilde, lt, rtol=1e-13, atol=0.0)
        if exact.any():  # a traced lambda0: its own samples
            return kappa * self.g[int(np.argmax(exact))]
        spline = CubicHermiteSpline(self.lambda_tilde, self.g, self.dg_dlambda, axis=0)
        return kappa * spline(lt)


def trace_landscape(curve: CurveAnalysis, lambda0s: Sequence[float], span_nm: tuple[float, float],
                    settings: SolverSettings, *, max_step_nm: float, step_nm: float,
                    kappa_min: float, kbt: float, grow_nm: float = 15.0,
                    min_length_nm: float = 1.0) -> tuple[PathLandscape, list[PathTrace]]:
    """Trace the path at each of ``lambda0s`` (pN/nm, the rigidity of ``curve``) over
    ``span_nm`` (nm; at the tip heights of :func:`path_heights_nm`, denser in :func:`core_nm`,
    :func:`trace_path`) and widen the span (steps of ``grow_nm``) until
    at every traced lambda0 the density at both ends of the l grid is below
    :data:`TAIL_RATIO` of its peak at the smallest rigidity ``kappa_min`` (pN nm; the broadest
    distribution) and thermal energy ``kbt`` (pN nm). Returns the landscape on an l grid of
    ``step_nm`` and the traces.

    Raises:
        ParameterError: for the ``published`` model (no energy landscape along the path).
        ValueError: when the span would have to reach below ``min_length_nm``.
    """
    require_landscape_model(curve.problem.base.model)
    core = core_nm(curve)
    traces = []
    with progress.stage("force traces", total=len(lambda0s), unit="lambda0") as line:
        for lam in lambda0s:
            line.show(f"lambda0 = {lam:.5g} pN/nm")
            traces.append(trace_path(curve, lam, span_nm, settings, max_step_nm, core))
            line.advance()
    lo, hi = span_nm
    while True:
        land = PathLandscape.from_traces(traces, step_nm)
        ends = np.array([kappa_min * (g[[0, -1]] - g.min()) / kbt for g in land.g])
        short_lo = bool((ends[:, 0] < -math.log(TAIL_RATIO)).any())
        short_hi = bool((ends[:, 1] < -math.log(TAIL_RATIO)).any())
        if not (short_lo or short_hi):
            return land, traces
        lo, hi = lo - grow_nm * short_lo, hi + grow_nm * short_hi
        if lo < min_length_nm:
            raise ValueError(f"the density does not fall below {TAIL_RATIO:g} of its peak "
                             f"above l = {min_length_nm:g} nm (kappa {kappa_min:g} pN nm, kBT "
                             f"{kbt:.4g} pN nm)")
        traces = [t.extended(lo, hi, max_step_nm) for t in traces]


# ---------------------------------------------------------------- the distribution


def _vertex(x: np.ndarray, y: np.ndarray, i: int) -> tuple[float, float]:
    """The extremum of the parabola through the samples i-1, i, i+1 (x, y); the sample itself
    at the ends of the grid."""
    if i <= 0 or i >= x.size - 1:
        return float(x[i]), float(y[i])
    y0, y1, y2 = y[i - 1], y[i], y[i + 1]
    den = y0 - 2.0 * y1 + y2
    if den == 0.0:
        return float(x[i]), float(y1)
    shift = 0.5 * (y0 - y2) / den
    h = x[i + 1] - x[i]
    return float(x[i] + shift * h), float(y1 - 0.25 * (y0 - y2) * shift)


def dividing_height(length_nm: np.ndarray, g: np.ndarray, between_nm: tuple[float, float]
                    ) -> tuple[float, float]:
    """(l, G) of the maximum of G0 over the heights ``between_nm`` of the two folds of the
    lambda0 curve: inside the bistable window the saddle (the only zero of f there), outside it
    the height of the nearest fold, where the vanished saddle merged with the dome or the tube
    (G0 is monotonic between the fold heights there). Equal ends: that fixed height."""
    if between_nm[0] == between_nm[1]:
        return float(between_nm[0]), float(np.interp(between_nm[0], length_nm, g))
    inside = np.nonzero((length_nm >= between_nm[0]) & (length_nm <= between_nm[1]))[0]
    if inside.size == 0:
        raise ValueError(f"no grid point between the fold heights {between_nm} nm")
    k = inside[int(np.argmax(g[inside]))]
    if k in (inside[0], inside[-1]):  # G0 monotonic in between: the fold height itself
        end = between_nm[0] if k == inside[0] else between_nm[1]
        return float(end), float(np.interp(end, length_nm, g))
    return _vertex(length_nm, g, k)


@dataclass(frozen=True)
class Side:
    """One side of the dividing height.

    Attributes:
        probability: the weight of the side; mean_nm, std_nm: the moments of l there (nm).
        minimum_nm: the l of the lowest G0 there (nm), ``None`` when that is the dividing
            height itself (no well on this side: outside the bistable window).
        depth_kBT: G0(divide) - G0(minimum) in kBT (``None`` without a well): the barrier out
            of this side's well where the dividing height is the saddle, i.e. inside the
            bistable window (its limit at a fold); outside the window no barrier.
    """

    probability: float
    mean_nm: float
    std_nm: float
    minimum_nm: float | None
    depth_kBT: float | None


@dataclass(frozen=True)
class TipHeightDistribution:
    """p(l) on the grid at one (kappa, lambda0, T).

    Attributes:
        length_nm: the l grid (nm); density_per_nm: p(l) (1/nm), normalised.
        landscape_kBT: (G0(l) - G0min) / kBT.
        divide_nm: the dividing height (:func:`dividing_height`).
        mean_nm, std_nm: moments of l (nm); tail_ratio: largest density at the grid ends over
            the peak.
        dome, tube: the sides below and above ``divide_nm`` (:class:`Side`).
    """

    length_nm: np.ndarray
    density_per_nm: np.ndarray
    landscape_kBT: np.ndarray
    divide_nm: float
    mean_nm: float
    std_nm: float
    tail_ratio: float
    dome: Side
    tube: Side

    @property
    def tube_probability(self) -> float:
        return self.tube.probability


def boltzmann(length_nm: np.ndarray, grand_potential: np.ndarray, kbt: float,
              between_nm: tuple[float, float]) -> TipHeightDistribution:
    """The distribution of l for G0(l) = ``grand_potential`` (pN nm) on ``length_nm`` (nm, an
    evenly spaced grid) at thermal energy ``kbt`` (pN nm); ``between_nm``: the fold heights of
    the lambda0 curve (:func:`dividing_height`). Integrals by the trapezoid rule (spectrally
    accurate for a density that vanishes at both ends)."""
    x = np.asarray(length_nm, dtype=float)
    u = (grand_potential - grand_potential.min()) / kbt
    w = np.exp(-u)
    p = w / trapezoid(w, x)
    mean = float(trapezoid(x * p, x))
    dx = x - mean
    divide, u_divide = dividing_height(x, u, between_nm)
    # cumulative moments about the mean, read at the dividing height
    cum = [np.interp(divide, x, cumulative_trapezoid(q, x, initial=0.0))
           for q in (p, dx * p, dx**2 * p)]
    total = [1.0, float(trapezoid(dx * p, x)), float(trapezoid(dx**2 * p, x))]
    below = np.nonzero(x < divide)[0]
    above = np.nonzero(x > divide)[0]
    sides = []
    for moments, idx in ((cum, below), ([t - c for t, c in zip(total, cum, strict=True)], above)):
        sides.append(_side(x, u, idx, moments, mean, u_divide))
    return TipHeightDistribution(x, p, u, divide, mean, math.sqrt(total[2]),
                                 float(max(w[0], w[-1]) / w.max()), *sides)


def _side(x: np.ndarray, u: np.ndarray, idx: np.ndarray, moments: list[float], mean: float,
          u_divide: float) -> Side:
    """Side statistics from its zeroth, first and second moments about ``mean``."""
    prob, m1, m2 = moments
    if prob <= 0.0:
        return Side(0.0, math.nan, math.nan, None, None)
    shift = m1 / prob
    var = max(m2 / prob - shift**2, 0.0)
    well = depth = None
    if idx.size >= 3:
        k = idx[int(np.argmin(u[idx]))]
        if k not in (idx[0], idx[-1]):  # a minimum inside the side, not at its edge
            well, u_min = _vertex(x, u, k)
            depth = u_divide - u_min
    return Side(float(prob), float(mean + shift), math.sqrt(var), well, depth)


# ---------------------------------------------------------------- across lambda0


@dataclass(frozen=True)
class ThermalPath:
    """The distribution of l at any lambda0 within the traced range, for one rigidity.

    Attributes:
        landscape: g = G0 / kappa on the (lambda~0, l) grid.
        kappa: rigidity (pN nm); kbt: thermal energy (pN nm).
        between_nm: the fold heights of the lambda0 curve (:func:`dividing_height`).
    """

    landscape: PathLandscape
    kappa: float
    kbt: float
    between_nm: tuple[float, float]

    @property
    def lambda0_range(self) -> tuple[float, float]:
        """The traced range in lambda0 (pN/nm) at this rigidity."""
        scale = self.kappa / self.landscape.r0_nm**2
        return (float(self.landscape.lambda_tilde[0] * scale),
                float(self.landscape.lambda_tilde[-1] * scale))

    def at(self, lambda0: float) -> TipHeightDistribution:
        g = self.landscape.grand_potential_pN_nm(self.kappa, lambda0)
        return boltzmann(self.landscape.length_nm, g, self.kbt, self.between_nm)

    def crossing(self, level: float, lo: float | None = None, hi: float | None = None
                 ) -> float | None:
        """The lambda0 (pN/nm) in [lo, hi] (default: the traced range) at which the tube-side
        probability is ``level`` (Brent's method on the interpolated landscape), ``None`` if it
        does not cross it there."""
        a, b = self.lambda0_range
        lo, hi = a if lo is None else lo, b if hi is None else hi
        return _root(lambda lam: self.at(lam).tube_probability - level, lo, hi)


def _root(fn: Callable[[float], float], lo: float, hi: float) -> float | None:
    f_lo, f_hi = fn(lo), fn(hi)
    if f_lo * f_hi > 0:
        return None
    return float(brentq(fn, lo, hi, xtol=1e-12, rtol=1e-10))
