"""IEC 61131-7 FCL: hand-written samples in both ACCU placements and with optional semicolons,
the standard-only export, and refusals with their positions."""

from __future__ import annotations

import math

import numpy as np
import pytest

import fuzzyrules
from fuzzyrules import RuleBaseError
from fuzzyrules.formats import ExportError, fcl
from tests.conftest import RULEBASES

STANDARD = """FUNCTION_BLOCK tipper  (* ACCU in the RULEBLOCK, as the standard has it *)

VAR_INPUT
    service : REAL;
    food : REAL;
END_VAR

VAR_OUTPUT
    tip : REAL;
END_VAR

FUZZIFY service
    TERM poor := (0, 1) (4, 0) ;
    TERM good := (1, 0) (4,1) (6,1) (9,0);
    TERM excellent := (6, 0) (9, 1);
    RANGE := (0 .. 10);
END_FUZZIFY

FUZZIFY food
    TERM rancid := (0, 1) (1, 1) (3, 0);
    TERM delicious := (7, 0) (9, 1);
END_FUZZIFY

DEFUZZIFY tip
    TERM cheap := 5;
    TERM average := 15;
    TERM generous := 25;
    METHOD : COGS;
    DEFAULT := 0;
END_DEFUZZIFY

RULEBLOCK No1
    AND : MIN;
    ACT : MIN;
    ACCU : MAX;
    RULE 1 : IF service IS poor OR food IS rancid THEN tip IS cheap;
    RULE 2 : IF service IS good THEN tip IS average;
    RULE 3 : IF service IS excellent AND food IS NOT rancid THEN tip IS generous WITH 0.5;
    RULE 4 : IF NOT (service IS poor) AND food IS delicious THEN tip IS generous;
END_RULEBLOCK

END_FUNCTION_BLOCK
"""

# the same system as FuzzyLite and jFuzzyLogic write it: ACCU in DEFUZZIFY, named families,
# lower-case keywords, // comments and no semicolons after the statements
DIALECT = """function_block tipper
var_input
    service : real
    food : real
end_var
var_output
    tip : real
end_var
fuzzify service
    term poor := (0, 1) (4, 0)
    term good := (1, 0) (4, 1) (6, 1) (9, 0)
    term excellent := (6, 0) (9, 1)
    range := (0 .. 10)
end_fuzzify
fuzzify food
    term rancid := Trapezoid -1 0 1 3   // FuzzyLite's class names
    term delicious := trape 7 9 100 101  // jFuzzyLogic's short names
end_fuzzify
defuzzify tip
    term cheap := 5
    term average := 15
    term generous := 25
    accu : max
    method : cogs
    default := 0
end_defuzzify
ruleblock No1
    and : min
    rule 1 : if service is poor or food is rancid then tip is cheap
    rule 2 : if service is good then tip is average
    rule 3 : if service is excellent and food is not rancid then tip is generous with 0.5
    rule 4 : if not (service is poor) and food is delicious then tip is generous
end_ruleblock
end_function_block
"""


def expected_tip(service: np.ndarray, food: np.ndarray) -> np.ndarray:
    """The sample by hand: MIN/MAX, ACCU MAX on each singleton, weighted average (COGS)."""
    poor = np.interp(service, [0, 4], [1, 0])
    good = np.interp(service, [1, 4, 6, 9], [0, 1, 1, 0])
    excellent = np.interp(service, [6, 9], [0, 1])
    rancid = np.interp(food, [0, 1, 3], [1, 1, 0])
    delicious = np.interp(food, [7, 9], [0, 1])
    cheap = np.maximum(poor, rancid)
    generous = np.maximum(0.5 * np.minimum(excellent, 1 - rancid),
                          np.minimum(1 - poor, delicious))
    total = cheap + good + generous
    return np.where(total > 0, (5 * cheap + 15 * good + 25 * generous) / total, 0.0)


