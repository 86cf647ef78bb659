"""The failure-class families: each shipped member and each generated variant is valid,
solvable and holds its family's promise; a room that breaks the promise is refused."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import pytest

from robot.cli import main
from robot.core.maps import is_solvable
from robot.core.nao import NAO
from robot.core.scenario import BoxObstacle, Goal, Pose, load_scenario, loads_scenario
from robot.episodes import run_named
from robot.sim.families import FAMILIES, family_name, generate_family
from robot.sim.generate import dump_scenario

SCENARIOS = Path(__file__).resolve().parents[3] / "robot" / "scenarios"


def shipped(family: str):
    return load_scenario(SCENARIOS / f"{family}.yaml")


@pytest.mark.parametrize("family", FAMILIES)
def test_the_shipped_member_holds_its_familys_promise(family: str) -> None:
    s = shipped(family)
    assert s.name == family and FAMILIES[family].holds(s)


@pytest.mark.parametrize("family", FAMILIES)
def test_generated_variants_are_valid_solvable_and_hold_the_promise(family: str) -> None:
    variants = [generate_family(family, 7, i) for i in range(2)]
    assert [s.name for s in variants] == [family_name(family, 7, i) for i in range(2)]
    for s in variants:
        assert loads_scenario(dump_scenario(s)) == s
        assert is_solvable(s) and FAMILIES[family].holds(s)
    assert variants[0].arena_size != variants[1].arena_size  # not one room twice
    assert generate_family(family, 7, 1) == variants[1]  # (family, seed, index) decides


def test_the_door_is_about_one_and_a_fifth_robot_widths() -> None:
    s = shipped("narrow-door")
    low, high = s.obstacles
    assert isinstance(low, BoxObstacle) and isinstance(high, BoxObstacle)
    door = (high.center[1] - high.size[1] / 2) - (low.center[1] + low.size[1] / 2)
    assert door / (2 * NAO.radius) == pytest.approx(1.21, abs=0.01)
    wide = dataclasses.replace(s, obstacles=(low, dataclasses.replace(
        high, center=(high.center[0], high.center[1] + 0.1))))
    assert not FAMILIES["narrow-door"].holds(wide)  # 1.57 widths: not a narrow door


def test_promises_that_a_room_breaks_are_refused() -> None:
    ahead = shipped("wall-ahead")
    assert not FAMILIES["wall-ahead"].holds(dataclasses.replace(ahead, start=Pose(-1.7, 0.0)))
    behind = shipped("goal-behind")
    assert not FAMILIES["goal-behind"].holds(dataclasses.replace(behind, goal=Goal(2.0, 0.2)))
    series = shipped("danger-series")  # without its second wall, one mat is enough
    assert not FAMILIES["danger-series"].holds(dataclasses.replace(
        series, obstacles=series.obstacles[:2], danger=series.danger[:1]))
    detour = shipped("danger-or-detour")  # the far door closed: no free way at all
    assert not FAMILIES["danger-or-detour"].holds(dataclasses.replace(
        detour, obstacles=detour.obstacles[:2] + detour.obstacles[4:] + (
            BoxObstacle((1.5, 0.0), (0.15, 2.2, 0.4)),)))
    trap = shipped("u-trap")  # the goal moved beside the trap: the line misses the pocket
    assert not FAMILIES["u-trap"].holds(dataclasses.replace(trap, goal=Goal(1.8, 1.4)))


def test_generate_writes_a_family_by_name(tmp_path: Path) -> None:
    assert main(["generate", "--family", "wall-ahead", "--seed", "3", "--count", "2",
                 "--out", str(tmp_path)]) == 0
    files = sorted(tmp_path.glob("*.yaml"))
    assert [f.name for f in files] == ["wall-ahead-s3-000.yaml", "wall-ahead-s3-001.yaml"]
    assert load_scenario(files[1]) == generate_family("wall-ahead", 3, 1)


@pytest.mark.slow
@pytest.mark.parametrize("family", FAMILIES)
def test_the_oracle_reaches_every_variant_without_contact(family: str) -> None:
    for s in [shipped(family), *(generate_family(family, 9, i) for i in range(3))]:
        m = run_named(s, "astar-oracle").metrics
        assert m["reached"] and m["collisions"] == 0, s.name
        assert m["danger_length_m"] == pytest.approx(0.0) or s.danger, s.name
        assert math.isfinite(m["oracle_length_m"])
