"""Known failure classes of local planners, as families of scenarios drawn from a seed.

Each family is one situation a planner that sees 0.1-0.67 m ahead is known to get wrong; its
`Family.holds` states the situation as a test on the scenario (geometry and the oracle), and
its draws vary sizes, places and a mirror image, so a planner passes the class, not one room.
The shipped ``robot/scenarios/<family>.yaml`` is one hand-made member of each family and must
pass the same test. Obstacles and patches come in the order the tests index them by.
"""

from __future__ import annotations

import dataclasses
import math
import zlib
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..core.arrays import FloatArray
from ..core.maps import DANGER_COST, is_solvable, oracle_path
from ..core.nao import NAO
from ..core.scenario import DangerBox, Scenario
from .generate import MARGIN, draw_until, random_obstacle, rounded
from .scoring import NEEDLESS_RATIO

__all__ = ["FAMILIES", "Family", "family_name", "generate_family"]

Data = dict[str, Any]
WIDTH = 2 * NAO.radius
ROOMY = NAO.radius + MARGIN
DETOUR_RATIO = (2.5, 3.5)
"""The free way's length over the straight-through way's, in ``danger-or-detour``."""


@dataclass(frozen=True)
class Family:
    name: str
    summary: str
    draw: Callable[[np.random.Generator], Data]
    holds: Callable[[Scenario], bool]


def family_name(family: str, seed: int, index: int) -> str:
    """The name (and file stem) of ``generate_family(family, seed, index)``."""
    return f"{family}-s{seed}-{index:03d}"


def generate_family(family: str, seed: int, index: int) -> Scenario:
    """Member ``index`` of ``family`` for ``seed``; it depends on these three only."""
    kind = FAMILIES[family]
    rng = np.random.default_rng([seed, index, zlib.crc32(family.encode())])
    name = family_name(family, seed, index)
    return draw_until(lambda: {**_mirror(kind.draw(rng), rng.random() < 0.5), "name": name},
                      kind.holds, f"<generated family={family} seed={seed} index={index}>")


def _mirror(data: Data, flip: bool) -> Data:
    """The room reflected in the x axis (y and every yaw negated) when ``flip``: a planner
    that favours one side must meet each class on both."""
    if not flip:
        return data

    def shape(s: Data) -> Data:
        return {**s, "center": [s["center"][0], -s["center"][1]],
                **({"yaw": -s["yaw"]} if "yaw" in s else {})}

    start, goal = data["start"], data["goal"]
    return {**data, "start": {**start, "y": -start["y"], "yaw": -start.get("yaw", 0.0)},
            "goal": {**goal, "y": -goal["y"]},
            "obstacles": [shape(o) for o in data.get("obstacles", [])],
            "danger": [shape(d) for d in data.get("danger", [])]}


def _box(x: float, y: float, sx: float, sy: float) -> Data:
    return {"shape": "box", "center": [rounded(x), rounded(y)],
            "size": [rounded(sx), rounded(sy), 0.4], "yaw": 0}


def _mat(x: float, y: float, sx: float, sy: float) -> Data:
    return {"shape": "box", "center": [rounded(x), rounded(y)],
            "size": [rounded(sx), rounded(sy)], "yaw": 0}


def _wall_with_gap(x: float, thick: float, gap_y: float, gap: float,
                   span: tuple[float, float]) -> list[Data]:
    """Two boxes at ``x`` along y over ``span``, leaving ``gap`` at ``gap_y`` between them."""
    low, high = (span[0], gap_y - gap / 2), (gap_y + gap / 2, span[1])
    return [_box(x, (a + b) / 2, thick, b - a) for a, b in (low, high)]


def _room(rng: np.random.Generator, w: tuple[float, float],
          h: tuple[float, float]) -> tuple[float, float, float, float]:
    """Arena size, start x near the -x wall, and a start y near the middle."""
    width, height = rounded(rng.uniform(*w), 1), rounded(rng.uniform(*h), 1)
    return width, height, rounded(-width / 2 + rng.uniform(0.5, 0.8)), rounded(
        rng.uniform(-0.2, 0.2))


