"""The move a planner decides and the walk executes, like NAOqi's ``moveTo(x, y, theta)``.

One type on both sides, so nothing is lost or renamed between deciding and walking.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = ["STEP", "Move"]

STEP = 0.1
"""Metres walked per decision in the authors' runs (NOTES.md section 6)."""


@dataclass(frozen=True)
class Move:
    """A move in the robot's frame: ``forward`` and ``left`` in metres, ``turn`` in radians
    (positive turns left)."""

    forward: float
    left: float
    turn: float

    @classmethod
    def towards(cls, heading: float, step: float = STEP, *, careful: bool = False) -> Move:
        """Turn to face ``heading`` and walk along it: the authors'
        ``moveTo(step cos(phi), step sin(phi), phi)``.

        ``careful`` shortens the step to ``step * cos(phi)`` (none beyond 90 degrees): the
        camera looks ahead, so a sharp turn first looks where it will go before walking there.
        """
        if careful:
            step *= max(0.0, math.cos(heading))
        return cls(step * math.cos(heading), step * math.sin(heading), heading)

    @property
    def heading(self) -> float:
        """The direction of the translation (0 straight ahead, positive to the left)."""
        return math.atan2(self.left, self.forward) if (self.left or self.forward) else 0.0

    @property
    def distance(self) -> float:
        """The length of the translation in metres."""
        return math.hypot(self.forward, self.left)
