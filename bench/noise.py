"""Every planner under sensor and motion noise, over generated scenarios.

Episodes: pixel noise sigma 0, 5, 10, 20 (8-bit levels); salt-and-pepper (2% of pixels); a
dim room (40% of the light, where the vision starts to fail); odometry heading drift (0.1 rad
per metre); walk slip (10% of each step). Before them, the vision alone: views along each
scenario's oracle path, clean and under stronger pixel and salt-and-pepper noise and in
dimmer light, to find where the view grid itself starts to change. Writes ``noise.md`` (both
tables), ``noise.csv`` (every episode's metrics) and ``noise.png`` (success per condition;
cells flipped against noise) into ``--out`` and prints the tables. Run with
``python bench/noise.py --out DIR [--count N]``.
"""

from __future__ import annotations

import argparse
import csv
import multiprocessing
import statistics
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from robot.core.maps import oracle_path
from robot.core.nao import CameraSpec
from robot.core.scenario import Pose
from robot.episodes import run_named
from robot.planners import PLANNERS
from robot.sim.camera import add_image_noise, add_salt_and_pepper, dim
from robot.sim.generate import generate_scenario
from robot.sim.runner import EpisodeOptions
from robot.sim.world import World
from robot.vision import VisionPipeline, rgb_to_yuyv

CONDITIONS: dict[str, dict[str, float]] = {
    "clean": {},
    "pixel sigma 5": {"image_sigma": 5.0},
    "pixel sigma 10": {"image_sigma": 10.0},
    "pixel sigma 20": {"image_sigma": 20.0},
    "salt-and-pepper 2%": {"salt_pepper": 0.02},
    "dim light 40%": {"brightness": 0.4},
    "odometry drift 0.1 rad/m": {"odometry_drift": 0.1},
    "slip 10%": {"slip": 0.1},
}


VISION_SIGMAS = (5, 10, 20, 40, 80, 120)
VISION_SALT_PEPPER = (0.02, 0.1, 0.25, 0.4, 0.5)
VISION_LIGHT = (0.8, 0.6, 0.4, 0.25, 0.15)
VIEWS_PER_SCENARIO = 5


@dataclass(frozen=True)
class VisionRow:
    condition: str
    level: float
    max_error: float
    """Mean over views of the largest change of any cell's class fraction."""
    flipped: float
    """Share of cells whose majority class changed."""


def _views(seed: int, index: int) -> list[np.ndarray]:
    """RGB frames at points along the oracle path, looking along it: views with obstacles."""
    scenario = generate_scenario(seed, index)
    points = oracle_path(scenario).points
    frames = []
    with World(scenario, CameraSpec.preset("160x120")) as world:
        for k in np.linspace(0, len(points) - 2, VIEWS_PER_SCENARIO).astype(int):
            (x, y), (nx, ny) = points[k], points[k + 1]
            frames.append(world.render(Pose(float(x), float(y), float(np.arctan2(ny - y, nx - x)))))
    return frames


def vision_sweep(seed: int, count: int) -> list[VisionRow]:
    """How much the view grid changes under each noise level, against the clean view."""
    vision = VisionPipeline()
    decoder = vision.config.decoder
    frames = [f for i in range(count) for f in _views(seed, i)]
    clean = [vision.process(rgb_to_yuyv(f, decoder)).probabilities for f in frames]
    rng = np.random.default_rng(seed)
    levels = [("pixel sigma", float(v), lambda f, v=v: add_image_noise(f, v, rng))
              for v in VISION_SIGMAS]
    levels += [("salt-and-pepper", v, lambda f, v=v: add_salt_and_pepper(f, v, rng))
               for v in VISION_SALT_PEPPER]
    levels += [("dim light", v, lambda f, v=v: dim(f, v)) for v in VISION_LIGHT]
    rows = []
    for condition, level, noise in levels:
        errors, flips = [], []
        for frame, reference in zip(frames, clean, strict=True):
            grid = vision.process(rgb_to_yuyv(noise(frame), decoder)).probabilities
            errors.append(float(np.abs(grid - reference).max()))
            flips.append(float((grid.argmax(axis=0) != reference.argmax(axis=0)).mean()))
        rows.append(VisionRow(condition, level, statistics.mean(errors), statistics.mean(flips)))
    return rows


def vision_table(rows: list[VisionRow], views: int) -> str:
    lines = [f"Vision alone, {views} views: change of the view grid against the clean view.", "",
             "| noise | level | mean largest fraction change | cells whose majority flips |",
             "|---|---:|---:|---:|"]
    for r in rows:
        level = f"{r.level:g}" if r.condition == "pixel sigma" else f"{r.level:.0%}"
        lines.append(f"| {r.condition} | {level} | {r.max_error:.3f} | {r.flipped:.2%} |")
    return "\n".join(lines) + "\n"


@dataclass(frozen=True)
class Job:
    seed: int
    index: int
    planner: str
    condition: str


def work(job: Job) -> dict[str, Any]:
    scenario = generate_scenario(job.seed, job.index)
    options = EpisodeOptions(seed=job.index, **CONDITIONS[job.condition])
    metrics = run_named(scenario, job.planner, options).metrics
    return {**metrics, "condition": job.condition}


