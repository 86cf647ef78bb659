"""MATLAB .fis: a hand-written Sugeno system with NOT and weights, MATLAB's parameter orders,
the no-rule-fired value, export refusals and error positions."""

from __future__ import annotations

import re

import numpy as np
import pytest

import fuzzyrules
from fuzzyrules import RuleBaseError
from fuzzyrules.engine.membership import FAMILIES
from fuzzyrules.formats import ExportError, fis

SAMPLE = """[System]
Name='tipper'
Type='sugeno'
Version=2.0
NumInputs=2
NumOutputs=1
NumRules=3
AndMethod='prod'
OrMethod='probor'
ImpMethod='prod'
AggMethod='sum'
DefuzzMethod='wtaver'

[Input1]
Name='service'
Range=[0 10]
NumMFs=3
MF1='poor':'gaussmf',[1.5 0]
MF2='good':'gbellmf',[2 3 5]
MF3='excellent':'sigmf',[2 8]

[Input2]
Name='food'
Range=[0 10]
NumMFs=2
MF1='rancid':'trapmf',[-2 0 1 3]
MF2='delicious':'trimf',[7 9 11]

[Output1]
Name='tip'
Range=[0 30]
NumMFs=3
MF1='cheap':'constant',[5]
MF2='average':'linear',[0.5 1 10]
MF3='generous':'constant',[25]

[Rules]
1 1, 1 (1) : 2
2 0, 2 (1) : 1
3 -1, 3 (0.5) : 1
"""


def expected(service: np.ndarray, food: np.ndarray) -> np.ndarray:
    poor = np.exp(-service**2 / (2 * 1.5**2))              # gaussmf [sigma c]
    good = 1 / (1 + np.abs((service - 5) / 2) ** (2 * 3))  # gbellmf [a b c]
    excellent = 1 / (1 + np.exp(-2 * (service - 8)))       # sigmf [a c]
    rancid = np.clip(np.minimum((food + 2) / 2, (3 - food) / 2), 0, 1)
    w = [poor + rancid - poor * rancid, good, 0.5 * excellent * (1 - rancid)]
    z = [5, 0.5 * service + food + 10, 25]
    return sum(wi * zi for wi, zi in zip(w, z, strict=True)) / sum(w)


def test_the_sample_evaluates_as_matlab_does() -> None:
    rb = fis.loads(SAMPLE, path="tipper.fis")
    service, food = np.meshgrid(np.linspace(0, 10, 21), np.linspace(0, 10, 21))
    got = rb.compile().evaluate(service=service, food=food)["tip"]
    np.testing.assert_allclose(got, expected(service, food), rtol=1e-12, atol=1e-12)
    assert rb.rules[2].antecedent.operands[1].hedges == ("not",)  # type: ignore[union-attr]
    assert rb.output("tip").default == 15.0  # MATLAB: the middle of the range


def test_export_reads_back_the_same_text() -> None:
    rb = fis.loads(SAMPLE)
    text = fis.dumps(rb)
    assert "MF1='poor':'gaussmf',[1.5 0]" in text and "MF2='good':'gbellmf',[2 3 5]" in text
    assert text.endswith("[Rules]\n1 1, 1 (1) : 2\n2 0, 3 (1) : 1\n3 -1, 2 (0.5) : 1\n")
    assert "MF3='tip_3':'linear',[0.5 1 10]" in text  # linear MFs are unnamed consequents here
    assert fis.dumps(fis.loads(text)) == text


def test_a_default_is_written_as_the_middle_of_the_range() -> None:
    rb = fuzzyrules.loads("input x on [0, 1], outside allow:\n  a = triangle(0, 0.2, 0.4)\n"
                          "output y on [0, 10] : weighted_average, default 2\nif x is a then y = 8")
    text = fis.dumps(rb)
    assert "Range=[-6 10]" in text
    assert fis.loads(text).compile().evaluate(x=0.9)["y"] == 2.0


