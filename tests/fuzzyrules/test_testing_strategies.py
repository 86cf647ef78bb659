"""fuzzyrules.testing's strategies: points inside the declared domain, in evaluate's form."""

from __future__ import annotations

import numpy as np
from hypothesis import given

import fuzzyrules
from fuzzyrules.testing import edge_points, point_arrays, points
from fuzzyrules.testing.edges import edge_values
from tests.conftest import RULEBASES

REWARD = fuzzyrules.load(RULEBASES / "reward.rules")  # domain simplex(obstacle, ..., target)
HEADING = fuzzyrules.load(RULEBASES / "heading.rules")  # a 5x5 input array
PARTIAL = fuzzyrules.loads("input a, b on [0, 1]:\n    hi = ramp(0, 1)\n"
                           "output y : weighted_sum, default 0\ndomain simplex(a, b, ...)\n"
                           "if a is hi then y = 1\nif b is hi then y = 2\n")


@given(points(REWARD))
def test_simplex_members_are_fractions_summing_to_one(p: dict[str, float]) -> None:
    assert set(p) == {"obstacle", "danger", "free", "target"}
    assert min(p.values()) >= 0 and abs(sum(p.values()) - 1) < 1e-12


@given(points(PARTIAL) | edge_points(PARTIAL))
def test_a_partial_simplex_sums_to_at_most_one(p: dict[str, float]) -> None:
    assert min(p.values()) >= 0 and sum(p.values()) <= 1 + 1e-12


@given(points(HEADING.compile()))
def test_an_input_array_is_an_array_of_its_shape(p: dict[str, object]) -> None:
    value = p["value"]
    assert isinstance(value, np.ndarray) and value.shape == (5, 5)
    assert isinstance(HEADING.compile().evaluate(**p)["phi"], float)


@given(point_arrays(REWARD, min_size=2, max_size=5))
def test_point_arrays_stack_points(p: dict[str, np.ndarray]) -> None:
    n = len(p["free"])
    assert 2 <= n <= 5 and all(a.shape == (n,) for a in p.values())
    assert np.allclose(sum(p.values()), 1)


def test_edge_values_are_bounds_peaks_feet_and_crossings() -> None:
    rb = fuzzyrules.loads("input x on [0, 10]:\n    low = triangle(0, 2, 6)\n"
                          "    high = trapezoid(4, 7, 8, 10)\noutput y : weighted_sum\n"
                          "if x is low then y = 1\nif x is high then y = 2\n")
    # feet and peaks are the parameters; low falls (6 - x) / 4 and high rises (x - 4) / 3,
    # equal where 3 (6 - x) = 4 (x - 4): x = 34 / 7
    values = edge_values(rb.input("x"))
    assert values[:3] == (0, 2, 4) and values[4:] == (6, 7, 8, 10)
    assert abs(values[3] - 34 / 7) < 1e-9
