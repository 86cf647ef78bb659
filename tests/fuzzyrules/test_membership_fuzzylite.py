"""The families FuzzyLite ships, against pyfuzzylite's own terms: random points, edges,
+-inf and NaN, and the parameter checks."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from fuzzyrules.engine.membership import FAMILIES

fl = pytest.importorskip("fuzzylite")
INF, NAN = math.inf, math.nan

# our family -> (FuzzyLite class, a draw of valid parameters from sorted points in [0, 1])
CASES = {
    "rectangle": (fl.Rectangle, lambda p, w: (p[0], p[2])),
    "gaussian_product": (fl.GaussianProduct, lambda p, w: (p[0], w, p[2], 2 * w)),
    "sigmoid_difference": (fl.SigmoidDifference, lambda p, w: (p[0], 5 / w, 7 / w, p[3])),
    "sigmoid_product": (fl.SigmoidProduct, lambda p, w: (p[0], 5 / w, -7 / w, p[3])),
    "pi_shape": (fl.PiShape, lambda p, w: tuple(p)),
    "s_shape": (fl.SShape, lambda p, w: (p[0], p[3])),
    "z_shape": (fl.ZShape, lambda p, w: (p[0], p[3])),
    "cosine": (fl.Cosine, lambda p, w: (p[1], w)),
    "spike": (fl.Spike, lambda p, w: (p[1], w)),
    "concave": (fl.Concave, lambda p, w: (p[0], p[3])),
    "binary": (fl.Binary, lambda p, w: (p[1], INF)),
    "arc": (fl.Arc, lambda p, w: (p[3], p[0])),
    "semi_ellipse": (fl.SemiEllipse, lambda p, w: (p[0], p[3])),
    "constant": (fl.Constant, lambda p, w: (p[1],)),
}


def ours(family: str, x: np.ndarray, params: tuple[float, ...]) -> np.ndarray:
    return FAMILIES[family].membership(x, params)


def theirs(family: str, x: np.ndarray, params: tuple[float, ...]) -> np.ndarray:
    cls = CASES[family][0]
    term = cls("t", *params)
    with np.errstate(all="ignore"):
        return np.broadcast_to(np.asarray(term.membership(x), dtype=float), x.shape)


def agree(family: str, x: np.ndarray, params: tuple[float, ...]) -> None:
    mine, reference = ours(family, x, params), theirs(family, x, params)
    if family in ("arc", "semi_ellipse"):
        # At a circle's foot FuzzyLite takes the sqrt of a rounding residue such as -1e-17 and
        # returns NaN; the curve meets the axis there, so the right value is 0, and ours must be.
        reference = np.where(np.isnan(reference) & np.isfinite(x), 0.0, reference)
    if family == "constant":  # FuzzyLite's Constant ignores x, even NaN; ours propagates NaN
        reference = np.where(np.isnan(x), np.nan, reference)
    # at the feet of a circle, sqrt turns the last bit of rounding into 1e-8
    atol = 1e-7 if family in ("arc", "semi_ellipse") else 1e-12
    np.testing.assert_allclose(mine, reference, rtol=0, atol=atol, equal_nan=True,
                               err_msg=f"{family}{params}")


@pytest.mark.parametrize("family", sorted(CASES))
@given(points=st.lists(st.floats(0, 1), min_size=4, max_size=4, unique=True),
       width=st.floats(0.05, 0.5), seed=st.integers(0, 2**32 - 1))
def test_families_agree_with_pyfuzzylite(family: str, points: list[float], width: float,
                                         seed: int) -> None:
    p = sorted(points)
    if min(b - a for a, b in itertools.pairwise(p)) < 1e-6:
        return
    params = CASES[family][1](p, width)
    assert FAMILIES[family].validate(params) is None
    rng = np.random.default_rng(seed)
    x = np.concatenate([rng.uniform(-0.5, 1.5, 200), list(params), [-INF, INF, NAN],
                        [v + d for v in params for d in (-1e-9, 1e-9)]])
    agree(family, x, params)


@pytest.mark.parametrize("family", sorted(CASES))
def test_families_stay_in_the_unit_interval_and_propagate_nan(family: str) -> None:
    params = CASES[family][1]([0.1, 0.3, 0.6, 0.9], 0.2)
    x = np.concatenate([np.linspace(-2, 3, 1001), [-INF, INF]])
    y = ours(family, x, params)
    assert np.all((y >= 0) & (y <= 1)), family
    assert math.isnan(ours(family, np.array(NAN), params))


def test_falling_and_degenerate_shapes_agree() -> None:
    x = np.concatenate([np.linspace(-1, 2, 601), [-INF, INF]])
    for family, params in [("concave", (0.7, 0.2)), ("binary", (0.4, -INF)),
                           ("arc", (0.2, 0.7)), ("rectangle", (0.5, 0.5)),
                           ("pi_shape", (0.1, 0.4, 0.4, 0.8)), ("sigmoid_difference",
                                                                (0.6, -10, -20, 0.2))]:
        agree(family, x, params)


@pytest.mark.parametrize(("family", "params"), [
    ("arc", (0.9084668072291711, 0.12299753357151125)),  # FuzzyLite: NaN at x == start
    ("arc", (0.12299753357151125, 0.9084668072291711)),
    ("semi_ellipse", (0.12299753357151125, 0.9084668072291711)),
])
def test_a_circle_is_zero_at_its_foot(family: str, params: tuple[float, float]) -> None:
    start = params[0]
    assert ours(family, np.array([start]), params)[0] == pytest.approx(0.0, abs=1e-7)
    agree(family, np.array([start, params[1]]), params)


@pytest.mark.parametrize(("family", "params", "message"), [
    ("rectangle", (0.6, 0.2), "start must not exceed end: found 0.6 > 0.2"),
    ("gaussian_product", (0, 0, 1, 1), "sigma_a must be positive, found 0"),
    ("sigmoid_product", (0, 0, 1, 1), "rising and falling must not be zero"),
    ("s_shape", (0.5, 0.5), "start must be below end: found 0.5 >= 0.5"),
    ("z_shape", (0.7, 0.5), "start must be below end: found 0.7 >= 0.5"),
    ("pi_shape", (0, 0.5, 0.4, 1), "top_left must not exceed top_right: found 0.5 > 0.4"),
    ("cosine", (0.5, -1), "width must be positive, found -1"),
    ("spike", (0.5, 0), "width must be positive, found 0"),
    ("concave", (0.5, 0.5), "inflection and end must differ: both are 0.5"),
    ("binary", (1, 1), "start and direction must differ: both are 1"),
    ("constant", (1.5,), "value must lie in [0, 1], found 1.5"),
    ("arc", (2, 2), "start and end must differ: both are 2"),
    ("semi_ellipse", (1, 0), "start must be below end: found 1 >= 0"),
])
def test_invalid_parameters_are_explained(family: str, params: tuple[float, ...],
                                          message: str) -> None:
    assert FAMILIES[family].validate(params) == message


def test_every_fuzzylite_input_class_has_a_family() -> None:
    from fuzzyrules.formats.fll_terms import CLASSES
    shipped = {"Triangle", "Trapezoid", "Rectangle", "Gaussian", "GaussianProduct", "Bell",
               "Sigmoid", "SigmoidDifference", "SigmoidProduct", "PiShape", "SShape", "ZShape",
               "Ramp", "Cosine", "Spike", "Concave", "Discrete", "Binary", "Constant", "Arc",
               "SemiEllipse"}
    assert shipped <= set(CLASSES)
    assert all(hasattr(fl, name) for name in shipped)
    assert all(family in FAMILIES for family in CLASSES.values())
