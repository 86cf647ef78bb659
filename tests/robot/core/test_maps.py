"""The full-map oracle: rasterisation, A* lengths, detours, danger cost and unreachable goals."""

from __future__ import annotations

import math

import numpy as np
import pytest

from robot.core.maps import UnreachableError, is_solvable, oracle_path, rasterise
from robot.core.nao import NAO
from robot.core.scenario import parse_scenario


def arena(obstacles=(), danger=(), start=(-1.0, 0.0), goal=(1.0, 0.0), size=(3.0, 2.0),
          radius=0.1):
    return parse_scenario({
        "name": "hand-made", "arena": {"size": list(size)},
        "start": {"x": start[0], "y": start[1]},
        "goal": {"x": goal[0], "y": goal[1], "radius": radius},
        "obstacles": list(obstacles), "danger": list(danger)})


def box(cx, cy, sx, sy, yaw=0.0):
    return {"shape": "box", "center": [cx, cy], "size": [sx, sy, 0.4], "yaw": yaw}


def test_rasterise_inflates_obstacles_and_walls_by_the_robot_radius():
    grid = rasterise(arena([box(0.0, 0.0, 0.2, 0.2)]), resolution=0.02)
    assert grid.blocked.shape == (100, 150)
    assert grid.blocked[grid.index(0.0, 0.0)]
    assert grid.blocked[grid.index(0.1 + NAO.radius - 0.03, 0.0)]
    assert not grid.blocked[grid.index(0.1 + NAO.radius + 0.03, 0.0)]
    assert grid.blocked[grid.index(1.5 - NAO.radius + 0.03, 0.5)]  # the wall at x = 1.5
    assert not grid.blocked[grid.index(1.5 - NAO.radius - 0.03, 0.5)]
    assert grid.point(*grid.index(0.51, -0.33)) == pytest.approx((0.51, -0.33))


def test_straight_line_length_is_the_distance_to_the_goal_disc():
    path = oracle_path(arena(radius=0.1))
    assert path.length_m == pytest.approx(1.9, abs=0.02)
    np.testing.assert_allclose(path.points[0], (-1.0, 0.0))
    assert math.hypot(*(path.points[-1] - (1.0, 0.0))) <= 0.1
    assert path.danger_length_m == 0.0
    assert len(path.points) == 2  # shortcutting leaves one straight segment


def test_detour_around_a_wall_with_a_gap():
    # a wall across the arena with a gap at y in [0.5, 1.0]: the path must climb to it
    scenario = arena([box(0.0, -0.25, 0.1, 1.5)])
    path = oracle_path(scenario)
    gap_y = 0.5 + NAO.radius  # the centre clears the wall's end by the robot radius
    # tangents to the inflated wall end: about 2 * hypot(0.95, 0.64) plus the wall's
    # 0.1 m thickness minus the 0.1 m goal radius
    assert path.length_m == pytest.approx(2 * math.hypot(0.95, gap_y), abs=0.05)
    assert np.max(path.points[:, 1]) >= gap_y - 0.02
    xs = np.linspace(path.points[:-1], path.points[1:], 50).reshape(-1, 2)
    assert np.all(scenario.obstacle_distance(xs[:, 0], xs[:, 1]) >= NAO.radius - 0.02)


def test_danger_is_avoided_when_a_free_detour_exists():
    scenario = arena(danger=[{"shape": "box", "center": [0, 0], "size": [0.4, 0.6]}])
    careful = oracle_path(scenario)
    reckless = oracle_path(scenario, danger_cost=0.0)
    assert careful.danger_length_m == 0.0
    assert reckless.danger_length_m == pytest.approx(0.4, abs=0.02)
    assert careful.length_m > reckless.length_m
    assert is_solvable(scenario, danger_cost=math.inf)


def test_danger_is_crossed_when_it_is_the_only_way():
    wall = [box(0.0, -0.75, 0.2, 0.9), box(0.0, 0.75, 0.2, 0.9)]  # gap |y| < 0.3
    mat = [{"shape": "box", "center": [0, 0], "size": [0.6, 0.8]}]
    scenario = arena(wall, mat)
    path = oracle_path(scenario)
    assert path.danger_length_m == pytest.approx(0.6, abs=0.03)
    assert not is_solvable(scenario, danger_cost=math.inf)
    with pytest.raises(UnreachableError, match=r"hand-made: .*danger ground forbidden"):
        oracle_path(scenario, danger_cost=math.inf)


def test_unreachable_goal_is_a_clear_error():
    scenario = arena([box(0.0, 0.0, 0.1, 2.0)])
    assert not is_solvable(scenario)
    with pytest.raises(UnreachableError, match=r"hand-made: the goal cannot be reached .*"
                                               r"start \(-1.0, 0.0\), goal \(1.0, 0.0\)"):
        oracle_path(scenario)


def test_start_against_an_obstacle_is_reported():
    with pytest.raises(UnreachableError, match="start is within the robot radius"):
        oracle_path(arena([box(-0.8, 0.0, 0.2, 0.2)]))


def test_a_crowded_six_by_four_arena_plans_around_every_obstacle():
    obstacles = [box(x, y, 0.3, 0.3, 30) for x in (-1.5, -0.5, 0.5, 1.5) for y in (-1, 0, 1)]
    scenario = arena(obstacles, size=(6.0, 4.0), start=(-2.7, 0.4), goal=(2.7, -0.4))
    path = oracle_path(scenario, resolution=0.02)
    assert path.length_m >= math.dist((-2.7, 0.4), (2.7, -0.4)) - 0.1
    for a, b in zip(path.points[:-1], path.points[1:], strict=True):  # every leg keeps clear
        t = np.linspace(0.0, 1.0, 50)[:, None]
        xs, ys = (a + t * (b - a)).T
        assert scenario.obstacle_distance(xs, ys).min() >= NAO.radius - 1e-9


def test_the_path_ends_inside_the_goal_disc_not_on_its_rim():
    # cells are centred on odd centimetres here, so the cell (0.81, 0.01) lies exactly on
    # the rim of the goal disc at (1.01, 0.01) of radius 0.2, the first cell a path meets
    path = oracle_path(arena(start=(-1.01, 0.01), goal=(1.01, 0.01), radius=0.2))
    end = path.points[-1]
    assert math.hypot(end[0] - 1.01, end[1] - 0.01) <= 0.2 - 0.001
    assert path.length_m == pytest.approx(1.82 + 0.02, abs=0.001)  # the rim is 1.82 m away
