"""Generated scenarios: deterministic per seed, valid, solvable, of every kind; YAML round trip."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from robot.core.maps import is_solvable
from robot.core.nao import NAO
from robot.core.scenario import (
    BoxObstacle,
    CylinderObstacle,
    DangerBox,
    DangerDisc,
    load_scenario,
    loads_scenario,
)
from robot.sim.generate import (
    KINDS,
    MARGIN,
    dump_scenario,
    generate_scenarios,
    write_scenarios,
)

SHIPPED = sorted((Path(__file__).parents[3] / "robot" / "scenarios").glob("*.yaml"))


@pytest.fixture(scope="module")
def batch():
    return generate_scenarios(seed=11, count=9)


def test_generation_is_deterministic_and_prefix_stable(batch):
    assert generate_scenarios(seed=11, count=9) == batch
    assert generate_scenarios(seed=11, count=2) == batch[:2]
    assert generate_scenarios(seed=12, count=2) != batch[:2]


def test_every_kind_holds_its_promise(batch):
    for i, s in enumerate(batch):
        kind = KINDS[i % len(KINDS)]
        assert s.name.endswith(kind)
        assert is_solvable(s, robot_radius=NAO.radius + MARGIN)  # with room to spare
        start, goal = (s.start.x, s.start.y), (s.goal.x, s.goal.y)
        assert math.dist(start, goal) >= 2.0
        if kind == "only-passage":
            assert not is_solvable(s, danger_cost=math.inf)
        if kind == "bypass":
            assert is_solvable(s, danger_cost=math.inf, robot_radius=NAO.radius + MARGIN)
            assert s.danger_length(start, goal) > 0


def test_shapes_are_varied(batch):
    obstacles = [o for s in batch for o in s.obstacles]
    patches = [d for s in batch for d in s.danger]
    assert {type(o) for o in obstacles} == {BoxObstacle, CylinderObstacle}
    assert {type(d) for d in patches} == {DangerBox, DangerDisc}
    assert len({o.size for o in obstacles if isinstance(o, BoxObstacle)}) > 5
    assert len({round(o.yaw, 3) for o in obstacles if isinstance(o, BoxObstacle)}) > 3


def test_dump_round_trips_generated_and_shipped_scenarios(batch):
    for s in [*batch, *(load_scenario(p) for p in SHIPPED)]:
        text = dump_scenario(s, comment="a comment\nover two lines")
        assert text.startswith("# a comment\n# over two lines\n")
        assert loads_scenario(text) == s


def test_write_scenarios_writes_loadable_files(tmp_path, batch):
    paths = write_scenarios(batch[:3], tmp_path / "out")
    assert [p.name for p in paths] == [f"{s.name}.yaml" for s in batch[:3]]
    assert [load_scenario(p) for p in paths] == batch[:3]
