"""The fuzzy MDP's step (paper sec. 3.4, eqs. 37-39): value -> heading -> a safe move.

The value of the cells around the robot is normalised (eq. 37) and `heading.rules` turns it
into a heading (eqs. 38-39). What follows is geometry and safety, each a knob of `MDPConfig`:
split modes, the lateral guard, obstacle memory, the step limit, the turn limit.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field

import numpy as np

import fuzzyrules

from ..core.arrays import BoolArray, FloatArray
from ..core.grid import SHAPE
from ..core.motion import STEP, Move
from ..core.nao import NAO
from ..core.view_geometry import Rows, cell_ground_points, reach_rows
from .base import LateralGuard, Observation, goal_bearing
from .config import MDPConfig
from .memory import ObstacleMemory

__all__ = ["BLOCKED_TURN", "HeadingStep", "body_intrusion", "heading_cells", "normalise"]

BLOCKED_TURN = 0.35
"""rad per decision turned on the spot when the way is blocked and no turn limit is set."""


def _near_rows() -> tuple[FloatArray, FloatArray, FloatArray]:
    """The two near rows' floor geometry from the camera's optics: each row's distance ahead
    (2,), and each cell's lateral left and right edge (2, 5), metres, left positive."""
    points = cell_ground_points()[3:]
    lateral = points[:, :, 1]
    width = np.abs(np.diff(lateral, axis=1)).mean(axis=1, keepdims=True)
    return points[:, 0, 0], lateral + width / 2, lateral - width / 2


NARROWING = 0.05
"""rad: the steps in which a blocked heading is narrowed towards straight ahead."""

NEAR_AHEAD, NEAR_LEFT, NEAR_RIGHT = _near_rows()
"""Where the cells of rows 3 and 4 lie on the floor (about 0.24 and 0.14 m ahead)."""
_MIDDLES = (NEAR_LEFT + NEAR_RIGHT) / 2
_WIDTHS = NEAR_LEFT - NEAR_RIGHT
_OUTER = _MIDDLES[:, 4], _MIDDLES[:, 0]  # the rightmost and leftmost cells' middles


def body_intrusion(obstacle: FloatArray, phi: float, expansion: float = 0.0) -> FloatArray:
    """(2, 5): how far into the body's corridor along ``phi`` each near cell's obstacle must
    reach, in shares of the cell's width, when it lies at the cell's side away from the
    corridor (a jamb beside a door: the most the cell's fraction allows without contact),
    the vision's ``expansion`` taken off (`obstacle_reach`).

    The corridor is the body's width (the NAO's radius either side) around the line the
    robot walks, at each row's distance ahead; a cell outside it intrudes by nothing.
    """
    reach = reach_rows(obstacle.tolist(), expansion)[3:]
    return np.array(list(_intrusion(reach, phi))).reshape(2, 5)


# the near rows' geometry as plain floats: `_intrusion` runs for every heading a decision
# tries, on ten numbers, where numpy's per-call cost is most of the work
_AHEAD_ROWS = NEAR_AHEAD.tolist()
_ROW_CELLS = [list(zip(m, left, right, w, strict=True)) for m, left, right, w in
              zip(_MIDDLES.tolist(), NEAR_LEFT.tolist(), NEAR_RIGHT.tolist(), _WIDTHS.tolist(),
                  strict=True)]
_LOW, _HIGH = _OUTER[0].tolist(), _OUTER[1].tolist()


def _intrusion(reach: Rows, phi: float) -> Iterator[float]:
    """`body_intrusion` of each near cell, row by row, from the near rows' ``reach`` (2, 5) as
    lists, which depends on the view alone and is computed once for every heading a decision
    tries."""
    # at most the outer cells' middles: a sharp turn walks (careful) little or not at all
    tangent = float(np.tan(min(max(phi, -1.5), 1.5)))
    for row, cells in enumerate(_ROW_CELLS):
        ahead = _AHEAD_ROWS[row] * tangent
        centre = _LOW[row] if _LOW[row] > ahead else ahead  # conditionals: min() costs more
        centre = _HIGH[row] if _HIGH[row] < centre else centre
        for (middle, left, right, width), r in zip(cells, reach[row], strict=True):
            # the obstacle packed at the cell's far edge; the free part between it and the body
            gap = left - (centre + NAO.radius) if centre <= middle \
                else (centre - NAO.radius) - right
            share = r - (0.0 if gap < 0.0 else gap)
            yield (share if share > 0.0 else 0.0) / width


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
    inside = values[mask].tolist()  # a dozen numbers: plain floats are quicker than numpy
    low, high = min(inside), max(inside)
    out = np.zeros_like(values)
    out[mask] = [(v - low) / (high - low) for v in inside] if high > low else 1.0
    return out


def _next_cell(phi: float) -> tuple[int, int]:
    """The near-row cell the robot steps into when it walks along ``phi``."""
    col = 2 - round(2.5 * np.sin(phi))
    return 4, int(min(4, max(0, col)))


def _constant_angles(heading: fuzzyrules.Engine) -> FloatArray | None:
    """Each heading rule's angle when every consequent is a constant (for split modes)."""
    rules = heading.rule_base.rules
    if all(len(r.consequents) == 1 and r.consequents[0].value is not None
           and r.consequents[0].value.is_constant for r in rules):
        return np.array([r.consequents[0].value.constant  # type: ignore[union-attr]
                         for r in rules])
    return None