@pytest.mark.parametrize("text", [STANDARD, DIALECT], ids=["standard", "dialect"])
def test_both_dialects_read_the_same_system(text: str) -> None:
    rb = fcl.loads(text, path="tipper.fcl")
    assert rb.output("tip").aggregate == "max" and rb.disjunction == "max"
    assert [r.id for r in rb.rules] == ["1", "2", "3", "4"] and rb.rules[2].weight == 0.5
    service_terms = rb.input("service").terms  # points read as the family they draw
    assert [(t.family, t.params) for t in service_terms] == [
        ("ramp", (4, 0)), ("trapezoid", (1, 4, 6, 9)), ("ramp", (6, 9))]
    service, food = np.meshgrid(np.linspace(0, 10, 41), np.linspace(0, 10, 41))
    got = rb.compile().evaluate(service=service, food=food)["tip"]
    np.testing.assert_allclose(got, expected_tip(service, food), rtol=0, atol=1e-12)


def test_an_operator_alone_brings_its_dual_and_nc_holds() -> None:
    text = STANDARD.replace("AND : MIN;", "AND : PROD;").replace(
        "DEFAULT := 0;", "DEFAULT := NC;\n    RANGE := (0 .. 30);")
    rb = fcl.loads(text)
    assert (rb.conjunction, rb.disjunction) == ("product", "probsum")
    tip = rb.output("tip")
    assert tip.hold and math.isnan(tip.default or 0.0) and tip.universe == (
        fuzzyrules.model.Universe(0, 30))


def test_export_reads_back_and_standard_only_refuses_extensions() -> None:
    rb = fuzzyrules.loads(
        "input x on [0, 1]:\n  a = triangle(0, 0.5, 1)\n  b = gaussian(1, 0.2)\n"
        "output y : weighted_average, default 0\n"
        "if x is a then y = 2 * x + 1\nif x is very b then y = 3\n")
    text = fcl.dumps(rb)
    assert "TERM a := (0, 0) (0.5, 1) (1, 0);" in text and "Linear 2 1" in text
    back = fcl.loads(text)
    assert back.input("x").terms == rb.input("x").terms
    x = np.linspace(0, 1, 11)
    np.testing.assert_allclose(back.compile().evaluate(x=x)["y"],
                               rb.compile().evaluate(x=x)["y"], rtol=1e-12, atol=1e-12)
    with pytest.raises(ExportError, match=r"rule at line 5: a first-order consequent"):
        fcl.dumps(rb, extensions=False)
    clipped = fuzzyrules.loads("input x on [0, 1]:\n  a = singleton(0.5)\n"
                               "output y : weighted_average, default 0\nif x is a then y = 2")
    with pytest.raises(ExportError, match=r"input 'x' clipped to its range \(RANGE and "
                       r"LOCK : RANGE in FUZZIFY\) is not standard FCL"):
        fcl.dumps(clipped, extensions=False)
    assert "LOCK :" not in fcl.dumps(fuzzyrules.loads(
        "input x on [0, 1], outside allow:\n  a = triangle(0, 0.5, 1)\n"
        "output y : weighted_average, default 0\nif x is a then y = 2"), extensions=False)


def test_a_clipped_input_is_written_as_points_ending_on_its_range() -> None:
    # FuzzyLite and jFuzzyLogic hold a point list's end values beyond its ends, which is the
    # membership of the value clipped to [0, 10]: mid at 0 is (0 + 2) / 5 = 0.4, at 10 it is
    # (12 - 10) / 8 = 0.25; hi is 0 up to 2 and 1 from 8
    rb = fuzzyrules.loads("input x on [0, 10]:\n  lo = triangle(0, 0, 10)\n"
                          "  mid = trapezoid(-2, 3, 4, 12)\n  hi = ramp(2, 8)\n"
                          "output y : weighted_average\n"
                          "if x is lo then y = 1\nif x is mid then y = 2\nif x is hi then y = 3")
    text = fcl.dumps(rb, extensions=False)
    assert "TERM lo := (0, 1) (10, 0);\n    TERM mid := (0, 0.4) (3, 1) (4, 1) (10, 0.25);\n" \
           "    TERM hi := (0, 0) (2, 0) (8, 1) (10, 1);\nEND_FUZZIFY" in text
    x = np.linspace(-5, 15, 81)
    np.testing.assert_allclose(fcl.loads(text).compile().evaluate(x=x)["y"],
                               rb.compile().evaluate(x=x)["y"], rtol=0, atol=1e-12)
    # a vertical edge inside the range cannot be drawn by points: LOCK : RANGE, an extension
    edge = fuzzyrules.loads("input x on [0, 10]:\n  a = triangle(2, 2, 5)\n"
                            "output y : weighted_average, default 0\nif x is a then y = 2")
    assert "LOCK : RANGE;" in fcl.dumps(edge)


