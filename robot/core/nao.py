"""NAO H25 V4 dimensions the simulated robot is built from (pure data, no simulator).

Lengths are metres, masses kilograms, in the robot frame of REP 103 (x forward, y left,
z up, origin on the floor below the torso). Sources: Aldebaran's NAO documentation
(doc.aldebaran.com, "H25 - Links", "Video camera", "Masses" pages) for the link lengths and
the camera; everything marked *estimate* is a rounded reading of the robot's drawings.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["NAO", "NaoDimensions"]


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
