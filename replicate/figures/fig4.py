"""Fig 4 (rigidity): equilibrium shapes for kappa = 21, 42, 168 pN nm at lambda0 = 0.01 pN/nm.

Panels as in :mod:`replicate.figures.shapes`; each state is reached by a warm-started natural
sweep of increasing kappa from 21 pN nm, 10 values per decade (4 with --quick).
"""

from __future__ import annotations

from .shapes import shape_figure

SPEC = shape_figure(
    name="fig4",
    alias="rigidity",
    param="kappa",
    fixed={"lambda0": 0.01},
    curves=(21.0, 42.0, 168.0),
    span=(21.0, 168.0),
    per_decade=(4, 10),
    title="Fig 4: shapes at three rigidities kappa",
    summary="Shapes for kappa = 21, 42, 168 pN nm (lambda0 0.01): D0 0.010/0.015/0.017 and "
            "coat 25,312/37,700/62,832 nm^2, by increasing-kappa sweeps.",
    accuracy=(
        "Per curve, length, energy and radius at the default tol 1e-4 agree with tol 1e-5 "
        "(same sweep) to 2e-6 relative; at --quick tol 1e-3 to 2.2e-5 (length), 1.4e-5 "
        "(energy), 3.5e-6 (radius). The quick and default sweeps (4 vs 10 kappa values "
        "per decade) reach the same branch for every curve. Shapes: 800 points uniform in "
        "arclength (quick: 300) from the solver interpolant."
    ),
)