def test_only_terms_no_point_list_says_keep_lock_range_in_the_shipped_rule_bases() -> None:
    # IEC 61131-7 has point lists and singletons only: a clipped gaussian or x^21 is written
    # with FuzzyLite's term and LOCK : RANGE, never sampled into points (docs/interop.md)
    locked = {p.name for p in sorted(RULEBASES.glob("*.rules"))
              if "LOCK : RANGE;\nEND_FUZZIFY" in fcl.dumps(fuzzyrules.load(p))}
    assert locked == {"heading.rules", "reward.rules", "reward-stalled.rules"}
    gaussian = fuzzyrules.loads("input x on [0, 1]:\n  a = gaussian(0.5, 0.1)\n"
                                "output y : weighted_average, default 0\nif x is a then y = 2")
    assert "TERM a := Gaussian 0.5 0.1;\n    RANGE := (0 .. 1);\n    LOCK : RANGE;" in \
        fcl.dumps(gaussian)
    with pytest.raises(ExportError) as info:
        fcl.dumps(gaussian, extensions=False)
    assert str(info.value) == ("term 'a' of input 'x' (gaussian) is not standard FCL "
                               "(IEC 61131-7); allow the extensions to write it")


def test_a_formula_consequent_is_written_as_fuzzylites_function() -> None:
    rb = fuzzyrules.loads("input u on [0, 1]:\n  a = ramp(0, 1)\n"
                          "output y : weighted_average, default 0\nif u is a then y = sin(u)")
    text = fcl.dumps(rb)
    assert "TERM y_1 := Function sin(u);" in text
    # at u = 0.5 the one rule fires at 0.5: the weighted average is sin(0.5) itself
    assert fcl.loads(text).compile().evaluate(u=0.5)["y"] == pytest.approx(math.sin(0.5))
    with pytest.raises(ExportError, match=r"a formula consequent \(FuzzyLite's Function\) is "
                                          r"not standard FCL"):
        fcl.dumps(rb, extensions=False)


def test_a_formula_cannot_name_a_variable_by_one_of_fuzzylites_words() -> None:
    rb = fuzzyrules.loads("input sin on [0, 1]:\n  a = ramp(0, 1)\n"
                          "output y : weighted_average, default 0\nif sin is a then y = sin * sin")
    with pytest.raises(ExportError, match="FCL cannot hold the name 'sin': a FuzzyLite "
                                          "formula reads it as one of its own words"):
        fcl.dumps(rb)


FUNCTIONS = """FUNCTION_BLOCK f
VAR_INPUT u : REAL; END_VAR
VAR_OUTPUT y : REAL; z : REAL; END_VAR
FUZZIFY u
  RANGE := (0 .. 4);
  TERM low := Ramp 4 0;
END_FUZZIFY
DEFUZZIFY y
  TERM sq := Function u^2 + ~1;
  METHOD : COGS;
  DEFAULT := nan | NC;
END_DEFUZZIFY
DEFUZZIFY z
  TERM dy := Function fabs(y - 10) ;
  METHOD : COGS;
  DEFAULT := 0;
END_DEFUZZIFY
RULEBLOCK
  RULE 1 : if u is low then y is sq and z is dy
END_RULEBLOCK
END_FUNCTION_BLOCK
"""


def test_fuzzylites_function_terms_are_formulas_of_inputs_and_earlier_outputs() -> None:
    # FuzzyLite's FCL: Function terms in its formula language, DEFAULT := nan | NC holds
    rb = fcl.loads(FUNCTIONS)
    assert rb.output("y").hold and not rb.output("z").hold
    # at u = 1, low is 0.75; y = 1 ^ 2 - 1 = 0, z = |0 - 10| = 10; at u = 3, y = 8, z = 2;
    # at u = 4 no rule fires: y keeps 8, z is its default 0
    out = rb.compile().evaluate(u=[1.0, 3.0, 4.0])
    np.testing.assert_allclose(out["y"], [0.0, 8.0, 8.0])
    np.testing.assert_allclose(out["z"], [10.0, 2.0, 0.0])