def table(rows: list[dict[str, Any]], planners: list[str]) -> str:
    lines = ["| condition | planner | success | reached | collisions | SPL | danger m |",
             "|---|---|---:|---:|---:|---:|---:|"]
    for condition in CONDITIONS:
        for planner in planners:
            mine = episodes(rows, condition, planner)
            if not mine:
                continue
            reached = sum(r["reached"] for r in mine) / len(mine)
            lines.append(f"| {condition} | {planner} | {success(mine):.0%} | "
                         f"{reached:.0%} | "
                         f"{sum(r['collisions'] for r in mine)} | "
                         f"{statistics.mean(r['spl'] for r in mine):.2f} | "
                         f"{statistics.mean(r['danger_length_m'] for r in mine):.2f} |")
    return "\n".join(lines) + "\n"


def episodes(rows: list[dict[str, Any]], condition: str, planner: str) -> list[dict[str, Any]]:
    """The episodes of one planner under one condition."""
    return [r for r in rows if r["condition"] == condition and r["planner"] == planner]


def success(mine: list[dict[str, Any]]) -> float:
    """Share of ``mine`` that reached the goal without a collision."""
    return sum(r["reached"] and r["collisions"] == 0 for r in mine) / max(len(mine), 1)


def plot(rows: list[dict[str, Any]], planners: list[str], vision: list[VisionRow],
         path: Path) -> None:
    from matplotlib.figure import Figure

    fig = Figure(figsize=(16, 4.8), dpi=120)
    ax, bx, cx = fig.subplots(1, 3, gridspec_kw={"width_ratios": [2.2, 1, 1]})
    width = 0.8 / len(planners)
    for k, planner in enumerate(planners):
        xs = [c + (k - (len(planners) - 1) / 2) * width for c in range(len(CONDITIONS))]
        shares = [100 * success(episodes(rows, c, planner)) for c in CONDITIONS]
        ax.bar(xs, shares, width, label=planner)
    ax.set_xticks(range(len(CONDITIONS)), [c.replace(" ", "\n", 1) for c in CONDITIONS],
                  fontsize=8)
    ax.set_ylabel("success: reached, no collision (%)")
    ax.set_ylim(0, 119)
    ax.set_yticks(range(0, 101, 20))
    ax.legend(fontsize=8, ncol=len(planners), loc="upper center")
    ax.set_title("Episodes: success under each kind of noise")
    pixel = [r for r in vision if r.condition == "pixel sigma"]
    bx.plot([r.level for r in pixel], [100 * r.flipped for r in pixel], "o-")
    bx.set_xlabel("pixel noise sigma (8-bit levels)")
    bx.set_title("Vision alone: pixel noise")
    for condition, lost in (("salt-and-pepper", False), ("dim light", True)):
        mine = [r for r in vision if r.condition == condition]
        cx.plot([1 - r.level if lost else r.level for r in mine],
                [100 * r.flipped for r in mine], "o-",
                label="dim light (share of light lost)" if lost else
                "salt-and-pepper (share of pixels hit)")
    cx.set_xlabel("share of pixels hit, or of the light lost")
    cx.legend(fontsize=8)
    cx.set_title("Vision alone: salt-and-pepper, dim light")
    for axis in (bx, cx):
        axis.set_ylabel("cells whose majority class flips (%)")
        axis.set_ylim(-5, 105)
    for axis in (ax, bx, cx):
        axis.grid(alpha=0.3, axis="y" if axis is ax else "both")
    fig.tight_layout()
    fig.savefig(path)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", required=True)
    parser.add_argument("--seed", type=int, default=11)
    parser.add_argument("--count", type=int, default=20)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--planner", action="append", choices=list(PLANNERS))
    parser.add_argument("--vision-only", action="store_true", help="skip the episodes")
    args = parser.parse_args()
    planners = args.planner or [p for p in PLANNERS if p != "astar-oracle"]
    vision = vision_sweep(args.seed, args.count)
    print(vision_table(vision, args.count * VIEWS_PER_SCENARIO), file=sys.stderr)
    if args.vision_only:
        return 0
    jobs = [Job(args.seed, i, p, c) for c in CONDITIONS for p in planners
            for i in range(args.count)]
    rows = []
    with multiprocessing.get_context("spawn").Pool(args.workers) as pool:
        for k, row in enumerate(pool.imap_unordered(work, jobs), start=1):
            rows.append(row)
            print(f"\r{k}/{len(jobs)} episodes", end="", file=sys.stderr, flush=True)
    print(file=sys.stderr)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    text = vision_table(vision, args.count * VIEWS_PER_SCENARIO) + "\n" + table(rows, planners)
    (out / "noise.md").write_text(text)
    with (out / "noise.csv").open("w", newline="") as stream:
        writer = csv.DictWriter(stream, fieldnames=list(rows[0]), extrasaction="ignore")
        writer.writeheader()
        writer.writerows(sorted(rows, key=lambda r: (r["condition"], r["planner"],
                                                     r["scenario"])))
    plot(rows, planners, vision, out / "noise.png")
    print(text, end="")
    print(f"command: python bench/noise.py --out {args.out} --seed {args.seed} "
          f"--count {args.count}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
