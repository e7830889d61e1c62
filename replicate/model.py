"""The membrane model: parameters, protein-coat profiles and the first-order BVP.

Everything here is the mathematics of ``docs/model.md`` written once. Physical
parameters live in :class:`Params`; the solver works with the dimensionless
:class:`Dimensionless` view (length scale ``R0``, area scale ``2 pi R0**2``,
tension scale ``kappa / R0**2``).

State vector ``y = [r, z, psi, H, L, lam]`` as a function of the dimensionless
membrane area ``a`` measured from the pole; all right-hand sides are vectorised
over the mesh (arrays of shape ``(6, m)``).
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, field, fields, replace
from typing import Literal

import numpy as np

ModelVariant = Literal["published", "variational"]

#: Factor f_L multiplying the L' equation in each model variant (see docs/model.md).
F_L: dict[str, float] = {"published": 0.5, "variational": 1.0}

N_STATE = 6
R, Z, PSI, H, L, LAM = range(N_STATE)


class ParameterError(ValueError):
    """A parameter is outside its allowed range (message names it, its value and the range)."""


def _is_number(value: object) -> bool:
    return isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_))


def check_number(name: str, value: object, low: float | None = None, high: float | None = None,
                 *, low_open: bool = False, high_open: bool = False, unit: str = "",
                 integer: bool = False) -> float:
    """``value`` as a float (an int if ``integer``) after checking that it is a real number
    (not a bool or a string), finite, integral if asked and within [low, high] (open ends
    where said); :class:`ParameterError` naming ``name``, the value and the allowed range
    otherwise. The one range check of the package's parameters and settings."""
    lo = "" if low is None else f"{low:g} {'<' if low_open else '<='} "
    hi = "" if high is None else f" {'<' if high_open else '<='} {high:g}"
    if low is not None and high is None:  # "n > 0" reads better than "0 < n"
        lo, hi = "", f" {'>' if low_open else '>='} {low:g}"
    allowed = lo + name + hi + (f" {unit}" if unit else "") + (" (an integer)" if integer else "")
    if low is None and high is None:
        allowed = f"a finite {'integer' if integer else 'number'}" + (f" ({unit})" if unit else "")
    if not _is_number(value):
        raise ParameterError(f"{name} = {value!r} is not a number; allowed: {allowed}")
    v = float(value)
    if not math.isfinite(v):
        raise ParameterError(f"{name} = {value!r} is not finite; allowed: {allowed}")
    if integer and not v.is_integer():
        raise ParameterError(f"{name} = {value!r} is not an integer; allowed: {allowed}")
    below = low is not None and (v <= low if low_open else v < low)
    above = high is not None and (v >= high if high_open else v > high)
    if below or above:
        raise ParameterError(f"{name} = {value!r} is out of range; allowed: {allowed}")
    return int(v) if integer else v


@dataclass(frozen=True)
class Range:
    """Allowed values of a :class:`Params` field: low..high (open ends where said), unit."""

    low: float | None
    high: float | None
    unit: str = ""
    low_open: bool = False
    high_open: bool = False

    def check(self, name: str, value: object) -> float:
        return check_number(name, value, self.low, self.high, low_open=self.low_open,
                            high_open=self.high_open, unit=self.unit)


#: Length scale R0 (nm) where the nondimensionalisation is numerically neutral: at equal
#: physical coat-edge width (2 pi R0^2 / sharpness) and pole radius, l, R and E change by
#: <= 1e-7 relative for R0 in 5-1000 nm (dome and tube, tol 1e-5); below, by up to 3e-5 at
#: 1 nm and 3e-3 at 1e-3 nm (where, at the default sharpness, an unverified solve even
#: "converged" to l = -12.5 nm).
R0_RANGE = (5.0, 1000.0)
#: Pole offset (dimensionless r(0)): l, R and E are the same to 1.2e-6 relative for physical
#: pole radii R0 * pole_offset of 2e-11 nm to MAX_POLE_RADIUS_NM (dome and tube at tol 1e-5,
#: against the default 2e-3 nm); at 0.2 nm they move by 1e-4, at 2 nm by 1e-2.
POLE_OFFSET_MIN = 1e-12
MAX_POLE_RADIUS_NM = 0.02

