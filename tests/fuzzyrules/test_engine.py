"""The engine on small hand-computed systems, its input checks, and its vectorisation."""

from __future__ import annotations

import math
import threading

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import fuzzyrules
from fuzzyrules import InputError, formats
from fuzzyrules.engine.strengths import GeneralLayer
from tests.conftest import RULEBASES

LINE = """\
input x on [0, 10]:
    low = triangle(0, 0, 10)
    high = triangle(0, 10, 10)
output y : weighted_average
rule lo: if x is low then y = 0
rule hi: if x is high then y = 10
"""


def engine(text: str) -> fuzzyrules.Engine:
    return fuzzyrules.loads(text, path="t.rules").compile()


def test_two_triangles_interpolate_linearly() -> None:
    e = engine(LINE)
    # mu_low = (10 - x) / 10, mu_high = x / 10, so y = x everywhere on [0, 10]
    for x in (0.0, 2.5, 7.0, 10.0):
        assert e.evaluate(x=x)["y"] == pytest.approx(x, abs=1e-12)


def test_weights_hedges_and_first_order_consequents() -> None:
    e = engine("""\
input x on [0, 10]:
    low = triangle(0, 0, 10)
    high = triangle(0, 10, 10)
input z on [0, 1]:
    all = trapezoid(0, 0, 1, 1)
output y : weighted_average
output s : weighted_sum, default 0
rule 1: if x is very low then y = 2 * x + 1 and s = 1 with 0.5
rule 2: if x is high and z is all then y = 3 - z and s = x
""")
    x, z = 4.0, 0.25
    w1 = 0.5 * ((10 - x) / 10) ** 2
    w2 = min(x / 10, 1.0)
    out = e.evaluate(x=x, z=z)
    assert out["y"] == pytest.approx((w1 * (2 * x + 1) + w2 * (3 - z)) / (w1 + w2), rel=1e-12)
    assert out["s"] == pytest.approx(w1 * 1 + w2 * x, rel=1e-12)


@pytest.mark.parametrize(("conj", "disj", "expected"), [
    ("min", "max", max(min(0.3, 0.8), 1 - 0.6)),
    ("product", "probsum", (0.3 * 0.8) + (1 - 0.6) - (0.3 * 0.8) * (1 - 0.6)),
])
def test_operators_or_and_not(conj: str, disj: str, expected: float) -> None:
    e = engine(f"""\
input a on [0, 1]:
    t = ramp(0, 1)
input b on [0, 1]:
    t = ramp(0, 1)
input c on [0, 1]:
    t = ramp(0, 1)
output y : weighted_sum
and = {conj}
or = {disj}
if a is t and b is t or not (c is t) then y = 1
""")
    assert e.evaluate(a=0.3, b=0.8, c=0.6)["y"] == pytest.approx(expected, rel=1e-12)


def test_no_fire_policy_default_value_nan_or_error() -> None:
    base = "input x on [0, 10]:\n    mid = triangle(4, 5, 6)\noutput y : weighted_average{}\n" \
           "if x is mid then y = 7\n"
    assert engine(base.format(", default -1")).evaluate(x=1.0)["y"] == -1.0
    assert math.isnan(engine(base.format(", default nan")).evaluate(x=1.0)["y"])
    strict = engine(base.format(""))
    assert strict.evaluate(x=5.0)["y"] == 7.0
    with pytest.raises(InputError, match=r"FR301 no rule fired for output 'y' at x=1, and the "
                                         r"output has no default"):
        strict.evaluate(x=1.0)
    with pytest.raises(InputError, match="FR301 no rule fired for output 'y' at x=9"):
        strict.evaluate(x=np.array([5.0, 9.0]))
    values = engine(base.format(", default 0")).evaluate(x=np.array([5.0, 9.0]))["y"]
    assert values.tolist() == [7.0, 0.0]


def test_outside_the_universe_clip_error_allow() -> None:
    text = """\
input x on [0, 10]{}:
    up = ramp(0, 20)
output y : weighted_sum
if x is up then y = 1
"""
    assert engine(text.format("")).evaluate(x=15.0)["y"] == pytest.approx(0.5)  # clipped to 10
    assert engine(text.format(", outside allow")).evaluate(x=15.0)["y"] == pytest.approx(0.75)
    strict = engine(text.format(", outside error"))
    with pytest.raises(InputError, match=r"FR505 input 'x' = 15 is outside its universe \[0, 10\]"):
        strict.evaluate(x=15.0)
    with pytest.raises(InputError, match=r"FR505 input 'x' = -1 at index \(1,\) is outside"):
        strict.evaluate(x=np.array([1.0, -1.0]))


