"""A user's own property tests of a rule base, with fuzzyrules.testing's strategies."""

from pathlib import Path

from hypothesis import given

import fuzzyrules
from fuzzyrules.testing import edge_points, point_arrays, points

ENGINE = fuzzyrules.load(Path(__file__).with_name("tipping.rules")).compile()


@given(points(ENGINE))
def test_the_tip_is_the_formula_in_the_comment(p):
    expected = (10 + 15 * p["service"] / 10 + 10 * p["food"] / 10) / 2
    assert abs(ENGINE.evaluate(**p)["tip"] - expected) < 1e-9


@given(edge_points(ENGINE))
def test_edges_are_round_values(p):
    assert p["service"] in (0, 5, 10) and p["food"] in (0, 5, 10)


@given(point_arrays(ENGINE, max_size=20))
def test_arrays_of_points_evaluate_at_once(p):
    tips = ENGINE.evaluate(**p)["tip"]
    assert tips.shape == p["service"].shape and (tips >= 5).all()
