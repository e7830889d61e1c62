"""The continuation core: natural sweeps, tracing through folds by height control, and the
analysis of traced curves (folds, steepest point, Maxwell point, stability).

It knows nothing of membranes: a problem plugs in through the small protocol of
:class:`~replicate.continuation.problem.Problem` (see :mod:`replicate.membrane`).
"""

from .analysis import (
    CurveAnalysis,
    Fold,
    Transition,
    analyse,
    known_folds,
    segment_at,
    steepest_point,
)
from .problem import Problem
from .stepping import StepSize
from .sweep import MIN_STEP_FRACTION, SweepPoint, sweep
from .trace import Branch, Point, march, trace

__all__ = [
    "MIN_STEP_FRACTION", "Branch", "CurveAnalysis", "Fold", "Point", "Problem", "StepSize",
    "SweepPoint", "Transition", "analyse", "known_folds", "march", "segment_at",
    "steepest_point", "sweep", "trace",
]
