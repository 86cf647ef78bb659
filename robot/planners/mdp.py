"""The plain MDP planner (paper sec. 3.3) and its linear danger extension (eq. 40, sec. 4.1).

Rewards are linear in the cell fractions: R = w_t P_target + w_f P_free + w_d P_danger +
w_o P_obstacle (eqs. 35-36; the plain MDP knows no danger, w_d = 0). The robot steps towards
the best of the near cells, with the authors' side-steps, and a rectifier that never reverses
its lateral direction on two consecutive steps.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..core.arrays import FloatArray
from ..core.motion import STEP, Move
from .base import Observation, goal_bearing, subtarget_cell, target_visible
from .mdp_core import ValueIteration

__all__ = ["LinearReward", "MDPPlanner"]


@dataclass(frozen=True)
class LinearReward:
    """Weights of eq. 40; the defaults are the authors' MDP code (NOTES sec. 4)."""

    target: float = 1.0
    free: float = -0.1
    danger: float = 0.0
    obstacle: float = -5.0

    def __call__(self, probabilities: FloatArray, with_target: bool) -> FloatArray:
        obstacle, danger, free, target = probabilities
        # typed: numpy 1.26's stubs give Any (unpacking an array)
        r: FloatArray = self.free * free + self.danger * danger + self.obstacle * obstacle
        return r + self.target * target if with_target else r


@dataclass
class MDPPlanner:
    """``mdp`` (danger-blind) and ``mdp-linear`` (eq. 40 with a danger weight)."""

    weights: LinearReward = field(default_factory=LinearReward)
    value_iteration: ValueIteration = field(default_factory=ValueIteration)
    step: float = STEP
    target_threshold: float = 0.3  # the authors' MDP: some cell over 30% target
    subtarget_bonus: float = 1.0
    rectifier: bool = True
    lateral_penalty: float | None = None  # -3 in the authors' code, whose loop never applied it
    name: str = "mdp"
    _last_side: int = 0

    def reset(self) -> None:
        self._last_side = 0

    def reward_map(self, observation: Observation) -> FloatArray:
        grid = observation.grid
        visible = target_visible(grid, self.target_threshold)
        rewards = self.weights(grid.probabilities, visible)
        if not visible:
            rewards[subtarget_cell(goal_bearing(observation))] += self.subtarget_bonus
        if self.lateral_penalty is not None:
            partial = (grid.obstacle > 0) & (grid.obstacle < 0.6)
            below = np.zeros_like(partial)
            below[1:] = partial[:-1]
            rewards = np.where(below, np.minimum(rewards, self.lateral_penalty), rewards)
        return rewards

    def decide(self, observation: Observation) -> Move:
        values = self.value_iteration.run(self.reward_map(observation))
        near = values[4]
        best = int(np.argmax(near[1:4])) + 1  # the three cells in front (authors' choice)
        side = {1: 1, 2: 0, 3: -1}[best]  # +1 left, -1 right
        if self.rectifier and side and side == -self._last_side:
            self._last_side = 0
            return Move(self.step, 0.0, 0.0)
        if side:
            self._last_side = side
        if side == 0:
            return Move(self.step, 0.0, 0.0)
        outer = near[0] if side > 0 else near[4]
        wide = outer > near[best]
        lateral = self.step if wide else self.step / 2
        turn = math.pi / 8 if wide else math.pi / 16
        return Move(self.step / 2, side * lateral, side * turn)