def test_output_clip_to_its_universe() -> None:
    e = engine("input x on [0, 1]:\n    t = ramp(0, 1)\noutput y on [0, 5] : weighted_sum, "
               "clip\nif x is t then y = 10\n")
    assert e.evaluate(x=1.0)["y"] == 5.0
    assert e.evaluate(x=np.array([0.2, 1.0]))["y"].tolist() == [2.0, 5.0]


def test_input_errors_name_the_input_and_the_expected_names() -> None:
    e = engine(LINE)
    with pytest.raises(InputError, match="FR501 missing input 'x'"):
        e.evaluate()
    with pytest.raises(InputError, match=r"FR502 unknown input 'xx' \(did you mean 'x'\?\); "
                                         r"the inputs are 'x'"):
        e.evaluate(xx=1.0)
    with pytest.raises(InputError, match="FR503 input 'x' is NaN; inputs must be finite"):
        e.evaluate(x=math.nan)
    with pytest.raises(InputError, match="FR503 input 'x' is -inf"):
        e.evaluate(x=-math.inf)
    with pytest.raises(InputError, match=r"FR503 input 'x' is NaN at index \(1, 0\)"):
        e.evaluate(x=np.array([[1.0], [math.nan]]))
    with pytest.raises(InputError, match="FR506 input 'x' must be real numbers, found dtype"):
        e.evaluate(x=np.array(["1"]))
    with pytest.raises(InputError, match="FR506"):
        e.evaluate(x=np.array([1, None], dtype=object))
    two = engine(LINE.replace("output y", "input w on [0, 1]:\n    t = ramp(0, 1)\noutput y"))
    with pytest.raises(InputError,
                       match=r"FR504 input shapes do not broadcast: x \(3,\), w \(2,\)"):
        two.evaluate(x=np.zeros(3), w=np.zeros(2))


def test_shapes_scalars_in_floats_out_arrays_broadcast() -> None:
    e = fuzzyrules.load(RULEBASES / "reward.rules").compile()
    point = e.evaluate(obstacle=0.1, danger=0, free=0.8, target=0.1)
    assert isinstance(point["reward"], float)
    grid = np.random.default_rng(0).random((5, 5))
    out = e.evaluate(obstacle=grid, danger=0.0, free=1 - grid, target=0.0)["reward"]
    assert out.shape == (5, 5)
    assert out[2, 3] == pytest.approx(
        e.evaluate(obstacle=grid[2, 3], danger=0.0, free=1 - grid[2, 3], target=0.0)["reward"],
        rel=1e-13)
    zero_d = e.evaluate(obstacle=np.float64(0.1), danger=np.array(0.0), free=0.8, target=0.1)
    assert zero_d["reward"] == point["reward"] and isinstance(zero_d["reward"], float)
    empty = e.evaluate(obstacle=np.zeros((0, 3)), danger=0.0, free=0.0, target=0.0)["reward"]
    assert empty.shape == (0, 3)


@given(st.lists(st.tuples(*[st.floats(-0.2, 1.2)] * 4), min_size=1, max_size=40))
def test_vectorised_evaluation_equals_a_loop_over_points(points: list[tuple[float, ...]]) -> None:
    e = fuzzyrules.load(RULEBASES / "reward.rules").compile()
    columns = np.array(points).T
    names = e.inputs
    batch = e.evaluate(**dict(zip(names, columns, strict=True)))["reward"]
    loop = [e.evaluate(**dict(zip(names, p, strict=True)))["reward"] for p in points]
    np.testing.assert_allclose(batch, loop, rtol=1e-12, atol=1e-13)


def test_blocks_of_many_points_agree_with_single_points() -> None:
    e = engine(LINE)
    x = np.linspace(-1, 11, 10_001)
    assert e.evaluate(x=x)["y"] == pytest.approx(np.clip(x, 0, 10), abs=1e-12)


def test_gaussian_product_layer_matches_the_general_layer() -> None:
    rb = fuzzyrules.load(RULEBASES / "reward.rules")
    e = rb.compile()
    assert e.layer == "gaussian-product"
    points = np.random.default_rng(1).random((4, 500))
    buffer = np.empty((4 + 5, 500))
    buffer[:4] = points
    fast = e._layer.strengths(buffer)
    general = GeneralLayer(rb).strengths(points)
    np.testing.assert_allclose(fast, general, rtol=1e-12, atol=1e-300)


