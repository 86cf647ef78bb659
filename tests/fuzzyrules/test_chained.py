"""Conditions on outputs (FuzzyLite's chained rules): a condition ``y is t`` reads the
activation the rules before it gave term ``t`` of ``y``, in file order across blocks."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import fuzzyrules
from fuzzyrules import RuleBaseError, formats
from fuzzyrules.engine.backend import BackendError
from fuzzyrules.formats import ExportError, fcl
from fuzzyrules.lint.linter import lint_text

CHAIN = """input x on [0, 1]:
    low = ramp(1, 0)
    high = ramp(0, 1)

output y on [0, 10] : weighted_average, default 0:
    small = singleton(2)
    big = singleton(8)
output z : weighted_average, default 0

if y is big then z = 5
if x is low then y is small
if x is high then y is big with 0.5
if x is high then y is big
if y is big then z = 10
if y is very small then z = 20
"""


def test_a_condition_reads_the_conclusions_of_the_rules_before_it() -> None:
    # at x = 0.25: low 0.75, high 0.25. The first rule reads 'y is big' before any rule
    # concludes it: 0. Then small 0.75, big 0.5 * 0.25 and 0.25, which y (no aggregation)
    # adds as FuzzyLite groups its terms: 0.375. y = (0.75*2 + 0.375*8) / 1.125 = 4;
    # z = (0.375*10 + 0.75^2*20) / (0.375 + 0.5625) = 15 / 0.9375 = 16.
    out = fuzzyrules.loads(CHAIN).compile().evaluate(x=0.25)
    assert out == {"y": pytest.approx(4.0), "z": pytest.approx(16.0)}


def test_an_aggregated_output_groups_its_term_with_its_own_norm() -> None:
    # with aggregate max, 'y is big' reads max(0.125, 0.25) = 0.25: z = (0.25*10 + 0.5625*20)
    # / 0.8125 = 13.75 / 0.8125; y = (0.75*2 + 0.25*8) / 1 = 3.5 (max keeps the larger)
    rb = fuzzyrules.loads(CHAIN.replace("default 0:", "default 0, aggregate max:", 1))
    out = rb.compile().evaluate(x=0.25)
    assert out["z"] == pytest.approx(13.75 / 0.8125)
    assert out["y"] == pytest.approx(3.5)


def test_explain_shows_the_degree_a_condition_read() -> None:
    text = str(fuzzyrules.loads(CHAIN).compile().explain(x=0.25))
    assert "      y is big: 0.375" in text and "      y is very small: 0.5625" in text


def test_only_the_numpy_backend_evaluates_them() -> None:
    rb = fuzzyrules.loads(CHAIN)
    with pytest.raises(BackendError, match=r"conditions on outputs \(chained rules\), which "
                                           "only the numpy backend evaluates"):
        rb.compile(backend="numba")
    points = np.linspace(0, 1, 5)
    batch = rb.compile().evaluate(x=points)
    assert [rb.compile().evaluate(x=float(v))["z"] for v in points] == \
        pytest.approx(batch["z"].tolist())


def test_they_agree_with_pyfuzzylite_through_fll() -> None:
    fl = pytest.importorskip("fuzzylite")
    rb = fuzzyrules.loads(CHAIN)
    engine = fl.FllImporter().from_string(formats.dumps(rb, ".fll"))
    x = np.random.default_rng(5).uniform(0, 1, 200)
    engine.input_variable("x").value = x
    engine.process()
    ours = rb.compile().evaluate(x=x)
    for name in ("y", "z"):
        np.testing.assert_allclose(ours[name], engine.output_variable(name).value, rtol=0,
                                   atol=1e-12, err_msg=name)


@pytest.mark.parametrize("extension", [".rules", ".fll", ".fcl"])
def test_the_rule_text_fll_and_fcl_keep_them(extension: str) -> None:
    rb = fuzzyrules.loads(CHAIN)
    back = formats.FORMATS[extension].loads(formats.dumps(rb, extension), path=f"b{extension}")
    x = np.linspace(0, 1, 11)
    assert back.chained
    np.testing.assert_allclose(back.compile().evaluate(x=x)["z"],
                               rb.compile().evaluate(x=x)["z"], rtol=0, atol=1e-12)


def test_standard_fcl_and_fis_refuse_them_saying_why() -> None:
    rb = fuzzyrules.loads(CHAIN)
    with pytest.raises(ExportError, match=r"a condition on output 'y' \(FuzzyLite's chained "
                                          r"rules\) is not standard FCL"):
        fcl.dumps(rb, extensions=False)
    with pytest.raises(ExportError, match="a rule tests output 'y'"):
        formats.dumps(rb, ".fis")


def test_fcl_refuses_a_rule_that_reads_what_it_concludes_beside_another_output() -> None:
    # one FCL rule per conclusion: the second would read the first's conclusion
    rb = fuzzyrules.loads(CHAIN + "if y is big then y is big and z = 1\n")
    with pytest.raises(ExportError, match="its condition tests 'y is big', which it concludes"):
        formats.dumps(rb, ".fcl")


def test_an_output_without_the_term_is_an_error_at_its_place() -> None:
    with pytest.raises(RuleBaseError) as info:
        fuzzyrules.loads(CHAIN + "if y is huge then z = 1\n")
    assert str(info.value).splitlines()[0] == \
        "<string>:16:9: FR101 unknown term 'huge' of output 'y'"
    with pytest.raises(RuleBaseError) as info:
        fuzzyrules.loads(CHAIN + "if z is big then y is big\n")
    assert "FR102 'z' is an output without terms" in str(info.value)


def test_the_linter_flags_a_condition_read_before_any_rule_concludes_it() -> None:
    found = [(d.line, d.code) for d in lint_text(CHAIN, "t.rules")]
    # line 10 reads 'y is big' first; lines 12-13 are the same rule twice (FR401); lines 10
    # and 14 test the same words but read different rules, so they do not conflict (no FR402)
    assert found == [(10, "FR405"), (13, "FR401")]


def test_hybrid_fitting_refuses_to_tune_a_rule_that_tests_an_output() -> None:
    from fuzzyrules.fitting import FitError, fit
    rb = fuzzyrules.loads(CHAIN)
    x = np.linspace(0, 1, 40)
    with pytest.raises(FitError, match="it tests output 'y', whose degree comes from other "
                                       "rules"):
        fit(rb, {"x": x, "z": x}, method="hybrid", outputs=["z"], epochs=2)


_TERMS = {"x": ("low", "mid", "high"), "y": ("a", "b", "c"), "m": ("lo", "hi")}
_HEAD = """input x on [0, 1]:
    low = ramp(1, 0)
    mid = triangle(0, 0.5, 1)
    high = ramp(0, 1)

