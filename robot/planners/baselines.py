"""Baselines that give the paper's planners a scale: an oracle that knows the whole map, and
Bug2, the classic for unknown environments.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field

import numpy as np

from ..core.arrays import FloatArray
from ..core.maps import DANGER_COST, UnreachableError, oracle_path
from ..core.motion import STEP, Move
from ..core.nao import NAO
from ..core.scenario import Scenario
from .base import Observation, goal_bearing

__all__ = ["AStarOracle", "Bug2"]


@dataclass
class AStarOracle:
    """``astar-oracle``: follows the full-map A* path with a danger cost (pure pursuit).

    It ignores the view: it is the path-length reference, not an honest planner. The path is
    kept in the start pose's frame, the frame of the odometry it is given.
    """

    scenario: Scenario
    danger_cost: float = DANGER_COST
    clearance: float = 0.06  # kept from obstacles beyond the robot's radius
    lookahead: float = 0.15
    step: float = STEP
    name: str = "astar-oracle"
    path: FloatArray = field(init=False, repr=False)
    _progress: int = 0

    def __post_init__(self) -> None:
        try:
            world = oracle_path(self.scenario, self.danger_cost,
                                robot_radius=NAO.radius + self.clearance).points
        except UnreachableError:  # a passage narrower than the margin: plan without it
            world = oracle_path(self.scenario, self.danger_cost).points
        s = self.scenario.start
        c, sn = math.cos(s.yaw), math.sin(s.yaw)
        d = _resample(world, 0.02) - np.array([s.x, s.y])
        self.path = np.stack([c * d[:, 0] + sn * d[:, 1], -sn * d[:, 0] + c * d[:, 1]], axis=1)

    def reset(self) -> None:
        self._progress = 0

    def decide(self, observation: Observation) -> Move:
        here = np.array([observation.x, observation.y])
        ahead = self.path[self._progress:]
        self._progress += int(np.argmin(np.linalg.norm(ahead - here, axis=1)))
        aim = self.path[min(self._progress + round(self.lookahead / 0.02), len(self.path) - 1)]
        bearing = math.atan2(aim[1] - here[1], aim[0] - here[0]) - observation.yaw
        bearing = math.atan2(math.sin(bearing), math.cos(bearing))
        distance = float(np.linalg.norm(aim - here))
        return Move.towards(bearing, min(self.step, distance))


def _resample(points: FloatArray, spacing: float) -> FloatArray:
    """The polyline through ``points`` with a point every ``spacing`` metres."""
    out = [points[0]]
    for a, b in itertools.pairwise(points):
        n = max(1, math.ceil(float(np.linalg.norm(b - a)) / spacing))
        out.extend(a + (b - a) * (k / n) for k in range(1, n + 1))
    return np.array(out)


_FRONT = (slice(3, 5), slice(1, 4))  # the near rows the robot's body will cross
_RIGHT = (slice(2, 5), slice(3, 5))


@dataclass
class Bug2:
    """``bug2``: head for the goal along the start-goal line; at an obstacle, follow its
    boundary keeping it on the right, and leave where the line is met again nearer the goal.

    With a camera that sees only ahead, "keeping it on the right" means keeping it in the right
    columns of the view, and turning right to look for it when it disappears. Danger is
    invisible to it, as to any planner that knows only obstacles.
    """

    blocked: float = 0.15  # obstacle fraction that makes a cell blocked
    line_tolerance: float = 0.1
    turn: float = 0.4
    step: float = STEP
    name: str = "bug2"
    _following: bool = False
    _hit_distance: float = math.inf
    _start: tuple[float, float] | None = None

    def reset(self) -> None:
        self._following, self._hit_distance, self._start = False, math.inf, None

    def decide(self, observation: Observation) -> Move:
        o = observation
        if self._start is None:
            self._start = (o.x, o.y)
        front = bool((o.grid.obstacle[_FRONT] > self.blocked).any())
        right = bool((o.grid.obstacle[_RIGHT] > self.blocked).any())
        distance = math.hypot(o.goal_x - o.x, o.goal_y - o.y)
        if not self._following:
            if front:
                self._following, self._hit_distance = True, distance
                return Move(0.0, 0.0, self.turn)
            bearing = goal_bearing(o)
            return Move.towards(max(-self.turn, min(self.turn, bearing)), self.step,
                                careful=True)
        if self._on_line(o) and distance < self._hit_distance - self.line_tolerance:
            self._following = False
            return Move(0.0, 0.0, max(-self.turn, min(self.turn, goal_bearing(o))))
        if front:
            return Move(0.0, 0.0, self.turn)
        if not right:
            return Move.towards(-self.turn, self.step / 2, careful=True)
        return Move(self.step, 0.0, 0.0)

    def _on_line(self, o: Observation) -> bool:
        assert self._start is not None
        sx, sy = self._start
        gx, gy = o.goal_x - sx, o.goal_y - sy
        norm = math.hypot(gx, gy) or 1.0
        return abs(gx * (o.y - sy) - gy * (o.x - sx)) / norm < self.line_tolerance