@pytest.mark.parametrize(("rules", "message"), [
    ("if x is a and (x is b or x is a) then y = 1",
     "rule at line 7: MATLAB rules AND or OR one term per input, each possibly NOT"),
    ("if x is seldom a then y = 1", "rule at line 7: .fis has no hedge 'seldom'"),
    # Octave's hedged indices k.01 to k.99: an input's degree to 0.1 ... 9.9, an output's
    # activation to 1 / 0.1 ... 1 / 9.9
    ("if x is power(1/3) a then y = 1", "rule at line 7: .fis cannot raise an input's degree "
     "to the power 1/3 (its hedged MF indices k.01 to k.99 raise it to 0.1 ... 9.9)"),
    ("if x is a then y is power(3) high", "rule at line 7: .fis cannot raise the activation "
     "of an output to the power 3"),
    ("if x is a then y = x * x", ".fis cannot hold the name 'x': a FuzzyLite formula reads "
                                 "it as one of its own words"),
    ("if x is a then y is high", "not the rule"),
])
def test_export_refusals(rules: str, message: str) -> None:
    rb = fuzzyrules.loads("input x on [0, 1]:\n  a = triangle(0, 0.2, 0.4)\n  b = ramp(0, 1)\n"
                          "terms t on [0, 1]:\n  high = singleton(1)\n"
                          "output y : weighted_average, default 0, terms t\n"
                          + rules + "\n")
    if message == "not the rule":
        assert "MF1='high':'constant',[1]" in fis.dumps(rb)
        return
    with pytest.raises(ExportError, match=re.escape(message)):
        fis.dumps(rb)


def test_systems_matlab_cannot_hold_are_refused() -> None:
    for text, message in [
        ("input x on [0, 1]:\n  a = power(2)\noutput y : weighted_average\nif x is a then y = 1",
         "MATLAB has no membership function for power()"),
        ("input x on [0, 1]:\n  a = ramp(0, 1)\noutput y : weighted_average, aggregate max\n"
         "if x is a then y = 1", "no equivalent of 'aggregate max'"),
        ("input x on [0, 1]:\n  a = ramp(0, 1)\noutput y : weighted_average\n"
         "and = nilpotent_minimum\nif x is a then y = 1", "MATLAB's AND is min or prod"),
    ]:
        with pytest.raises(ExportError, match=message):
            fis.dumps(fuzzyrules.loads(text))


@pytest.mark.parametrize(("change", "message"), [
    (("Type='sugeno'", "Type='fuzzy'"),
     "t.fis:3:6: FR108 unknown Type='fuzzy': expected 'sugeno', 'mamdani', 'tsukamoto', "
     "'hybrid'"),
    (("'gbellmf',[2 3 5]", "'gbellmf',[2 3]"), "t.fis:19:5: FR201 gbellmf takes 3 parameters, "
                                              "found 2"),
    (("'gaussmf',[1.5 0]", "'gaussmf',[-1 0]"), "t.fis:18:5: FR202 invalid gaussian() for "
                                               "term 'poor': sigma must be positive, found -1"),
    (("2 0, 2 (1) : 1", "2 4, 2 (1) : 1"), "t.fis:39:3: FR101 input 'food' has 2 MFs, found "
                                           "index 4"),
    (("3 -1, 3 (0.5) : 1", "3 -1, 3 (0.5) : 3"), "t.fis:40:17: FR001 expected 1 (AND) or 2 "
                                                 "(OR), found 3"),
    (("NumRules=3", "NumRules=4"), "t.fis:7:10: FR201 NumRules=4, but [Rules] has 3 rules"),
    (("'trimf',[7 9 11]", "'trapezoid',[7 9 11]"),
     "t.fis:27:5: FR106 unsupported membership function 'trapezoid'"),
])
def test_errors_point_into_the_fis_file(change: tuple[str, str], message: str) -> None:
    with pytest.raises(RuleBaseError) as info:
        fis.loads(SAMPLE.replace(*change), path="t.fis")
    assert str(info.value).splitlines()[0] == message


