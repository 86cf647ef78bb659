"""Planners on constructed views: they avoid obstacles, seek the target, and weigh danger."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import fuzzyrules
from robot.core.grid import ViewGrid
from robot.core.maps import DANGER_COST
from robot.planners import PLANNERS, Observation, make_planner
from robot.planners.base import Move, border_cells, subtarget_cell
from robot.planners.heading_step import heading_cells, normalise
from robot.planners.mdp import MDPPlanner
from robot.planners.mdp_core import TRANSITIONS, ValueIteration, policy_evaluation
from robot.rulebases import RULEBASE_DIR

VIEW_PLANNERS = ["potential-field", "linguistic", "mdp", "mdp-linear", "fuzzy-mdp", "bug2"]


def grid(**planes: np.ndarray) -> ViewGrid:
    """A view of the given planes, free floor everywhere else."""
    taken = sum(planes.values(), np.zeros((5, 5)))
    return ViewGrid.from_planes(free=1 - taken, **planes)


def look(planner: str | object, view: ViewGrid, goal: tuple[float, float] = (3.0, 0.0)
         ) -> Move:
    p = make_planner(planner) if isinstance(planner, str) else planner
    return p.decide(Observation(view, 0.0, 0.0, 0.0, *goal))  # type: ignore[attr-defined]


def turned(d: Move) -> float:
    """Which way the move goes: the turn, or the side-step when it does not turn."""
    return d.turn or d.heading


@pytest.mark.parametrize("name", VIEW_PLANNERS)
def test_an_obstacle_dead_ahead_turns_the_robot_away(name: str) -> None:
    block = np.zeros((5, 5))
    block[2:, 1:4] = 1.0  # a wall across the middle three columns, near and far
    d = look(name, grid(obstacle=block))
    assert abs(turned(d)) > math.radians(10)
    assert d.forward <= 0.1 + 1e-12


@pytest.mark.parametrize("name", VIEW_PLANNERS)
def test_a_target_to_the_left_turns_the_robot_left(name: str) -> None:
    target = np.zeros((5, 5))
    target[2:, 0] = 1.0
    assert turned(look(name, grid(target=target), goal=(0.5, 0.5))) > math.radians(5)


@pytest.mark.parametrize("name", VIEW_PLANNERS)
@pytest.mark.parametrize("side", [1, -1])
def test_an_unseen_goal_is_sought_through_the_sub_target(name: str, side: int) -> None:
    d = look(name, ViewGrid.uniform("free"), goal=(2.0, 2.0 * side))
    assert side * turned(d) > math.radians(5)


def test_sub_targets_are_the_border_cells_towards_the_goal() -> None:
    # NOTES sec. 4: the authors' bearing thresholds, 90 degrees being straight ahead
    angles = (0, 3, 10, 20, 30, 45, 60, 90, 179, -179)
    cells = [subtarget_cell(math.radians(a)) for a in angles]
    assert cells == [(0, 2), (0, 2), (0, 1), (0, 0), (2, 0), (3, 0), (4, 0), (4, 0), (4, 0),
                     (4, 4)]
    assert subtarget_cell(math.radians(-30)) == (2, 4)  # mirror of (2, 0)
    assert all(c in border_cells() for c in cells)


def test_fuzzy_mdp_crosses_danger_when_it_is_the_only_passage() -> None:
    obstacle = np.zeros((5, 5))
    obstacle[:, [0, 1, 3, 4]] = 1.0
    danger = np.zeros((5, 5))
    danger[:, 2] = 1.0
    d = look("fuzzy-mdp", ViewGrid.from_planes(obstacle=obstacle, danger=danger))
    assert abs(d.heading) < math.radians(10)  # into the danger column, not the walls


def test_fuzzy_mdp_avoids_danger_when_free_ground_is_beside_it() -> None:
    danger = np.zeros((5, 5))
    danger[:, 1:3] = 1.0
    d = look("fuzzy-mdp", grid(danger=danger))
    assert d.heading < -math.radians(15)  # towards the free columns on the right


def test_a_linear_reward_with_close_weights_crosses_danger_where_fuzzy_mdp_does_not() -> None:
    # Sec. 4.1: free ground exists on both sides, but a sliver of obstacle in it costs more,
    # linearly, than the small danger penalty, so the linear MDP walks through the danger.
    danger = np.zeros((5, 5))
    danger[1:, 2] = 1.0
    sliver = np.where(danger == 0, 0.02, 0.0)
    view = grid(danger=danger, obstacle=sliver)
    assert look("mdp-linear", view) == Move(0.1, 0.0, 0.0)  # straight on, into the danger
    assert abs(look("fuzzy-mdp", view).heading) > math.radians(15)
    apart = make_planner("mdp-linear", rulebases={"reward": RULEBASE_DIR / "reward-linear.rules"})
    assert abs(look(apart, view).heading) > math.radians(15)  # weights far apart: avoided


def test_value_iteration_agrees_with_a_direct_solve_of_the_bellman_equation() -> None:
    rng = np.random.default_rng(0)
    reward = rng.uniform(-1, 1, (5, 5))
    solver = ValueIteration(gamma=0.9, sweeps=10_000, tolerance=1e-12, cap=None)
    values = solver.run(reward)
    policy = solver.policy(values)
    direct = policy_evaluation(reward, policy, 0.9)
    np.testing.assert_allclose(values, direct, atol=1e-9)
    # and V is a fixed point of the Bellman optimality backup (eq. 33)
    backup = reward.reshape(-1) + 0.9 * (TRANSITIONS @ values.reshape(-1)).max(axis=0)
    np.testing.assert_allclose(backup.reshape(5, 5), values, atol=1e-9)


def test_value_iteration_stops_at_its_tolerance_or_its_sweep_count() -> None:
    reward = np.full((5, 5), -0.2)
    quick = ValueIteration(gamma=0.5, sweeps=1000, tolerance=1e-6, cap=None).run(reward)
    np.testing.assert_allclose(quick, -0.4, atol=2e-6)  # the fixed point -0.2 / (1 - 0.5)
    authors = ValueIteration().run(reward)  # 20 sweeps at gamma 0.999, no tolerance
    expected = -0.2 * sum(0.999**k for k in range(20))
    np.testing.assert_allclose(authors, expected, rtol=1e-12)
    capped = ValueIteration().run(np.full((5, 5), 2.0))
    assert capped.max() == 1.0  # the authors' cap on every backup


def test_normalisation_is_eq_37_over_the_heading_neighbourhood() -> None:
    values = np.arange(25.0).reshape(5, 5)
    mask = np.zeros((5, 5), dtype=bool)
    mask[3:] = True
    out = normalise(values, mask)
    assert out[mask].min() == 0.0 and out[mask].max() == 1.0 and not out[~mask].any()
    assert normalise(np.ones((5, 5)), mask)[mask].tolist() == [1.0] * 10


def test_the_heading_neighbourhood_comes_from_the_rule_file() -> None:
    planner = make_planner("fuzzy-mdp")
    assert isinstance(planner, MDPPlanner) and planner.heading is not None
    mask = heading_cells(planner.heading)
    assert mask.sum() == 13 and mask[4].all() and mask[2, 1:4].all()


def test_editing_a_rule_file_changes_the_behaviour(tmp_path: Path) -> None:
    danger = np.zeros((5, 5))
    danger[:, 1:3] = 1.0
    view = grid(danger=danger)
    shipped = look("fuzzy-mdp", view)
    edited = tmp_path / "reward.rules"
    text = (RULEBASE_DIR / "reward.rules").read_text()
    edited.write_text(text.replace("const DANGER = -2", "const DANGER = 2"))  # danger is good
    relaxed = make_planner("fuzzy-mdp", rulebases={"reward": edited}).decide(
        Observation(view, 0.0, 0.0, 0.0, 3.0, 0.0))
    assert shipped.heading < 0 < relaxed.heading  # away from the danger, then into it


def test_the_registry_names_every_planner_and_refuses_unknown_ones() -> None:
    assert set(PLANNERS) == {*VIEW_PLANNERS, "astar-oracle"}
    with pytest.raises(KeyError, match="unknown planner 'fuzzy'; the planners are"):
        make_planner("fuzzy")
    with pytest.raises(ValueError, match="astar-oracle needs the scenario"):
        make_planner("astar-oracle")


def test_mdp_rectifier_never_reverses_the_side_step_on_consecutive_steps() -> None:
    left, right = np.zeros((5, 5)), np.zeros((5, 5))
    left[2:, 2:] = 1.0  # obstacles centre and right: step left
    right[2:, :3] = 1.0  # then obstacles centre and left: would step right
    planner = make_planner("mdp")
    first = look(planner, grid(obstacle=left))
    second = look(planner, grid(obstacle=right))
    assert first.left > 0 and second == Move(0.1, 0.0, 0.0)
    assert look(planner, grid(obstacle=right)).left < 0  # the flag was reset


def test_the_oracle_prices_danger_at_the_reward_files_danger_free_ratio() -> None:
    prices = {c.name: c.value for c in fuzzyrules.load(RULEBASE_DIR / "reward.rules").constants}
    assert prices["DANGER"] / prices["FREE"] == pytest.approx(1 + DANGER_COST)  # -2 / -0.2
