"""Where the camera looks: its axes in the world, its floor footprint, and where the cells of
the 5x5 view lie on the floor, from the camera's mounting and optics (pure numpy).

The potential field needs distances to what the robot sees; the view grid itself carries only
fractions. Rays through each cell's centre pixel meet the floor at these points.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .arrays import FloatArray
from .grid import SHAPE, cell_bounds
from .nao import CameraSpec
from .scenario import Pose

__all__ = ["Footprint", "camera_axes", "camera_pose", "cell_ground_points", "ground_footprint"]


@dataclass(frozen=True)
class Footprint:
    """Where the image corners meet the floor, in the robot frame (x forward, y left).

    ``corners`` rows: top-left, top-right, bottom-right, bottom-left of the image.
    """

    corners: FloatArray
    near_m: float
    far_m: float
    near_width_m: float
    far_width_m: float


def camera_axes(spec: CameraSpec,
                pose: Pose) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """Eye position, forward, right and up unit vectors of the camera in the world."""
    fwd, up_m = spec.mount()
    cy, sy = math.cos(pose.yaw), math.sin(pose.yaw)
    cp, sp = math.cos(spec.total_pitch_rad), math.sin(spec.total_pitch_rad)
    eye = np.array([pose.x + fwd * cy, pose.y + fwd * sy, up_m])
    forward = np.array([cy * cp, sy * cp, -sp])
    up = np.array([cy * sp, sy * sp, cp])
    right = np.cross(forward, up)
    return eye, forward, right, up


def camera_pose(spec: CameraSpec, pose: Pose) -> tuple[FloatArray, FloatArray, FloatArray]:
    """(eye, target, up) of the camera of a robot at ``pose``; target is 1 m along the axis."""
    eye, forward, _, up = camera_axes(spec, pose)
    return eye, eye + forward, up


def ground_footprint(spec: CameraSpec) -> Footprint:
    """Intersect the rays through the image corners with the floor (robot at the origin)."""
    eye, forward, right, up = camera_axes(spec, Pose(0.0, 0.0, 0.0))
    tx = math.tan(math.radians(spec.hfov_deg) / 2)
    ty = math.tan(math.radians(spec.vfov_deg) / 2)
    corners = []
    for sx, sy in ((-1, 1), (1, 1), (1, -1), (-1, -1)):
        ray = forward + sx * tx * right + sy * ty * up
        if ray[2] >= 0:
            raise ValueError("the top of the image looks above the horizon; no floor footprint")
        hit = eye - ray * (eye[2] / ray[2])
        corners.append(hit[:2])
    pts = np.array(corners)
    return Footprint(corners=pts, near_m=float(pts[2, 0]), far_m=float(pts[0, 0]),
                     near_width_m=float(pts[3, 1] - pts[2, 1]),
                     far_width_m=float(pts[0, 1] - pts[1, 1]))


def cell_ground_points(spec: CameraSpec | None = None) -> FloatArray:
    """(5, 5, 2) floor points (forward, left) in metres, robot frame, of each cell's centre."""
    spec = spec or CameraSpec()
    bounds = cell_bounds(spec.width, spec.height)
    forward_m, up_m = spec.mount()
    pitch = spec.total_pitch_rad
    axis = np.array([math.cos(pitch), 0.0, -math.sin(pitch)])  # forward, left, up
    up = np.array([math.sin(pitch), 0.0, math.cos(pitch)])
    right = np.array([0.0, -1.0, 0.0])
    tx = math.tan(math.radians(spec.hfov_deg) / 2)
    ty = math.tan(math.radians(spec.vfov_deg) / 2)
    eye = np.array([forward_m, 0.0, up_m])
    points = np.zeros((*SHAPE, 2))
    for r, (v0, v1) in enumerate(bounds.rows):
        for c, (u0, u1) in enumerate(bounds.cols):
            sx = (u0 + u1) / spec.width - 1.0
            sy = 1.0 - (v0 + v1) / spec.height
            ray = axis + sx * tx * right + sy * ty * up
            hit = eye - ray * (eye[2] / ray[2])
            points[r, c] = hit[:2]
    return points