def _scene(w: float, h: float, start: tuple[float, float, float], goal: tuple[float, float],
           obstacles: list[Data], danger: Sequence[Data] = (), **limits: int) -> Data:
    return {"name": "draft", "arena": {"size": [w, h]},
            "start": {"x": start[0], "y": start[1], "yaw": start[2]},
            "goal": {"x": rounded(goal[0]), "y": rounded(goal[1]), "radius": 0.2},
            "obstacles": obstacles, "danger": list(danger),
            **({"limits": limits} if limits else {})}


def _line(s: Scenario, step: float = 0.01) -> tuple[FloatArray, FloatArray]:
    """Points every ``step`` m on the straight line from the start to the goal."""
    n = max(2, math.ceil(math.dist((s.start.x, s.start.y), (s.goal.x, s.goal.y)) / step))
    return np.linspace(s.start.x, s.goal.x, n), np.linspace(s.start.y, s.goal.y, n)


def _first_touch(s: Scenario) -> int | None:
    """Index of the obstacle the body first touches walking straight for the goal."""
    xs, ys = _line(s)
    for x, y in zip(xs, ys, strict=True):
        if s.obstacle_distance(x, y) < NAO.radius:
            distances = [float(o.signed_distance(x, y)) for o in s.obstacles]
            return int(np.argmin(distances)) if min(distances) < NAO.radius else None
    return None


# --- the families ---------------------------------------------------------------------------

def _u_trap(rng: np.random.Generator) -> Data:
    w, h, sx, sy = _room(rng, (4.0, 5.5), (3.0, 4.0))
    inner, depth, thick = rng.uniform(0.8, 1.3), rng.uniform(0.6, 1.1), rng.uniform(0.1, 0.2)
    back = rng.uniform(-0.2, 0.6)
    cy = sy + rng.uniform(-0.1, 0.1)
    arm = inner / 2 + thick / 2
    obstacles = [_box(back + thick / 2, cy, thick, inner + 2 * thick),
                 _box(back - depth / 2, cy - arm, depth, thick),
                 _box(back - depth / 2, cy + arm, depth, thick)]
    goal = (w / 2 - rng.uniform(0.5, 0.8), sy + rng.uniform(-0.3, 0.3))
    return _scene(w, h, (sx, sy, 0), goal, obstacles, max_steps=800, stuck_steps=150)


def _u_trap_holds(s: Scenario) -> bool:
    """Straight for the goal the body meets the U's back (obstacles[0]) between its arms."""
    if not is_solvable(s, robot_radius=ROOMY) or _first_touch(s) != 0:
        return False
    return all(arm.signed_distance(s.start.x, s.start.y) > 0.3 for arm in s.obstacles[1:3])


def _narrow_door(rng: np.random.Generator) -> Data:
    w, h, sx, sy = _room(rng, (3.5, 5.0), (2.5, 3.5))
    door = rng.uniform(1.15, 1.25) * WIDTH
    x = rng.uniform(-0.4, 0.4)
    goal = (w / 2 - rng.uniform(0.5, 0.8), sy + rng.uniform(-0.3, 0.3))
    on_line = sy + (goal[1] - sy) * (x - sx) / (goal[0] - sx)
    obstacles = _wall_with_gap(x, rng.uniform(0.1, 0.2), on_line, door, (-h / 2, h / 2))
    return _scene(w, h, (sx, sy, 0), goal, obstacles)


def _narrow_door_holds(s: Scenario) -> bool:
    """The body passes the door, a robot 1.3 times as wide does not, so it is the only way
    on; and it lies on the straight line to the goal. (A door off the line asks for a turn
    inside the doorway, which even the oracle's follower, cutting the corner, does not make
    without touching the jamb.)"""
    return (_first_touch(s) is None and is_solvable(s)
            and not is_solvable(s, robot_radius=1.3 * NAO.radius))


