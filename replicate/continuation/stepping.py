"""The adaptive step controller every stepping loop uses: shrink on failure, grow on success."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

#: A step whose effort (:meth:`replicate.continuation.Problem.effort`) is at most EASY lets the
#: next one grow; above HARD the next one shrinks. For the membrane the effort is the nodes the
#: solve ended with over those of the state it started from: a converged step of a trace needs
#: <= 1.1x; one that refined its mesh 2-7x laboured (its Newton iteration went far from the
#: guess first) and costs 5-20x an easy step, and a longer one would fail.
EASY, HARD = 1.25, 2.0

#: After each success the bound a failure set (``StepSize.recall``) grows by this factor.
RELAX = 1.05


@dataclass
class StepSize:
    """An adaptive step (its sign is the direction).

    Attributes:
        size: the current step.
        minimum: below this magnitude a failed step gives up (:meth:`failed` returns False).
        maximum: the magnitude a step may grow to.
        grow: factor after a success; shrink: factor after a failure.
        recall: with it, a step grows to at most ``recall`` times the last one that failed,
            a bound that itself grows by :data:`RELAX` after each success (None: no bound).
    """

    size: float
    minimum: float
    maximum: float = math.inf
    grow: float = 1.3
    shrink: float = 0.5
    recall: float | None = None
    _failed_at: float = field(default=math.inf, repr=False)

    def succeeded(self, effort: float = 1.0) -> None:
        """Grow the step (up to ``maximum``) after an easy success; keep it after a laboured
        one (``effort`` above :data:`EASY`), shrink it after a hard one (above :data:`HARD`).
        ``effort`` is the problem's measure of a solve's work (1: no more than its guess's)."""
        factor = self.grow if effort <= EASY else self.shrink if effort > HARD else 1.0
        bound = self.maximum
        if self.recall is not None:
            bound = min(bound, self.recall * self._failed_at)
            self._failed_at *= RELAX
        size = abs(self.size) * factor
        self.size = math.copysign(min(size, max(bound, abs(self.size))), self.size)

    def failed(self) -> bool:
        """Shrink the step; False once it is below ``minimum`` (give up)."""
        self._failed_at = abs(self.size)
        self.size *= self.shrink
        return abs(self.size) >= self.minimum
