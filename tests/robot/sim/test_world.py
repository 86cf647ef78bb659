"""The PyBullet world: exact palette colours, a hidden robot, contact queries, determinism."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest

from robot.core.nao import CameraSpec
from robot.core.scenario import Pose, parse_scenario
from robot.core.view_geometry import ground_footprint
from robot.sim.world import Palette, World

RED, GREEN, YELLOW, BLUE = (255, 0, 0), (0, 255, 0), (255, 255, 0), (0, 0, 255)


def scene(obstacles=(), danger=(), goal=(1.2, 0.0), size=(3.0, 2.0)):
    return parse_scenario({
        "name": "world-test", "arena": {"size": list(size)},
        "start": {"x": -1.0, "y": 0.0}, "goal": {"x": goal[0], "y": goal[1], "radius": 0.2},
        "obstacles": list(obstacles), "danger": list(danger)})


def mask(img: np.ndarray, rgb: tuple[int, int, int]) -> np.ndarray:
    return np.all(img == np.array(rgb, dtype=np.uint8), axis=-1)


@pytest.fixture(scope="module")
def empty():
    with World(scene()) as world:
        yield world


def test_the_floor_renders_pure_green(empty):
    img = empty.render(Pose(0.0, 0.0, 0.3))
    assert img.shape == (120, 160, 3) and img.dtype == np.uint8
    assert mask(img, GREEN).all()


def test_a_red_wall_straight_ahead_fills_the_upper_image(empty):
    img = empty.render(Pose(1.5 - 0.45, 0.6, 0.0))  # 0.45 m from the east wall, facing it
    red = mask(img, RED)
    # rays above ~11 degrees over the optical axis meet the wall: rows 0-32 of 120
    assert red[:30].all() and not red[36:].any()
    assert mask(img, GREEN)[36:].all()
    assert (red | mask(img, GREEN)).all()  # nothing but exact palette colours


def test_danger_and_target_render_in_exact_colours():
    patches = [{"shape": "box", "center": [-0.6, 0.15], "size": [0.2, 0.2], "yaw": 0}]
    with World(scene(danger=patches, goal=(-0.6, -0.15))) as world:
        img = world.render(Pose(-1.0, 0.0, 0.0))
    yellow, blue = mask(img, YELLOW), mask(img, BLUE)
    assert yellow.sum() > 100 and blue.sum() > 100
    assert (yellow | blue | mask(img, GREEN)).all()
    cols = np.nonzero(yellow)[1].mean(), np.nonzero(blue)[1].mean()
    assert cols[0] < 80 < cols[1]  # the patch on the robot's left shows on the image's left


def test_footprint_edges_agree_with_the_rendered_image():
    fp = ground_footprint(CameraSpec())
    x0 = -1.0
    def yellow_rows(lo, hi):
        strip = [{"shape": "box", "center": [x0 + (lo + hi) / 2, 0.0], "size": [hi - lo, 0.2]}]
        with World(scene(danger=strip)) as world:
            return np.nonzero(mask(world.render(Pose(x0, 0.0, 0.0)), YELLOW).any(axis=1))[0]
    assert yellow_rows(fp.far_m - 0.02, fp.far_m + 0.2)[0] == 0  # reaches the top row
    assert yellow_rows(fp.far_m + 0.01, fp.far_m + 0.2).size == 0
    assert yellow_rows(fp.near_m - 0.05, fp.near_m + 0.02)[-1] == 119  # the bottom row
    assert yellow_rows(fp.near_m - 0.05, fp.near_m - 0.01).size == 0


def test_the_robot_is_hidden_from_its_own_camera():
    spec = CameraSpec(head_pitch_rad=0.5)  # nodding far enough to see its own feet
    with World(scene(), camera=spec) as world:
        shown = world.render(Pose(0.0, 0.0, 0.0), hide_robot=False)
        hidden = world.render(Pose(0.0, 0.0, 0.0))
        again = world.render(Pose(0.0, 0.0, 0.0), hide_robot=False)
    robot = Palette().robot
    assert mask(shown, robot).sum() > 100
    assert mask(hidden, GREEN).all()
    np.testing.assert_array_equal(shown, again)  # the colours come back after rendering


@pytest.mark.parametrize(("obstacle", "touching"), [
    ({"shape": "box", "center": [0.5, 0.0], "size": [0.2, 0.4, 0.3], "yaw": 0}, 0.4 - 0.14),
    ({"shape": "box", "center": [0.5, 0.0], "size": [0.2, 0.4, 0.05], "yaw": 0}, 0.4 - 0.14),
    ({"shape": "cylinder", "center": [0.5, 0.0], "radius": 0.1, "height": 0.3}, 0.4 - 0.14),
])
def test_collisions_with_obstacles_and_not_a_centimetre_away(obstacle, touching):
    with World(scene([obstacle])) as world:
        assert world.collides(Pose(touching + 0.005, 0.0, 0.0))
        assert world.collides(Pose(0.5, 0.0, 1.0))
        assert not world.collides(Pose(touching - 0.01, 0.0, 0.0))
        assert world.clearance(Pose(touching - 0.01, 0.0, 0.0)) == pytest.approx(0.01, abs=1e-4)


def test_walls_collide(empty):
    edge = 1.5 - 0.14
    assert empty.collides(Pose(edge + 0.005, 0.3, 0.0))
    assert not empty.collides(Pose(edge - 0.01, 0.3, 0.0))
    assert empty.collides(Pose(0.0, -(1.0 - 0.14) - 0.005, 0.0))
    assert not empty.collides(Pose(0.0, -(1.0 - 0.14) + 0.01, 0.0))
    assert math.isinf(empty.clearance(Pose(0.0, 0.0, 0.0), max_distance=0.2))


def test_advance_stops_before_the_obstacle_and_reports_contact():
    obstacle = {"shape": "box", "center": [0.5, 0.0], "size": [0.2, 1.0, 0.3], "yaw": 0}
    with World(scene([obstacle])) as world:
        free = world.advance(Pose(-0.5, 0.0, 0.0), Pose(-0.4, 0.0, 0.2))
        assert free.pose == Pose(-0.4, 0.0, 0.2) and not free.contact
        blocked = world.advance(Pose(0.15, 0.0, 0.0), Pose(0.3, 0.0, 0.0))
        assert blocked.contact
        assert 0.4 - 0.14 - 0.003 <= blocked.pose.x <= 0.4 - 0.14
        assert not world.collides(blocked.pose)
        assert world.robot_pose == blocked.pose
        away = world.advance(blocked.pose, Pose(blocked.pose.x - 0.1, 0.0, 0.0))
        assert not away.contact


def test_two_worlds_render_identical_frames_and_close_independently():
    danger = [{"shape": "disc", "center": [-0.4, 0.1], "radius": 0.15}]
    obstacles = [{"shape": "box", "center": [0.0, -0.2], "size": [0.3, 0.3, 0.4], "yaw": 25}]
    poses = [Pose(-1.0, 0.0, 0.0), Pose(-0.6, -0.1, 0.4), Pose(-0.5, 0.3, -0.7)]
    with World(scene(obstacles, danger)) as a, World(scene(obstacles, danger)) as b:
        frames_a = [a.render(p) for p in poses]
        frames_b = [b.render(p) for p in poses]
        a.close()
        assert mask(b.render(poses[0]), YELLOW).any()
    for fa, fb in zip(frames_a, frames_b, strict=True):
        np.testing.assert_array_equal(fa, fb)
    assert any(mask(f, RED).any() for f in frames_a)


@pytest.mark.slow
def test_three_hundred_wandering_steps_touch_but_never_pass_through():
    from robot.core.motion import Move
    from robot.sim.camera import add_image_noise
    from robot.sim.walk import WalkModel, walk_step
    from robot.vision import rgb_to_yuyv

    obstacles = [{"shape": "box", "center": [0.3, 0.0], "size": [0.3, 0.6, 0.4], "yaw": 10}]
    scenario = scene(obstacles, [{"shape": "disc", "center": [-0.3, 0.3], "radius": 0.3}])
    rng, model = np.random.default_rng(0), WalkModel(slip=0.05)
    with World(scenario) as world:
        true = odom = scenario.start
        contacts = 0
        for k in range(300):
            frame = rgb_to_yuyv(add_image_noise(world.render(true), 2.0, rng))
            assert frame.shape == (120, 160, 2)
            intended, odom = walk_step(true, odom, Move.towards(0.4 * math.sin(k / 7)), model,
                                       rng)
            result = world.advance(true, intended)
            contacts += result.contact
            true = result.pose
            assert not world.collides(true)  # contact stops the robot; it never passes through
    assert contacts > 0  # the wandering walk does bump into things


def test_importing_the_world_neither_imports_pybullet_nor_touches_stderr() -> None:
    code = ("import sys, robot.sim.world; assert 'pybullet' not in sys.modules; "
            "print('still here', file=sys.stderr)")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            timeout=60, check=False)
    assert (result.returncode, result.stderr) == (0, "still here\n")
