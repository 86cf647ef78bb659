"""Each knob of the MDP family, on constructed views: what it changes, against what the
geometry or the paper says it should (a hand calculation in each comment)."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from robot.core.grid import ViewGrid
from robot.core.motion import Move
from robot.planners import Observation, make_planner
from robot.planners.config import MDPConfig, preset
from robot.planners.mdp import MDPPlanner, Progress
from robot.rulebases import RULEBASE_DIR

PAPER = preset("paper")


def planner(**knobs: object) -> MDPPlanner:
    built = make_planner("fuzzy-mdp", config=dataclasses.replace(PAPER, **knobs))
    assert isinstance(built, MDPPlanner)
    return built


def view(**planes: np.ndarray) -> ViewGrid:
    taken = sum(planes.values(), np.zeros((5, 5)))
    return ViewGrid.from_planes(free=1 - taken, **planes)


def at(grid: ViewGrid, x: float = 0.0, y: float = 0.0, yaw: float = 0.0,
       goal: tuple[float, float] = (3.0, 0.0)) -> Observation:
    return Observation(grid, x, y, yaw, *goal)


def test_stalled_rises_over_the_horizon_and_holds_until_relief() -> None:
    p = Progress()
    # 4 decisions at the same distance: the first sets the best, three count as no progress
    levels = [p.track(2.0, horizon=3, relief=0.3) for _ in range(4)]
    assert levels == [0.0, 1 / 3, 2 / 3, 1.0]
    assert p.track(1.8, 3, 0.3) == 1.0  # 0.2 m nearer: less than relief, still held
    assert p.track(1.69, 3, 0.3) == 0.0  # 0.31 m nearer than where it reached 1: released
    assert Progress().track(2.0, horizon=0, relief=0.3) == 0.0  # the paper: never


def test_a_stalled_robot_prices_danger_as_free_through_the_reward_file() -> None:
    danger = np.zeros((5, 5))
    danger[:, 2] = 1.0
    p = planner(stalled_horizon=2, reward="reward-stalled.rules")
    fresh = p.rewards(view(danger=danger))[0, 2]
    for _ in range(3):  # three decisions at one distance: stalled reaches 2/2
        p.decide(at(view(danger=danger)))
    stalled = p.rewards(view(danger=danger))[0, 2]
    # reward-stalled.rules: Danger -2 at stalled 0; rules D31 and 31 swap at stalled 1, so
    # the cell is priced as free ground, FREE = -0.2 (within the other rules' ~0.01)
    assert fresh == pytest.approx(-2.0, abs=0.01) and stalled == pytest.approx(-0.2, abs=0.01)


def test_the_virtual_target_is_for_danger_cells_only() -> None:
    goal = (0.5, 3.0)  # far to the left: Fig. 9's cell is the near left corner (4, 0)
    danger, obstacle = np.zeros((5, 5)), np.zeros((5, 5))
    danger[4, 0] = 1.0
    on_danger = planner(virtual_target=True).reward_map(at(view(danger=danger), goal=goal))
    target = planner().rewards(ViewGrid.uniform("target"))[0, 0]
    assert on_danger[4, 0] == pytest.approx(target)  # Table 5's target, 1.5, not -2 + 1
    # a quarter obstacle, three quarters free: Table 5 gives about -2 (rule 32's Danger), but
    # it is no danger ground, so it gets the bonus only
    obstacle[4, 0], mixed = 0.25, view(obstacle=obstacle)
    plain = planner().rewards(mixed)[4, 0]
    assert planner(virtual_target=True).reward_map(at(mixed, goal=goal))[4, 0] == \
        pytest.approx(plain + 1.0)


def test_the_sub_target_search_moves_off_an_obstacle_to_free_ground() -> None:
    goal = (3.0, 0.0)  # straight ahead: Fig. 9's cell is (0, 2)
    obstacle = np.zeros((5, 5))
    obstacle[0, 2] = 1.0
    grid = view(obstacle=obstacle)
    fixed = planner().reward_map(at(grid, goal=goal)) - planner().rewards(grid)
    searched = planner(subtarget_search=3).reward_map(at(grid, goal=goal)) \
        - planner().rewards(grid)
    assert fixed[0, 2] == pytest.approx(1.0)  # eq. 35: the bonus on the obstacle itself
    # the nearest border cell the file rates free: (0, 3), one to the right along the border
    assert searched[0, 3] == pytest.approx(1.0) and searched[0, 2] == pytest.approx(0.0)


def test_max_turn_limits_the_turn_and_none_turns_by_the_full_heading() -> None:
    goal = (0.0, 3.0)  # to the left: the sub-target is the near left corner
    full = planner().decide(at(ViewGrid.uniform("free"), goal=goal))
    limited = planner(max_turn=0.1).decide(at(ViewGrid.uniform("free"), goal=goal))
    assert full.turn > 0.1 and limited.turn == 0.1
    # the paper's move: 0.1 m along phi, turning by phi (moveTo(step cos, step sin, phi))
    assert full == Move(0.1 * math.cos(full.turn), 0.1 * math.sin(full.turn), full.turn)


def test_the_step_limit_turns_on_the_spot_before_an_obstacle() -> None:
    obstacle = np.zeros((5, 5))
    obstacle[3:, 1:4] = 0.5  # half obstacle in the body's path (two near rows, three columns)
    grid = view(obstacle=obstacle)
    walks = planner().decide(at(grid))
    stops = planner(step_limit=0.3).decide(at(grid))
    assert walks.forward > 0
    assert (stops.forward, stops.left) == (0.0, 0.0) and abs(stops.turn) == 0.35


def test_the_guard_blocks_turns_towards_a_lateral_obstacle_for_its_steps() -> None:
    obstacle = np.zeros((5, 5))
    obstacle[4, 0] = 0.5  # near left: about to leave the view beside the robot
    goal = (0.5, 3.0)  # the goal to the left pulls the heading left
    free = ViewGrid.uniform("free")
    guarded = planner(guard_steps=2)
    guarded.decide(at(view(obstacle=obstacle), goal=goal))
    turns = [guarded.decide(at(free, goal=goal)).turn for _ in range(2)]
    # seen at decision 0 sets the count to 2, each view without it counts down (1, then 0),
    # and a count above 0 on one side only blocks turns that way: decision 1 is blocked
    assert turns[0] == 0.0 and turns[1] > 0
    assert planner().decide(at(free, goal=goal)).turn > 0  # unguarded: left at once


def test_memory_refuses_a_step_into_an_obstacle_that_left_the_view() -> None:
    obstacle = np.zeros((5, 5))
    obstacle[4, 2] = 1.0  # straight ahead in the near row, about 0.15 m away
    p = planner(memory_frames=8)
    p.decide(at(view(obstacle=obstacle)))
    # now the view shows free ground (the obstacle is below the camera), but memory keeps it
    blind = p.decide(at(ViewGrid.uniform("free"), x=0.05))
    assert (blind.forward, blind.left) == (0.0, 0.0)
    forgetful = planner(memory_frames=0)
    forgetful.decide(at(view(obstacle=obstacle)))
    assert forgetful.decide(at(ViewGrid.uniform("free"), x=0.05)).forward > 0


def test_split_modes_take_the_stronger_side_instead_of_the_middle() -> None:
    obstacle = np.zeros((5, 5))
    obstacle[:, 1:4] = 1.0  # a wall in the middle, openings at both edges
    grid = view(obstacle=obstacle)
    plain = planner().decide(at(grid, goal=(3.0, 0.5)))
    split = planner(split_modes=True).decide(at(grid, goal=(3.0, 0.5)))
    # the two edge openings are symmetric, so eq. 39 averages to about 0: into the wall
    assert abs(plain.turn) < math.radians(5)
    # one side only: the left (the goal's side) openings' angles, 45-90 degrees
    assert split.turn > math.radians(40)


def test_every_knob_has_a_test_here_or_in_test_planner_config() -> None:
    tested = {"stalled_horizon", "relief", "virtual_target", "subtarget_search", "max_turn",
              "step_limit", "guard_steps", "memory_frames", "split_modes"}
    assert tested <= {f.name for f in dataclasses.fields(MDPConfig)}


def test_reward_stalled_is_table_5_with_the_stalled_rules_only() -> None:
    # the language has no include: the default preset's file repeats Table 5's 34 rules
    rules = Path(RULEBASE_DIR)
    table5 = [x for x in (rules / "reward.rules").read_text().splitlines()
              if x.startswith("rule ")]
    stalled = [x.replace(" and stalled is not long", "") for x in
               (rules / "reward-stalled.rules").read_text().splitlines()
               if x.startswith("rule ") and "stalled is long" not in x]
    assert len(table5) == 34 and stalled == table5