# --- files MATLAB and Octave write that must load ---------------------------------------

OLD = """[System]
Name = 'juggler'
Type = 'sugeno'
NumInputs = 1
NumOutputs = 1
NumRules = 2
AndMethod = 'prod'
OrMethod = 'max'
ImpMethod = 'prod'
AggMethod = 'max'
DefuzzMethod = 'wtaver'

[Input1]
Name = 'xHit'
Range = [-pi/4 pi/4]
NumMFs = 2
MF1='in1mf':'gbellmf',[2 4 -4 0]
MF2='in1mf':'trimf',[-1 0 1 0]

[Output1]
Name = 'theta'
Range = [0 0]
NumMFs = 2
MF1='out1mf':'linear',[0.5 1]
MF2='out1mf':'constant',[3 0 0]

[Rules]
1, 1 (1) : 1
2, 2 (1) : 1
"""


def test_an_old_matlab_file_loads_as_matlab_reads_it() -> None:
    # juggler.fis's shape: zero padding, Range=[0 0], repeated MF names, arithmetic
    rb = fis.loads(OLD)
    assert rb.input("xHit").universe.low == pytest.approx(-np.pi / 4)
    assert [t.params for t in rb.input("xHit").terms] == [(-4.0, 2.0, 4.0), (-1.0, 0.0, 1.0)]
    assert [t.name for t in rb.input("xHit").terms] == ["in1mf", "in1mf_2"]
    assert rb.output("theta").default == 0.0  # MATLAB: the middle of [0 0]
    # at 0.5: bell 1 / (1 + |4.5 / 2|^8), triangle 0.5; linear 0.5 * 0.5 + 1, constant 3
    bell = 1 / (1 + (4.5 / 2) ** 8)
    out = rb.compile().evaluate(xHit=0.5)["theta"]
    assert out == pytest.approx((bell * 1.25 + 0.5 * 3) / (bell + 0.5))


@pytest.mark.parametrize(("change", "message"), [
    (("[2 4 -4 0]", "[2 4 -4 1]"), "gbellmf takes 3 parameters, found 4 (only zeros may "
                                   "follow them)"),
    (("[-pi/4 pi/4]", "[-pi/ pi/4]"), "expected a number, found '-pi/'"),
    (("[-pi/4 pi/4]", "[-pi/0 pi/4]"), "division by zero"),
    (("[-pi/4 pi/4]", "[-pie pi/4]"), "expected a number, found '-pie'"),
    (("[3 0 0]", "[3 0 2]"), "constant takes 1 parameters, found 3"),
])
def test_what_is_not_padding_or_arithmetic_is_refused(change: tuple[str, str], message: str
                                                      ) -> None:
    with pytest.raises(RuleBaseError, match=re.escape(message)):
        fis.loads(OLD.replace(*change))


def test_octaves_norms_are_read_and_written() -> None:
    # the Octave fuzzy-logic-toolkit's sugeno_tip_calculator.fis uses these two
    text = SAMPLE.replace("AndMethod='prod'", "AndMethod='einstein_product'").replace(
        "OrMethod='probor'", "OrMethod='einstein_sum'")
    rb = fis.loads(text)
    assert (rb.conjunction, rb.disjunction) == ("einstein_product", "einstein_sum")
    # rule 1 ORs poor (at service 0: 1) and rancid (at food 0: 1): (1 + 1) / (1 + 1) = 1
    assert rb.compile().evaluate(service=0, food=0)["tip"] == pytest.approx(
        (1 * 5 + 1 / (1 + 2.5 ** 6) * 10) / (1 + 1 / (1 + 2.5 ** 6)))
    assert "AndMethod='einstein_product'" in fis.dumps(rb)