#: Allowed range of every numeric :class:`Params` field (coat_area is further bounded by
#: domain_area, pole_offset by MAX_POLE_RADIUS_NM / r0). Physical fields get wide physical
#: bounds (the paper's ranges are far inside; the stress map probes 5-2000 pN nm, 1e-5-1 pN/nm,
#: D0 <= 0.08 1/nm); the numerical ones (r0, pole_offset) the ranges where results do not
#: depend on them (above; docs/model.md, "Numerical parameters").
RANGES: dict[str, Range] = {
    "kappa": Range(0.1, 1e5, "pN nm"),
    "lambda0": Range(0.0, 100.0, "pN/nm"),
    "d0": Range(0.0, 1.0, "1/nm"),
    "coat_area": Range(0.0, None, "nm^2", low_open=True),
    "domain_area": Range(1e2, 1e10, "nm^2"),
    "r0": Range(R0_RANGE[0], R0_RANGE[1], "nm"),
    "sharpness": Range(0.0, None, low_open=True),
    "pole_offset": Range(POLE_OFFSET_MIN, None),
}


@dataclass(frozen=True)
class Params:
    """Physical parameters of one equilibrium problem.

    Attributes:
        kappa: bending rigidity kappa = kappa_d (pN nm).
        lambda0: boundary tension lambda0 (pN/nm).
        d0: coat spontaneous deviatoric curvature D0 (1/nm); C0 = D0 on the coat, 2 D0 on the cap.
        coat_area: area of the protein coat (nm^2).
        domain_area: total membrane area (nm^2).
        r0: length scale R0 (nm); with ``sharpness`` it also sets the width of the coat edges
            (2 pi R0^2 / g in nm^2), so at fixed sharpness it is part of the model.
        sharpness: tanh sharpness g of the coat edges (in dimensionless-area units).
        pole_offset: dimensionless pole radius r(0) (regularises the axis).

    Every field is checked at construction (:data:`RANGES`; a number, not a bool or string):
    :class:`ParameterError` names the field, the value and the allowed range.
        model: ``"published"`` (f_L = 1/2, the authors' code) or ``"variational"`` (f_L = 1).
    """

    kappa: float = 42.0
    lambda0: float = 0.01
    d0: float = 0.015
    coat_area: float = 37700.0
    domain_area: float = 1.0e6
    r0: float = 20.0
    sharpness: float = 20.0
    pole_offset: float = 1.0e-4
    model: ModelVariant = "published"

    def __post_init__(self) -> None:
        for name, allowed in RANGES.items():
            object.__setattr__(self, name, allowed.check(name, getattr(self, name)))
        if not self.coat_area < self.domain_area:
            raise ParameterError(f"coat_area = {self.coat_area!r} is out of range; allowed: "
                                 f"0 < coat_area < domain_area = {self.domain_area:g} nm^2")
        if self.r0 * self.pole_offset > MAX_POLE_RADIUS_NM:
            raise ParameterError(
                f"pole_offset = {self.pole_offset!r} is out of range; allowed: "
                f"{POLE_OFFSET_MIN:g} <= pole_offset <= {MAX_POLE_RADIUS_NM / self.r0:g} (a pole "
                f"radius r0 * pole_offset <= {MAX_POLE_RADIUS_NM:g} nm at r0 = {self.r0:g} nm)")
        if not isinstance(self.model, str) or self.model not in F_L:
            raise ParameterError(
                f"model = {self.model!r} is unknown; allowed: {', '.join(sorted(F_L))}"
            )

    def with_(self, **changes: float | str) -> Params:
        """Return a copy with some fields changed (validated again)."""
        return replace(self, **changes)

    @property
    def area_scale(self) -> float:
        """A0 = 2 pi R0^2 (nm^2)."""
        return 2.0 * math.pi * self.r0**2

    @property
    def tension_scale(self) -> float:
        """kappa / R0^2 (pN/nm): the unit of the dimensionless tension."""
        return self.kappa / self.r0**2

    def tension_pN_per_nm(self, lam: float) -> float:
        """A dimensionless tension in pN/nm (lam kappa / R0^2)."""
        return lam * self.kappa / self.r0**2

    @property
    def lambda_tilde(self) -> float:
        """Dimensionless boundary tension lambda0 R0^2 / kappa."""
        return self.lambda0 * self.r0**2 / self.kappa

    def dimensionless(self) -> Dimensionless:
        """The dimensionless problem the solver works with."""
        return Dimensionless(
            lam=self.lambda_tilde,
            c=self.r0 * self.d0,
            a_coat=self.coat_area / self.area_scale,
            a_total=self.domain_area / self.area_scale,
            g=self.sharpness,
            r_pole=self.pole_offset,
            f_l=F_L[self.model],
        )

    def as_dict(self) -> dict[str, float | str]:
        """Parameters as a plain dict (for sidecars)."""
        return {f.name: getattr(self, f.name) for f in fields(self)}