def test_explain_reports_each_rule_with_its_position() -> None:
    e = engine(LINE)
    explanation = e.explain(x=2.5)
    assert explanation.outputs == {"y": pytest.approx(2.5)}
    by_id = {a.rule.id: a for a in explanation.rules}
    assert by_id["lo"].strength == pytest.approx(0.75)
    assert by_id["hi"].strength == pytest.approx(0.25)
    assert by_id["hi"].consequents == {"y": 10.0}
    assert (by_id["hi"].span.line, by_id["hi"].span.column) == (6, 1)
    assert [a.rule.id for a in explanation.fired()] == ["lo", "hi"]


def test_an_engine_is_shared_safely_between_threads() -> None:
    e = fuzzyrules.load(RULEBASES / "reward.rules").compile()
    rng = np.random.default_rng(2)
    batches = [rng.random((4, 300)) for _ in range(8)]
    expected = [e.evaluate(**dict(zip(e.inputs, b, strict=True)))["reward"]
                for b in batches]
    results: list[np.ndarray | None] = [None] * len(batches)

    def work(k: int) -> None:
        for _ in range(20):
            results[k] = e.evaluate(**dict(zip(e.inputs, batches[k], strict=True)))["reward"]

    threads = [threading.Thread(target=work, args=(k,)) for k in range(len(batches))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for got, want in zip(results, expected, strict=True):
        np.testing.assert_array_equal(got, want)


FEATURES = """\
input x on [0, 10]:
    low = triangle(0, 0, 10)
    high = triangle(0, 10, 10)
terms levels on [0, 100]:
    small = singleton(10)
    large = singleton(90)
"""


def test_rule_blocks_use_their_own_operators() -> None:
    e = engine(FEATURES + "input z on [0, 10]:\n    high = triangle(0, 10, 10)\n"
               "output y : weighted_sum, default 0\n"
               "block soft: and = product\n"
               "rule a: if x is high and z is high then y = 1\n"
               "block hard: and = min\n"
               "rule b: if x is high and z is high then y = 10\n")
    got = e.evaluate(x=4.0, z=5.0)["y"]
    assert got == pytest.approx(0.4 * 0.5 * 1 + min(0.4, 0.5) * 10)
    assert e.rule_base.operators(e.rule_base.rules[1]) == ("min", "max")


def test_x_is_any_always_holds() -> None:
    e = engine(FEATURES + "output y : weighted_average\nif x is any then y = 3\n"
               "if x is high then y = 5\n")
    assert e.evaluate(x=0.0)["y"] == 3.0
    assert e.evaluate(x=10.0)["y"] == pytest.approx(4.0)


def test_hedged_consequents_modify_the_rule_s_activation_for_that_output() -> None:
    e = engine(FEATURES + "output p : weighted_average, terms levels\n"
               "if x is low then p is small\nif x is high then p is very large\n")
    w_low, w_high = 0.6, 0.4 ** 2
    assert e.evaluate(x=4.0)["p"] == pytest.approx((w_low * 10 + w_high * 90) / (w_low + w_high))


def test_a_power_hedge_raises_a_degree_or_an_activation_to_its_exponent() -> None:
    # Octave's hedged MF index .30: a condition's degree cubed, a conclusion's activation to
    # 1/3; power(1.5) is written power(3/2), the same exponent
    text = (FEATURES + "output p : weighted_average, terms levels\n"
            "if x is power(3) low then p is power(1/3) small\n"
            "if x is not power(1.5) high then p is large\n")
    rb = fuzzyrules.loads(text, path="t.rules")
    assert rb.rules[1].antecedent.hedges == ("not", "power(3/2)")  # type: ignore[union-attr]
    x = np.array([2.0, 4.0, 7.0])
    low, high = (10 - x) / 10, x / 10
    w_small, w_large = (low**3) ** (1 / 3), 1 - high**1.5
    want = (w_small * 10 + w_large * 90) / (w_small + w_large)
    np.testing.assert_allclose(rb.compile().evaluate(x=x)["p"], want, rtol=1e-12)
    # without the hedged conclusion the compiled backend takes it too, with the same numbers
    plain = fuzzyrules.loads(text.replace("power(1/3) small", "small"), path="t.rules")
    w_small = low**3
    want = (w_small * 10 + w_large * 90) / (w_small + w_large)
    for backend in ("numpy", "numba"):
        np.testing.assert_allclose(plain.compile(backend).evaluate(x=x)["p"], want, rtol=1e-12)
    assert "if x is not power(3/2) high then p is large" in formats.dumps(rb, ".rules")


def test_aggregate_combines_rules_that_share_a_consequent() -> None:
    text = (FEATURES + "output p : weighted_average, terms levels{}\n"
            "if x is low then p is small\nif x is very low then p is small\n"
            "if x is high then p is large\n")
    x, low, high = 4.0, 0.6, 0.4
    summed = engine(text.format("")).evaluate(x=x)["p"]
    maxed = engine(text.format(", aggregate max")).evaluate(x=x)["p"]
    assert summed == pytest.approx(((low + low**2) * 10 + high * 90) / (low + low**2 + high))
    assert maxed == pytest.approx((low * 10 + high * 90) / (low + high))


def test_hold_keeps_the_previous_value_where_no_rule_fires() -> None:
    e = engine("input x on [0, 10]:\n    mid = triangle(2, 5, 8)\n"
               "output y : weighted_average, default nan, hold\nif x is mid then y = x\n")
    out = e.evaluate(x=np.array([1.0, 4.0, 9.0, 6.0, 10.0]))["y"]
    assert math.isnan(out[0]) and out[1:].tolist() == [4.0, 4.0, 6.0, 6.0]
    long = e.evaluate(x=np.r_[4.0, np.full(5000, 9.0)])["y"]  # across evaluation blocks
    assert np.all(long == 4.0)


def test_nonlinear_formulas_may_use_earlier_outputs() -> None:
    e = engine("input x on [0, 10]:\n    all = trapezoid(0, 0, 10, 10)\n"
               "output exact : weighted_average, default nan\n"
               "output diff : weighted_average, default nan\n"
               "if x is all then exact = sin(x) / x and diff = abs(exact - 1)\n")
    out = e.evaluate(x=np.array([0.0, 2.0]))
    assert math.isnan(out["exact"][0]) and out["exact"][1] == pytest.approx(math.sin(2) / 2)
    assert out["diff"][1] == pytest.approx(1 - math.sin(2) / 2)
    strict = engine("input x on [0, 10]:\n    all = trapezoid(0, 0, 10, 10)\n"
                    "output y : weighted_average\nif x is all then y = sin(x) / x\n")
    with pytest.raises(InputError, match=r"FR304 output 'y' is NaN at x=0: a consequent "
                                         r"formula has no value there"):
        strict.evaluate(x=np.array([1.0, 0.0]))
    assert strict.evaluate(x=2.0)["y"] == pytest.approx(math.sin(2) / 2)


@pytest.mark.parametrize(("conj", "disj", "a", "b", "expected"), [
    ("drastic_product", "max", 1.0, 0.3, 0.3),
    ("drastic_product", "max", 0.9, 0.3, 0.0),
    ("min", "drastic_sum", 0.0, 0.3, 0.3),
    ("min", "drastic_sum", 0.2, 0.3, 1.0),
    ("min", "unbounded_sum", 0.7, 0.6, 1.3),
])
def test_discontinuous_and_unbounded_norms(conj: str, disj: str, a: float, b: float,
                                           expected: float) -> None:
    word = "and" if conj != "min" else "or"
    e = engine(f"input a on [0, 1]:\n    t = ramp(0, 1)\ninput b on [0, 1]:\n    t = ramp(0, 1)\n"
               f"output y : weighted_sum, default 0\nand = {conj}\nor = {disj}\n"
               f"if a is t {word} b is t then y = 1\n")
    assert e.evaluate(a=a, b=b)["y"] == pytest.approx(expected)


def test_activations_are_explain_s_strengths_as_one_array() -> None:
    e = engine(LINE.replace("rule hi:", "rule hi:").replace("then y = 10", "then y = 10 with 0.5"))
    x = np.array([2.5, 7.5])
    got = e.activations(x=x)
    assert got.shape == (2, 2)
    assert got[:, 0] == pytest.approx([0.75, 0.25 * 0.5])
    per_point = e.explain(x=7.5).rules
    assert got[:, 1] == pytest.approx([a.strength for a in per_point])


def test_a_rule_that_does_not_fire_adds_nothing_where_its_formula_has_no_value() -> None:
    engine = fuzzyrules.loads(
        "input speed on [0, 1]:\n    fast = ramp(0.6, 1)\n    slow = ramp(1, 0)\n"
        "output force : weighted_average\n"
        "rule 1: if speed is fast then force = sqrt(speed - 0.5)\n"
        "rule 2: if speed is slow then force = 0\n").compile()
    # at 0.3 only 'slow' fires (0.7): the root of -0.2 is never used
    assert engine.evaluate(speed=0.3)["force"] == 0.0
    # at 0.8: fast 0.5, slow 0.2 -> 0.5 * sqrt(0.3) / 0.7
    assert engine.evaluate(speed=0.8)["force"] == pytest.approx(0.5 * 0.3 ** 0.5 / 0.7)
    assert engine.evaluate(speed=np.array([0.3, 0.8]))["force"].tolist() == pytest.approx(
        [0.0, 0.5 * 0.3 ** 0.5 / 0.7])
