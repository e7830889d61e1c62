"""Every text a figure shows about a quantity, from the registries of
:mod:`replicate.parameters`: axis labels (:func:`label`), legend entries of a parameter value
(:func:`value`), plain registry text turned into mathtext (:func:`tex`, for the series names the
CSVs hold, ``kappa = 42 pN nm``), and the line of a title that says what is fixed
(:func:`fixed`).
"""

from __future__ import annotations

import re
from collections.abc import Mapping

from ..parameters import PARAMETERS, label, parameter, tex_unit

__all__ = ["label", "value", "tex", "fixed", "PLAIN_SYMBOLS"]

#: Plain-text symbols of the CSVs and messages and their mathtext: the registered parameters'
#: (``lambda0`` -> ``$\lambda_0$``) and the few other symbols series names use.
PLAIN_SYMBOLS: dict[str, str] = {
    **{q.symbol: q.tex for q in PARAMETERS.values() if q.symbol != "coat"},
    "lambda_eff": r"$\lambda_\mathrm{eff}$",
    "lambda_tube": r"$\lambda_\mathrm{tube}$",
    "f_L": "$f_L$",
    "R0": "$R_0$",
}

_SYMBOL = re.compile(r"(?<![\w$\\])(" + "|".join(map(re.escape, sorted(
    PLAIN_SYMBOLS, key=len, reverse=True))) + r")(?![\w$])")
_COAT = re.compile(r"(?<![\w$])coat(?= =)")


def value(name: str, v: float) -> str:
    """``$\\kappa$ = 42 pN nm``: parameter ``name`` at ``v`` in mathtext with its unit."""
    return parameter(name).tex_legend(v)


def tex(text: str) -> str:
    """Plain registry text in mathtext: each plain symbol of :data:`PLAIN_SYMBOLS` (outside
    ``$...$``) becomes its TeX, ``coat =`` the coat area's, ``nm^2`` and ``kBT`` their TeX
    units; ``kappa = 42 pN nm`` -> ``$\\kappa$ = 42 pN nm``. Text already in mathtext is left
    as it is."""
    parts = re.split(r"(\$[^$]*\$)", text)
    for i in range(0, len(parts), 2):  # the even parts are outside math
        s = _SYMBOL.sub(lambda m: PLAIN_SYMBOLS[m.group(1)], parts[i])
        parts[i] = tex_unit(_COAT.sub(lambda _: PARAMETERS["coat_area"].tex, s))
    return "".join(parts)


def fixed(values: Mapping[str, float], model: str | None = None) -> str:
    """What a figure holds fixed, for its title: ``$\\kappa$ = 42 pN nm, $D_0$ = 0.015 1/nm
    (published model)``; ``values``: parameter name -> value (registry units)."""
    text = ", ".join(value(k, v) for k, v in values.items())
    return text + (f" ({model} model)" if model else "")