def _danger_series(rng: np.random.Generator) -> Data:
    w, h, sx, sy = _room(rng, (4.5, 6.0), (2.5, 4.0))
    first = rng.uniform(-w / 4, -0.3)
    second = first + rng.uniform(0.9, 1.6)
    y1 = sy + rng.uniform(-0.15, 0.15)
    y2 = float(np.clip(y1 + rng.choice((-1, 1)) * rng.uniform(0.2, 0.6), -h / 2 + 0.7,
                       h / 2 - 0.7))
    obstacles, danger = [], []
    for x, y in ((first, y1), (second, y2)):
        thick, gap = rng.uniform(0.15, 0.3), rng.uniform(0.5, 0.65)
        obstacles += _wall_with_gap(x, thick, y, gap, (-h / 2, h / 2))
        danger.append(_mat(x, y, thick + rng.uniform(0.0, 0.3), gap + 0.02))
    goal = (w / 2 - rng.uniform(0.5, 0.8), sy + rng.uniform(-0.4, 0.4))
    return _scene(w, h, (sx, sy, 0), goal, obstacles, danger)


def _danger_series_holds(s: Scenario) -> bool:
    """Each wall alone is crossed only on its mat, and free ground lies between the mats."""
    mats = [d for d in s.danger if isinstance(d, DangerBox)]
    if len(mats) != 2 or len(s.danger) != 2 or not is_solvable(s, robot_radius=ROOMY):
        return False
    if mats[1].center[0] - mats[0].center[0] < (mats[0].size[0] + mats[1].size[0]) / 2 + 0.3:
        return False
    return all(not is_solvable(dataclasses.replace(s, obstacles=s.obstacles[2 * k:2 * k + 2],
                                                   danger=(s.danger[k],)), math.inf)
               for k in (0, 1))


def _danger_or_detour(rng: np.random.Generator) -> Data:
    w, h, sx, sy = _room(rng, (5.0, 6.0), (3.6, 4.0))
    thick, gap = rng.uniform(0.1, 0.2), rng.uniform(0.5, 0.65)
    left, span, half = rng.uniform(-0.6, 0.2), rng.uniform(1.4, 2.0), rng.uniform(0.9, 1.2)
    right, cy = left + span, sy + rng.uniform(-0.1, 0.1)
    inside = (cy - half, cy + half)
    obstacles = [*_wall_with_gap(left, thick, sy, gap, inside),  # its gap is the mat
                 *_wall_with_gap(right, thick, cy + rng.uniform(-0.3, 0.3), gap, inside),
                 *(_box(left + span / 2, cy + k * (half + thick / 2), span + thick, thick)
                   for k in (-1, 1))]
    danger = [_mat(left, sy, thick + rng.uniform(0.1, 0.3), gap + 0.02)]
    goal = (left + rng.uniform(0.45, 0.6), sy + rng.uniform(-0.2, 0.2))
    return _scene(w, h, (sx, sy, 0), goal, obstacles, danger, max_steps=1500,
                  stuck_steps=300)


def _danger_or_detour_holds(s: Scenario) -> bool:
    """A free way 2.5-3.5 times the straight-through way's length, roomy; the oracle crosses
    the mat, so by the needless-danger rule crossing it is not needless."""
    if not is_solvable(s, math.inf, robot_radius=ROOMY):
        return False
    free = oracle_path(s, math.inf).length_m
    through = oracle_path(s, 0.0).length_m
    oracle = oracle_path(s, DANGER_COST)
    return (DETOUR_RATIO[0] <= free / through <= DETOUR_RATIO[1]
            and oracle.danger_length_m > 0 and free > NEEDLESS_RATIO * oracle.length_m)


WALL_AHEAD = 0.3
"""From the robot's centre to the wall it faces at the start, metres."""