@pytest.mark.parametrize(("change", "message"), [
    (("Function fabs(y - 10)", "Function fabs(z - 10)"),
     "f.fcl:14:28: FR206 output 'z' is defuzzified after this one"),
    (("Function u^2 + ~1", "Function z * 2"),
     "f.fcl:9:23: FR206 output 'z' is defuzzified after this one"),
    (("Function u^2 + ~1", "Function w * 2"), "f.fcl:9:23: FR103 unknown variable 'w'"),
    # FuzzyLite C++ 6.0 reads x as the activation degree even where an input is called x
    (("Function u^2 + ~1", "Function x * 2"), "f.fcl:9:23: FR103 'x' in an output Function "
                                              "is the rule's activation degree"),
    (("Function u^2 + ~1", "Function u^"),
     "f.fcl:9:25: FR003 expected an operand, found the end of the formula$"),
])
def test_a_bad_function_term_is_refused_where_it_is(change: tuple[str, str], message: str
                                                     ) -> None:
    with pytest.raises(RuleBaseError, match=message):
        fcl.loads(FUNCTIONS.replace(*change), path="f.fcl")


@pytest.mark.parametrize(("change", "message"), [
    (("METHOD : COGS;", "METHOD : COGF;"),
     "t.fcl:28:14: FR108 unknown METHOD 'COGF': expected COGS, COGSS, COG, COA, LM, RM or MM"),
    (("TERM cheap := 5;", "TERM cheap := (0, 0) (5, 1) (10, 0);"),
         "t.fcl:25:19: FR202 output term `(x, y) points` of 'tip' is a fuzzy set, which "
         "METHOD : COGS cannot defuzzify; a weighted output has singleton, Linear or monotonic "
         "terms (Arc, Concave, Ramp, SShape, Sigmoid, ZShape)"),
        (("food IS rancid THEN", "food IS rotten THEN"),
     "t.fcl:36:44: FR101 unknown term 'rotten' of input 'food'"),
    (("THEN tip IS average;", "THEN tip IS average WITH 1.5;"),
     "t.fcl:37:58: FR205 rule weight must lie in [0, 1], found 1.5"),
    (("IF service IS good THEN", "IF tip IS big THEN"),
     "t.fcl:37:24: FR101 unknown term 'big' of output 'tip'"),
    (("TERM good := (1, 0) (4,1) (6,1) (9,0);", "TERM good := (1, 0) (4,1) (6,2) (9,0);"),
     "t.fcl:14:10: FR202 invalid piecewise() for term 'good': point y values must lie in "
     "[0, 1], found 2"),
    (("FUZZIFY food", "FUZZIFY meal"), "t.fcl:19:9: FR102 'meal' is not declared in VAR_INPUT"),
    (("standard has it *)", "standard has it"),
     "t.fcl:1:24: FR003 comment not closed before the end of the file"),
])
def test_errors_point_into_the_fcl_file(change: tuple[str, str], message: str) -> None:
    with pytest.raises(RuleBaseError) as info:
        fcl.loads(STANDARD.replace(*change), path="t.fcl")
    assert str(info.value).splitlines()[0] == message


def test_a_condition_on_an_output_reads_the_rules_before_it() -> None:
    # FuzzyLite's FclImporter parses each rule with its own rule parser, which takes outputs
    # in conditions; rule 4 reads 'tip is generous' as rule 3 concluded it: at service 9 (
    # excellent 1), food 8 (rancid 0, delicious 0.5), rule 3 gives 0.5, so rule 4 does too
    text = STANDARD.replace("IF NOT (service IS poor) AND food IS delicious THEN tip IS "
                            "generous", "IF tip IS generous THEN tip IS cheap")
    rb = fcl.loads(text, path="t.fcl")
    assert rb.chained
    # rules 1 and 2 give 0; generous (25) 0.5 from rule 3, cheap (5) 0.5 from rule 4
    assert rb.compile().evaluate(service=9, food=8)["tip"] == pytest.approx(15.0)


