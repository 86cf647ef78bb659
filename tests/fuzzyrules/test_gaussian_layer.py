"""The Gaussian-product layer: products of Gaussian literals as one exp of a quadratic form,
other literals of those products as factors; the same degrees as the general layer, which
multiplies each rule's memberships one by one."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

import fuzzyrules
from fuzzyrules.engine.strengths import GaussianProductLayer, GeneralLayer, choose_layer
from tests.conftest import RULEBASES

# the other families a product may mix in, on [0, 1]
OTHERS = ("ramp(0.2, 0.9)", "triangle(0, 0.4, 0.8)", "bell(0.5, 0.2, 2)", "sigmoid(0.5, 8)",
          "trapezoid(0.1, 0.3, 0.6, 1)")
POWERS = ("", "very ", "somewhat ", "extremely ", "power(3) ")
OTHER_HEDGES = ("", "not ", "seldom ", "not very ")


@st.composite
def mixed_products(draw: st.DrawFn) -> str:
    """Product rules over up to four inputs on [0, 1], each with two Gaussian terms and one
    term of another family: the Gaussians under power hedges, the other term (and now and
    then a Gaussian under `not`) under one hedge per input, so that most systems keep their
    factors below the layer's limit."""
    n = draw(st.integers(1, 4))
    inputs, others = [], []
    for i in range(n):
        mean = draw(st.floats(0, 1))
        sigma = draw(st.floats(0.1, 0.5))
        inputs.append(f"input x{i} on [0, 1]:\n    lo = gaussian(0, {sigma!r})\n"
                      f"    mid = gaussian({mean!r}, 0.2)\n"
                      f"    other = {draw(st.sampled_from(OTHERS))}\n")
        others.append(draw(st.sampled_from([f"{h}other" for h in OTHER_HEDGES] + ["not mid"])))
    rules = []
    for r in range(draw(st.integers(1, 10))):
        literals = []
        for _ in range(draw(st.integers(1, 6))):
            i = draw(st.integers(0, n - 1))
            kind = draw(st.sampled_from(["gaussian", "gaussian", "other", "any"]))
            literal = (others[i] if kind == "other" else "any" if kind == "any" else
                       draw(st.sampled_from(POWERS)) + draw(st.sampled_from(["lo", "mid"])))
            literals.append(f"x{i} is {literal}")
        rules.append(f"rule r{r}: if {' and '.join(literals)} then y = {r}")
    return ("".join(inputs) + "output y : weighted_sum, default 0\nand = product\n"
            + "\n".join(rules) + "\n")


def _agree(rb: fuzzyrules.RuleBase, layer: GaussianProductLayer, points: np.ndarray) -> None:
    buffer = np.empty((len(points) + layer.extra, points.shape[1]))
    buffer[:len(points)] = points
    fast = layer.strengths(buffer)
    general = GeneralLayer(rb).strengths(points)
    np.testing.assert_allclose(fast, general, rtol=1e-12, atol=1e-300)
    for k in (0, points.shape[1] - 1):  # one point at a time, as a scalar call
        np.testing.assert_allclose(layer.point(points[:, k].tolist()), general[:, k],
                                   rtol=1e-12, atol=1e-300)


@settings(max_examples=100)
@given(mixed_products(), st.integers(0, 2**32 - 1))
def test_mixed_products_have_the_general_layer_s_degrees(text: str, seed: int) -> None:
    rb = fuzzyrules.loads(text)
    layer = GaussianProductLayer.build(rb)
    if layer is None:  # no Gaussian left in the quadratic form, or too many factors
        assert isinstance(choose_layer(rb), GeneralLayer)
        return
    rng = np.random.default_rng(seed)
    points = rng.random((len(rb.inputs), 40))
    points[:, :4] = rng.integers(0, 2, (len(rb.inputs), 4))  # the universe's ends
    _agree(rb, layer, points)


def test_the_stalled_reward_takes_the_quadratic_form_with_its_ramps_as_factors() -> None:
    rb = fuzzyrules.load(RULEBASES / "reward-stalled.rules")
    layer = choose_layer(rb)
    assert isinstance(layer, GaussianProductLayer)
    # `stalled is long`, `stalled is not long`, `visited is walked`, `visited is not walked`:
    # two terms, each computed once per block (in one ramp call), and two negations
    factors = layer.factors
    assert factors is not None and factors.terms.count == 2
    assert [inputs.tolist() for _, _, inputs, _, _ in factors.terms.groups] == [[4, 5]]
    assert [hedges for _, _, hedges in factors.hedged] == [("not",), ("not",)]
    rng = np.random.default_rng(3)
    points = rng.random((6, 300))
    points[4:, :50] = rng.choice([0.0, 0.25, 0.75, 1.0], (2, 50))  # the ramps' corners
    _agree(rb, layer, points)


def test_products_without_a_gaussian_or_with_many_factors_stay_general() -> None:
    ramps = "".join(f"input x{i} on [0, 1]:\n    a = ramp(0, 1)\n    b = ramp(1, 0)\n"
                    f"    g = gaussian(0.5, 0.2)\n" for i in range(2))
    head = ramps + "output y : weighted_sum, default 0\nand = product\n"
    assert isinstance(choose_layer(fuzzyrules.loads(
        head + "if x0 is a and x1 is b then y = 1\n")), GeneralLayer)
    # three distinct factors on two inputs: more numpy calls than the general layer makes
    assert isinstance(choose_layer(fuzzyrules.loads(
        head + "if x0 is g and x0 is a and x1 is b and x1 is not b then y = 1\n")),
        GeneralLayer)
    assert isinstance(choose_layer(fuzzyrules.loads(
        head + "if x0 is g and x0 is a and x1 is not b then y = 1\n")), GaussianProductLayer)
