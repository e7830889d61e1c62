"""The parameter registry: every physical parameter that can be swept or traced, once.

Each :class:`Parameter` knows its CSV column unit, display unit, plain and TeX symbols, the
paper's range and axis scale, on which side of its range the shape is a dome, and which
unknown of the dimensionless BVP stands for it together with the maps to and from that unknown.
Every figure, the CLI help and the CSV columns read it from here.

:data:`QUANTITIES` registers the other quantities the figures draw (tube length, energy, force,
the numerical parameters of the stress map, ...) the same way: their CSV column, words, TeX
symbol and unit. Every axis label and legend of a figure is made from these two registries
(:func:`label`, :meth:`Parameter.tex_legend`, :mod:`replicate.drawing.labels`).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

from .model import ParameterError, Params, check_number

#: Unknowns of the dimensionless BVP that a parameter can be traced through (fields of
#: :class:`replicate.model.Dimensionless`).
UNKNOWNS = ("lam", "c", "a_coat")


@dataclass(frozen=True)
class Parameter:
    """One physical parameter (a field of :class:`~replicate.model.Params`).

    Attributes:
        name: field name (``lambda0``).
        column_unit: unit suffix of its CSV column (``pN_per_nm``).
        unit: unit as displayed (``pN/nm``).
        symbol: plain-text symbol for legends and messages (``lambda0``).
        tex: TeX symbol for axis labels (``$\\lambda_0$``).
        description: one line for ``--help`` (with the unit).
        paper_range: (low, high) the paper's figures span (physical units).
        log: whether axes and grids over it are logarithmic.
        dome_side: +1 if the shape is a dome at high values, -1 at low values.
        unknown: the BVP unknown that carries it under tip-height control.
        to_unknown: the unknown's value for given parameters.
        from_unknown: parameters with this one set from a solved unknown's value.
        legend_format: format of a value in legends.
    """

    name: str
    column_unit: str
    unit: str
    symbol: str
    tex: str
    description: str
    paper_range: tuple[float, float]
    log: bool
    dome_side: int
    unknown: str
    to_unknown: Callable[[Params], float]
    from_unknown: Callable[[Params, float], Params]
    legend_format: str = "{:g}"

    @property
    def column(self) -> str:
        """CSV column name with its unit, e.g. ``lambda0_pN_per_nm``."""
        return f"{self.name}_{self.column_unit}"

    @property
    def label(self) -> str:
        """Axis label with its unit in mathtext, e.g. ``$\\lambda_0$ (pN/nm)``."""
        return f"{self.tex} ({tex_unit(self.unit)})"

    def legend(self, value: float) -> str:
        """Plain legend text ``symbol = value unit`` (series names in the CSVs, messages)."""
        return f"{self.symbol} = {self.legend_format.format(value)} {self.unit}"

    def tex_legend(self, value: float) -> str:
        """The same in mathtext for a figure, e.g. ``$\\kappa$ = 42 pN nm``."""
        return f"{self.tex} = {self.legend_format.format(value)} {tex_unit(self.unit)}"

    def value(self, params: Params) -> float:
        return float(getattr(params, self.name))


def tex_unit(unit: str) -> str:
    """A unit as mathtext for a figure: ``nm^2`` -> ``nm$^2$``, ``kBT`` -> ``$k_BT$``, others
    as they are (``pN/nm``, ``pN nm``, ``1/nm``)."""
    return unit.replace("^2", "$^2$").replace("kBT", "$k_BT$")


def _tension_from(p: Params, lam: float) -> Params:
    return p.with_(lambda0=p.tension_pN_per_nm(lam))


def _rigidity_from(p: Params, lam: float) -> Params:
    return p.with_(kappa=p.lambda0 * p.r0**2 / lam)


PARAMETERS: dict[str, Parameter] = {
    "lambda0": Parameter(
        "lambda0", "pN_per_nm", "pN/nm", "lambda0", r"$\lambda_0$",
        "Boundary tension lambda0 (pN/nm).", (0.001, 0.1), True, +1, "lam",
        lambda p: p.lambda_tilde, _tension_from),
    "kappa": Parameter(
        "kappa", "pN_nm", "pN nm", "kappa", r"$\kappa$",
        "Bending rigidity kappa = kappa_d (pN nm).", (21.0, 336.0), True, -1, "lam",
        lambda p: p.lambda_tilde, _rigidity_from),
    "d0": Parameter(
        "d0", "per_nm", "1/nm", "D0", r"$D_0$",
        "Coat spontaneous deviatoric curvature D0 (1/nm); C0 = D0 on the coat.",
        (0.01, 0.02), False, -1, "c",
        lambda p: p.r0 * p.d0, lambda p, c: p.with_(d0=c / p.r0)),
    "coat_area": Parameter(
        "coat_area", "nm2", "nm^2", "coat", r"$a_\mathrm{coat}$",
        "Area of the protein coat (nm^2).", (25000.0, 62832.0), False, -1, "a_coat",
        lambda p: p.coat_area / p.area_scale,
        lambda p, a: p.with_(coat_area=a * p.area_scale), "{:,.0f}"),
}

#: Names of the registered parameters, in a fixed order (CSV columns follow it).
NAMES: tuple[str, ...] = tuple(PARAMETERS)


@dataclass(frozen=True)
class Quantity:
    """A quantity a figure draws that is not a registered parameter.

    Attributes:
        key: its CSV column (``length_nm``) or, for a field of :class:`~replicate.model.Params`
            that is no column, the field name (``pole_offset``).
        words: what it is, in words ('' where the symbol says it: ``$E/\\kappa$``).
        tex: TeX symbol (``$l$``).
        unit: unit as displayed ('' for a pure number).
    """

    key: str
    words: str
    tex: str
    unit: str = ""

    @property
    def label(self) -> str:
        """Axis label: words, symbol and unit in mathtext, e.g. ``tube length $l$ (nm)``."""
        unit = f" ({tex_unit(self.unit)})" if self.unit else ""
        return " ".join(w for w in (self.words, self.tex) if w) + unit


QUANTITIES: dict[str, Quantity] = {q.key: q for q in (
    Quantity("length_nm", "tube length", "$l$", "nm"),
    Quantity("tip_height", "tip height", "$l$", "nm"),  # l where it is prescribed (pulling)
    Quantity("radius_nm", "tube radius", "$R$", "nm"),
    Quantity("energy_pN_nm", "bending energy", "$E$", "pN nm"),
    Quantity("energy_over_kappa", "", r"$E/\kappa$"),
    Quantity("grand_potential_pN_nm", "grand potential", "$G$", "pN nm"),
    Quantity("force_pN", "pole force", "$f$", "pN"),
    Quantity("landscape_kBT", "", r"$G_0(l) - G_0(\mathrm{dome})$", "kBT"),
    Quantity("barrier_kBT", "barrier", r"$\Delta G_0$", "kBT"),
    Quantity("r_nm", "", "$r$", "nm"),
    Quantity("z_nm", "", "$z$", "nm"),
    Quantity("arclength_nm", "arclength", "$s$", "nm"),
    Quantity("lambda_tilde", "", r"$\tilde\lambda_0 = \lambda_0 R_0^2/\kappa$"),
    Quantity("lambda_eff_pN_per_nm", "", r"$\lambda_\mathrm{eff} = \lambda + 2\kappa D_0^2$",
             "pN/nm"),
    Quantity("lambda0_over_kappa_d0sq", "", r"$\lambda_0/(\kappa D_0^2)$"),
    Quantity("sqrt_coat_area_times_d0", "", r"$\sqrt{a_\mathrm{coat}}\,D_0$"),
    Quantity("density_per_nm", "", "$p(l)$", "1/nm"),
    Quantity("tube_probability", "tube-side probability", r"$P(l > l_\mathrm{saddle})$"),
    Quantity("pole_offset", "pole radius", r"$r_\mathrm{pole}/R_0$"),
    Quantity("domain_area", "domain area", "$A$", "nm^2"),
    Quantity("sharpness", "coat-edge sharpness", "$g$"),
    Quantity("nodes", "final mesh", "", "nodes"),
)}


def label(key: str) -> str:
    """The axis label of a registered parameter (by name or CSV column) or quantity (by
    :attr:`Quantity.key`), in mathtext with its unit; KeyError for anything else."""
    by_column = {q.column: q for q in PARAMETERS.values()}
    q = PARAMETERS.get(key) or by_column.get(key) or QUANTITIES.get(key)
    if q is None:
        raise KeyError(f"no label registered for {key!r}")
    return q.label


def parameter(name: str) -> Parameter:
    """The registered parameter ``name``; ParameterError naming the allowed ones otherwise."""
    try:
        return PARAMETERS[name]
    except KeyError:
        raise ParameterError(
            f"param = {name!r} is unknown; allowed: {', '.join(NAMES)}") from None


def columns(p: Params) -> dict[str, float]:
    """The registered parameters of a state as CSV columns with units."""
    return {q.column: q.value(p) for q in PARAMETERS.values()}


def value_range(name: str, lo: float | None = None, hi: float | None = None,
                base: Params | None = None, ends: Sequence[str] = ("low", "high")
                ) -> tuple[float, float]:
    """The range [lo, hi] of parameter ``name`` (its paper range where an end is not given),
    checked once for every command and the library: each end a finite number > 0, lo < hi,
    and with ``base`` both ends allowed values of the parameter at the other parameters of
    ``base`` (a coat area must fit in the domain). ``ends`` names the two ends in the
    :class:`ParameterError` (the options, e.g. ``("--from", "--to")``)."""
    q = parameter(name)
    values = (q.paper_range[0] if lo is None else lo, q.paper_range[1] if hi is None else hi)
    low, high = (check_number(end, v, 0.0, low_open=True, unit=q.unit)
                 for end, v in zip(ends, values, strict=True))
    if not low < high:
        raise ParameterError(f"{'/'.join(ends)} = {low:g}, {high:g} {q.unit}: the low end must "
                             "be below the high end")
    for end, v in zip(ends, (low, high), strict=True) if base is not None else ():
        try:
            base.with_(**{name: v})
        except ParameterError as exc:
            raise ParameterError(f"{end}: {exc}") from None
    return low, high