# The shape of FuzzyLite's examples/takagi-sugeno/octave/sugeno_tip_calculator.fcl: hedges on
# conclusions, which FuzzyLite applies to the rule's activation in place.
HEDGED_CONCLUSIONS = """FUNCTION_BLOCK sugeno_tip_calculator
VAR_INPUT
  FoodQuality: REAL;
  Service: REAL;
END_VAR
VAR_OUTPUT
  CheapTip: REAL;
  AverageTip: REAL;
  GenerousTip: REAL;
END_VAR
FUZZIFY FoodQuality
  RANGE := (1.000 .. 10.000);
  TERM Bad := Trapezoid 0.000 1.000 3.000 7.000;
  TERM Good := Trapezoid 3.000 7.000 10.000 11.000;
END_FUZZIFY
FUZZIFY Service
  RANGE := (1.000 .. 10.000);
  TERM Bad := Trapezoid 0.000 1.000 3.000 7.000;
  TERM Good := Trapezoid 3.000 7.000 10.000 11.000;
END_FUZZIFY
""" + "".join(f"""DEFUZZIFY {tip}
  RANGE := (5.000 .. 25.000);
  TERM Low := 10.000;
  TERM Medium := 15.000;
  TERM High := 20.000;
  METHOD : COGS;
  DEFAULT := nan;
END_DEFUZZIFY
""" for tip in ("CheapTip", "AverageTip", "GenerousTip")) + """RULEBLOCK
  AND : EPROD;
  RULE 1 : if FoodQuality is extremely Bad and Service is extremely Bad then CheapTip is extremely Low and AverageTip is very Low and GenerousTip is Low
  RULE 2 : if FoodQuality is Good and Service is extremely Bad then CheapTip is Low and AverageTip is Low and GenerousTip is Medium
  RULE 3 : if FoodQuality is very Good and Service is very Bad then CheapTip is Low and AverageTip is Medium and GenerousTip is High
  RULE 4 : if FoodQuality is Bad and Service is Bad then CheapTip is Low and AverageTip is Low and GenerousTip is Medium
  RULE 5 : if FoodQuality is Good and Service is Bad then CheapTip is Low and AverageTip is Medium and GenerousTip is High
  RULE 6 : if FoodQuality is extremely Good and Service is Bad then CheapTip is Low and AverageTip is Medium and GenerousTip is very High
  RULE 7 : if FoodQuality is Bad and Service is Good then CheapTip is Low and AverageTip is Medium and GenerousTip is High
  RULE 8 : if FoodQuality is Good and Service is Good then CheapTip is Medium and AverageTip is Medium and GenerousTip is very High
  RULE 9 : if FoodQuality is very Bad and Service is very Good then CheapTip is Low and AverageTip is Medium and GenerousTip is High
  RULE 10 : if FoodQuality is very very Good and Service is very very Good then CheapTip is High and AverageTip is very High and GenerousTip is extremely High
END_RULEBLOCK
END_FUNCTION_BLOCK
"""  # noqa: E501 -- the rule lines as FuzzyLite writes them


def test_a_hedge_on_a_conclusion_carries_to_the_conclusions_after_it() -> None:
    # pyfuzzylite 8.0.6 on FuzzyLite's sugeno_tip_calculator.fll at FoodQuality=5, Service=5
    out = fcl.loads(HEDGED_CONCLUSIONS).compile().evaluate(FoodQuality=5, Service=5)
    assert out["CheapTip"] == pytest.approx(10.74943525, abs=1e-8)
    assert out["AverageTip"] == pytest.approx(13.42042012, abs=1e-8)
    assert out["GenerousTip"] == pytest.approx(17.86423841, abs=1e-8)


def test_an_output_concluded_twice_counts_both_conclusions() -> None:
    # jFuzzyLogic's tests conclude one output twice; both tools add each conclusion to it:
    # at x = 0.25, low is 0.75 and high 0.25, so (0.75 * (1 + 3) + 0.25 * 5) / (2 * 0.75 + 0.25)
    text = """FUNCTION_BLOCK twice
VAR_INPUT x : REAL; END_VAR
VAR_OUTPUT y : REAL; END_VAR
FUZZIFY x
  TERM low := (0, 1) (1, 0);
  TERM high := (0, 0) (1, 1);
END_FUZZIFY
DEFUZZIFY y
  TERM one := 1; TERM three := 3; TERM five := 5;
  METHOD : COGS;
END_DEFUZZIFY
RULEBLOCK rules
  RULE 1 : IF x IS low THEN y IS one, y IS three;
  RULE 2 : IF x IS high THEN y IS five;
END_RULEBLOCK
END_FUNCTION_BLOCK
"""
    out = fcl.loads(text).compile().evaluate(x=0.25)
    assert out["y"] == pytest.approx((0.75 * 4 + 0.25 * 5) / 1.75)
