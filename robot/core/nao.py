"""NAO H25 V4 facts every layer shares: the body's dimensions and the bottom camera's mounting
and optics (pure data, no simulator).

Lengths are metres, masses kilograms, in the robot frame of REP 103 (x forward, y left,
z up, origin on the floor below the torso). Sources: Aldebaran's NAO documentation
(doc.aldebaran.com, "H25 - Links", "Video camera", "Masses" pages) for the link lengths and
the camera; everything marked *estimate* is a rounded reading of the robot's drawings.
Camera: 60.9 x 47.6 degree field of view, CameraBottom at (50.71 mm, 0, 17.74 mm) from the
head-pitch axis, pitched 39.7 degrees down; plus the authors' HeadPitch of 0.35 rad, which also
lowers the camera.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

__all__ = ["NAO", "RESOLUTIONS", "CameraSpec", "NaoDimensions"]

RESOLUTIONS: dict[str, tuple[int, int]] = {
    "160x120": (160, 120),  # kQQVGA, the authors' setting
    "320x240": (320, 240),  # kQVGA
    "640x480": (640, 480),  # kVGA
}


@dataclass(frozen=True)
class NaoDimensions:
    """The few numbers the simulation needs to look and collide like a NAO H25 V4."""

    height: float = 0.573
    """Overall height standing (Aldebaran: 573 mm)."""
    mass: float = 5.3
    """Whole-robot mass; only informative, the walk is kinematic."""
    radius: float = 0.14
    """Collision capsule radius: half the 275 mm shoulder width, rounded up."""
    neck_offset_z: float = 0.1265
    """Torso origin to the HeadYaw/HeadPitch axis (NeckOffsetZ)."""
    hip_offset_z: float = 0.085
    """Torso origin down to the hip joints (HipOffsetZ)."""
    hip_offset_y: float = 0.050
    """Half the distance between the hip joints (HipOffsetY)."""
    thigh_length: float = 0.100
    tibia_length: float = 0.1029
    foot_height: float = 0.04519
    """Ankle axis above the sole (FootHeight)."""
    torso_z_standinit: float = 0.3197
    """Torso origin above the floor in StandInit, so that the bottom camera sits at 0.464 m
    (0.464 - NeckOffsetZ - the camera's 17.74 mm above the head axis); legs bend ~13 mm."""
    torso_size: tuple[float, float, float] = (0.10, 0.16, 0.20)
    """Torso shell box (depth, width, height), centred 0.04 m above the torso origin; estimate."""
    head_radius: float = 0.065
    """Head shell sphere, centred 0.06 m above the head axis; estimate."""
    leg_size: tuple[float, float] = (0.07, 0.06)
    """Leg box cross-section (depth, width); estimate."""
    foot_size: tuple[float, float, float] = (0.16, 0.088, 0.03)
    """Foot box (length, width, thickness), toes 0.10 m ahead of the ankle; estimate."""
    foot_forward: float = 0.02
    """Foot box centre ahead of the ankle axis; estimate."""


NAO = NaoDimensions()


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
