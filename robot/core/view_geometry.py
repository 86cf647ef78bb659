"""Where the cells of the 5x5 view lie on the floor, from the camera's mounting and optics.

The potential field needs distances to what the robot sees; the view grid itself carries only
fractions. Rays through each cell's centre pixel meet the floor at these points.
"""

from __future__ import annotations

import math

import numpy as np

from ..sim.camera import CameraSpec
from .grid import SHAPE, cell_bounds

__all__ = ["cell_ground_points"]


def cell_ground_points(spec: CameraSpec | None = None) -> np.ndarray:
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

