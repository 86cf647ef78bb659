"""The kinematic moveTo walk: exact poses, seeded slip, odometry drift."""

from __future__ import annotations

import math

import numpy as np
import pytest

from robot.core.angles import wrap_angle
from robot.core.motion import Move
from robot.core.scenario import Pose
from robot.sim.walk import (
    WalkModel,
    apply_move,
    odometry_update,
    relative,
    walk_step,
)


def close(a: Pose, b: Pose, tol: float = 1e-12) -> bool:
    return (abs(a.x - b.x) < tol and abs(a.y - b.y) < tol
            and abs(wrap_angle(a.yaw - b.yaw)) < tol)


def test_move_translates_in_the_start_frame_then_turns():
    pose = apply_move(Pose(1.0, 2.0, math.pi / 2), Move(0.1, 0.2, 0.3))
    assert close(pose, Pose(1.0 - 0.2, 2.0 + 0.1, math.pi / 2 + 0.3))


def test_towards_is_turn_then_walk_straight():
    start, phi = Pose(0.5, -0.5, 0.4), math.radians(30)
    moved = apply_move(start, Move.towards(phi, 0.1))
    turned = apply_move(apply_move(start, Move(0, 0, phi)), Move(0.1, 0, 0))
    assert close(moved, turned)
    assert Move.towards(phi).distance == pytest.approx(0.1)


def test_ten_exact_steps_along_a_square():
    pose, rng = Pose(0.0, 0.0, 0.0), np.random.default_rng(0)
    for _ in range(4):
        for _ in range(10):
            pose, odom = walk_step(pose, pose, Move(0.1, 0, 0), WalkModel(), rng)
            assert odom == pose
        pose = apply_move(pose, Move(0, 0, math.pi / 2))
    assert close(pose, Pose(0.0, 0.0, 0.0), tol=1e-9)


def test_yaw_stays_wrapped():
    pose = apply_move(Pose(0, 0, 3.0), Move(0, 0, 0.5))
    assert -math.pi <= pose.yaw < math.pi
    assert pose.yaw == pytest.approx(3.5 - 2 * math.pi)


def test_slip_is_seeded_zero_mean_and_scaled_by_the_step():
    model, move = WalkModel(slip=0.1), Move.towards(0.2)
    def run(seed):
        rng, pose, odom = np.random.default_rng(seed), Pose(0, 0, 0), Pose(0, 0, 0)
        for _ in range(20):
            pose, odom = walk_step(pose, odom, move, model, rng)
        return pose, odom
    assert run(7) == run(7)
    assert run(7)[0] != run(8)[0]
    pose, odom = run(7)
    assert pose != odom  # the odometry never sees the slip
    assert close(odom, run(9)[1])  # and is the same whatever the slip did
    rng = np.random.default_rng(0)
    ends = np.array([(q.x, q.y) for q, _ in (
        walk_step(Pose(0, 0, 0), Pose(0, 0, 0), Move(0.1, 0, 0), model, rng)
        for _ in range(4000))])
    assert np.mean(ends[:, 0]) == pytest.approx(0.1, abs=0.001)
    assert np.std(ends[:, 0]) == pytest.approx(0.01, rel=0.1)  # 10 % of a 0.1 m step


def test_odometry_drift_diverges_as_specified():
    model = WalkModel(odom_scale=0.05, odom_yaw_drift=0.1)
    truth = odom = Pose(0.0, 0.0, 0.0)
    rng = np.random.default_rng(0)
    for _ in range(10):
        truth, odom = walk_step(truth, odom, Move(0.1, 0.0, 0.0), model, rng)
    assert close(truth, Pose(1.0, 0.0, 0.0), tol=1e-9)
    assert odom.yaw == pytest.approx(0.1 * 1.0)  # 0.1 rad per metre over 1 m
    # each step is 0.105 m along the heading before it, which grows by 0.01 rad per step
    expect = sum(0.105 * np.exp(1j * 0.01 * k) for k in range(10))
    assert (odom.x, odom.y) == pytest.approx((expect.real, expect.imag))
    assert odometry_update(Pose(0, 0, 0), Move(0, 0, 0.3), model).yaw == pytest.approx(0.3)


def test_relative_inverts_apply_move():
    pose = Pose(1.0, -0.5, 2.0)
    moved = apply_move(pose, Move(0.3, -0.2, 0.0))
    assert relative(pose, moved.x, moved.y) == pytest.approx((0.3, -0.2))
