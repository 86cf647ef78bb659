"""Random, solvable scenarios from a seed, and YAML text for any scenario.

Scenario ``i`` of seed ``s`` depends on (s, i) only, so a longer list starts with the same
scenarios. Kinds rotate: ``only-passage`` (a wall across the arena whose one gap, near the
start-goal line, is paved with danger), ``bypass`` (a danger patch of at most 0.7 m on the
straight line, free ground around it) and ``mixed`` (danger anywhere). Obstacles are scattered
boxes and cylinders, a handful per arena: rooms like the paper's, not mazes. Every scenario
is validated by the schema and checked by the oracle: some path keeps the robot `MARGIN` clear
of everything, so no room asks a stepping robot to squeeze through a gap of its own width.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Any

import numpy as np

from robot.core.maps import is_solvable
from robot.core.nao import NAO
from robot.core.scenario import (
    BoxObstacle,
    CylinderObstacle,
    DangerBox,
    Scenario,
    ScenarioError,
    parse_scenario,
)

__all__ = ["KINDS", "draw_until", "dump_scenario", "generate_scenario", "generate_scenarios",
           "random_obstacle", "rounded", "scenario_name", "write_scenarios"]

KINDS = ("only-passage", "bypass", "mixed")
MAX_ATTEMPTS = 200
_CLEAR = NAO.radius + 0.15  # free ground kept around the start and the goal
MARGIN = 0.05
"""Clearance beyond the robot's radius that a promised path keeps from obstacles and walls."""


def generate_scenarios(seed: int, count: int) -> list[Scenario]:
    """``count`` scenarios; the i-th is ``generate_scenario(seed, i)``."""
    return [generate_scenario(seed, i) for i in range(count)]


def scenario_name(seed: int, index: int) -> str:
    """The name (and file stem) of ``generate_scenario(seed, index)``, known before drawing."""
    return f"gen-s{seed}-{index:03d}-{KINDS[index % len(KINDS)]}"


def generate_scenario(seed: int, index: int) -> Scenario:
    """One scenario of kind ``KINDS[index % 3]``, redrawn until it meets its kind's test."""
    rng = np.random.default_rng([seed, index])
    kind = KINDS[index % len(KINDS)]
    return draw_until(lambda: _draw(rng, kind, scenario_name(seed, index)),
                      lambda s: _fits(s, kind), f"<generated seed={seed} index={index}>")


def draw_until(draw: Callable[[], dict[str, Any]], fits: Callable[[Scenario], bool],
               source: str) -> Scenario:
    """The first of up to `MAX_ATTEMPTS` draws that passes the schema and ``fits``."""
    for _ in range(MAX_ATTEMPTS):
        data = draw()
        try:
            scenario = parse_scenario(data, source=source)
        except ScenarioError:  # e.g. the start fell inside an obstacle: draw again
            continue
        if fits(scenario):
            return scenario
    raise RuntimeError(f"{data['name']}: no acceptable scenario in {MAX_ATTEMPTS} draws")


def _fits(s: Scenario, kind: str) -> bool:
    sx, sy, gx, gy = s.start.x, s.start.y, s.goal.x, s.goal.y
    for x, y in ((sx, sy), (gx, gy)):
        if s.in_obstacle(x, y, _CLEAR) or np.any(s.on_danger(x, y)):
            return False
    roomy = NAO.radius + MARGIN
    if not is_solvable(s, robot_radius=roomy):
        return False
    if kind == "only-passage":  # not even a squeeze past the danger
        return not is_solvable(s, danger_cost=math.inf)
    if kind == "bypass":
        crosses = s.danger_length((sx, sy), (gx, gy)) > 0
        return crosses and is_solvable(s, danger_cost=math.inf, robot_radius=roomy)
    return True


def rounded(value: float, digits: int = 2) -> float:
    """Centimetres (or ``digits``), so the YAML a scenario is written to reads back exactly."""
    return round(float(value), digits)