@dataclass(frozen=True)
class Dimensionless:
    """Dimensionless problem: tension ``lam``, coat curvature ``c = R0 D0``, areas in A0 units."""

    lam: float
    c: float
    a_coat: float
    a_total: float
    g: float
    r_pole: float
    f_l: float
    a_cap: float = field(init=False)

    def __post_init__(self) -> None:
        cap = 0.25 / self.c / self.c if self.c > 0 else math.inf  # inf, not an error, for tiny c
        object.__setattr__(self, "a_cap", min(cap, self.a_coat))


# ---------------------------------------------------------------- coat profiles


def step(a: np.ndarray, b: float, g: float) -> tuple[np.ndarray, np.ndarray]:
    """Smooth indicator of [0, b] and its derivative: T_b = (tanh g(a+b) - tanh g(a-b)) / 2."""
    tp = np.tanh(g * (a + b))
    tm = np.tanh(g * (a - b))
    return 0.5 * (tp - tm), 0.5 * g * ((1.0 - tp**2) - (1.0 - tm**2))


def coat_profiles(a: np.ndarray, d: Dimensionless) -> tuple[np.ndarray, ...]:
    """C0, D0, C0', D0' (dimensionless, ' = d/da) at areas ``a``.

    Cap (a < a_cap): C0 = 2c, D0 = 0; rest of the coat: C0 = D0 = c; outside: 0.
    """
    t_coat, dt_coat = step(a, d.a_coat, d.g)
    t_cap, dt_cap = step(a, d.a_cap, d.g)
    c = d.c
    return (
        c * (t_coat + t_cap),
        c * (t_coat - t_cap),
        c * (dt_coat + dt_cap),
        c * (dt_coat - dt_cap),
    )


# ---------------------------------------------------------------- the BVP


#: The coat profiles C0, D0, C0', D0' at a mesh (:func:`coat_profiles`), which a caller that
#: evaluates the right-hand side many times on the same mesh passes in precomputed.
Profiles = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]


def rhs(a: np.ndarray, y: np.ndarray, d: Dimensionless,
        profiles: Profiles | None = None) -> np.ndarray:
    """Right-hand side dy/da, shape (6, m), for states ``y`` of shape (6, m); ``profiles``:
    :func:`coat_profiles` at ``a`` for ``d`` when the caller has them."""
    r, _, psi, h, ell, lam = y
    c0, d0, dc0, dd0 = coat_profiles(a, d) if profiles is None else profiles
    s, co = np.sin(psi), np.cos(psi)
    dev = s / r - h
    w = (h - c0) ** 2 + (dev - d0) ** 2
    out = np.empty_like(y)
    out[R] = co / r
    out[Z] = s / r
    out[PSI] = (2.0 * r * h - s) / r**2
    out[H] = ell / (2.0 * r**2) + 0.5 * (dc0 - dd0) - d0 * co / r**2
    out[L] = d.f_l * (
        -2.0 * (h - c0) * (h**2 + dev**2) + 2.0 * h * (w + lam - 2.0 * dev * (dev - d0))
    )
    out[LAM] = 2.0 * (h - c0) * dc0 + 2.0 * (dev - d0) * dd0
    return out


