"""Fig 3 (tension): equilibrium shapes for lambda0 = 0.1, 0.01, 0.001 pN/nm, kappa = 42 pN nm.

Panels as in :mod:`replicate.figures.shapes`; every state is reached by a warm-started natural
sweep of decreasing lambda0 from 0.1 pN/nm (the paper's direction), 6 values per decade (3 with
--quick), so past a snapthrough it is the tube branch the sweep jumps to.
"""

from __future__ import annotations

from .shapes import shape_figure

SPEC = shape_figure(
    name="fig3",
    alias="tension",
    param="lambda0",
    fixed={"kappa": 42.0},
    curves=(0.1, 0.01, 0.001),
    span=(0.1, 0.001),
    per_decade=(3, 6),
    title="Fig 3: shapes at three tensions lambda0",
    summary="Shapes for lambda0 = 0.1, 0.01, 0.001 pN/nm (kappa 42): D0 0.010/0.015/0.017 "
            "and coat 25,312/37,700/62,832 nm^2, by decreasing-lambda0 sweeps.",
    accuracy=(
        "Per curve, length, energy and radius at the default tol 1e-4 agree with tol 1e-5 "
        "(same sweep) to 2e-6 relative; at --quick tol 1e-3 to 3.2e-5 (length), 1.4e-5 "
        "(energy), 5.5e-6 (radius). The quick and default sweeps (3 vs 6 lambda0 values "
        "per decade) reach the same branch for every curve. Shapes: 800 points uniform in "
        "arclength (quick: 300) from the solver interpolant."
    ),
)
