"""Each membership family against its closed form, at edges, at +-inf and NaN."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fuzzyrules.engine.membership import FAMILIES

INF, NAN = math.inf, math.nan


def mu(family: str, x: float | list[float], *params: float) -> np.ndarray:
    return FAMILIES[family].membership(np.asarray(x, dtype=float), params)


def test_gaussian_closed_form() -> None:
    x = np.linspace(-1, 2, 31)
    expected = np.exp(-((x - 0.5) ** 2) / (2 * 0.2**2))
    np.testing.assert_allclose(mu("gaussian", x, 0.5, 0.2), expected, rtol=0, atol=1e-15)
    assert mu("gaussian", 0.5, 0.5, 0.2) == 1.0
    assert mu("gaussian", [-INF, INF], 0.5, 0.2).tolist() == [0.0, 0.0]


@pytest.mark.parametrize(("x", "expected"), [
    (-1, 0), (0, 0), (0.25, 0.5), (0.5, 1), (0.75, 0.5), (1, 0), (2, 0), (-INF, 0), (INF, 0),
])
def test_triangle(x: float, expected: float) -> None:
    assert mu("triangle", x, 0, 0.5, 1) == pytest.approx(expected, abs=1e-15)


def test_triangle_with_vertical_edges_and_infinite_shoulders() -> None:
    assert mu("triangle", [0, 0.5, 1], 0, 0, 1).tolist() == [1.0, 0.5, 0.0]
    assert mu("triangle", [0, 0.5, 1], 0, 1, 1).tolist() == [0.0, 0.5, 1.0]
    assert mu("triangle", [-1e9, -INF, 0.5, 2], -INF, 1, 2).tolist() == [1, 1, 1, 0]
    assert mu("triangle", [1e9, INF, 0.5], 0, 1, INF).tolist() == [1, 1, 0.5]


@pytest.mark.parametrize(("x", "expected"), [
    (-1, 0), (0, 0), (0.1, 0.5), (0.2, 1), (0.5, 1), (0.8, 1), (0.9, 0.5), (1, 0), (INF, 0),
])
def test_trapezoid(x: float, expected: float) -> None:
    assert mu("trapezoid", x, 0, 0.2, 0.8, 1) == pytest.approx(expected, abs=1e-12)


def test_trapezoid_shoulders() -> None:
    assert mu("trapezoid", [-INF, -5, 0.5, 1.5], -INF, -INF, 1, 2).tolist() == [1, 1, 1, 0.5]
    assert mu("trapezoid", [INF, 5, 0.5], 0, 1, INF, INF).tolist() == [1, 1, 0.5]


def test_bell() -> None:
    x = np.array([-1.0, 0.0, 0.3, 1.0])
    expected = 1 / (1 + np.abs((x - 0.3) / 0.2) ** (2 * 3))
    np.testing.assert_allclose(mu("bell", x, 0.3, 0.2, 3), expected, atol=1e-15)
    assert mu("bell", [-INF, INF], 0.3, 0.2, 3).tolist() == [0.0, 0.0]


def test_sigmoid() -> None:
    x = np.array([-1.0, 0.5, 2.0])
    np.testing.assert_allclose(mu("sigmoid", x, 0.5, 4), 1 / (1 + np.exp(-4 * (x - 0.5))))
    assert mu("sigmoid", [-INF, INF], 0.5, 4).tolist() == [0.0, 1.0]
    assert mu("sigmoid", [-INF, INF], 0.5, -4).tolist() == [1.0, 0.0]


def test_ramp_rising_and_falling() -> None:
    assert mu("ramp", [-1, 0, 0.25, 1, 3, INF, -INF], 0, 1).tolist() == [0, 0, 0.25, 1, 1, 1, 0]
    assert mu("ramp", [-1, 0, 0.25, 1, 3, INF, -INF], 1, 0).tolist() == [1, 1, 0.75, 0, 0, 0, 1]


def test_power_is_paper_eq_38_on_the_unit_interval() -> None:
    x = np.array([0.0, 0.5, 0.9, 1.0])
    np.testing.assert_allclose(mu("power", x, 21), x**21)
    assert mu("power", [-0.5, 1.5, -INF, INF], 21).tolist() == [0.0, 1.0, 0.0, 1.0]


def test_singleton() -> None:
    assert mu("singleton", [0.3, 0.30000001, -INF, INF], 0.3).tolist() == [1, 0, 0, 0]


def test_piecewise_interpolates_and_holds_its_end_values() -> None:
    got = mu("piecewise", [-1, 0, 0.25, 0.5, 1, 2, -INF, INF], 0, 0.2, 0.5, 1, 1, 0.4)
    assert got.tolist() == pytest.approx([0.2, 0.2, 0.6, 1.0, 0.4, 0.4, 0.2, 0.4])


TYPICAL = {
    "gaussian": (0.5, 0.2), "triangle": (0, 0.5, 1), "trapezoid": (0, 0.2, 0.8, 1),
    "bell": (0.5, 0.2, 2), "sigmoid": (0.5, 10), "ramp": (0, 1), "power": (3,),
    "singleton": (0.5,), "piecewise": (0, 0, 0.5, 1, 1, 0),
}


@pytest.mark.parametrize("name", sorted(TYPICAL))
def test_nan_propagates_and_values_stay_in_unit_interval(name: str) -> None:
    params = TYPICAL[name]
    assert math.isnan(mu(name, NAN, *params))
    x = np.concatenate([np.linspace(-2, 3, 501), [-INF, INF]])
    y = mu(name, x, *params)
    assert np.all((y >= 0) & (y <= 1)), name


@pytest.mark.parametrize(("name", "params", "message"), [
    ("gaussian", (0.5, 0.0), "sigma must be positive, found 0"),
    ("gaussian", (0.5, -0.1), "sigma must be positive, found -0.1"),
    ("triangle", (0.5, 0.2, 1), "a must not exceed b: found 0.5 > 0.2"),
    ("triangle", (0.5, 0.5, 0.5), "a and c must differ: both are 0.5"),
    ("trapezoid", (0, 0.5, 0.4, 1), "b must not exceed c: found 0.5 > 0.4"),
    ("bell", (0, 0, 2), "width must be positive, found 0"),
    ("bell", (0, 1, -2), "slope must be positive, found -2"),
    ("sigmoid", (0, 0), "slope must not be zero"),
    ("ramp", (1, 1), "start and end must differ: both are 1"),
    ("power", (0,), "n must be positive, found 0"),
    ("piecewise", (0, 0), "needs at least 2 points, found 1"),
    ("piecewise", (0, 0, -1, 1), "point x values must not decrease: 0 then -1"),
    ("piecewise", (0, 0, 1, 1.5), "point y values must lie in [0, 1], found 1.5"),
])
def test_invalid_parameters_are_explained(name: str, params: tuple[float, ...],
                                          message: str) -> None:
    assert FAMILIES[name].validate(params) == message
