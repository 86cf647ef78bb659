"""Episode speed: 300 decisions at 160x120, rendering included, wall-clock.

A 40 m hall with a few obstacles and danger patches and the goal 35 m away, so the robot
walks all 300 decisions (the episode's own `wall_s`: render, noise, YUV packing, vision,
planner, walk and contact checks). Run with ``python bench/episode.py [--planner NAME]``.
"""

from __future__ import annotations

import argparse
import platform

from robot.core.scenario import parse_scenario
from robot.episodes import run_named
from robot.planners import PLANNERS
from robot.sim.runner import EpisodeOptions

HALL = {
    "name": "hall-300-decisions",
    "arena": {"size": [40.0, 4.0]},
    "start": {"x": -19.0, "y": 0.0, "yaw": 0},
    "goal": {"x": 16.0, "y": 0.0, "radius": 0.2},
    "obstacles": [{"shape": "cylinder", "center": [-15.0 + 6 * k, 0.9 * (-1) ** k],
                   "radius": 0.2, "height": 0.4} for k in range(6)],
    "danger": [{"shape": "box", "center": [-12.0 + 6 * k, -0.9 * (-1) ** k], "size": [0.6, 0.6],
                "yaw": 0} for k in range(5)],
}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--planner", default="fuzzy-mdp", choices=list(PLANNERS))
    parser.add_argument("--resolution", default="160x120")
    args = parser.parse_args()
    scenario = parse_scenario(HALL, source="bench/episode.py")
    options = EpisodeOptions(resolution=args.resolution, max_steps=300, stuck_steps=10**6)
    m = run_named(scenario, args.planner, options).metrics
    print(f"{platform.processor() or platform.machine()}: {args.planner} at {args.resolution}: "
          f"{m['steps']} decisions in {m['wall_s']:.2f} s wall "
          f"({1000 * m['wall_s'] / m['steps']:.1f} ms per decision, of which "
          f"{m['decision_ms_median']:.2f} ms median vision + planner), "
          f"{m['collisions']} collisions")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