def test_an_empty_method_blocks_only_a_rule_that_uses_it() -> None:
    text = SAMPLE.replace("AndMethod='prod'", "AndMethod=''")
    with pytest.raises(RuleBaseError) as info:
        fis.loads(text, path="t.fis")
    assert str(info.value).splitlines()[0] == (
        "t.fis:40:17: FR108 this rule uses AND, and AndMethod is empty (line 8)")
    no_and = text.replace("3 -1, 3 (0.5) : 1", "3 0, 3 (0.5) : 1")
    assert fis.loads(no_and).conjunction == "min"


def test_the_kind_of_system_decides_the_defuzzification() -> None:
    # wtaver weights Sugeno outputs; a Mamdani (or hybrid) system defuzzifies fuzzy sets
    for kind in ("mamdani", "hybrid"):
        with pytest.raises(RuleBaseError, match=re.escape(f"unsupported DefuzzMethod 'wtaver' "
                                                          f"for Type='{kind}'")):
            fis.loads(SAMPLE.replace("Type='sugeno'", f"Type='{kind}'"))
    # the defuzzification is named before an empty AND
    text = SAMPLE.replace("AndMethod='prod'", "AndMethod=''").replace("'wtaver'", "'centroid'")
    with pytest.raises(RuleBaseError, match="unsupported DefuzzMethod 'centroid' for "
                                            "Type='sugeno'"):
        fis.loads(text)


# the Octave fuzzy-logic-toolkit's hedged MF indices: k.05 raises an input's degree to 0.5,
# k.20 to 2, k.40 to 4; on a Sugeno output the activation to the inverse power
# (private/get_mf_index_and_hedge.m, evalmf_private.m and eval_rules_sugeno.m)
HEDGED = SAMPLE.replace("NumRules=3", "NumRules=2").replace(
    "1 1, 1 (1) : 2\n2 0, 2 (1) : 1\n3 -1, 3 (0.5) : 1\n",
    "1.20 0, 1.05 (1) : 1\n0 -1.40, 3.20 (1) : 1\n")


def test_octaves_hedged_indices_are_read_as_the_hedges_they_are() -> None:
    rb = fis.loads(HEDGED)
    first, second = rb.rules
    assert first.antecedent.hedges == ("very",) and first.consequents[0].hedges == ("very",)
    assert second.antecedent.hedges == ("not", "very", "very")
    assert second.consequents[0].hedges == ("somewhat",)
    # at service 1.5 poor is exp(-0.5): rule 1 is (exp(-0.5)^2)^2 = exp(-2) for cheap (5);
    # at food 2 rancid is (3 - 2) / (3 - 1) = 0.5: rule 2 is sqrt(1 - 0.5^4) for generous (25)
    one, two = np.exp(-2), np.sqrt(1 - 0.5**4)
    assert rb.compile().evaluate(service=1.5, food=2)["tip"] == pytest.approx(
        (one * 5 + two * 25) / (one + two))
    # written back as Octave's indices, which read back as the same hedges
    assert "1.20 0, 1.05 (1) : 1\n0 -1.40, 2.20 (1) : 1" in fis.dumps(rb)
    assert fis.loads(fis.dumps(rb)).rules == rb.rules


def test_octaves_cube_is_a_power_hedge_on_an_input_and_its_root_on_an_output() -> None:
    # .30 is hedge 3: an input's degree cubed (evalmf_private.m: y .^ hedge), an output's
    # activation to 1/3 (eval_rules_sugeno.m: height ^ (1 / hedge)); -2.30 is 1 - rancid^3
    rb = fis.loads(HEDGED.replace("1.20 0, 1.05 (1) : 1\n0 -1.40, 3.20 (1) : 1",
                                  "1.30 0, 1.30 (1) : 1\n0 -1.30, 3 (1) : 1"))
    first, second = rb.rules
    assert first.antecedent.hedges == ("power(3)",)
    assert first.consequents[0].hedges == ("power(1/3)",)
    assert second.antecedent.hedges == ("not", "power(3)")
    # at service 1.5 poor is exp(-0.5): rule 1 is (exp(-0.5)^3)^(1/3) = exp(-0.5) for cheap;
    # at food 2 rancid is 0.5: rule 2 is 1 - 0.5^3 = 0.875 for generous
    one, two = np.exp(-0.5), 0.875
    assert rb.compile().evaluate(service=1.5, food=2)["tip"] == pytest.approx(
        (one * 5 + two * 25) / (one + two))
    # written back as the same indices, and read back as the same hedges
    text = fis.dumps(rb)
    assert "1.30 0, 1.30 (1) : 1\n0 -1.30, 2 (1) : 1" in text  # the MFs rules use
    assert fis.loads(text).rules == rb.rules


