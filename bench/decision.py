"""Decision latency: a YUV422 camera frame to a heading, per planner and resolution.

Frames are the simulator's own: the bottom camera along a fuzzy-mdp walk of fig17 (obstacles,
danger, the target), packed to YUYV as the robot gets them. A decision is the vision pipeline
plus the planner's ``decide``; each figure is the median over every frame of the walk, best of
several rounds (other processes may share the machine), in wall time and in the process's CPU
time: a decision of 2 ms that loses the core to another process waits a scheduler tick (4 ms),
which the wall time shows and the CPU time does not. A profile splits fuzzy-mdp's time into
its stages; its first row is the planner alone, vision done beforehand, which the vision's
thread pools on a busy machine do not blur. Prints markdown; run with
``python bench/decision.py [--quick]``.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from robot.core.grid import ViewGrid
from robot.core.nao import CameraSpec
from robot.core.scenario import load_scenario
from robot.episodes import run_named
from robot.planners import Observation, Planner, make_planner
from robot.planners.heading_step import heading_cells, normalise
from robot.planners.mdp import MDPPlanner
from robot.sim.walk import relative
from robot.sim.world import World
from robot.vision import VisionPipeline, load_vision_config, rgb_to_yuyv

ROOT = Path(__file__).resolve().parents[1]
RESOLUTIONS = ("160x120", "320x240", "640x480")
PLANNERS = ("potential-field", "linguistic", "mdp", "mdp-linear", "fuzzy-mdp", "bug2",
            "astar-oracle")


def frames(resolution: str) -> tuple[list[np.ndarray], list[Observation]]:
    """YUYV frames and the observations of a fuzzy-mdp walk of fig17."""
    scenario = load_scenario(ROOT / "robot" / "scenarios" / "fig17.yaml")
    walk = run_named(scenario, "fuzzy-mdp")
    goal = relative(scenario.start, scenario.goal.x, scenario.goal.y)
    decoder = load_vision_config().decoder
    out, observations = [], []
    with World(scenario, camera=CameraSpec.preset(resolution)) as world:
        poses = [scenario.start, *(s.true for s in walk.steps[:-1])]
        for pose, step in zip(poses, walk.steps, strict=True):
            out.append(rgb_to_yuyv(world.render(pose), decoder))
            o = step.odometry
            observations.append(Observation(ViewGrid.uniform("free"), o.x, o.y, o.yaw, *goal))
    return out, observations


def _decider(vision: VisionPipeline, planner: Planner, yuyv: list[np.ndarray],
             obs: list[Observation]) -> Callable[[int], object]:
    """One decision on frame ``k``: vision, then the planner."""

    def decide(k: int) -> object:
        o = obs[k]
        grid = vision.process(yuyv[k])
        return planner.decide(Observation(grid, o.x, o.y, o.yaw, o.goal_x, o.goal_y))

    return decide


def median_ms(fn: Callable[[int], object], count: int, rounds: int,
              clock: Callable[[], float] = time.perf_counter) -> float:
    best = float("inf")
    for _ in range(rounds):
        samples = []
        for k in range(count):
            start = clock()
            fn(k)
            samples.append(clock() - start)
        best = min(best, statistics.median(samples))
    return best * 1e3


def profile(planner: MDPPlanner, vision: VisionPipeline, yuyv: list[np.ndarray],
            obs: list[Observation], rounds: int) -> dict[str, float]:
    """Median ms of each fuzzy-mdp stage over the frames."""
    assert planner.heading is not None
    heading, mask = planner.heading, heading_cells(planner.heading)
    grids = [vision.process(f) for f in yuyv]
    views = [Observation(g, o.x, o.y, o.yaw, o.goal_x, o.goal_y) for g, o in zip(grids, obs,
                                                                                 strict=True)]
    rewards = [planner.reward_map(v) for v in views]
    values = [planner.value_iteration.run(r) for r in rewards]
    normal = [normalise(v, mask) for v in values]
    n = len(yuyv)

    def decide(k: int) -> object:
        if not k:  # each round walks the frames from a fresh episode's state
            planner.reset()
        return planner.decide(views[k])

    return {
        "planner (all of `decide`)": median_ms(decide, n, rounds),
        "vision": median_ms(lambda k: vision.process(yuyv[k]), n, rounds),
        "reward (Table 5, 25 cells)": median_ms(lambda k: planner.reward_map(views[k]), n,
                                                rounds),
        "value iteration (20 sweeps)": median_ms(
            lambda k: planner.value_iteration.run(rewards[k]), n, rounds),
        "normalise (eq. 37)": median_ms(lambda k: normalise(values[k], mask), n, rounds),
        "heading (13 rules)": median_ms(lambda k: heading.evaluate(value=normal[k]), n,
                                        rounds),
    }


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--quick", action="store_true")
    args = parser.parse_args()
    rounds = 2 if args.quick else 5
    vision = VisionPipeline(load_vision_config())
    scenario = load_scenario(ROOT / "robot" / "scenarios" / "fig17.yaml")
    table: dict[str, dict[str, float]] = {p: {} for p in PLANNERS}
    cpu_time: dict[str, dict[str, float]] = {p: {} for p in PLANNERS}
    profiles = {}
    for resolution in RESOLUTIONS:
        yuyv, obs = frames(resolution)
        for name in PLANNERS:
            for found, clock in ((table, time.perf_counter), (cpu_time, time.process_time)):
                planner = make_planner(name, scenario=scenario)
                planner.reset()
                found[name][resolution] = median_ms(_decider(vision, planner, yuyv, obs),
                                                    len(yuyv), rounds, clock)
        fuzzy = make_planner("fuzzy-mdp")
        assert isinstance(fuzzy, MDPPlanner)
        profiles[resolution] = profile(fuzzy, vision, yuyv, obs, rounds)
    cpu = platform.processor() or platform.machine()
    print(f"Machine: {cpu}, {os.cpu_count()} cores, Python {platform.python_version()}, "
          f"numpy {np.__version__}; {len(yuyv)} frames of a fig17 walk, best of {rounds} "
          "rounds of medians.\n")
    for title, found in (("Wall time", table), ("CPU time of the process (its threads "
                                                 "included)", cpu_time)):
        print(f"{title}, median per decision:\n")
        print("| planner | " + " | ".join(RESOLUTIONS) + " |")
        print("|---|" + "---:|" * len(RESOLUTIONS))
        for name in PLANNERS:
            print(f"| {name} | " + " | ".join(f"{found[name][r]:.3f} ms" for r in RESOLUTIONS)
                  + " |")
        print()
    print("fuzzy-mdp, where the time goes (median ms per decision, wall time):\n")
    print("| stage | " + " | ".join(RESOLUTIONS) + " |")
    print("|---|" + "---:|" * len(RESOLUTIONS))
    for stage in profiles[RESOLUTIONS[0]]:
        print(f"| {stage} | " + " | ".join(f"{profiles[r][stage]:.3f}" for r in RESOLUTIONS)
              + " |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
