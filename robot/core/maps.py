"""Full-map occupancy grids and the ``astar-oracle`` shortest path (pure numpy + heapq).

The oracle knows the whole scenario, so its path length is the reference the episodes are
scored against (SPL). A cell is blocked when a robot centred on it would overlap an obstacle
or a wall (obstacles inflated by the robot radius); danger cells cost ``1 + danger_cost``
per metre instead of 1. A* runs 8-connected with exact Euclidean step costs and no corner
cutting, then the path is shortened by straight shortcuts that stay clear and cost no more.
"""

from __future__ import annotations

import heapq
import itertools
import math
from dataclasses import dataclass

import numpy as np

from robot.core.arrays import BoolArray, FloatArray
from robot.core.nao import NAO
from robot.core.scenario import Scenario

__all__ = [
    "DANGER_COST",
    "GridMap",
    "OraclePath",
    "UnreachableError",
    "is_solvable",
    "oracle_path",
    "rasterise",
]

DANGER_COST = 9.0
"""Extra cost per metre on danger: a danger metre costs ten free metres, the ratio of the
rewards of plain danger (-2) and free ground (-0.2) in Table 5, `DANGER` and `FREE` of
robot/rulebases/reward.rules (a test keeps the two equal)."""

GOAL_SLACK = 0.001
"""The path ends this far inside the goal disc, not on its rim: a follower that lands on a
cell exactly on the rim, give or take a rounding error, has not reached the goal."""

Point = tuple[float, float]
_OCTILE_SLACK = math.sqrt(4 - 2 * math.sqrt(2))  # max octile / Euclidean distance ratio


class UnreachableError(ValueError):
    """The oracle found no collision-free path from the start to the goal disc."""


@dataclass(frozen=True)
class GridMap:
    """Cell-centred raster of a scenario: ``blocked[row, col]``, row along y, col along x."""

    resolution: float
    origin: tuple[float, float]
    """World (x, y) of the centre of cell [0, 0], the cell in the arena's (-x, -y) corner."""
    blocked: BoolArray
    danger: BoolArray

    def index(self, x: float, y: float) -> tuple[int, int]:
        """(row, col) of the cell containing (x, y), clipped to the grid."""
        rows, cols = self.blocked.shape
        col = round((x - self.origin[0]) / self.resolution)
        row = round((y - self.origin[1]) / self.resolution)
        return min(max(row, 0), rows - 1), min(max(col, 0), cols - 1)

    def point(self, row: int, col: int) -> tuple[float, float]:
        return (self.origin[0] + col * self.resolution, self.origin[1] + row * self.resolution)


@dataclass(frozen=True)
class OraclePath:
    points: FloatArray
    """(N, 2) waypoints from the start to the first point inside the goal radius."""
    length_m: float
    danger_length_m: float


def rasterise(scenario: Scenario, resolution: float = 0.02,
              robot_radius: float = NAO.radius) -> GridMap:
    """Occupancy (obstacles and walls inflated by ``robot_radius``) and danger masks."""
    w, h = scenario.arena_size
    cols, rows = max(1, round(w / resolution)), max(1, round(h / resolution))
    origin = (-(cols - 1) * resolution / 2, -(rows - 1) * resolution / 2)
    xs = origin[0] + resolution * np.arange(cols)
    ys = origin[1] + resolution * np.arange(rows)
    gx, gy = np.meshgrid(xs, ys)
    return GridMap(resolution, origin,
                   blocked=scenario.obstacle_distance(gx, gy) < robot_radius,
                   danger=scenario.on_danger(gx, gy))


