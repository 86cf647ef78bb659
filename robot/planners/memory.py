"""Short memories: where obstacles were seen, for steps beside what the camera sees now, and
where the robot has walked, for the reward file to price.

The camera looks ahead; an obstacle the robot passes leaves the view before it leaves the
robot's side. The paper's rectifier (sec. 3.3) informs the robot of such lateral obstacles;
here the floor points of recently seen obstacle cells are kept in the odometry frame, and a
step whose end comes within the robot's radius of one is refused. A cell's point is the
inner edge of its obstacle (`robot.core.view_geometry.obstacle_edges`: packed against the side
of its more obstacle-laden neighbour, the vision's expansion taken off), not the cell's
middle, which for a cell half obstacle lies 5 cm inside the free part.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field

import numpy as np

from ..core.arrays import FloatArray
from ..core.grid import SHAPE, ViewGrid
from ..core.motion import Move
from ..core.nao import NAO
from ..core.view_geometry import Rows, cell_ground_points, edge_points, reach_rows

__all__ = ["ObstacleMemory", "PathMemory"]


@dataclass
class ObstacleMemory:
    frames: int = 8  # decisions remembered
    threshold: float = 0.5  # obstacle fraction that puts a cell's points in memory
    # the body's radius from an obstacle's edge where it lies (the vision's expansion, 3-3.5
    # cm near the robot, taken off), and 1 cm for what the point does not measure: it lies at
    # its cell's middle distance ahead (a box's corner is nearer), carried through up to
    # `frames` steps of odometry
    clearance: float = NAO.radius + 0.01
    _points: deque[FloatArray] = field(default_factory=deque, repr=False)
    _all: FloatArray = field(default_factory=lambda: np.zeros((0, 2)), repr=False)
    """`_points` as one array, for `safe`"""

    def reset(self) -> None:
        self._points.clear()
        self._all = np.zeros((0, 2))

    def see(self, grid: ViewGrid, x: float, y: float, yaw: float,
            reach: Rows | None = None) -> None:
        """Remember this view's obstacle cells (the inner edges of their obstacle); ``reach``
        is the view's `reach_rows` when the caller has measured it already."""
        obstacle = grid.obstacle.tolist()
        if reach is None:
            reach = reach_rows(obstacle, grid.expansion)
        local = edge_points(obstacle, reach, self.threshold)
        if local:
            c, s = math.cos(yaw), math.sin(yaw)
            self._points.append(np.array(local) @ np.array([[c, s], [-s, c]])
                                + np.array([x, y]))
        else:
            self._points.append(np.zeros((0, 2)))
        while len(self._points) > self.frames:
            self._points.popleft()
        self._all = np.concatenate(list(self._points))

    def safe(self, decision: Move, x: float, y: float, yaw: float) -> bool:
        """Whether the step's end (and its middle) keeps the robot clear of remembered points."""
        points = self._all
        if not len(points) or not (decision.forward or decision.left):
            return True
        c, s = math.cos(yaw), math.sin(yaw)
        ends_x, ends_y = [], []  # the step's middle and end
        for fraction in (0.5, 1.0):
            fx, fy = decision.forward * fraction, decision.left * fraction
            ends_x.append(x + c * fx - s * fy)
            ends_y.append(y + s * fx + c * fy)
        gaps = np.hypot(points[:, 0, None] - ends_x, points[:, 1, None] - ends_y)
        return bool(gaps.min() >= self.clearance)


@dataclass
class PathMemory:
    """Where the robot has walked, so the reward file can price ground it keeps returning to.

    The odometry position of every decision is kept for the episode. A cell's ``visited`` is
    1 where its floor point lies on an earlier position, falling linearly to 0 at ``radius``.
    Positions within ``radius`` of where the robot stands now are left out: that is where it
    is, not where it has been (turning on the spot adds no walked ground).
    """

    radius: float = 0.15
    # the positions so far are the first `_count` rows; the array doubles when full
    _walked: FloatArray = field(default_factory=lambda: np.empty((64, 2)), repr=False)
    _count: int = field(default=0, repr=False)
    _centres: FloatArray = field(default_factory=lambda: cell_ground_points().reshape(-1, 2),
                                 repr=False)  # (25, 2), the cells row by row

    def visited(self, x: float, y: float, yaw: float) -> FloatArray:
        """(5, 5) in [0, 1]: how near each cell of this view is to ground walked before;
        then this position joins the walked ground."""
        count = self._count
        out = None
        if count:
            walked = self._walked[:count]
            walked = walked[np.hypot(walked[:, 0] - x, walked[:, 1] - y) >= self.radius]
            if len(walked):
                c, s = math.cos(yaw), math.sin(yaw)
                cells = self._centres @ np.array([[c, s], [-s, c]]) + (x, y)
                nearest = np.hypot(cells[:, 0, None] - walked[:, 0],
                                   cells[:, 1, None] - walked[:, 1]).min(axis=1)
                # a distance is never negative: 1 - nearest / radius is at most 1
                out = np.maximum(1 - nearest / self.radius, 0.0).reshape(SHAPE)
        if count == len(self._walked):
            self._walked = np.concatenate([self._walked, np.empty_like(self._walked)])
        self._walked[count] = x, y
        self._count = count + 1
        return np.zeros(SHAPE) if out is None else out