def test_fuzzylites_own_fis_reads_hedged_indices_as_fuzzylites_hedges() -> None:
    # FuzzyLite's FisImporter: .3 is its extremely (a contrast, not a cube), and a hedge on a
    # conclusion hedges the activation in place, so it carries to the conclusions after it
    text = "#Code automatically generated with fuzzylite 6.0.\n\n" + SAMPLE.replace(
        "NumOutputs=1", "NumOutputs=2").replace("NumRules=3", "NumRules=1").replace(
        "[Rules]\n1 1, 1 (1) : 2\n2 0, 2 (1) : 1\n3 -1, 3 (0.5) : 1\n",
        "[Output2]\nName='bonus'\nRange=[0 30]\nNumMFs=1\nMF1='some':'constant',[10]\n\n"
        "[Rules]\n1.30 0, 1.20 1 (1) : 1\n")
    rule = fis.loads(text).rules[0]
    assert rule.antecedent.hedges == ("extremely",)
    assert [a.hedges for a in rule.consequents] == [("very",), ("very",)]
    with pytest.raises(RuleBaseError) as info:
        fis.loads(text.replace("1.30 0, 1.20 1", "1.15 0, 1 1"), path="t.fis")
    assert str(info.value).splitlines()[0].startswith(
        "t.fis:46:1: FR202 MF index 1.15 is not one of FuzzyLite's hedged indices")


def test_an_octave_hedge_on_a_mamdani_output_is_refused() -> None:
    # Octave's eval_rules_mamdani.m hedges the output MF itself, which no hedge here does
    text = EINSTEIN.replace("[Rules]\n1, 1 (1) : 1", "[Rules]\n1, 1.20 (1) : 1")
    assert text != EINSTEIN
    with pytest.raises(RuleBaseError) as info:
        fis.loads(text, path="t.fis")
    assert "FR202 MF index 1.20 is an Octave fuzzy-logic-toolkit hedge on a Mamdani output" \
        in str(info.value).splitlines()[0]


EINSTEIN = """[System]
Name='einstein'
Type='mamdani'
Version=2.0
NumInputs=1
NumOutputs=1
NumRules=2
AndMethod='min'
OrMethod='max'
ImpMethod='einstein_product'
AggMethod='einstein_sum'
DefuzzMethod='centroid'

[Input1]
Name='x'
Range=[0 1]
NumMFs=2
MF1='low':'trimf',[-1 0 1]
MF2='high':'trimf',[0 1 2]

[Output1]
Name='y'
Range=[0 10]
NumMFs=2
MF1='small':'trimf',[0 2 6]
MF2='big':'trimf',[4 8 10]

[Rules]
1, 1 (1) : 1
2, 2 (1) : 1
"""


