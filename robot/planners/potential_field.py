"""The fuzzy synthetic potential field (paper sec. 3.1, eqs. 16-24).

The goal attracts, every cell repels in proportion to its obstacle fraction (the fuzzy mu of
eqs. 20-21), with inverse-square magnitudes; the rectifier adds 1 to the attraction's
denominator so the goal cannot drown the obstacles when it is near (eq. 24). Cells sit where
the camera sees them on the floor. Known limit: a symmetric obstacle straight ahead is a local
minimum.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..core.arrays import FloatArray
from ..core.motion import STEP, Move
from ..core.view_geometry import cell_ground_points
from .base import Observation

__all__ = ["PotentialField"]


@dataclass
class PotentialField:
    """``potential-field``: heading along the total force, turns limited to ``max_turn``."""

    attraction: float = 1.0  # k_a
    repulsion: float = 0.02  # k_d
    rectifier: float = 1.0  # added to |r_goal|^3 (eq. 24)
    max_turn: float = 0.3  # rad per step, as the authors' mphi
    step: float = STEP
    cells: FloatArray = field(default_factory=cell_ground_points, repr=False)
    name: str = "potential-field"

    def reset(self) -> None:
        """Stateless."""

    def force(self, observation: Observation) -> FloatArray:
        """The total force (forward, left) in the robot frame."""
        o = observation
        dx, dy = o.goal_x - o.x, o.goal_y - o.y
        c, s = math.cos(o.yaw), math.sin(o.yaw)
        goal = np.array([c * dx + s * dy, -s * dx + c * dy])
        distance = float(np.hypot(*goal))
        attraction = self.attraction * goal / (distance**3 + self.rectifier)
        r = self.cells.reshape(-1, 2)
        mu = o.grid.obstacle.reshape(-1)
        magnitude = mu / np.linalg.norm(r, axis=1) ** 3
        repulsion = -self.repulsion * (magnitude[:, None] * r).sum(axis=0)
        return np.asarray(attraction + repulsion)

    def decide(self, observation: Observation) -> Move:
        fx, fy = self.force(observation)
        phi = math.atan2(fy, fx) if fx or fy else 0.0
        return Move.towards(max(-self.max_turn, min(self.max_turn, phi)), self.step,
                            careful=True)
