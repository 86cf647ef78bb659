"""The oracle's references of an episode and the needless-danger rule, on a danger strip across
a 3 x h m arena (start (-1, 0), goal (1, 0), goal radius 0.1), with hand-computed lengths.

The robot's centre may not stand on danger when danger is forbidden, and keeps its 0.14 m
radius from the walls; the free way climbs over the strip's corner into the gap beside it.
"""

from __future__ import annotations

import math

import pytest

from robot.core.scenario import parse_scenario
from robot.sim.scoring import NEEDLESS_RATIO, References

STRAIGHT = 1.9  # from the start to the goal disc: 2 m less the 0.1 m radius


def strip(height: float, thick: float, gap: float) -> References:
    """A danger strip ``thick`` m along x across the arena, but for a ``gap`` at the top."""
    covered = height - gap
    return References.of(parse_scenario({
        "name": "strip", "arena": {"size": [3.0, height]},
        "start": {"x": -1.0, "y": 0.0}, "goal": {"x": 1.0, "y": 0.0, "radius": 0.1},
        "danger": [{"shape": "box", "center": [0.0, -height / 2 + covered / 2],
                    "size": [thick, covered]}]}))


def test_a_strip_across_the_whole_arena_has_no_free_way():
    refs = strip(height=2.0, thick=0.4, gap=0.0)
    assert refs.free is None
    assert refs.oracle is not None and refs.oracle.length_m == pytest.approx(STRAIGHT, abs=0.03)
    assert refs.oracle.danger_length_m == pytest.approx(0.4, abs=0.03)
    assert refs.needless_danger(0.4) == 0.0  # danger was the only way on


def test_a_gap_beside_the_line_makes_the_danger_walked_needless():
    # gap y in [0.5, 1.0]: over the corners (-0.2, 0.5) and (0.2, 0.5), then to the goal disc
    refs = strip(height=2.0, thick=0.4, gap=0.5)
    climb = math.hypot(0.8, 0.5)
    assert refs.free is not None
    assert refs.free.length_m == pytest.approx(climb + 0.4 + climb - 0.1, abs=0.04)
    # straight on costs 1.9 + 4 * 0.4 = 3.5 against the free 2.19: the oracle goes free too
    assert refs.oracle is not None and refs.oracle.danger_length_m == 0.0
    assert refs.needless_danger(0.4) == 0.4


def test_a_free_way_more_than_twice_as_long_excuses_the_danger():
    # a 5 m high arena, gap y in [2.0, 2.5]: the free way is 2 hypot(0.9, 2) + 0.1 = 4.49 m,
    # the oracle crosses the 0.2 m strip (cost 1.9 + 4 * 0.2 = 2.7) and walks 1.9 m
    refs = strip(height=5.0, thick=0.2, gap=0.5)
    assert refs.free is not None
    assert refs.free.length_m == pytest.approx(2 * math.hypot(0.9, 2.0) + 0.1, abs=0.04)
    assert refs.oracle is not None and refs.oracle.length_m == pytest.approx(STRAIGHT, abs=0.03)
    assert refs.free.length_m > NEEDLESS_RATIO * refs.oracle.length_m
    assert refs.needless_danger(0.2) == 0.0


def test_no_danger_walked_is_never_needless():
    assert strip(height=2.0, thick=0.4, gap=0.5).needless_danger(0.0) == 0.0