def test_octaves_einstein_implication_and_aggregation_read_and_written_back() -> None:
    # Octave's fuzzy-logic-toolkit names: T(a, b) = ab / (2 - (a + b - ab)) implies each
    # rule's strength onto its term, S(a, b) = (a + b) / (1 + ab) aggregates; MATLAB's centroid
    # is a plain sum over 101 points from end to end
    rb = fis.loads(EINSTEIN, path="einstein.fis")
    assert (rb.outputs[0].implication, rb.outputs[0].aggregate) == \
        ("einstein_product", "einstein_sum")
    y = np.linspace(0, 10, 101)
    small, big = np.interp(y, [0, 2, 6, 10], [0, 1, 0, 0]), np.interp(y, [0, 4, 8, 10],
                                                                       [0, 0, 1, 0])

    def t(a: np.ndarray | float, b: np.ndarray) -> np.ndarray:
        return a * b / (2 - (a + b - a * b))

    x = 0.3  # low 0.7, high 0.3
    a, b = t(0.7, small), t(0.3, big)
    mu = (a + b) / (1 + a * b)
    assert rb.compile().evaluate(x=np.array([x]))["y"][0] == pytest.approx(
        (mu * y).sum() / mu.sum(), abs=1e-12)
    text = fis.dumps(rb)
    assert "ImpMethod='einstein_product'" in text and "AggMethod='einstein_sum'" in text


def test_fuzzylites_rectangle_cosine_spike_and_discrete_read_by_its_definitions() -> None:
    text = EINSTEIN.replace("NumMFs=2\nMF1='low':'trimf',[-1 0 1]\nMF2='high':'trimf',[0 1 2]",
                            "NumMFs=4\nMF1='low':'rectmf',[0.2 0.6]\n"
                            "MF2='high':'cosinemf',[0.5 0.4]\nMF3='peak':'spikemf',[0.5 0.5]\n"
                            "MF4='steps':'discretemf',[0 0 0.5 1 1 0.25]")
    rb = fis.loads(text, path="allterms.fis")
    terms = {t.name: t for t in rb.inputs["x"].terms}
    assert [t.family for t in terms.values()] == ["rectangle", "cosine", "spike", "piecewise"]
    x = np.array([0.1, 0.2, 0.4, 0.6, 0.65, 0.75, 1.0])
    expected = {
        # FuzzyLite: Rectangle 1 on [start, end]; Cosine (1 + cos(2 pi (x - c) / w)) / 2 within
        # w / 2 of c; Spike exp(-|10 (x - c) / w|); Discrete linear between its points
        "low": [0, 1, 1, 1, 0, 0, 0],
        "high": [0, 0, (1 + np.cos(2 * np.pi * -0.1 / 0.4)) / 2, (1 + np.cos(np.pi / 2)) / 2,
                 (1 + np.cos(2 * np.pi * 0.15 / 0.4)) / 2, 0, 0],
        "peak": list(np.exp(-np.abs(10 * (x - 0.5) / 0.5))),
        "steps": [0.2, 0.4, 0.8, 0.85, 0.775, 0.625, 0.25],
    }
    for name, values in expected.items():
        np.testing.assert_allclose(FAMILIES[terms[name].family].membership(x, terms[name].params),
                                   values, atol=1e-12, err_msg=name)
    with pytest.raises(ExportError, match="rectangle"):
        fis.dumps(rb)


FUNCTIONS = """[System]
Name='f'
Type='sugeno'
NumInputs=1
NumOutputs=2
NumRules=2
AndMethod='min'
OrMethod='max'
DefuzzMethod='wtaver'

[Input1]
Name='u'
Range=[0 4]
NumMFs=1
MF1='low':'trapmf',[-1 0 0 4]

[Output1]
Name='y'
Range=[0 20]
NumMFs=1
MF1='sq':'function',[u^2 + ~1]

[Output2]
Name='z'
Range=[0 20]
NumMFs=1
MF1='dy':'function',[fabs(y - 10)]

[Rules]
1, 1 0 (1) : 1
0.99, 0 1 (1) : 1
"""


