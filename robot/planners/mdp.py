"""The MDP planner family (paper secs. 3.3-4): `mdp`, `mdp-linear` and `fuzzy-mdp` are this one
planner with different `MDPConfig`s.

Every cell's reward comes from a rule file: Table 5 (`reward.rules`, eq. 41) or a linear rule
(eqs. 35 and 40, `reward-linear*.rules`, `reward-mdp.rules`). The sub-target of Fig. 9 gets
its bonus when the target is out of view, value iteration spreads the reward over the view
(Algorithm 1), and the step is either the fuzzy heading (eqs. 37-39, `heading_step`) or the
authors' plain MDP step (`near_cells`).
"""

from __future__ import annotations

import functools
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np

import fuzzyrules

from ..core.arrays import FloatArray
from ..core.grid import SHAPE, ViewGrid
from ..core.motion import Move
from ..rulebases import Interface
from .base import Observation, border_cells, goal_bearing, subtarget_cell, target_visible
from .config import MDPConfig
from .heading_step import HeadingStep
from .mdp_core import ValueIteration
from .memory import PathMemory
from .near_cells import NearCells

__all__ = ["MDPPlanner", "Progress"]


ZERO = 0.125
"""A fraction below this is Fig. 15's Zero (where Zero and Small cross)."""


@dataclass
class Progress:
    """How long the robot has got no nearer the goal (by 5 cm): one episode's state.

    `level` rises from 0 to 1 over ``horizon`` such decisions; at 1 it holds until the robot
    is ``relief`` metres nearer than where it got there, so a danger passage that meant no
    progress at first is not given up half-way across.
    """

    best: float = float("inf")
    stalled: int = 0
    held_at: float | None = None

    def track(self, distance: float, horizon: int, relief: float) -> float:
        """Count this decision; the level the reward file's ``stalled`` input gets."""
        if self.held_at is not None and distance < self.held_at - relief:
            self.held_at, self.best, self.stalled = None, distance, 0  # progress at last
        elif distance < self.best - 0.05:
            self.best, self.stalled = distance, 0
        else:
            self.stalled += 1
        if not horizon:
            return 0.0
        if self.held_at is None and self.stalled >= horizon:
            self.held_at = distance
        return 1.0 if self.held_at is not None else self.stalled / horizon


@functools.lru_cache(maxsize=64)
def _along_border(cell: tuple[int, int], search: int) -> tuple[tuple[int, int], ...]:
    """The border cells at most ``search`` cells along the border from ``cell``, nearest
    first (the nearer-right one first on a tie)."""
    border = border_cells()
    k = border.index(cell)
    return tuple(c for c in sorted(border, key=lambda c: abs(border.index(c) - k))
                 if abs(border.index(c) - k) <= search)


