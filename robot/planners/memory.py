"""Short memory of where obstacles were seen, for steps beside what the camera sees now.

The camera looks ahead; an obstacle the robot passes leaves the view before it leaves the
robot's side. The paper's rectifier (sec. 3.3) informs the robot of such lateral obstacles;
here the floor points of recently seen obstacle cells are kept in the odometry frame, and a
step whose end comes within the robot's radius of one is refused.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field

import numpy as np

from ..core.arrays import FloatArray
from ..core.grid import ViewGrid
from ..core.motion import Move
from ..core.nao import NAO
from ..core.view_geometry import cell_ground_points

__all__ = ["ObstacleMemory"]


@dataclass
class ObstacleMemory:
    frames: int = 8  # decisions remembered
    threshold: float = 0.5  # obstacle fraction that puts a cell's points in memory
    clearance: float = NAO.radius + 0.02
    _points: deque[FloatArray] = field(default_factory=deque, repr=False)
    _centres: FloatArray = field(default_factory=cell_ground_points, repr=False)

    def reset(self) -> None:
        self._points.clear()

    def see(self, grid: ViewGrid, x: float, y: float, yaw: float) -> None:
        """Remember this view's obstacle cells (their centres on the floor)."""
        obstacle = grid.obstacle
        local = self._centres[obstacle >= self.threshold]
        c, s = math.cos(yaw), math.sin(yaw)
        world = local @ np.array([[c, s], [-s, c]]) + np.array([x, y])
        self._points.append(world)
        while len(self._points) > self.frames:
            self._points.popleft()

    def safe(self, decision: Move, x: float, y: float, yaw: float) -> bool:
        """Whether the step's end (and its middle) keeps the robot clear of remembered points."""
        points = np.concatenate(list(self._points)) if self._points else np.zeros((0, 2))
        if not len(points) or not (decision.forward or decision.left):
            return True
        c, s = math.cos(yaw), math.sin(yaw)
        for fraction in (0.5, 1.0):
            fx, fy = decision.forward * fraction, decision.left * fraction
            end = np.array([x + c * fx - s * fy, y + s * fx + c * fy])
            if np.min(np.hypot(*(points - end).T)) < self.clearance:
                return False
        return True