def test_fuzzylites_function_mfs_are_formulas_and_its_099_is_any() -> None:
    # FuzzyLite's .fis: 'function' MFs in its formula language, index 0.99 for 'u is any';
    # the file is FuzzyLite's, so no rule fired gives its NaN, not MATLAB's middle
    rb = fis.loads(FUNCTIONS)
    assert all(o.default is not None and np.isnan(o.default) for o in rb.outputs)
    # at u = 1 low is 0.75: y = 1 - 1 = 0, z = |0 - 10| = 10 (any: degree 1); at u = 3,
    # y = 8, z = 2; at u = 4 no rule of y fires (NaN) and z is |NaN - 10|
    out = rb.compile().evaluate(u=[1.0, 3.0, 4.0])
    np.testing.assert_allclose(out["y"], [0.0, 8.0, np.nan])
    np.testing.assert_allclose(out["z"], [10.0, 2.0, np.nan])
    text = fis.dumps(rb)
    assert "MF1='y_1':'function',[( ( u ^ 2.0 ) + ( ~ 1.0 ) )]" in text and "\n0.99, 0 1 (1) : 1" \
        in text
    again = fis.loads(text).compile().evaluate(u=[1.0, 3.0, 4.0])
    np.testing.assert_allclose(again["z"], out["z"])


@pytest.mark.parametrize(("change", "message"), [
    (("fabs(y - 10)", "fabs(z - 10)"), "t.fis:27:27: FR206 output 'z' is defuzzified after"),
    (("fabs(y - 10)", "fabs(w - 10)"), "t.fis:27:27: FR103 unknown variable 'w'"),
])
def test_a_bad_function_mf_is_refused_where_it_is(change: tuple[str, str], message: str
                                                   ) -> None:
    with pytest.raises(RuleBaseError, match=re.escape(message)):
        fis.loads(FUNCTIONS.replace(*change), path="t.fis")


def test_fuzzylites_default_and_lock_lines_are_read() -> None:
    # FuzzyLite's FisImporter reads Default, LockPrevious and LockRange on an output: at u = 4
    # no rule of y fires, so y keeps its last value, 8, and z is |8 - 10| = 2
    text = FUNCTIONS.replace("Name='y'\n", "Name='y'\nLockPrevious=1\nLockRange=1\n").replace(
        "Name='z'\n", "Name='z'\nDefault=7\n")
    rb = fis.loads(text)
    assert (rb.output("y").hold, rb.output("y").clip, rb.output("z").default) == (True, True, 7)
    out = rb.compile().evaluate(u=[3.0, 4.0])
    np.testing.assert_allclose(out["y"], [8.0, 8.0])
    np.testing.assert_allclose(out["z"], [2.0, 2.0])
    # written back the same way, in a file that is FuzzyLite's anyway (its 'function' MFs)
    written = fis.dumps(rb)
    assert "Name='y'\nRange=[0 20]\nDefault=nan\nLockPrevious=1\nLockRange=1\nNumMFs=1\n" \
        in written and "Name='z'\nRange=[0 20]\nDefault=7\nNumMFs=1\n" in written
    again = fis.loads(written).compile().evaluate(u=[3.0, 4.0])
    np.testing.assert_allclose(again["y"], out["y"])
    np.testing.assert_allclose(again["z"], out["z"])
    with pytest.raises(RuleBaseError, match="expected LockPrevious=0 or 1, found 2"):
        fis.loads(text.replace("LockPrevious=1", "LockPrevious=2"))


@pytest.mark.parametrize(("mf", "kind"), [
    ("'trimf',[0 5 10]", "fuzzy sets make a Mamdani output: Type='mamdani'"),
    ("'sigmf',[2 5]", "monotonic MFs make a Tsukamoto output, which FuzzyLite writes as "
                      "Type='tsukamoto'"),
])
def test_a_fuzzy_set_in_a_sugeno_output_is_refused_naming_its_kind(mf: str, kind: str) -> None:
    text = SAMPLE.replace("MF1='cheap':'constant',[5]", f"MF1='cheap':{mf}")
    with pytest.raises(RuleBaseError) as info:
        fis.loads(text, path="t.fis")
    assert str(info.value).splitlines()[0] == (
        f"t.fis:33:5: FR202 output MF 'cheap' is a {mf.split(',')[0][1:-1]}: a Sugeno output "
        f"takes constant or linear MFs ({kind})")
