"""Rendering the bottom camera: the OpenGL matrices pybullet's renderer takes, and what the
simulation does to a rendered frame (pixel noise, salt and pepper, dim light). The camera's
mounting and optics are `robot.core.nao.CameraSpec`; where it looks, `robot.core.view_geometry`.
"""

from __future__ import annotations

import math

import numpy as np

from ..core.arrays import ByteArray, FloatArray
from ..core.nao import CameraSpec
from ..core.scenario import Pose
from ..core.view_geometry import camera_axes

__all__ = ["add_image_noise", "add_salt_and_pepper", "dim", "projection_matrix", "view_matrix"]


def view_matrix(spec: CameraSpec, pose: Pose) -> tuple[float, ...]:
    """OpenGL view matrix, column-major (the layout pybullet's getCameraImage takes)."""
    eye, forward, right, up = camera_axes(spec, pose)
    m = np.eye(4)
    m[0, :3], m[1, :3], m[2, :3] = right, up, -forward
    m[:3, 3] = -m[:3, :3] @ eye
    return tuple(float(v) for v in m.T.ravel())


def projection_matrix(spec: CameraSpec) -> tuple[float, ...]:
    """OpenGL perspective projection with separate horizontal and vertical fields of view."""
    n, f = spec.near_m, spec.far_m
    m = np.zeros((4, 4))
    m[0, 0] = 1.0 / math.tan(math.radians(spec.hfov_deg) / 2)
    m[1, 1] = 1.0 / math.tan(math.radians(spec.vfov_deg) / 2)
    m[2, 2] = -(f + n) / (f - n)
    m[2, 3] = -2.0 * f * n / (f - n)
    m[3, 2] = -1.0
    return tuple(float(v) for v in m.T.ravel())


def add_image_noise(rgb: ByteArray, sigma: float, rng: np.random.Generator) -> ByteArray:
    """Zero-mean Gaussian pixel noise of ``sigma`` intensity levels, rounded and clipped."""
    if sigma <= 0:
        return rgb
    noisy = rgb.astype(np.float64) + rng.normal(0.0, sigma, rgb.shape)
    return np.clip(np.rint(noisy), 0, 255).astype(np.uint8)


def add_salt_and_pepper(rgb: ByteArray, fraction: float, rng: np.random.Generator) -> ByteArray:
    """Set about ``fraction`` of the pixels to black or white (equally likely), at random."""
    if fraction <= 0:
        return rgb
    out = rgb.copy()
    hit = rng.random(rgb.shape[:2]) < fraction
    out[hit] = np.where(rng.random(int(hit.sum())) < 0.5, 0, 255)[:, None]
    return out


def dim(rgb: ByteArray, brightness: float) -> ByteArray:
    """The frame under ``brightness`` times the light: colours scaled, rounded and clipped."""
    if brightness == 1:
        return rgb
    # typed: numpy 1.26's stubs give Any
    scaled: FloatArray = np.rint(rgb * brightness)
    return np.clip(scaled, 0, 255).astype(np.uint8)
