"""What every boundary value problem of the package shares: the membrane BVP of
:mod:`replicate.solver` and the fold system of :mod:`replicate.foldcurve` are both solved in t
with the authors' mesh map a = A t^4, read back through one interpolant in area, carry their
unknown parameters on one :class:`~replicate.model.Dimensionless` problem and differentiate the
equations in them the same way.

In t the pole layer (a ~ r_pole^2) spans many nodes, whereas in a its intervals shrink to
~1e-11, where differences of O(10) values are round-off and tight tolerances never converge.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field, replace

import numpy as np

from .model import Dimensionless, Params, Profiles, coat_profiles

#: Relative step of the central differences in a BVP unknown: h = FD_STEP * max(1, |u|).
FD_STEP = 1e-6


# ---- the map a = A t^4


def t_of_area(a: np.ndarray, total: float) -> np.ndarray:
    """t = (a / A)^(1/4) of areas ``a`` (dimensionless; ``total`` = A, the domain's area)."""
    return (np.asarray(a) / total) ** 0.25


def mesh_in_t(a: np.ndarray, total: float) -> np.ndarray:
    """A mesh of areas ``a`` (first node the pole, last the edge) as the mesh in t that
    solve_bvp takes: clipped to [0, 1], its ends exactly 0 and 1."""
    t = np.clip(a / total, 0.0, 1.0) ** 0.25
    t[0], t[-1] = 0.0, 1.0
    return t


def area_of_t(t: np.ndarray, total: float) -> np.ndarray:
    """The areas a = A t^4 of the nodes ``t``."""
    return total * t**4


def area_and_rate(t: np.ndarray, total: float) -> tuple[np.ndarray, np.ndarray]:
    """The areas a = A t^4 of the nodes ``t`` and da/dt = 4 A t^3 (so dy/dt = dy/da * da/dt)."""
    return total * t**4, 4.0 * total * t**3


def initial_mesh(d: Dimensionless, n: int) -> np.ndarray:
    """The authors' pole-refined mesh a = A t^4, t uniform on [0, 1], n nodes."""
    return area_of_t(np.linspace(0.0, 1.0, n), d.a_total)


@dataclass(frozen=True)
class AreaInterpolant:
    """solve_bvp's C1 cubic interpolant (a function of t) as a function of area a = A t^4,
    optionally only its first ``rows`` components (the membrane state of a larger system).
    A class, not a closure, so that solutions can be pickled to worker processes."""

    spline: object
    total: float
    rows: int | None = None

    def __call__(self, a: np.ndarray) -> np.ndarray:
        y = self.spline(t_of_area(a, self.total))
        return y if self.rows is None else y[:self.rows]


@dataclass
class MeshTerms:
    """What the right-hand side needs of the nodes ``t`` besides the state: the areas
    a = A t^4, da/dt and the coat profiles (:func:`replicate.model.coat_profiles`), kept for
    the last few node arrays evaluated. solve_bvp evaluates its right-hand side and Jacobian
    again and again on the same nodes (the mesh, its midpoints, the residual points) while only
    the state changes, and the profiles (four tanh pairs) cost as much as the rest of the
    right-hand side. Keyed by the node values (compared exactly) and the coat parameters of
    the problem, so a p-dependent coat (D0 or the coat area solved for) is recomputed."""

    total: float
    size: int = 6
    entries: list = field(default_factory=list)

    def __call__(self, t: np.ndarray, d: Dimensionless
                 ) -> tuple[np.ndarray, np.ndarray, Profiles]:
        """(a, da/dt, profiles) at nodes ``t`` for the problem ``d``."""
        key = (d.c, d.a_coat, d.a_cap, d.g)
        for k, (nodes, kk, terms) in enumerate(self.entries):
            if kk == key and nodes.shape == t.shape and np.array_equal(nodes, t):
                if k:
                    self.entries.insert(0, self.entries.pop(k))
                return terms
        a, dadt = area_and_rate(t, self.total)
        terms = (a, dadt, coat_profiles(a, d))
        self.entries.insert(0, (np.array(t, copy=True), key, terms))
        del self.entries[self.size:]
        return terms


# ---- the unknowns of a BVP


def with_unknowns(d: Dimensionless, unknowns: Sequence[str], values: Sequence[float]
                  ) -> Dimensionless:
    """``d`` with the BVP unknowns ``unknowns`` (fields of Dimensionless: lam, c, a_coat) set
    to ``values``."""
    return replace(d, **{u: float(x) for u, x in zip(unknowns, values, strict=True)})


@dataclass
class UnknownsCache:
    """:func:`with_unknowns` of one problem, remembered for the last values: solve_bvp calls
    the right-hand side, its Jacobian and the boundary conditions with the same unknowns
    many times, and a new :class:`~replicate.model.Dimensionless` (``dataclasses.replace``,
    its ``__post_init__``) costs ~20 us each time."""

    d: Dimensionless
    unknowns: tuple[str, ...]
    last: tuple[tuple[float, ...], Dimensionless] | None = None

    def __call__(self, values: Sequence[float]) -> Dimensionless:
        key = tuple(float(x) for x in values)
        if self.last is None or self.last[0] != key:
            self.last = (key, with_unknowns(self.d, self.unknowns, key))
        return self.last[1]


def shifted_unknown(d: Dimensionless, unknowns: Sequence[str], values: Sequence[float], k: int
                    ) -> tuple[Dimensionless, Dimensionless, float]:
    """The problems with unknown ``k`` moved up and down by its step h = FD_STEP max(1, |u_k|),
    the others at ``values``, and h: a central difference of any function F of the problem in
    that unknown is (F(up) - F(down)) / (2 h)."""
    h = FD_STEP * max(1.0, abs(float(values[k])))
    up, down = np.array(values, float), np.array(values, float)
    up[k] += h
    down[k] -= h
    return with_unknowns(d, unknowns, up), with_unknowns(d, unknowns, down), h


# ---- meshes that follow the coat


def edge_knots(d: Dimensionless) -> np.ndarray:
    """Where a state's features sit in area: 0, the cap edge, midway between cap and coat
    edge, the coat edge and the domain's edge (only 0, coat edge, domain edge when the cap
    fills the coat)."""
    if d.a_cap < d.a_coat:
        return np.array([0.0, d.a_cap, 0.5 * (d.a_cap + d.a_coat), d.a_coat, d.a_total])
    return np.array([0.0, d.a_coat, d.a_total])


def moved_nodes(a: np.ndarray, old: Params, new: Params) -> np.ndarray:
    """The nodes ``a`` of a state at ``old`` moved with the coat and cap edges to where they
    are at ``new`` (a piecewise-linear map of area through :func:`edge_knots`; the identity
    when the edges do not move). A warm start whose values ride on the moved nodes has its
    edge layers where the new state has them: without it a step in the coat area or D0 starts
    from layers in the wrong place, and solve_bvp refines there at ~7x the cost of a step in
    the tension."""
    k_old, k_new = edge_knots(old.dimensionless()), edge_knots(new.dimensionless())
    if k_old.size != k_new.size or np.array_equal(k_old, k_new):
        return a
    moved = np.interp(a, k_old, k_new)
    moved[0], moved[-1] = a[0], a[-1]
    return moved


def refined_mesh(a: np.ndarray, refine: int) -> np.ndarray:
    """Mesh ``a`` with ``refine - 1`` equally spaced extra points in every interval."""
    t = np.linspace(0.0, 1.0, refine, endpoint=False)
    inner = (a[:-1, None] + np.diff(a)[:, None] * t[None, :]).ravel()
    return np.append(inner, a[-1])
