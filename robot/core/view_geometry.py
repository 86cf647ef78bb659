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

from .arrays import FloatArray
from .grid import SHAPE, cell_bounds
from .nao import CameraSpec
from .scenario import Pose

__all__ = ["Footprint", "camera_axes", "camera_pose", "cell_ground_points", "cell_widths",
           "edge_points", "ground_footprint", "obstacle_edges", "obstacle_reach", "reach_rows"]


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


Rows = list[list[float]]
"""A (5, 5) plane as plain floats, row by row: a decision's geometry works on 25 numbers,
where a numpy call costs more than the arithmetic (`reach_rows`, `edge_points`)."""


@functools.lru_cache(maxsize=8)
def _floor_rows(spec: CameraSpec) -> tuple[Rows, Rows, list[float]]:
    """`_floor` as floats: each cell's lateral and forward floor position, and each row's cell
    width."""
    centres, widths = _floor(spec)
    return centres[:, :, 1].tolist(), centres[:, :, 0].tolist(), widths[:, 0].tolist()


_DEFAULT = CameraSpec()


def _from_left(row: list[float]) -> list[bool]:
    """Each cell of a row: its obstacle lies against its left side (its left neighbour holds
    at least as much as its right; beyond the view's border lies what the border cell shows)."""
    return [row[0] >= row[1], *(row[c - 1] >= row[c + 1] for c in range(1, len(row) - 1)),
            row[-2] >= row[-1]]


def reach_rows(obstacle: Rows, expansion: float, spec: CameraSpec | None = None) -> Rows:
    """`obstacle_reach` of the plane ``obstacle`` given as rows of floats, as rows of floats."""
    out = []
    for row, width in zip(obstacle, _floor_rows(spec or _DEFAULT)[2], strict=True):
        grown, left, last = expansion * len(row) * width, _from_left(row), len(row) - 1
        reached = []
        for c, f in enumerate(row):
            inner = 0.0  # the inner neighbour's drawn obstacle, where it continues this full one
            if f >= 1.0:
                if c < last and left[c + 1]:
                    inner = row[c + 1] * width
                if c and not left[c - 1] and not left[c]:
                    inner = row[c - 1] * width
            spill = grown - inner
            r = f * width - (0.0 if spill < 0.0 else spill)  # conditionals: max() costs more
            reached.append(0.0 if r < 0.0 else r)
        out.append(reached)
    return out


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
    return np.array(reach_rows(obstacle.tolist(), expansion, spec))


def edge_points(obstacle: Rows, reach: Rows, threshold: float = -math.inf,
                spec: CameraSpec | None = None) -> list[tuple[float, float]]:
    """`obstacle_edges` of the cells whose obstacle is at least ``threshold``, row by row, from
    the view's ``obstacle`` and its `reach_rows`."""
    lateral, ahead, widths = _floor_rows(spec or _DEFAULT)
    out = []
    for r, row in enumerate(obstacle):
        half, reached, left = widths[r] / 2, reach[r], _from_left(row)
        for c, f in enumerate(row):
            if f >= threshold:
                m = lateral[r][c]
                out.append((ahead[r][c], m + half - reached[c] if left[c]
                            else m - half + reached[c]))
    return out


def obstacle_edges(obstacle: FloatArray, expansion: float,
                   spec: CameraSpec | None = None) -> FloatArray:
    """(5, 5, 2) floor points (forward, left): per cell, the inner edge of its obstacle laid
    against the side whose neighbour holds more obstacle (the left on a tie), as a jamb fills
    a door's side cells from outside in; beyond the view's border lies what its border cell
    shows. The expansion is taken off (`obstacle_reach`)."""
    rows = obstacle.tolist()
    points = edge_points(rows, reach_rows(rows, expansion, spec), spec=spec)
    return np.array(points).reshape(*obstacle.shape, 2)