def _draw(rng: np.random.Generator, kind: str, name: str) -> dict[str, Any]:
    """A candidate in the schema's own terms (degrees, lists), before any check."""
    w, h = rounded(rng.uniform(3.5, 6.0), 1), rounded(rng.uniform(2.5, 4.0), 1)
    start = (rounded(-w / 2 + rng.uniform(0.4, 0.6)),
             rounded(rng.uniform(-h / 2 + 0.5, h / 2 - 0.5)))
    goal = (rounded(w / 2 - rng.uniform(0.4, 0.6)),
            rounded(rng.uniform(-h / 2 + 0.5, h / 2 - 0.5)))
    bearing = math.degrees(math.atan2(goal[1] - start[1], goal[0] - start[0]))
    obstacles = [random_obstacle(rng, w, h)
                 for _ in range(int(rng.integers(2, 2 + int(w * h / 4))))]
    if kind == "only-passage":
        barrier, patch = _barrier(rng, w, h, start, goal)
        obstacles += barrier
        danger = [patch] + [_patch(rng, w, h) for _ in range(int(rng.integers(0, 2)))]
    elif kind == "bypass":
        t = rng.uniform(0.3, 0.7)
        at = (start[0] + t * (goal[0] - start[0]), start[1] + t * (goal[1] - start[1]))
        danger = [_patch(rng, w, h, at)]
        danger += [_patch(rng, w, h) for _ in range(int(rng.integers(0, 2)))]
    else:
        danger = [_patch(rng, w, h) for _ in range(int(rng.integers(1, 4)))]
    return {"name": name, "arena": {"size": [w, h]},
            "start": {"x": start[0], "y": start[1],
                      "yaw": rounded(bearing + rng.uniform(-20, 20), 0)},
            "goal": {"x": goal[0], "y": goal[1], "radius": 0.2},
            "obstacles": obstacles, "danger": danger}


def _point(rng: np.random.Generator, w: float, h: float) -> list[float]:
    return [rounded(rng.uniform(-w / 2 + 0.3, w / 2 - 0.3)),
            rounded(rng.uniform(-h / 2 + 0.3, h / 2 - 0.3))]


def random_obstacle(rng: np.random.Generator, w: float, h: float) -> dict[str, Any]:
    if rng.random() < 0.6:
        return {"shape": "box", "center": _point(rng, w, h),
                "size": [rounded(rng.uniform(0.1, 0.7)), rounded(rng.uniform(0.1, 0.7)),
                         rounded(rng.uniform(0.2, 0.5))], "yaw": rounded(rng.uniform(0, 180), 0)}
    return {"shape": "cylinder", "center": _point(rng, w, h),
            "radius": rounded(rng.uniform(0.06, 0.25)), "height": rounded(rng.uniform(0.2, 0.5))}


def _patch(rng: np.random.Generator, w: float, h: float,
           at: tuple[float, float] | None = None) -> dict[str, Any]:
    """A danger patch; one placed ``at`` the start-goal line is small enough (at most 0.7 m)
    that free ground around it is in view as the robot comes near."""
    center = [rounded(at[0]), rounded(at[1])] if at else _point(rng, w, h)
    largest = 0.7 if at else 1.0
    if rng.random() < 0.6:
        return {"shape": "box", "center": center,
                "size": [rounded(rng.uniform(0.3, largest)), rounded(rng.uniform(0.3, largest))],
                "yaw": rounded(rng.uniform(0, 180), 0)}
    return {"shape": "disc", "center": center, "radius": rounded(rng.uniform(0.15, largest / 2))}