def rhs_jac(a: np.ndarray, y: np.ndarray, d: Dimensionless,
            profiles: Profiles | None = None) -> np.ndarray:
    """Analytic Jacobian d(rhs)/dy, shape (6, 6, m) (``profiles`` as in :func:`rhs`)."""
    r, _, psi, h, ell, lam = y
    c0, d0, dc0, dd0 = coat_profiles(a, d) if profiles is None else profiles
    s, co = np.sin(psi), np.cos(psi)
    dev = s / r - h
    w = (h - c0) ** 2 + (dev - d0) ** 2
    # D = sin(psi)/r - H depends on r, psi and H.
    dd_r, dd_psi = -s / r**2, co / r
    j = np.zeros((N_STATE, N_STATE, y.shape[1]))
    j[R, R] = -co / r**2
    j[R, PSI] = -s / r
    j[Z, R] = -s / r**2
    j[Z, PSI] = co / r
    j[PSI, R] = -2.0 * h / r**2 + 2.0 * s / r**3
    j[PSI, PSI] = -co / r**2
    j[PSI, H] = 2.0 / r
    j[H, R] = -ell / r**3 + 2.0 * d0 * co / r**3
    j[H, PSI] = d0 * s / r**2
    j[H, L] = 0.5 / r**2
    # L' = f_L g(H, D, lam): partial derivatives of g holding D fixed, then chain rule.
    g_h = -2.0 * (h**2 + dev**2) + 2.0 * (w + lam - 2.0 * dev * (dev - d0))
    g_d = -4.0 * dev * (2.0 * h - c0)
    j[L, R] = d.f_l * g_d * dd_r
    j[L, PSI] = d.f_l * g_d * dd_psi
    j[L, H] = d.f_l * (g_h - g_d)
    j[L, LAM] = d.f_l * 2.0 * h
    j[LAM, R] = 2.0 * dd0 * dd_r
    j[LAM, PSI] = 2.0 * dd0 * dd_psi
    j[LAM, H] = 2.0 * dc0 - 2.0 * dd0
    return j


def boundary_residual(ya: np.ndarray, yb: np.ndarray, d: Dimensionless) -> np.ndarray:
    """The six boundary conditions.

    Pole: r(0) = r_pole, psi(0) = 0, L(0) = 0; edge: z(A) = psi(A) = 0, lam(A) = lam0.
    """
    return np.array(
        [ya[R] - d.r_pole, ya[PSI], ya[L], yb[Z], yb[PSI], yb[LAM] - d.lam]
    )


def boundary_jac(ya: np.ndarray, yb: np.ndarray, d: Dimensionless) -> tuple[np.ndarray, np.ndarray]:
    """Jacobians of :func:`boundary_residual` with respect to ya and yb, each (6, 6)."""
    dya = np.zeros((N_STATE, N_STATE))
    dyb = np.zeros((N_STATE, N_STATE))
    dya[0, R] = dya[1, PSI] = dya[2, L] = 1.0
    dyb[3, Z] = dyb[4, PSI] = dyb[5, LAM] = 1.0
    return dya, dyb


def edge_traction_residual(yb: np.ndarray, d: Dimensionless) -> float:
    """The natural condition of a clamped edge (psi = 0) free to move radially: its radial
    traction equals the applied tension, lam - 2 H^2 + C0^2 + D0^2 - lam0 = 0 at a = A
    (dimensionless; lam - (psi' r W_H / 2 - W) with the coat profiles at the edge). It replaces
    lam(A) = lam0 under force control (docs/landscape.md); the two agree at f = 0 up to
    2 H(A)^2, exponentially small for a free state."""
    c0, d0, _, _ = coat_profiles(np.array([d.a_total]), d)
    return float(yb[LAM] - 2.0 * yb[H] ** 2 + c0[0] ** 2 + d0[0] ** 2 - d.lam)


def edge_traction_jac(yb: np.ndarray, d: Dimensionless) -> np.ndarray:
    """Gradient of :func:`edge_traction_residual` with respect to yb, shape (6,)."""
    row = np.zeros(N_STATE)
    row[LAM] = 1.0
    row[H] = -4.0 * yb[H]
    return row


# ---------------------------------------------------------------- derived fields


def curvatures(y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Mean curvature H and deviatoric curvature D = sin(psi)/r - H (dimensionless)."""
    return y[H], np.sin(y[PSI]) / y[R] - y[H]


def energy_density(a: np.ndarray, y: np.ndarray, d: Dimensionless) -> np.ndarray:
    """Dimensionless bending energy density W = (H - C0)^2 + (D - D0)^2 (kappa_d = kappa)."""
    c0, d0, _, _ = coat_profiles(a, d)
    h, dev = curvatures(y)
    return (h - c0) ** 2 + (dev - d0) ** 2
