"""Render speed of the simulated camera at the three camera resolutions.

fig17's room with the robot hidden, the median of 5 runs of 20 frames, plus the per-frame cost
of pixel noise and YUV 4:2:2 packing at each size. Run with ``python bench/render.py``.
"""

from __future__ import annotations

import itertools
import platform
from pathlib import Path

import numpy as np
from timing import median_seconds

from robot.core.nao import CameraSpec
from robot.core.scenario import Pose, load_scenario
from robot.sim.camera import add_image_noise
from robot.sim.world import World
from robot.vision import rgb_to_yuyv

SCENARIO = Path(__file__).resolve().parents[1] / "robot" / "scenarios" / "fig17.yaml"


def main() -> int:
    scenario = load_scenario(SCENARIO)
    rng = np.random.default_rng(0)
    start = scenario.start
    print(f"{platform.processor() or platform.machine()}, {SCENARIO.name}")
    print("| resolution | render | noise | YUV packing |")
    print("|---|---|---|---|")
    for resolution in ("160x120", "320x240", "640x480"):
        with World(scenario, CameraSpec.preset(resolution)) as world:
            frame = world.render(start)
            walk = itertools.cycle([Pose(start.x + 0.02 * k, start.y, start.yaw + 0.05 * k)
                                    for k in range(20)])  # a short walk, turning, repeated
            render = 1000 * median_seconds(lambda w=world, p=walk: w.render(next(p)), repeat=5,
                                           number=20)
        noise = 1000 * median_seconds(lambda frame=frame: add_image_noise(frame, 2.0, rng),
                                      repeat=5, number=20)
        packing = 1000 * median_seconds(lambda frame=frame: rgb_to_yuyv(frame), repeat=5,
                                        number=20)
        print(f"| {resolution} | {render:.1f} ms | {noise:.2f} ms | {packing:.2f} ms |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
