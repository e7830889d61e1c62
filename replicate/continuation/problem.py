"""What the continuation core needs to know of a problem: a small protocol.

A :class:`Problem` is a one-parameter family of equilibria ``F(state, value) = 0`` whose states
also have a scalar *height* that grows monotonically along the solution curve, through its
folds (for the membrane: the tip height; the snapthrough is a fold of the parameter, not of
the height). The core traces, sweeps and analyses such families without knowing what a state
is; :mod:`replicate.membrane` implements the protocol for the membrane BVP.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Protocol, TypeVar

#: A converged state of the problem (opaque to the core).
State = TypeVar("State")


class Problem(Protocol[State]):
    """A one-parameter family of equilibria, as the continuation core sees it.

    Attributes:
        errors: exception types a failed solve raises (the core catches only these).
        dome_side: +1 if the states of smallest height (where a trace starts) lie at the high
            end of the parameter range, -1 if at the low end.
    """

    errors: tuple[type[Exception], ...]
    dome_side: int

    def solve(self, value: float, guess: Any = None) -> State:
        """The equilibrium at parameter ``value``, warm from ``guess`` (a state or a guess
        from :meth:`predict`) when given, else cold."""
        ...

    def step(self, state: State, value: float) -> State:
        """One warm step of a natural sweep from ``state`` to ``value``; may be cheaper than
        :meth:`solve` and fail fast past a fold."""
        ...

    def solve_at_height(self, height: float, guess: Any) -> State:
        """The equilibrium of prescribed ``height``, the parameter solved for (starting from
        the guess's)."""
        ...

    def predict(self, previous: State | None, last: State, height: float) -> Any:
        """A starting guess for :meth:`solve_at_height` at ``height`` from the last one or
        two points of a curve (``previous`` is None at the first step)."""
        ...

    def effort(self, last: State, state: State) -> float:
        """Optional: the work of the step from ``last`` to ``state`` (1: none beyond what
        ``last`` needed); a laboured step stops the next one growing
        (:data:`replicate.continuation.stepping.EASY`). Without it every step counts as easy."""
        ...

    def predict_from(self, states: Sequence[State], height: float) -> Any:
        """Optional: a starting guess at ``height`` from the last (up to three, last one
        last) points of a curve; without it the core uses :meth:`predict`."""
        ...

    def value(self, state: State) -> float:
        """The parameter value of a state."""
        ...

    def height(self, state: State) -> float:
        """The height of a state (the coordinate along the curve)."""
        ...

    def potential(self, state: State) -> float:
        """The potential whose equality on two stable branches is the Maxwell point."""
        ...

    def failure(self, state: State, reason: str) -> Exception:
        """The error (one of :attr:`errors`) that reports ``reason`` at ``state``."""
        ...

    def describe(self, error: Exception) -> str:
        """One line for a failed solve: where (the parameter value) and why."""
        ...

    def fold(self, points: Sequence[Any]) -> tuple[State, int]:
        """Optional: the fold next to the middle one of three consecutive curve points (an
        extremum of the parameter), solved exactly to the problem's accuracy, and the number
        of solves it took. Without it the core refines folds by a bounded search in height
        (:func:`replicate.continuation.analysis.refine_fold`)."""
        ...

    def stability(self, state: State, neighbours: Sequence[State]) -> float:
        """Smallest eigenvalue of the second variation at ``state`` (negative: unstable);
        ``neighbours``: the states either side on the curve."""
        ...
