"""The fold system: one fold of the membrane BVP and how it is solved.

A fold of the one-parameter curves in ``p1`` solves the *extended BVP* (the membrane BVP, its
linearisation along a null vector v with v_z(0) = 1, ``p1`` unknown: :mod:`.extended`); a
fold point, guesses combined from earlier ones and the fold at a given value of either
parameter (:mod:`.points`); a fold of a traced curve solved from the three points around it
and then tight at its tip height (:mod:`.refine`). This package sits below the membrane
family (:mod:`replicate.membrane` refines its folds with :mod:`.refine`) and below the fold
curves built from it (:mod:`replicate.foldcurve`). Derivation: docs/foldcurve.md.
"""

from .extended import Arclength, ExtendedProblem, ExtendedResult, solve_extended
from .points import FoldPoint, Pair, fold_at_value

__all__ = ["Arclength", "ExtendedProblem", "ExtendedResult", "FoldPoint", "Pair",
           "fold_at_value", "solve_extended"]
