"""Where the camera looks: its axes in the world, its floor footprint, and where the cells of
the 5x5 view lie on the floor, from the camera's mounting and optics (pure numpy).

The potential field needs distances to what the robot sees; the view grid itself carries only
fractions. Rays through each cell's centre pixel meet the floor at these points. Where an
obstacle's edge lies is its fraction of the cell's floor width, less the vision's expansion
(``ViewGrid.expansion``, a share of the image width, so of the row's five cells).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from .arrays import BoolArray, FloatArray
from .grid import SHAPE, cell_bounds
from .nao import CameraSpec
from .scenario import Pose

__all__ = ["Footprint", "camera_axes", "camera_pose", "cell_ground_points", "cell_widths",
           "ground_footprint", "obstacle_edges", "obstacle_reach"]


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



@functools.lru_cache(maxsize=8)
def _floor(spec: CameraSpec) -> tuple[FloatArray, FloatArray]:
    """The cells' floor points (5, 5, 2) and each row's cell width (5, 1), read-only."""
    centres = cell_ground_points(spec)
    widths = np.abs(np.diff(centres[:, :, 1], axis=1)).mean(axis=1, keepdims=True)
    centres.setflags(write=False)
    widths.setflags(write=False)
    return centres, widths


def cell_widths(spec: CameraSpec | None = None) -> FloatArray:
    """(5, 1) metres: the lateral floor width of a cell of each row, at the row's centre
    (along one image row the floor is linear in the pixel column, so every cell of a row
    is as wide)."""
    return _floor(spec or CameraSpec())[1]


def _from_left(obstacle: FloatArray) -> BoolArray:
    """(5, 5) bool: each cell's obstacle lies against its left side (its left neighbour holds
    at least as much as its right; beyond the view's border lies what the border cell shows)."""
    left = np.empty(obstacle.shape, dtype=bool)
    np.greater_equal(obstacle[:, :-2], obstacle[:, 2:], out=left[:, 1:-1])
    np.greater_equal(obstacle[:, 0], obstacle[:, 1], out=left[:, 0])
    np.greater_equal(obstacle[:, -2], obstacle[:, -1], out=left[:, -1])
    return left


def obstacle_reach(obstacle: FloatArray, expansion: float,
                   spec: CameraSpec | None = None) -> FloatArray:
    """(5, 5) metres: how far each cell's obstacle reaches across it from the side it lies
    at (`obstacle_edges`), the vision's expansion taken off (``expansion`` of the image's
    width, five cells of the row), never below 0.

    The expansion grows an obstacle's edge, not each cell: where it spilled over into the next
    cell inwards (a full cell whose inner neighbour lies against it), that spill is taken off
    there, and only the rest here. Taken off, a wall's edge lies where the simulator put it to
    about a centimetre (tests/robot/sim/test_view_edges.py).
    """
    widths = cell_widths(spec)
    grown = expansion * len(widths) * widths
    drawn = obstacle * widths
    left = _from_left(obstacle)
    full = obstacle >= 1.0
    # the inner neighbour's drawn obstacle, where it continues this full cell's obstacle
    inner = np.zeros_like(drawn)
    inner[:, :-1] = np.where(full[:, :-1] & left[:, 1:], drawn[:, 1:], 0.0)
    inner[:, 1:] = np.where(full[:, 1:] & ~left[:, :-1] & ~left[:, 1:], drawn[:, :-1],
                            inner[:, 1:])
    return np.asarray(np.maximum(drawn - np.maximum(grown - inner, 0.0), 0.0))


def obstacle_edges(obstacle: FloatArray, expansion: float, spec: CameraSpec | None = None,
                   reach: FloatArray | None = None) -> FloatArray:
    """(5, 5, 2) floor points (forward, left): per cell, the inner edge of its obstacle laid
    against the side whose neighbour holds more obstacle (the left on a tie), as a jamb fills
    a door's side cells from outside in; beyond the view's border lies what its border cell
    shows. The expansion is taken off (`obstacle_reach`; ``reach`` is that of this view when
    the caller has measured it already, so a decision measures its view once)."""
    centres, widths = _floor(spec or CameraSpec())
    lateral = centres[:, :, 1]
    if reach is None:
        reach = obstacle_reach(obstacle, expansion, spec)
    edge = np.where(_from_left(obstacle), lateral + widths / 2 - reach,
                    lateral - widths / 2 + reach)
    return np.stack([centres[:, :, 0], edge], axis=-1)