def _barrier(rng: np.random.Generator, w: float, h: float, start: tuple[float, float],
             goal: tuple[float, float]) -> tuple[list[dict[str, Any]], dict[str, Any]]:
    """A wall across the arena with one gap near the start-goal line, and the danger patch
    that paves the gap (reaching at most 0.2 m beyond the wall's faces)."""
    x = rounded(rng.uniform(-w / 5, w / 5))
    thick = rounded(rng.uniform(0.15, 0.4))
    gap = rounded(rng.uniform(0.5, 0.65))  # narrower than the view, so its walls are seen beside it
    t = (x - start[0]) / (goal[0] - start[0])
    on_line = start[1] + t * (goal[1] - start[1])
    limit = h / 2 - 0.3 - gap / 2
    y = rounded(min(limit, max(-limit, on_line + rng.uniform(-0.15, 0.15))))
    low, high = (-h / 2, y - gap / 2), (y + gap / 2, h / 2)
    walls = [{"shape": "box", "center": [x, rounded((a + b) / 2, 3)],
              "size": [thick, rounded(b - a, 3), 0.4], "yaw": 0} for a, b in (low, high)]
    patch = {"shape": "box", "center": [x, y],
             "size": [rounded(thick + rng.uniform(0.0, 0.4)), rounded(gap + 0.02)], "yaw": 0}
    return walls, patch


# --- YAML text ------------------------------------------------------------------------------

def _num(value: float) -> str:
    """A float as YAML 1.1 reads it back exactly (PyYAML needs a dot before an exponent)."""
    text = repr(float(value))
    if "e" in text and "." not in text:
        text = text.replace("e", ".0e")
    return text


def _nums(values: tuple[float, ...]) -> str:
    return "[" + ", ".join(_num(v) for v in values) + "]"


def _deg(rad: float) -> str:
    return _num(round(math.degrees(rad), 9))


def _shape_line(shape: Any) -> str:
    c = _nums(shape.center)
    if isinstance(shape, BoxObstacle | DangerBox):
        return f"{{shape: box, center: {c}, size: {_nums(shape.size)}, yaw: {_deg(shape.yaw)}}}"
    if isinstance(shape, CylinderObstacle):
        return (f"{{shape: cylinder, center: {c}, radius: {_num(shape.radius)}, "
                f"height: {_num(shape.height)}}}")
    return f"{{shape: disc, center: {c}, radius: {_num(shape.radius)}}}"


def _section(key: str, shapes: tuple[Any, ...]) -> list[str]:
    return [f"{key}:", *(f"  - {_shape_line(s)}" for s in shapes)] if shapes else [f"{key}: []"]


def dump_scenario(scenario: Scenario, comment: str | None = None) -> str:
    """YAML text in schema version 1 that ``loads_scenario`` reads back to an equal Scenario."""
    s, n = scenario, scenario.noise
    lines = [f"# {line}".rstrip() for line in (comment or "").splitlines()]
    lines += [
        f"name: {json.dumps(s.name)}",
        f"arena: {{size: {_nums(s.arena_size)}}}",
        f"start: {{x: {_num(s.start.x)}, y: {_num(s.start.y)}, yaw: {_deg(s.start.yaw)}}}",
        f"goal: {{x: {_num(s.goal.x)}, y: {_num(s.goal.y)}, radius: {_num(s.goal.radius)}}}",
        *_section("obstacles", s.obstacles),
        *_section("danger", s.danger),
        f"noise: {{image_sigma: {_num(n.image_sigma)}, slip: {_num(n.slip)}, seed: {n.seed}}}",
        f"limits: {{max_steps: {s.limits.max_steps}, stuck_steps: {s.limits.stuck_steps}}}",
    ]
    return "\n".join(lines) + "\n"


def write_scenarios(scenarios: Iterable[Scenario], directory: str | Path) -> list[Path]:
    """Write each scenario to ``directory/<name>.yaml`` as soon as the iterable yields it (so a
    long run keeps every file drawn so far); the paths written."""
    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for s in scenarios:
        path = out / f"{s.name}.yaml"
        path.write_text(dump_scenario(s, comment=f"{s.name}: generated by robot.sim.generate"),
                        encoding="utf-8")
        paths.append(path)
    return paths
