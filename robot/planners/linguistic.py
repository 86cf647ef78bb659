"""The linguistic method (paper sec. 3.2): Tables 1-2 as rules, forces summed (eqs. 27-29).

`robot/rulebases/linguistic.rules` gives each cell's obstacle push and target pull; the robot walks
along the resulting force. When the target is out of view, a virtual target sits in the border
cell towards the goal (Fig. 7).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

import fuzzyrules

from ..core.grid import SHAPE
from ..core.motion import STEP, Move
from ..rulebases import Interface
from .base import Observation, goal_bearing, subtarget_cell, target_visible

__all__ = ["Linguistic"]


@dataclass
class Linguistic:
    """``linguistic``: heading = atan2(fx, fy) with fx lateral (left) and fy forward."""

    # what `forces` passes the rule file and reads back
    RULEBASES: ClassVar[Mapping[str, Interface]] = {
        "linguistic": Interface({"obstacle": SHAPE, "target": SHAPE}, ("fx", "fy")),
    }

    rules: fuzzyrules.Engine
    target_threshold: float = 0.1  # the authors' code: some cell over 10% target
    max_turn: float = 0.3
    step: float = STEP
    name: str = "linguistic"

    def reset(self) -> None:
        """Stateless."""

    def forces(self, observation: Observation) -> tuple[float, float]:
        grid = observation.grid
        target = np.array(grid.target)
        if not target_visible(grid, self.target_threshold):
            target[:] = 0.0
            target[subtarget_cell(goal_bearing(observation))] = 1.0
        out = self.rules.evaluate(obstacle=grid.obstacle, target=target)
        return float(out["fx"]), float(out["fy"])

    def decide(self, observation: Observation) -> Move:
        fx, fy = self.forces(observation)
        phi = math.atan2(fx, fy) if fx or fy else 0.0
        return Move.towards(max(-self.max_turn, min(self.max_turn, phi)), self.step,
                            careful=True)
