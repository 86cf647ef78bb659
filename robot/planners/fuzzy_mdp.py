"""The fuzzy MDP with the danger-aware reward (paper secs. 3.4 and 4): the paper's method.

Each cell's reward comes from the Takagi-Sugeno rules of `robot/rulebases/reward.rules` (Table 5),
value iteration spreads it over the view (Algorithm 1), the value of the cells around the robot
is normalised (eq. 37), and the rules of `robot/rulebases/heading.rules` turn it into a heading
(eqs. 38-39). Both rule files can be edited to change the behaviour.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np

import fuzzyrules

from ..core.arrays import BoolArray, FloatArray
from ..core.grid import SHAPE, ViewGrid
from ..core.motion import STEP, Move
from ..rulebases import Interface
from .base import (
    LateralGuard,
    Observation,
    border_cells,
    goal_bearing,
    subtarget_cell,
    target_visible,
)
from .mdp_core import ValueIteration
from .memory import ObstacleMemory

__all__ = ["FuzzyMDP", "heading_cells", "normalise"]


def heading_cells(heading: fuzzyrules.Engine) -> BoolArray:
    """A (5, 5) mask of the cells the heading rules look at (Table 4's neighbourhood)."""
    mentioned = {p.variable for r in heading.rule_base.rules
                 for p in fuzzyrules.model.propositions(r.antecedent)}
    mask = np.zeros(SHAPE, dtype=bool)
    for v in heading.rule_base.inputs:
        if v.array == "value" and v.name in mentioned:
            mask[v.index] = True
    return mask


def normalise(values: FloatArray, mask: BoolArray) -> FloatArray:
    """Eq. 37 over the masked cells: (V - min) / (max - min), 0 outside the mask.

    A flat neighbourhood gives every masked cell 1, so every heading rule fires equally.
    """
    inside = values[mask]
    low, high = float(inside.min()), float(inside.max())
    out = np.zeros_like(values)
    out[mask] = (inside - low) / (high - low) if high > low else 1.0
    return out


def _next_cell(phi: float) -> tuple[int, int]:
    """The near-row cell the robot steps into when it walks along ``phi``."""
    col = 2 - round(2.5 * np.sin(phi))
    return 4, int(min(4, max(0, col)))


@dataclass
class FuzzyMDP:
    """``fuzzy-mdp``: TS reward, value iteration, fuzzy heading; the additions that let it walk
    real rooms are flags (docs/planners.md)."""

    # what `rewards` passes each rule file and what `decide` reads back, in argument order
    RULEBASES: ClassVar[Mapping[str, Interface]] = {
        "reward": Interface({"obstacle": (), "danger": (), "free": (), "target": ()},
                            ("reward",)),
        "heading": Interface({"value": SHAPE}, ("phi",)),
    }

    reward: fuzzyrules.Engine
    heading: fuzzyrules.Engine
    value_iteration: ValueIteration = field(default_factory=ValueIteration)
    step: float = STEP
    target_threshold: float = 0.05  # "target visible": some cell over 5% target (authors)
    subtarget_bonus: float = 1.0
    # The sub-target prefers, near the goal's direction, free ground, then danger, never an
    # obstacle: the first border cell within `search` cells whose reward exceeds `free_reward`,
    # else the first above `danger_reward`. (The authors moved it off any cell at or below -1,
    # which on this reward's scale also refuses danger where it is the only way on.) A
    # sub-target on danger is a virtual target (`virtual_target`): it gets a target's reward.
    free_reward: float = -1.0
    danger_reward: float = -5.0
    search: int = 3
    virtual_target: bool = True
    # How the heading becomes a move (docs/planners.md); None or False restores the paper's.
    split_modes: bool = True  # see _stronger_side; False is the paper's plain eq. 39
    max_turn: float | None = 0.35  # rad per step; None turns by the full heading (the authors)
    step_limit: float = 0.3  # obstacle fraction of the body's path that stops the step
    guard: LateralGuard | None = field(default_factory=LateralGuard)
    memory: ObstacleMemory | None = field(default_factory=ObstacleMemory)
    # Danger may be crossed when free ground offers no way on (sec. 4): after `patience`
    # decisions without getting nearer the goal, danger counts as free ground until the robot
    # is `relief` metres nearer than it was when it lost patience. None never relaxes.
    patience: int | None = 12
    relief: float = 0.3
    name: str = "fuzzy-mdp"
    mask: BoolArray = field(init=False, repr=False)
    _target_reward: float = field(init=False, repr=False)
    _angles: FloatArray | None = field(init=False, repr=False)
    _best: float = field(default=float("inf"), init=False, repr=False)
    _stalled: int = field(default=0, init=False, repr=False)
    _relaxed_at: float | None = field(default=None, init=False, repr=False)
    _turning: int = field(default=0, init=False, repr=False)

    def __post_init__(self) -> None:
        self.mask = heading_cells(self.heading)
        self._target_reward = float(self.rewards(ViewGrid.uniform("target"))[0, 0])
        rb = self.heading.rule_base
        constant = all(len(r.consequents) == 1 and r.consequents[0].value is not None
                       and r.consequents[0].value.is_constant for r in rb.rules)
        # For _stronger_side: each heading rule's angle, when it is a constant.
        self._angles = np.array([r.consequents[0].value.constant  # type: ignore[union-attr]
                                 for r in rb.rules]) if constant else None

    def reset(self) -> None:
        if self.guard is not None:
            self.guard.reset()
        if self.memory is not None:
            self.memory.reset()
        self._best, self._stalled, self._relaxed_at = float("inf"), 0, None
        self._turning = 0

    @property
    def relaxed(self) -> bool:
        """Whether danger currently counts as free ground (patience ran out)."""
        return self._relaxed_at is not None

    def _track(self, o: Observation) -> None:
        distance = float(np.hypot(o.goal_x - o.x, o.goal_y - o.y))
        if self._relaxed_at is not None and distance < self._relaxed_at - self.relief:
            self._relaxed_at, self._best, self._stalled = None, distance, 0
        if distance < self._best - 0.05:
            self._best, self._stalled = distance, 0
        else:
            self._stalled += 1
        if self.patience is not None and self._relaxed_at is None \
                and self._stalled >= self.patience:
            self._relaxed_at = distance

    def rewards(self, grid: ViewGrid) -> FloatArray:
        """Table 5's reward of every cell, (5, 5)."""
        out = self.reward.evaluate(obstacle=grid.obstacle, danger=grid.danger,
                                   free=grid.free, target=grid.target)["reward"]
        return np.asarray(out, dtype=float)

    def reward_map(self, observation: Observation) -> FloatArray:
        """The cell rewards, with the sub-target's bonus when the target is out of view."""
        grid = observation.grid
        if self.relaxed:
            p = grid.probabilities
            grid = ViewGrid.from_planes(obstacle=p[0], free=p[1] + p[2], target=p[3])
        rewards = self.rewards(grid)
        if not target_visible(observation.grid, self.target_threshold):
            cell = self._subtarget(rewards, subtarget_cell(goal_bearing(observation)))
            if self.virtual_target and self.danger_reward < rewards[cell] <= self.free_reward:
                # a sub-target on danger is a virtual target: what Table 5 gives a target cell
                rewards[cell] = max(rewards[cell] + self.subtarget_bonus, self._target_reward)
            else:
                rewards[cell] += self.subtarget_bonus
        return rewards

    def _subtarget(self, rewards: FloatArray, cell: tuple[int, int]) -> tuple[int, int]:
        """The border cell towards the goal, or its nearest neighbour along the border with
        free ground, else with danger; never an obstacle when anything else is near."""
        border = border_cells()
        k = border.index(cell)
        near = [c for c in sorted(border, key=lambda c: abs(border.index(c) - k))
                if abs(border.index(c) - k) <= self.search]
        for floor in (self.free_reward, self.danger_reward):
            for candidate in near:
                if rewards[candidate] > floor:
                    return candidate
        return cell

    def decide(self, observation: Observation) -> Move:
        self._track(observation)
        rewards = self.reward_map(observation)
        normalised = normalise(self.value_iteration.run(rewards), self.mask)
        phi = float(self.heading.evaluate(value=normalised)["phi"])
        if self.split_modes and self._between_modes(normalised, phi):
            phi = self._stronger_side(normalised, goal_bearing(observation), phi)
        if self.guard is not None:
            phi = self.guard.limit(observation.grid, phi)
        o = observation
        if self.memory is not None:
            self.memory.see(o.grid, o.x, o.y, o.yaw)
        if self._blocked(o.grid, phi) or (self.memory is not None and not self.memory.safe(
                Move.towards(phi, self.step, careful=True), o.x, o.y, o.yaw)):
            # never step into an obstacle: turn on the spot, keeping one direction until free
            if not self._turning:
                side = phi if phi else goal_bearing(observation)
                self._turning = 1 if side >= 0 else -1
            turn = self.max_turn if self.max_turn is not None else 0.35
            return Move(0.0, 0.0, self._turning * turn)
        self._turning = 0
        decision = Move.towards(phi, self.step, careful=True)
        if self.max_turn is not None:
            turn = max(-self.max_turn, min(self.max_turn, decision.turn))
            decision = Move(decision.forward, decision.left, turn)
        return decision

    def _blocked(self, grid: ViewGrid, phi: float) -> bool:
        """Whether the body, stepping along ``phi``, would reach an obstacle: the two near rows
        of the cell it steps into and of its neighbours (the body spans three columns there)."""
        _, col = _next_cell(phi)
        return bool(grid.obstacle[3:, max(col - 1, 0):col + 2].max() > self.step_limit)

    def _between_modes(self, normalised: FloatArray, phi: float) -> bool:
        """Whether ``phi`` steps into a poor cell while both sides offer good ones."""
        left = normalised[:, :2][self.mask[:, :2]]
        right = normalised[:, 3:][self.mask[:, 3:]]
        good = min(left.max(initial=0.0), right.max(initial=0.0))
        return bool(normalised[_next_cell(phi)] < 0.5 <= good)

    def _stronger_side(self, normalised: FloatArray, bearing: float, phi: float) -> float:
        """Eq. 39 over the stronger side only, when averaging both sides points at a poor cell.

        Two equally good openings left and right average to "straight ahead", into whatever
        lies between them; the weighted average of one side keeps the robot clear of it.
        Ties go to the goal's side (left when the goal is straight ahead).
        """
        if self._angles is not None:
            strengths = self.heading.activations(value=normalised)
            angles = self._angles
        else:  # consequents that depend on the inputs: ask the engine
            fired = self.heading.explain(value=normalised).rules
            strengths = np.array([float(a.strength) for a in fired])
            angles = np.array([float(a.consequents["phi"]) for a in fired])
        sides = {}
        for sign in (1, -1):
            on_side = np.sign(angles) == sign
            sides[sign] = [float(strengths[on_side].sum()),
                           float((strengths[on_side] * angles[on_side]).sum())]
        left, right = sides[1], sides[-1]
        if not (left[0] and right[0]):
            return phi
        if left[0] == right[0]:
            chosen = left if bearing >= 0 else right
        else:
            chosen = left if left[0] > right[0] else right
        return chosen[1] / chosen[0]
