"""A kinematic omnidirectional walk like NAOqi's ``moveTo(x, y, theta)``, with odometry.

``moveTo(x, y, theta)`` ends the walk at (x, y) in the robot's frame at the start, turned by
theta: the translation is expressed in the start frame and the turn is applied on top, so

    x' = x + forward cos(yaw) - left sin(yaw)
    y' = y + forward sin(yaw) + left cos(yaw)
    yaw' = yaw + turn

The authors command ``moveTo(step cos(phi), step sin(phi), phi)`` for a heading phi
(``Move.towards``), which lands where "turn by phi, then walk ``step`` straight" lands. The
body is a vertical capsule, so the path in between is the straight segment. Slip perturbs
the executed move, never the command; the odometry integrates the command (NAOqi's
``getRobotPosition(False)``) with optional systematic drift, and it is the only pose the
planner is given.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..core.angles import wrap_angle
from ..core.motion import Move
from ..core.scenario import Pose

__all__ = ["WalkModel", "apply_move", "odometry_update", "relative", "slip", "walk_step"]


def relative(pose: Pose, x: float, y: float) -> tuple[float, float]:
    """(forward, left) of the world point (x, y) as seen from ``pose``."""
    dx, dy = x - pose.x, y - pose.y
    c, s = math.cos(pose.yaw), math.sin(pose.yaw)
    return c * dx + s * dy, -s * dx + c * dy


@dataclass(frozen=True)
class WalkModel:
    """Noise and drift of the walk; the defaults give an exact walk and exact odometry."""

    slip: float = 0.0
    """Std. dev. of the executed forward and left components, as a fraction of the step's
    length; the turn gets ``slip * (|turn| + distance * 1 rad/m)``."""
    odom_scale: float = 0.0
    """Odometry reports translations ``1 + odom_scale`` times the command."""
    odom_yaw_drift: float = 0.0
    """Odometry heading error added per metre commanded (rad/m, positive = counter-clockwise)."""


def apply_move(pose: Pose, move: Move) -> Pose:
    """The pose after ``move`` from ``pose``, exactly (the formula in the module docstring)."""
    c, s = math.cos(pose.yaw), math.sin(pose.yaw)
    return Pose(pose.x + move.forward * c - move.left * s,
                pose.y + move.forward * s + move.left * c,
                wrap_angle(pose.yaw + move.turn))


def slip(move: Move, fraction: float, rng: np.random.Generator) -> Move:
    """The move actually executed: zero-mean Gaussian errors scaled by the step."""
    if fraction <= 0:
        return move
    d = move.distance
    ef, el, et = rng.normal(0.0, 1.0, 3)
    return Move(move.forward + fraction * d * ef, move.left + fraction * d * el,
                move.turn + fraction * (abs(move.turn) + d) * et)


def odometry_update(odom: Pose, move: Move, model: WalkModel) -> Pose:
    """Where the robot believes it is after commanding ``move`` from ``odom``."""
    k = 1.0 + model.odom_scale
    drift = model.odom_yaw_drift * move.distance
    return apply_move(odom, Move(k * move.forward, k * move.left, move.turn + drift))


def walk_step(true_pose: Pose, odom: Pose, move: Move, model: WalkModel,
              rng: np.random.Generator) -> tuple[Pose, Pose]:
    """(intended true pose, new odometry) for one command.

    The intended pose is where the robot would stop in free space; the world may stop it
    earlier on contact (``World.advance``). The odometry integrates the command either way.
    """
    return apply_move(true_pose, slip(move, model.slip, rng)), odometry_update(odom, move, model)