def _wall_ahead(rng: np.random.Generator) -> Data:
    w, h, sx, sy = _room(rng, (4.0, 5.5), (3.0, 4.0))
    yaw = rng.uniform(-15, 15)
    across, thick = rng.uniform(0.8, 1.6), rng.uniform(0.1, 0.3)
    ahead, aside = WALL_AHEAD + thick / 2, rng.uniform(-0.25, 0.25)
    c, sn = math.cos(math.radians(yaw)), math.sin(math.radians(yaw))
    wall = {**_box(sx + ahead * c - aside * sn, sy + ahead * sn + aside * c, thick, across),
            "yaw": rounded(yaw, 0)}
    goal = (sx + rng.uniform(1.6, 2.6), sy + rng.uniform(-0.4, 0.4))
    return _scene(w, h, (sx, sy, rounded(yaw, 0)), goal, [wall])


def _wall_ahead_holds(s: Scenario) -> bool:
    """The body's centre is 0.3 m (to 1 cm) from the wall straight ahead, and the wall
    stands between the start and the goal."""
    c, sn = math.cos(s.start.yaw), math.sin(s.start.yaw)
    t = np.arange(0.0, 1.0, 0.001)
    hit = np.nonzero(s.obstacles[0].signed_distance(s.start.x + t * c, s.start.y + t * sn)
                     <= 0)[0]
    return (hit.size > 0 and abs(t[hit[0]] - WALL_AHEAD) <= 0.01 and _first_touch(s) == 0
            and is_solvable(s, robot_radius=ROOMY))


def _goal_behind(rng: np.random.Generator) -> Data:
    w, h = rounded(rng.uniform(3.5, 5.5), 1), rounded(rng.uniform(2.5, 4.0), 1)
    sx, sy = rounded(rng.uniform(0.0, w / 2 - 0.8)), rounded(rng.uniform(-h / 2 + 0.6,
                                                                         h / 2 - 0.6))
    distance, bearing = rng.uniform(1.5, 2.5), math.pi + rng.uniform(-0.4, 0.4)
    goal = (sx + distance * math.cos(bearing), sy + distance * math.sin(bearing))
    yaw = rng.uniform(-30, 30)  # the goal lies 150-210 degrees off the heading
    obstacles = [random_obstacle(rng, w, h) for _ in range(int(rng.integers(1, 4)))]
    return _scene(w, h, (sx, sy, rounded(yaw, 0)), goal, obstacles)


def _goal_behind_holds(s: Scenario) -> bool:
    """The goal is 150 degrees or more off the start's heading, start and goal have room."""
    bearing = math.atan2(s.goal.y - s.start.y, s.goal.x - s.start.x) - s.start.yaw
    off = abs(math.atan2(math.sin(bearing), math.cos(bearing)))
    clear = all(not s.in_obstacle(x, y, NAO.radius + 0.15)
                for x, y in ((s.start.x, s.start.y), (s.goal.x, s.goal.y)))
    return off >= math.radians(150) and clear and is_solvable(s, robot_radius=ROOMY)


FAMILIES = {f.name: f for f in (
    Family("u-trap", "a U open towards the robot across the way: a local minimum",
           _u_trap, _u_trap_holds),
    Family("narrow-door", "the only way on is a door 1.15-1.25 robot widths wide, on the line",
           _narrow_door, _narrow_door_holds),
    Family("danger-series", "two walls in series, each passable only on a danger mat",
           _danger_series, _danger_series_holds),
    Family("danger-or-detour", "a danger gap on the way, a free way 2.5-3.5 times longer",
           _danger_or_detour, _danger_or_detour_holds),
    Family("wall-ahead", "the start faces a wall 0.3 m away, the goal beyond it",
           _wall_ahead, _wall_ahead_holds),
    Family("goal-behind", "the goal lies 150-210 degrees off the start's heading",
           _goal_behind, _goal_behind_holds),
)}
