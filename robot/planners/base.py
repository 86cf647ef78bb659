"""What every planner shares: what it sees, what it decides, and the sub-target of Fig. 9.

A planner sees the 5x5 view grid, its own pose as odometry estimates it and the goal in the
same frame (the start pose's frame: x forward, y left). It returns a `Move`, an
omnidirectional move in its own frame like NAOqi's ``moveTo(x, y, theta)``. It never touches
the simulator.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol

from ..core.angles import wrap_angle
from ..core.grid import ViewGrid
from ..core.motion import Move

__all__ = ["LateralGuard", "Observation", "Planner", "border_cells",
           "goal_bearing", "subtarget_cell", "target_visible"]

@dataclass(frozen=True)
class Observation:
    grid: ViewGrid
    x: float
    y: float
    yaw: float
    goal_x: float
    goal_y: float


class Planner(Protocol):
    name: str

    def reset(self) -> None:
        """Forget everything about the previous episode."""
        ...

    def decide(self, observation: Observation) -> Move: ...


@dataclass
class LateralGuard:
    """The paper's rectifier for lateral obstacles (sec. 3.3), as memory of what left the view.

    An obstacle seen in the near rows at one side is beside the robot a step or two later,
    where the camera no longer sees it; for ``steps`` decisions after, no turn goes that way.
    """

    steps: int = 4
    threshold: float = 0.1
    first_row: int = 3  # rows from this one to the nearest are watched
    _left: int = 0
    _right: int = 0

    def reset(self) -> None:
        self._left = self._right = 0

    def limit(self, grid: ViewGrid, heading: float) -> float:
        """``heading``, with turns towards a remembered lateral obstacle removed."""
        near = grid.obstacle[self.first_row:].tolist()  # a few numbers: plain floats are quicker
        self._left = self.steps if max(v for row in near for v in row[:2]) > self.threshold \
            else max(self._left - 1, 0)
        self._right = self.steps if max(v for row in near for v in row[3:]) > self.threshold \
            else max(self._right - 1, 0)
        if heading > 0 and self._left and not self._right:
            return 0.0
        if heading < 0 and self._right and not self._left:
            return 0.0
        return heading


def goal_bearing(o: Observation) -> float:
    """The goal's direction relative to the robot's heading, in [-pi, pi), positive left."""
    return wrap_angle(math.atan2(o.goal_y - o.y, o.goal_x - o.x) - o.yaw)


def target_visible(grid: ViewGrid, threshold: float) -> bool:
    return bool(grid.target.max() > threshold)  # the method: np.max's wrapper costs more


def _boundaries() -> list[float]:
    """Angles (from the robot's right, as the authors measure) where the ray towards the goal
    crosses from one border cell of the view to the next (NOTES sec. 4)."""
    right = [math.atan2(v, 2.0) for v in (1.5, 2.5, 3.5, 4.5)]
    top = [math.atan2(5.0, u) for u in (1.5, 0.5)]
    half = right + top
    return half + [math.pi - a for a in reversed(half)]


_BOUNDARIES = _boundaries()
_BORDER = [(4, 4), (3, 4), (2, 4), (1, 4), (0, 4), (0, 3), (0, 2), (0, 1), (0, 0), (1, 0),
           (2, 0), (3, 0), (4, 0)]


def border_cells() -> list[tuple[int, int]]:
    """The view's border cells from the near right, over the far row, to the near left."""
    return list(_BORDER)


def subtarget_cell(bearing: float) -> tuple[int, int]:
    """The border cell (row, col) the ray towards the goal leaves the view through (Fig. 9).

    A goal behind the robot maps to the near cell on its side.
    """
    # the authors' convention: pi/2 straight ahead; with bearing in [-pi, pi) the angle lies in
    # [-pi/2, 3pi/2), so a goal behind falls below the first or above the last boundary
    angle = bearing + math.pi / 2
    return _BORDER[sum(1 for b in _BOUNDARIES if angle >= b)]

