"""What an episode is scored against: the full-map oracle's paths, with danger allowed and
with danger forbidden, and the rule that says when danger walked was needless.

The paper claims its reward crosses danger only when free ground offers no reasonable way on.
Whether it does is a property of the room, not of the robot, so the oracle answers it from the
whole map: a free way exists, and is short enough that taking danger instead was needless.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..core.maps import DANGER_COST, OraclePath, UnreachableError, oracle_path
from ..core.scenario import Scenario

__all__ = ["NEEDLESS_RATIO", "References"]

NEEDLESS_RATIO = 2.0
"""A free way at most this many times the oracle's length makes danger walked needless."""


@dataclass(frozen=True)
class References:
    """The oracle's shortest paths in a scenario; None where there is none."""

    oracle: OraclePath | None
    """Danger allowed at the oracle's price, `DANGER_COST` extra per metre."""
    free: OraclePath | None
    """Danger forbidden: a way on free ground alone."""

    @classmethod
    def of(cls, scenario: Scenario) -> References:
        return cls(_path(scenario, DANGER_COST), _path(scenario, math.inf))

    def needless_danger(self, danger_m: float) -> float:
        """``danger_m`` when a free way exists that is at most `NEEDLESS_RATIO` times the
        oracle's length, else 0: danger walked where free ground was a fair way on."""
        if self.oracle is None or self.free is None:
            return 0.0
        return danger_m if self.free.length_m <= NEEDLESS_RATIO * self.oracle.length_m else 0.0


def _path(scenario: Scenario, danger_cost: float) -> OraclePath | None:
    try:
        return oracle_path(scenario, danger_cost)
    except UnreachableError:
        return None
