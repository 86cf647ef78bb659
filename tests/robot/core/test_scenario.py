"""Scenario schema: valid files load, every mistake names its key path, geometry is exact."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from robot.core.maps import is_solvable
from robot.core.scenario import (
    MAX_FILE_BYTES,
    BoxObstacle,
    CylinderObstacle,
    DangerBox,
    DangerDisc,
    Goal,
    Limits,
    Noise,
    Pose,
    Scenario,
    ScenarioError,
    load_scenario,
    loads_scenario,
    parse_scenario,
)

SCENARIOS = sorted((Path(__file__).parents[3] / "robot" / "scenarios").glob("*.yaml"))

DESIGN_EXAMPLE = """\
name: fig17-danger-only-passage
arena: {size: [6.0, 4.0]}
start: {x: -2.5, y: 0.0, yaw: 0}
goal:  {x: 2.5, y: 0.5, radius: 0.2}
obstacles:
  - {shape: box, center: [0.0, 0.6], size: [0.3, 1.6, 0.4], yaw: 0}
  - {shape: cylinder, center: [1.2, -0.5], radius: 0.15, height: 0.4}
danger:
  - {shape: box, center: [-1.0, 0.0], size: [0.6, 1.2], yaw: 0}
noise: {image_sigma: 0.0, slip: 0.0, seed: 0}
limits: {max_steps: 600}
"""


def minimal(**extra: object) -> dict:
    data: dict = {"arena": {"size": [6.0, 4.0]}, "start": {"x": -2.0, "y": 0.0},
                  "goal": {"x": 2.0, "y": 0.0}}
    data.update(extra)
    return data


def error_of(data: object, source: str = "x.yaml") -> str:
    with pytest.raises(ScenarioError) as info:
        parse_scenario(data, source)
    return str(info.value)


def test_design_example_parses_with_degrees_converted():
    text = DESIGN_EXAMPLE.replace("yaw: 0}\n  - {shape: cyl", "yaw: 90}\n  - {shape: cyl")
    s = loads_scenario(text)
    assert s.name == "fig17-danger-only-passage"
    assert s.arena_size == (6.0, 4.0)
    assert s.start == Pose(-2.5, 0.0, 0.0)
    assert s.goal == Goal(2.5, 0.5, 0.2)
    assert s.obstacles == (BoxObstacle((0.0, 0.6), (0.3, 1.6, 0.4), math.pi / 2),
                           CylinderObstacle((1.2, -0.5), 0.15, 0.4))
    assert s.danger == (DangerBox((-1.0, 0.0), (0.6, 1.2), 0.0),)
    assert s.noise == Noise() and s.limits == Limits(600)


def test_optional_keys_take_defaults_and_the_file_stem_names_it(tmp_path):
    path = tmp_path / "tiny.yaml"
    path.write_text("arena: {size: [3, 2]}\nstart: {x: -1, y: 0}\ngoal: {x: 1, y: 0}\n")
    s = load_scenario(path)
    assert (s.name, s.source, s.goal.radius, s.start.yaw) == ("tiny", str(path), 0.2, 0.0)
    assert s.obstacles == () and s.danger == () and s.limits == Limits(600, 80)


def test_limits_set_both_step_counts():
    s = parse_scenario(minimal(limits={"max_steps": 1500, "stuck_steps": 300}))
    assert s.limits == Limits(max_steps=1500, stuck_steps=300)
    assert parse_scenario(minimal(limits={"stuck_steps": 5})).limits == Limits(600, 5)


@pytest.mark.parametrize(("data", "message"), [
    (minimal(colour="red"),
     "x.yaml: colour: unknown key (expected name, arena, start, goal, obstacles, danger, "
     "noise, limits)"),
    (minimal(obstacles=[{"shape": "box", "center": [0, 1], "size": [1, 1, 1], "colour": 1}]),
     "x.yaml: obstacles[0].colour: unknown key (expected shape, center, size, yaw)"),
    (minimal(obstacles=[{"shape": "cylinder", "center": [0, 1], "radius": 1, "height": 1},
                        {"shape": "box", "center": [0, 1], "size": [1, 1]}]),
     "x.yaml: obstacles[1].size: expected 3 numbers, found 2"),
    (minimal(danger=[{"shape": "disc", "center": [0, 1], "radius": 0.2, "yaw": 3}]),
     "x.yaml: danger[0].yaw: unknown key (expected shape, center, radius)"),
    (minimal(obstacles=[{"shape": "cone", "center": [0, 1]}]),
     "x.yaml: obstacles[0].shape: expected 'box' or 'cylinder', found 'cone'"),
    (minimal(danger=[{"center": [0, 1], "radius": 0.2}]),
     "x.yaml: danger[0].shape: missing required key (expected 'box' or 'disc')"),
    (minimal(obstacles=[{"shape": "cylinder", "center": [0, 1], "radius": 0.2}]),
     "x.yaml: obstacles[0].height: missing required key"),
    (minimal(start={"x": "left", "y": 0}), "x.yaml: start.x: expected a number, found 'left'"),
    (minimal(start={"x": True, "y": 0}), "x.yaml: start.x: expected a number, found true"),
    (minimal(goal={"x": 1, "y": float("nan")}),
     "x.yaml: goal.y: expected a finite number, found nan"),
    (minimal(goal={"x": 1, "y": 0, "radius": 0}),
     "x.yaml: goal.radius: expected a number > 0, found 0"),
    (minimal(arena={"size": 6}), "x.yaml: arena.size: expected a list of 2 numbers, found 6"),
    (minimal(arena={"size": [6, -4]}), "x.yaml: arena.size[1]: expected a number > 0, found -4"),
    (minimal(start=[1, 2]), "x.yaml: start: expected a mapping, found a list of 2"),
    (minimal(obstacles={"shape": "box"}), "x.yaml: obstacles: expected a list, found a mapping"),
    (minimal(noise={"seed": 1.5}), "x.yaml: noise.seed: expected an integer, found 1.5"),
    (minimal(noise={"slip": -0.1}), "x.yaml: noise.slip: expected a number >= 0, found -0.1"),
    (minimal(limits={"max_steps": 0}),
     "x.yaml: limits.max_steps: expected an integer >= 1, found 0"),
    (minimal(limits={"stuck_steps": 0}),
     "x.yaml: limits.stuck_steps: expected an integer >= 1, found 0"),
    (minimal(limits={"stuck_steps": 2.5}),
     "x.yaml: limits.stuck_steps: expected an integer, found 2.5"),
    (minimal(limits={"stuck": 200}),
     "x.yaml: limits.stuck: unknown key (expected max_steps, stuck_steps)"),
    ({"arena": {"size": [6, 4]}, "goal": {"x": 1, "y": 0}}, "x.yaml: start: missing required key"),
    ([1, 2], "x.yaml: expected a mapping, found a list of 2"),
])
def test_schema_errors_name_the_key_path(data, message):
    assert error_of(data) == message


@pytest.mark.parametrize(("data", "message"), [
    (minimal(start={"x": 3.5, "y": 0.0}),
     "x.yaml: start: (3.5, 0.0) is outside the 6.0 x 4.0 arena"),
    (minimal(goal={"x": 0.0, "y": -2.5}),
     "x.yaml: goal: (0.0, -2.5) is outside the 6.0 x 4.0 arena"),
    (minimal(obstacles=[{"shape": "cylinder", "center": [2.0, 0.0], "radius": 0.3,
                         "height": 0.4}]),
     "x.yaml: goal: (2.0, 0.0) is inside obstacles[0]"),
    (minimal(obstacles=[{"shape": "box", "center": [0, 0], "size": [1, 1, 1]},
                        {"shape": "box", "center": [-2.0, 0.3], "size": [1, 0.2, 1], "yaw": 90}]),
     "x.yaml: start: (-2.0, 0.0) is inside obstacles[1]"),
    (minimal(danger=[{"shape": "disc", "center": [3.2, 0], "radius": 0.5}]),
     "x.yaml: danger[0].center: (3.2, 0.0) is outside the 6.0 x 4.0 arena"),
    (minimal(goal={"x": -1.9, "y": 0.0}),
     "x.yaml: goal: the start (-2.0, 0.0) is already within the goal radius 0.2"),
])
def test_places_are_checked_against_arena_and_obstacles(data, message):
    assert error_of(data) == message


def test_yaml_syntax_error_reports_line_and_column():
    with pytest.raises(ScenarioError) as info:
        loads_scenario("arena: {size: [6, 4]}\nstart: {x: 1, y: 2\ngoal: {x: 1}\n", "bad.yaml")
    assert str(info.value).startswith("bad.yaml:3:5: invalid YAML: ")


MINIMAL_TEXT = "arena: {size: [6, 4]}\nstart: {x: -2, y: 0}\ngoal: {x: 2, y: 0}\n"


@pytest.mark.parametrize(("text", "message"), [
    (MINIMAL_TEXT + "goal: {x: 1, y: 1}\n",
     "dup.yaml:4:1: invalid YAML: duplicate key 'goal' (first on line 3)"),
    (MINIMAL_TEXT.replace("x: -2, y: 0", "x: -2, y: 0, x: 1"),
     "dup.yaml:2:22: invalid YAML: duplicate key 'x' (first on line 2)"),
    (MINIMAL_TEXT + "noise: {seed: " + "9" * 4301 + "}\n",
     "dup.yaml:4:15: invalid YAML: a number of 4301 characters (at most 100)"),
    (MINIMAL_TEXT + "noise: " + "[" * 50_000 + "]" * 50_000 + "\n",
     "dup.yaml:4:39: invalid YAML: nested more than 32 levels deep"),
])
def test_yaml_that_pyyaml_accepts_or_crashes_on_is_refused_at_its_line(text, message):
    # the top mapping is level 1, so the 32nd "[" (column 8 + 31) is level 33
    with pytest.raises(ScenarioError) as info:
        loads_scenario(text, "dup.yaml")
    assert str(info.value) == message


def test_a_start_on_danger_is_refused():
    assert error_of(minimal(danger=[{"shape": "box", "center": [0, 0], "size": [1, 1]},
                                    {"shape": "disc", "center": [-2.1, 0.1], "radius": 0.3}])) \
        == ("x.yaml: start: (-2.0, 0.0) is on danger[1]: a robot may cross danger but not start "
            "on it")


def test_an_arena_larger_than_the_oracle_can_map_is_refused():
    # 20 x 20 m is the limit: 1000 x 1000 cells of 2 cm
    assert parse_scenario(minimal(arena={"size": [20.0, 20.0]})).arena_size == (20.0, 20.0)
    assert error_of(minimal(arena={"size": [1000.0, 1000.0]})) == (
        "x.yaml: arena.size: 1000.0 x 1000.0 m is more than the 400 m2 allowed (the oracle "
        "maps the whole arena in 2 cm cells)")


def test_yaml_is_loaded_safely():
    with pytest.raises(ScenarioError, match="invalid YAML"):
        loads_scenario("!!python/object/apply:os.system ['true']\n", "evil.yaml")


def test_oversized_and_missing_files_are_clear_errors(tmp_path):
    big = tmp_path / "big.yaml"
    big.write_text("#" * (MAX_FILE_BYTES + 1))
    with pytest.raises(ScenarioError, match=r"big.yaml: the file has \d+ bytes"):
        load_scenario(big)
    with pytest.raises(ScenarioError, match="cannot read the file"):
        load_scenario(tmp_path / "absent.yaml")


def test_obstacle_distance_and_walls():
    s = parse_scenario(minimal(obstacles=[
        {"shape": "box", "center": [0, 0], "size": [0.4, 0.2, 0.3], "yaw": 90},
        {"shape": "cylinder", "center": [1.0, 1.0], "radius": 0.25, "height": 0.3}]))
    assert s.obstacle_distance(0.0, 0.5) == pytest.approx(0.3)  # rotated: 0.2 m half-length on y
    assert s.obstacle_distance(0.5, 0.0) == pytest.approx(0.4)
    assert s.obstacle_distance(1.0, 1.5) == pytest.approx(0.25)
    assert s.obstacle_distance(2.9, -1.5) == pytest.approx(0.1)  # wall at x = 3
    assert bool(s.in_obstacle(0.0, 0.0)) and not bool(s.in_obstacle(0.0, 0.5, margin=0.29))
    assert bool(s.in_obstacle(0.0, 0.5, margin=0.31))
    assert bool(s.in_arena(2.9, 0.0, margin=0.1)) and not bool(s.in_arena(2.95, 0.0, 0.1))
    grid = s.obstacle_distance(np.array([0.0, 0.5]), np.array([0.5, 0.0]))
    np.testing.assert_allclose(grid, [0.3, 0.4])


def test_danger_membership_and_exact_segment_length():
    s = parse_scenario(minimal(danger=[
        {"shape": "box", "center": [0, 0], "size": [1.0, 0.4], "yaw": 0},
        {"shape": "disc", "center": [0.5, 0.0], "radius": 0.25},
        {"shape": "box", "center": [-1.5, 1.0], "size": [0.2, 0.2], "yaw": 45}]))
    assert bool(s.on_danger(0.0, 0.0)) and bool(s.on_danger(0.7, 0.0))
    assert not bool(s.on_danger(0.0, 0.3))
    # box [-0.5, 0.5] and disc [0.25, 0.75] overlap on y = 0: union [-0.5, 0.75]
    assert s.danger_length((-2.0, 0.0), (2.0, 0.0)) == pytest.approx(1.25)
    assert s.danger_length((0.0, -1.0), (0.0, 1.0)) == pytest.approx(0.4)
    assert s.danger_length((-2.0, 0.5), (2.0, 0.5)) == 0.0
    assert s.danger_length((0.1, 0.0), (0.2, 0.0)) == pytest.approx(0.1)
    # the rotated square's diagonal runs along x: 0.2 * sqrt(2)
    assert s.danger_length((-2.0, 1.0), (-1.0, 1.0)) == pytest.approx(0.2 * math.sqrt(2))
    assert DangerDisc((0, 0), 1.0).segment_span((0.0, 0.0), (0.0, 0.0)) == (0.0, 1.0)


@pytest.mark.parametrize("path", SCENARIOS, ids=lambda p: p.name)
def test_every_shipped_scenario_loads_and_is_solvable(path):
    s = load_scenario(path)
    assert s.name.startswith(path.stem)
    assert path.read_text().startswith("# Figure") or not path.stem.startswith("fig")
    assert is_solvable(s)


def test_all_paper_figures_are_shipped():
    assert {p.stem for p in SCENARIOS} >= {"fig06", "fig08", "fig11", "fig12", "fig14",
                                           "fig17", "fig18"}


def test_fig17_danger_is_the_only_passage_and_fig18_can_be_bypassed():
    fig17 = load_scenario(SCENARIOS[0].with_name("fig17.yaml"))
    fig18 = load_scenario(SCENARIOS[0].with_name("fig18.yaml"))
    assert not is_solvable(fig17, danger_cost=math.inf)
    assert is_solvable(fig18, danger_cost=math.inf)
    s, g = fig18.start, fig18.goal
    assert fig18.danger_length((s.x, s.y), (g.x, g.y)) > 0  # danger lies on the straight line


coords = st.floats(-1.5, 1.5)


@given(a=st.tuples(coords, coords), b=st.tuples(coords, coords),
       box=st.tuples(coords, coords, st.floats(0.05, 1.0), st.floats(0.05, 1.0),
                     st.floats(0, 180)),
       disc=st.tuples(coords, coords, st.floats(0.05, 0.8)))
def test_danger_length_agrees_with_dense_sampling(a, b, box, disc):
    # built directly: the patches may cover the start, which the schema refuses
    s = Scenario("t", (6.0, 4.0), Pose(-2.0, 0.0), Goal(2.0, 0.0), danger=(
        DangerBox((box[0], box[1]), (box[2], box[3]), math.radians(box[4])),
        DangerDisc((disc[0], disc[1]), disc[2])))
    t = (np.arange(20000) + 0.5) / 20000
    xs, ys = a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])
    sampled = s.on_danger(xs, ys).mean() * math.dist(a, b)
    assert s.danger_length(a, b) == pytest.approx(sampled, abs=3e-4 * max(1.0, math.dist(a, b)))
