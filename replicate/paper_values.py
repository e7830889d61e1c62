"""Values the paper states that several figures use as settings (the claims they are judged
against are :mod:`replicate.claims_catalog`'s; the two coincide for these brackets).

At coat 37,700 nm^2 and D0 0.015 1/nm (paper Fig 6): the tube forms on decreasing lambda0 at
kappa 168 pN nm between the ends of :data:`LAMBDA0_BRACKET` (pN/nm), and on increasing kappa at
lambda0 0.01 pN/nm between the ends of :data:`KAPPA_BRACKET` (pN nm).
"""

from __future__ import annotations

#: The paper's bracket of the transition in lambda0 (pN/nm) at kappa 168 pN nm.
LAMBDA0_BRACKET = (0.017, 0.023)
#: The paper's bracket of the transition in kappa (pN nm) at lambda0 0.01 pN/nm.
KAPPA_BRACKET = (77.7, 88.2)