@dataclass
class HeadingStep:
    """Eqs. 37-39 and the safety that follows; one per episode (its fields are the episode's
    state: the guard's and the memory's, and which way a blocked robot is turning)."""

    config: MDPConfig
    heading: fuzzyrules.Engine
    mask: BoolArray
    angles: FloatArray | None
    step: float = STEP
    guard: LateralGuard | None = field(init=False)
    memory: ObstacleMemory | None = field(init=False)
    turning: int = field(default=0, init=False)
    # computed once: the masked cells left and right of the middle column (`_between_modes`),
    # and which rules turn left (1) and right (-1) when their angles are constants
    _sides: tuple[BoolArray, BoolArray] = field(init=False, repr=False)
    _rules_on: dict[int, BoolArray] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        c = self.config
        columns = np.arange(SHAPE[1])
        self._sides = (self.mask & (columns < 2), self.mask & (columns > 2))
        self._rules_on = {} if self.angles is None \
            else {sign: np.sign(self.angles) == sign for sign in (1, -1)}
        self.guard = LateralGuard(steps=c.guard_steps) if c.guard_steps else None
        self.memory = ObstacleMemory(frames=c.memory_frames) if c.memory_frames else None

    @classmethod
    def of(cls, config: MDPConfig, heading: fuzzyrules.Engine) -> HeadingStep:
        return cls(config, heading, heading_cells(heading), _constant_angles(heading))

    def move(self, values: FloatArray, o: Observation) -> Move:
        c = self.config
        normalised = normalise(values, self.mask)
        phi = float(self.heading.evaluate(value=normalised)["phi"])
        if c.split_modes and self._between_modes(normalised, phi):
            phi = self._stronger_side(normalised, goal_bearing(o), phi)
        if self.guard is not None:
            phi = self.guard.limit(o.grid, phi)
        # the view's obstacle edges, measured once for the memory and every heading tried
        view_reach = None if c.step_limit is None and self.memory is None \
            else reach_rows(o.grid.obstacle.tolist(), o.grid.expansion)
        if self.memory is not None:
            self.memory.see(o.grid, o.x, o.y, o.yaw, view_reach)
        reach = None if c.step_limit is None or view_reach is None else view_reach[3:]
        if self._unsafe(o, reach, phi):
            narrower = self._narrower_safe_heading(o, reach, phi)
            if narrower is None:
                # never step into an obstacle: turn on the spot, one direction until free
                if not self.turning:
                    side = phi if phi else goal_bearing(o)
                    self.turning = 1 if side >= 0 else -1
                return Move(0.0, 0.0, self.turning * (c.max_turn or BLOCKED_TURN))
            phi = narrower
        self.turning = 0
        decision = Move.towards(phi, self.step, careful=c.careful)
        if c.max_turn is not None:
            turn = max(-c.max_turn, min(c.max_turn, decision.turn))
            decision = Move(decision.forward, decision.left, turn)
        return decision

    def _unsafe(self, o: Observation, reach: Rows | None, phi: float) -> bool:
        """Whether a step along ``phi`` would reach an obstacle seen now (``reach``, the near
        rows' `obstacle_reach`) or remembered."""
        return self._blocked(reach, phi) or (self.memory is not None and not self.memory.safe(
            Move.towards(phi, self.step, careful=True), o.x, o.y, o.yaw))

    def _narrower_safe_heading(self, o: Observation, reach: Rows | None,
                               phi: float) -> float | None:
        """The first heading from ``phi`` towards straight ahead, in steps of `NARROWING`,
        whose path is safe: a turn the body cannot make may still be made smaller (into a
        door just beside the heading), never larger. None when there is none."""
        steps = int(abs(phi) / NARROWING)
        for heading in [phi - np.sign(phi) * k * NARROWING for k in range(1, steps + 1)] \
                + ([0.0] if steps * NARROWING < abs(phi) else []):
            if not self._unsafe(o, reach, float(heading)):
                return float(heading)
        return None

    def _blocked(self, reach: Rows | None, phi: float) -> bool:
        """Whether the body, stepping along ``phi``, would reach an obstacle: the two near rows
        of the cell it steps into and of its neighbours (the body spans three columns there).

        An obstacle, its vision's expansion taken off, may reach ``step_limit`` of a cell's
        width into the body's corridor. A cell beside the corridor may be obstacle up to where
        the corridor begins (`body_intrusion`): a door the body fits through is open even
        where its jambs reach into the cells either side of the robot's."""
        limit = self.config.step_limit
        if reach is None or limit is None:  # no step limit, no reach
            return False
        return any(share > limit for share in _intrusion(reach, phi))

    def _between_modes(self, normalised: FloatArray, phi: float) -> bool:
        """Whether ``phi`` steps into a poor cell while both sides offer good ones."""
        left, right = (normalised[side].tolist() for side in self._sides)
        good = min(max([0.0, *left]), max([0.0, *right]))
        return bool(normalised[_next_cell(phi)] < 0.5 <= good)

    def _stronger_side(self, normalised: FloatArray, bearing: float, phi: float) -> float:
        """Eq. 39 over the stronger side only, when averaging both sides points at a poor cell.

        Two equally good openings left and right average to "straight ahead", into whatever
        lies between them; the weighted average of one side keeps the robot clear of it.
        Ties go to the goal's side (left when the goal is straight ahead).
        """
        if self.angles is not None:
            strengths = self.heading.activations(value=normalised)
            angles = self.angles
        else:  # consequents that depend on the inputs: ask the engine
            fired = self.heading.explain(value=normalised).rules
            strengths = np.array([float(a.strength) for a in fired])
            angles = np.array([float(a.consequents["phi"]) for a in fired])
        sides = {}
        for sign in (1, -1):
            on_side = self._rules_on[sign] if self.angles is not None \
                else np.sign(angles) == sign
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