def _search(grid: GridMap, scenario: Scenario, danger_cost: float) -> list[tuple[int, int]]:
    """A* from the start cell to any free cell within the goal radius; cells of the path."""
    rows, cols = grid.blocked.shape
    stride = cols + 2
    forbid = math.isinf(danger_cost)
    blocked = np.pad(grid.blocked | grid.danger if forbid else grid.blocked, 1,
                     constant_values=True)
    weight = np.ones(grid.blocked.shape) if forbid else 1.0 + danger_cost * grid.danger
    half_cost = np.pad(weight, 1, constant_values=1.0) * (grid.resolution / 2)
    gy, gx = np.mgrid[-1:rows + 1, -1:cols + 1]
    dx = np.abs(grid.origin[0] + gx * grid.resolution - scenario.goal.x)
    dy = np.abs(grid.origin[1] + gy * grid.resolution - scenario.goal.y)
    goal = (np.hypot(dx, dy) <= scenario.goal.radius - GOAL_SLACK) & ~blocked
    octile = np.maximum(dx, dy) + (math.sqrt(2) - 1) * np.minimum(dx, dy)
    heuristic = np.maximum(octile - _OCTILE_SLACK * scenario.goal.radius, 0.0)
    row, col = grid.index(scenario.start.x, scenario.start.y)
    start = (row + 1) * stride + col + 1
    if blocked.flat[start]:
        raise UnreachableError(_describe(scenario, "the start is within the robot radius of an "
                                         "obstacle or a wall" + _danger_note(danger_cost)))
    if not goal.any():
        raise UnreachableError(_describe(scenario, "no point within the goal radius is free"))
    came = _astar(start, stride, ~blocked.ravel(), half_cost.ravel(), heuristic.ravel(),
                  goal.ravel())
    if came is None:
        raise UnreachableError(_describe(scenario, "the goal cannot be reached from the start"
                                         + _danger_note(danger_cost)))
    return [(i // stride - 1, i % stride - 1) for i in came]


def _astar(start: int, stride: int, free_mask: BoolArray, half_cost: FloatArray,
           heuristic: FloatArray, goal_mask: BoolArray) -> list[int] | None:
    """Plain A* over flat indices of a padded grid; the cell sequence or None."""
    free, cost, h, goal = (free_mask.tolist(), half_cost.tolist(), heuristic.tolist(),
                           goal_mask.tolist())
    diag = math.sqrt(2)
    straight = (1, -1, stride, -stride)
    diagonal = [(dr * stride + dc, dr * stride, dc) for dr in (1, -1) for dc in (1, -1)]
    g = [math.inf] * len(free)
    g[start] = 0.0
    parent = {start: -1}
    closed = bytearray(len(free))
    heap = [(h[start], start)]
    push, pop = heapq.heappush, heapq.heappop
    while heap:
        cur = pop(heap)[1]
        if closed[cur]:
            continue
        if goal[cur]:
            path = [cur]
            while parent[path[-1]] >= 0:
                path.append(parent[path[-1]])
            return path[::-1]
        closed[cur] = 1
        gc, cc = g[cur], cost[cur]
        for o in straight:
            nb = cur + o
            if free[nb] and not closed[nb]:
                ng = gc + cc + cost[nb]
                if ng < g[nb]:
                    g[nb], parent[nb] = ng, cur
                    push(heap, (ng + h[nb], nb))
        for o, a, b in diagonal:
            nb = cur + o
            if free[nb] and free[cur + a] and free[cur + b] and not closed[nb]:
                ng = gc + diag * (cc + cost[nb])
                if ng < g[nb]:
                    g[nb], parent[nb] = ng, cur
                    push(heap, (ng + h[nb], nb))
    return None


def _describe(scenario: Scenario, what: str) -> str:
    s, g = scenario.start, scenario.goal
    return (f"{scenario.name}: {what} (start ({s.x!r}, {s.y!r}), goal ({g.x!r}, {g.y!r}) "
            f"radius {g.radius!r})")


def _danger_note(danger_cost: float) -> str:
    return " with danger ground forbidden" if math.isinf(danger_cost) else ""


def _segment_cost(scenario: Scenario, a: Point, b: Point, danger_cost: float) -> float:
    length = math.hypot(b[0] - a[0], b[1] - a[1])
    if math.isinf(danger_cost) or danger_cost == 0:
        return length
    return length + danger_cost * scenario.danger_length(a, b)


def _clear(scenario: Scenario, a: Point, b: Point, radius: float, step: float,
           avoid_danger: bool) -> bool:
    n = max(2, math.ceil(math.hypot(b[0] - a[0], b[1] - a[1]) / step) + 1)
    xs, ys = np.linspace(a[0], b[0], n), np.linspace(a[1], b[1], n)
    if np.any(scenario.obstacle_distance(xs, ys) < radius):
        return False
    return not (avoid_danger and np.any(scenario.on_danger(xs, ys)))


def _shortcut(scenario: Scenario, points: list[Point], danger_cost: float,
              radius: float, step: float) -> list[Point]:
    """Greedy string pulling: jump ahead while the straight segment is clear and no dearer."""
    out, i, n = [points[0]], 0, len(points)
    while i < n - 1:
        j, along = i + 1, _segment_cost(scenario, points[i], points[i + 1], danger_cost)
        while j + 1 < n:
            along += _segment_cost(scenario, points[j], points[j + 1], danger_cost)
            direct = _segment_cost(scenario, points[i], points[j + 1], danger_cost)
            if direct > along + 1e-9 or not _clear(scenario, points[i], points[j + 1], radius,
                                                   step, math.isinf(danger_cost)):
                break
            j, along = j + 1, direct
        out.append(points[j])
        i = j
    return out


def oracle_path(scenario: Scenario, danger_cost: float = DANGER_COST, resolution: float = 0.02,
                robot_radius: float = NAO.radius) -> OraclePath:
    """Shortest path with the whole map known; ``danger_cost=math.inf`` forbids danger.

    Raises UnreachableError, naming the scenario, when no path exists.
    """
    if danger_cost < 0:
        raise ValueError(f"danger_cost must be >= 0, found {danger_cost}")
    grid = rasterise(scenario, resolution, robot_radius)
    cells = _search(grid, scenario, danger_cost)
    points = [grid.point(r, c) for r, c in cells]
    points[0] = (scenario.start.x, scenario.start.y)
    points = _shortcut(scenario, points, danger_cost, robot_radius, resolution / 2)
    pairs = list(itertools.pairwise(points))
    return OraclePath(points=np.array(points, dtype=float),
                      length_m=sum(math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in pairs),
                      danger_length_m=sum(scenario.danger_length(a, b) for a, b in pairs))


def is_solvable(scenario: Scenario, danger_cost: float = DANGER_COST,
                resolution: float = 0.02, robot_radius: float = NAO.radius) -> bool:
    """Whether the oracle can reach the goal (``danger_cost=math.inf``: without danger)."""
    try:
        _search(rasterise(scenario, resolution, robot_radius), scenario, danger_cost)
    except UnreachableError:
        return False
    return True