@dataclass
class MDPPlanner:
    """Reward file, sub-target, value iteration, then the configured step."""

    # what `rewards` passes each rule file and what `decide` reads back, in argument order
    RULEBASES: ClassVar[Mapping[str, Interface]] = {
        "reward": Interface({"obstacle": (), "danger": (), "free": (), "target": ()},
                            ("reward",), optional={"stalled": (), "visited": ()}),
        "heading": Interface({"value": SHAPE}, ("phi",)),
    }

    config: MDPConfig
    reward: fuzzyrules.Engine
    heading: fuzzyrules.Engine | None = None
    name: str = "fuzzy-mdp"
    value_iteration: ValueIteration = field(init=False)
    _target_reward: float = field(init=False, repr=False)
    _floors: tuple[float, float] = field(init=False, repr=False)
    _stalled: float = field(default=0.0, init=False, repr=False)
    _visited: FloatArray = field(default_factory=lambda: np.zeros(SHAPE), init=False,
                                 repr=False)
    _progress: Progress = field(init=False, repr=False)
    _path: PathMemory | None = field(default=None, init=False, repr=False)
    _step: HeadingStep | NearCells = field(init=False, repr=False)
    _declared: frozenset[str] = field(init=False, repr=False)  # the reward file's inputs

    def __post_init__(self) -> None:
        c = self.config
        self._declared = frozenset(v.name for v in self.reward.rule_base.inputs)
        if c.action == "heading" and self.heading is None:
            raise ValueError("action heading needs the heading rule file")
        self.value_iteration = ValueIteration(gamma=c.gamma, sweeps=c.sweeps, cap=c.cap)
        pure = {k: float(self.rewards(ViewGrid.uniform(k))[0, 0])
                for k in ("target", "free", "danger", "obstacle")}
        self._target_reward = pure["target"]
        # what the sub-target search rates free ground, then danger: the configuration's
        # floors, else halfway between the reward file's pure cells
        self._floors = (c.free_floor if c.free_floor is not None
                        else (pure["free"] + pure["danger"]) / 2,
                        c.danger_floor if c.danger_floor is not None
                        else (pure["danger"] + pure["obstacle"]) / 2)
        self.reset()

    def reset(self) -> None:
        self._progress, self._stalled, self._visited = Progress(), 0.0, np.zeros(SHAPE)
        radius = self.config.visited_radius
        self._path = PathMemory(radius) if radius and self._wants("visited") else None
        if self.config.action == "heading":
            assert self.heading is not None
            self._step = HeadingStep.of(self.config, self.heading)
        else:
            self._step = NearCells(rectifier=self.config.rectifier)

    def reward_inputs(self, grid: ViewGrid, *, target: bool = True) -> dict[str, Any]:
        """What the reward file is given for ``grid``, by input name; ``target=False`` hides
        the target. A file that declares ``stalled`` gets how long the robot has made no
        progress, one that declares ``visited`` how near each cell is to ground walked before."""
        extra: dict[str, FloatArray] = {}
        if self._wants("stalled"):
            # a plane like the others: inputs of one shape take the engine's quickest way in
            extra["stalled"] = np.full(SHAPE, self._stalled)
        if self._wants("visited"):
            extra["visited"] = self._visited
        return {"obstacle": grid.obstacle, "danger": grid.danger, "free": grid.free,
                "target": grid.target if target else np.zeros(SHAPE), **extra}

    def rewards(self, grid: ViewGrid, *, target: bool = True) -> FloatArray:
        """The reward file's value of every cell, (5, 5); ``target=False`` hides the target."""
        out = self.reward.evaluate(**self.reward_inputs(grid, target=target))["reward"]
        return np.asarray(out, dtype=float)

    def _wants(self, name: str) -> bool:
        return name in self._declared

    def reward_map(self, observation: Observation) -> FloatArray:
        """The cell rewards, with the sub-target's bonus when the target is out of view."""
        c, grid = self.config, observation.grid
        visible = target_visible(grid, c.target_threshold)
        rewards = self.rewards(grid, target=visible or not c.hide_unseen_target)
        if not visible:
            cell = self._subtarget(rewards, subtarget_cell(goal_bearing(observation)))
            on_danger = grid.obstacle[cell] < ZERO <= grid.danger[cell] \
                and rewards[cell] <= self._floors[0]
            if c.virtual_target and on_danger:
                # a sub-target on danger is a virtual target: what the file gives a target cell
                rewards[cell] = max(rewards[cell] + c.subtarget_bonus, self._target_reward)
            else:
                rewards[cell] += c.subtarget_bonus
        return rewards

    def _subtarget(self, rewards: FloatArray, cell: tuple[int, int]) -> tuple[int, int]:
        """The border cell towards the goal, or its nearest neighbour along the border that the
        reward file rates free, else danger (`_floors`); never an obstacle when anything else
        is near. Editing the file's prices moves the floors with them."""
        search = self.config.subtarget_search
        if not search:
            return cell
        for floor in self._floors:
            for candidate in _along_border(cell, search):
                if rewards[candidate] > floor:
                    return candidate
        return cell

    def decide(self, observation: Observation) -> Move:
        o, c = observation, self.config
        self._stalled = self._progress.track(float(np.hypot(o.goal_x - o.x, o.goal_y - o.y)),
                                             c.stalled_horizon, c.relief)
        if self._path is not None:
            self._visited = self._path.visited(o.x, o.y, o.yaw)
        values = self.value_iteration.run(self.reward_map(o))
        if isinstance(self._step, HeadingStep):
            return self._step.move(values, o)
        return self._step.move(values)
