"""NAO's bottom head camera: its pose, OpenGL matrices, floor footprint and pixel noise.

Pure numpy, so planners, tests and docs can reason about what the robot sees without a
simulator. Numbers from Aldebaran's "Video camera" page for the V4 head: 60.9 x 47.6 degree
field of view, CameraBottom at (50.71 mm, 0, 17.74 mm) from the head-pitch axis, pitched
39.7 degrees down; plus the authors' HeadPitch of 0.35 rad, which also lowers the camera.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from robot.core.scenario import Pose

__all__ = [
    "RESOLUTIONS",
    "CameraSpec",
    "Footprint",
    "add_image_noise",
    "add_salt_and_pepper",
    "camera_pose",
    "dim",
    "ground_footprint",
    "projection_matrix",
    "view_matrix",
]

RESOLUTIONS: dict[str, tuple[int, int]] = {
    "160x120": (160, 120),  # kQQVGA, the authors' setting
    "320x240": (320, 240),  # kQVGA
    "640x480": (640, 480),  # kVGA
}


@dataclass(frozen=True)
class CameraSpec:
    """Intrinsics and mounting of the bottom camera; lengths in metres."""

    width: int = 160
    height: int = 120
    hfov_deg: float = 60.9
    vfov_deg: float = 47.6
    height_m: float = 0.464
    """Camera above the floor in StandInit with the head level (HeadPitch 0)."""
    pitch_deg: float = 39.7
    """Optical axis below the head's x axis."""
    head_pitch_rad: float = 0.35
    """HeadPitch, positive nods down; it turns the camera about the head-pitch axis."""
    forward_m: float = 0.05071
    """Camera ahead of the head-pitch axis, which sits above the robot's origin."""
    above_axis_m: float = 0.01774
    """Camera above the head-pitch axis."""
    near_m: float = 0.01
    far_m: float = 20.0

    @classmethod
    def preset(cls, resolution: str) -> CameraSpec:
        """The default camera at one of ``RESOLUTIONS`` ("160x120", "320x240", "640x480")."""
        return cls().with_resolution(resolution)

    def with_resolution(self, resolution: str) -> CameraSpec:
        if resolution not in RESOLUTIONS:
            raise ValueError(f"unknown resolution {resolution!r} "
                             f"(expected {', '.join(RESOLUTIONS)})")
        width, height = RESOLUTIONS[resolution]
        return replace(self, width=width, height=height)

    @property
    def total_pitch_rad(self) -> float:
        """Optical axis below the horizontal: camera pitch plus head pitch."""
        return math.radians(self.pitch_deg) + self.head_pitch_rad

    def mount(self) -> tuple[float, float]:
        """(forward, up) of the camera centre in the robot frame, head pitch applied."""
        c, s = math.cos(self.head_pitch_rad), math.sin(self.head_pitch_rad)
        axis_z = self.height_m - self.above_axis_m
        return (self.forward_m * c + self.above_axis_m * s,
                axis_z - self.forward_m * s + self.above_axis_m * c)


@dataclass(frozen=True)
class Footprint:
    """Where the image corners meet the floor, in the robot frame (x forward, y left).

    ``corners`` rows: top-left, top-right, bottom-right, bottom-left of the image.
    """

    corners: np.ndarray
    near_m: float
    far_m: float
    near_width_m: float
    far_width_m: float


def _axes(spec: CameraSpec, pose: Pose) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Eye position, forward, right and up unit vectors of the camera in the world."""
    fwd, up_m = spec.mount()
    cy, sy = math.cos(pose.yaw), math.sin(pose.yaw)
    cp, sp = math.cos(spec.total_pitch_rad), math.sin(spec.total_pitch_rad)
    eye = np.array([pose.x + fwd * cy, pose.y + fwd * sy, up_m])
    forward = np.array([cy * cp, sy * cp, -sp])
    up = np.array([cy * sp, sy * sp, cp])
    right = np.cross(forward, up)
    return eye, forward, right, up


def camera_pose(spec: CameraSpec, pose: Pose) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(eye, target, up) of the camera of a robot at ``pose``; target is 1 m along the axis."""
    eye, forward, _, up = _axes(spec, pose)
    return eye, eye + forward, up


def view_matrix(spec: CameraSpec, pose: Pose) -> tuple[float, ...]:
    """OpenGL view matrix, column-major (the layout pybullet's getCameraImage takes)."""
    eye, forward, right, up = _axes(spec, pose)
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


def ground_footprint(spec: CameraSpec) -> Footprint:
    """Intersect the rays through the image corners with the floor (robot at the origin)."""
    eye, forward, right, up = _axes(spec, Pose(0.0, 0.0, 0.0))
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


def add_image_noise(rgb: np.ndarray, sigma: float, rng: np.random.Generator) -> np.ndarray:
    """Zero-mean Gaussian pixel noise of ``sigma`` intensity levels, rounded and clipped."""
    if sigma <= 0:
        return rgb
    noisy = rgb.astype(np.float64) + rng.normal(0.0, sigma, rgb.shape)
    return np.clip(np.rint(noisy), 0, 255).astype(np.uint8)


def add_salt_and_pepper(rgb: np.ndarray, fraction: float, rng: np.random.Generator) -> np.ndarray:
    """Set about ``fraction`` of the pixels to black or white (equally likely), at random."""
    if fraction <= 0:
        return rgb
    out = rgb.copy()
    hit = rng.random(rgb.shape[:2]) < fraction
    out[hit] = np.where(rng.random(int(hit.sum())) < 0.5, 0, 255)[:, None]
    return out


def dim(rgb: np.ndarray, brightness: float) -> np.ndarray:
    """The frame under ``brightness`` times the light: colours scaled, rounded and clipped."""
    if brightness == 1:
        return rgb
    return np.clip(np.rint(rgb * brightness), 0, 255).astype(np.uint8)
