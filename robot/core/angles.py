"""The one angle wrap every layer uses, so headings, bearings and poses agree on (-pi, pi)."""

from __future__ import annotations

import math

__all__ = ["wrap_angle"]


def wrap_angle(angle: float) -> float:
    """The angle in [-pi, pi)."""
    return (angle + math.pi) % (2 * math.pi) - math.pi