output y on [0, 10] : weighted_average, default 0{aggregate}:
    a = singleton(2)
    b = singleton(5)
    c = singleton(8)
output m on [0, 1] : centroid, default nan, resolution 100:
    lo = triangle(0, 0.25, 0.5)
    hi = triangle(0.5, 0.75, 1)
output z : weighted_average, default 0

"""


@st.composite
def _chains(draw: st.DrawFn) -> str:
    """A random chained rule base: conditions on x, y and m, in one or two blocks."""
    def proposition() -> str:
        variable = draw(st.sampled_from(sorted(_TERMS)))
        hedge = draw(st.sampled_from(["", "very ", "somewhat ", "not "]))
        return f"{variable} is {hedge}{draw(st.sampled_from(_TERMS[variable]))}"

    lines = []
    for k in range(draw(st.integers(2, 8))):
        if k and draw(st.integers(0, 5)) == 0:
            lines.append(f"block b{k}: and = product, or = probsum")
        condition = proposition()
        if draw(st.booleans()):
            condition += f" {draw(st.sampled_from(['and', 'or']))} {proposition()}"
        output = draw(st.sampled_from(["y", "m", "z"]))
        conclusion = f"z = {draw(st.integers(-3, 3))}" if output == "z" else \
            f"{output} is {draw(st.sampled_from(_TERMS[output]))}"
        weight = draw(st.sampled_from(["", " with 0.5"]))
        lines.append(f"if {condition} then {conclusion}{weight}")
    aggregate = draw(st.sampled_from(["", ", aggregate max", ", aggregate probsum"]))
    return _HEAD.format(aggregate=aggregate) + "\n".join(lines) + "\n"


@settings(deadline=None, max_examples=40)
@given(_chains())
def test_random_chains_agree_with_pyfuzzylite(text: str) -> None:
    fl = pytest.importorskip("fuzzylite")
    rb = fuzzyrules.loads(text)
    engine = fl.FllImporter().from_string(formats.dumps(rb, ".fll"))
    x = np.linspace(0, 1, 41)
    engine.input_variable("x").value = x
    engine.process()
    ours = rb.compile().evaluate(x=x)
    for name in ("y", "m", "z"):
        theirs = np.broadcast_to(np.asarray(engine.output_variable(name).value, float), x.shape)
        np.testing.assert_allclose(ours[name], theirs, rtol=0, atol=1e-9, equal_nan=True,
                                   err_msg=f"{name}\n{text}")
