"""The numbers the paper states, in one place, each with the lines of its LaTeX source.

A. Mahapatra & P. Rangamani, "Formation of protein-mediated tubes is governed by a snapthrough
transition" (arXiv 2206.03652). Line numbers refer to ``paper.tex`` (the source the project
read; it is not part of the repository: ``docs/paper_claims.md`` says where it lives). Only
what the text states is here; where the paper leaves a parameter unstated, the figure modules
and the claims catalogue say which value the project chose and why.

Units: kappa pN nm, lambda0 pN/nm, D0 1/nm, areas nm^2, lengths nm, energies pN nm.
"""

from __future__ import annotations

#: The dome-to-cylinder transition on decreasing lambda0 lies between these tensions (pN/nm),
#: paper.tex:376; coat 37,700 nm^2 and D0 0.015 1/nm (:322); kappa is not stated (:375).
LAMBDA0_BRACKET = (0.017, 0.023)
#: The transition on increasing kappa lies between these rigidities (pN nm), paper.tex:382;
#: "snapthrough occurs for lambda0 = 0.01" (caption, :324).
KAPPA_BRACKET = (77.7, 88.2)
#: The tube lengths (nm) around which the l-scaling curves change nature, paper.tex:313 and :370
#: (Fig 5 (b, c)); :367 says "around 200 nm" for (b).
REGIME_CHANGE_LENGTH_NM = (150.0, 200.0)
#: Fig 8's largest bending energies (pN nm): "as high as 3000" in the lambda0-kappa plane (at
#: kappa 336), "around 1000" in the other two planes, paper.tex:389.
FIG8_MAX_ENERGY_PN_NM = {"lambda0_kappa": 3000.0, "coat_area_d0": 1000.0, "lambda0_d0": 1000.0}
#: kappa = 42 pN nm is "roughly 10 k_BT" (caption of Fig 3, paper.tex:297).
KAPPA_42_IN_KBT = 10.0

#: Table 2 (paper.tex:136-140): the parameter ranges, (low, high).
TABLE2_RANGES = {
    "c0_per_nm": (0.01, 0.02),
    "d0_per_nm": (0.01, 0.02),
    "kappa_pN_nm": (21.0, 336.0),
    "lambda0_pN_per_nm": (0.001, 0.1),
    "coat_area_nm2": (2.5e4, 5e4),
}
#: The membrane patch (nm^2), paper.tex:258.
DOMAIN_AREA_NM2 = 1e6

__all__ = ["LAMBDA0_BRACKET", "KAPPA_BRACKET", "REGIME_CHANGE_LENGTH_NM", "FIG8_MAX_ENERGY_PN_NM",
           "KAPPA_42_IN_KBT", "TABLE2_RANGES", "DOMAIN_AREA_NM2"]
