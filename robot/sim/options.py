"""How to run an episode: `EpisodeOptions` and the bounds of its noise settings.

Kept apart from the runner so the command line can check its options without importing the
simulator or the vision.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from ..core.nao import RESOLUTIONS
from ..rulebases import Overrides

__all__ = ["NOISE_BOUNDS", "EpisodeOptions"]

NOISE_BOUNDS: dict[str, tuple[float, float, bool]] = {
    "image_sigma": (0.0, math.inf, False),
    "salt_pepper": (0.0, 1.0, False),
    "brightness": (0.0, math.inf, True),  # True: the lower bound itself is excluded
    "slip": (0.0, 1.0, False),
    "odometry_drift": (-math.inf, math.inf, False),
}
"""The finite values each noise option of `EpisodeOptions` (and of ``robot-nav``) accepts."""


@dataclass(frozen=True)
class EpisodeOptions:
    """How to run an episode; None means "as the scenario says"."""

    resolution: str = "160x120"
    seed: int | None = None
    max_steps: int | None = None
    stuck_steps: int | None = None  # goal no nearer (by 5 cm) for this many steps: stop
    image_sigma: float | None = None
    salt_pepper: float = 0.0  # fraction of pixels set to black or white
    brightness: float = 1.0  # light level: the rendered colours are scaled by it
    slip: float | None = None
    odometry_drift: float = 0.0  # heading error per metre walked, rad/m
    rulebases: Overrides = field(default_factory=dict)
    keep_stages: bool = False  # keep every frame's vision stages (for the video)
    gui: bool = False

    def __post_init__(self) -> None:
        if self.resolution not in RESOLUTIONS:
            raise ValueError(f"resolution: expected one of {', '.join(RESOLUTIONS)}, "
                             f"found {self.resolution!r}")
        for name, least in (("seed", 0), ("max_steps", 1), ("stuck_steps", 1)):
            value = getattr(self, name)
            if value is not None and (not isinstance(value, int) or value < least):
                raise ValueError(f"{name}: expected an integer >= {least}, found {value!r}")
        for name, (low, high, above) in NOISE_BOUNDS.items():
            value = getattr(self, name)
            if value is not None and not (math.isfinite(value) and low <= value <= high):
                raise ValueError(f"{name}: expected a finite number in [{low:g}, {high:g}], "
                                 f"found {value!r}")
            if above and value == low:
                raise ValueError(f"{name}: expected a number > {low:g}, found {value:g}")
