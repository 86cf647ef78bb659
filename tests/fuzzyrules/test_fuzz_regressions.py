"""Inputs a fuzzer found crashing, hanging or answering wrongly, each kept as a case.

Every expected value comes from docs/dsl.md ("Limits", the families table, the `output`
section) or from a hand calculation written next to it.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import fuzzyrules
from fuzzyrules import InputError, RuleBaseError
from fuzzyrules.formats import dumps, reads
from tests.conftest import run_cli


def _refused(text: str, path: str = "f.rules") -> RuleBaseError:
    with pytest.raises(RuleBaseError) as info:
        reads(text, path)
    return info.value


def _one_term(term: str, *, conjunction: str = "min") -> str:
    return (f"input x on [0, 1]:\n    t = {term}\noutput y : weighted_average, default 0\n"
            f"and = {conjunction}\nif x is t and x is t then y = 1\n")


# --- widths, sigmas and magnitudes (docs/dsl.md "Limits": 1e-150 <= width, |p| <= 1e150) ---

@pytest.mark.parametrize("term", [
    "gaussian(0, 1e-320)", "gaussian(0, 1e-160)", "gaussian(0, 1e200)", "gaussian(1e308, 1)",
    "gaussian_product(0, 1e-200, 1, 1)", "bell(0, 1e-320, 1)", "spike(0, 1e-320)",
    "cosine(0, 1e-320)", "ramp(-1e308, 1e308)", "arc(0, 1e200)", "sigmoid(0, 1e308)",
])
@pytest.mark.parametrize("conjunction", ["min", "product"])
def test_extreme_widths_and_magnitudes_are_refused_at_the_term(term: str,
                                                              conjunction: str) -> None:
    error = _refused(_one_term(term, conjunction=conjunction))
    assert (error.code, error.line, error.column) == ("FR202", 2, 5)


def test_the_smallest_sigma_allowed_evaluates_without_nan() -> None:
    # sigma = 1e-150: 2 sigma^2 = 2e-300 is a normal float; exp(0) = 1 at the mean, and
    # exp(-1 / 2e-300) underflows to exactly 0 at x = 1.
    for conjunction in ("min", "product"):
        engine = fuzzyrules.loads(_one_term("gaussian(0, 1e-150)",
                                            conjunction=conjunction)).compile()
        assert engine.evaluate(x=0.0) == {"y": 1.0}
        assert engine.activations(x=np.array([0.0, 1.0])).tolist() == [[1.0, 0.0]]


@pytest.mark.parametrize("extension", [".fll", ".fcl", ".fis"])
def test_foreign_files_pass_through_the_same_parameter_check(extension: str) -> None:
    text = dumps(fuzzyrules.loads("input x on [0, 1]:\n    t = gaussian(0.5, 0.25)\n"
                                  "output y : weighted_average, default 0\n"
                                  "if x is t then y = 1\n"), extension)
    assert text.count("0.25") == 1  # the sigma, whatever the format's parameter order
    error = _refused(text.replace("0.25", "1e-200"), f"f{extension}")
    assert error.code == "FR202" and "sigma" in error.message


def test_universes_beyond_the_magnitude_bound_are_refused() -> None:
    error = _refused("input x on [-1e200, 1]:\n    t = ramp(0, 1)\n")
    assert (error.code, error.line, error.column) == ("FR203", 1, 9)  # at `on [...]`


# --- number literals --------------------------------------------------------------------

@pytest.mark.parametrize(("text", "line", "column"), [
    ("const A = 1e309\n", 1, 11),
    ("input x on [0, 1]:\n    t = ramp(0, 1)\noutput y : weighted_sum, default 0\n"
     "if x is t then y = 1e309 * x\n", 4, 20),
    ("input x on [0, 1]:\n    t = ramp(0, 1)\noutput y : weighted_sum, default 0\n"
     "if x is t then y = 1 with 1e999\n", 4, 27),
    ("input o[2] on [0, 1]:\n    t = ramp(0, 1)\noutput y : weighted_sum, default 0\n"
     "table r[c]: if o[c] is t then y = [\n    1 -1e309\n]\n", 5, 8),
])
def test_number_literals_beyond_float_range_are_refused(text: str, line: int,
                                                        column: int) -> None:
    error = _refused(text)
    assert (error.code, error.line, error.column) == ("FR204", line, column)


def test_a_foreign_literal_beyond_float_range_is_refused_but_inf_is_kept() -> None:
    fll = dumps(fuzzyrules.loads(_one_term("binary(0.5, inf)")), ".fll")
    assert "inf" in fll  # FuzzyLite spells infinity out; that stays infinite
    assert reads(fll, "f.fll").inputs[0].terms[0].params == (0.5, float("inf"))
    error = _refused(fll.replace("Binary 0.5", "Binary 1e999"), "f.fll")
    assert error.code == "FR204"


@pytest.mark.parametrize("digits", [101, 5000, 100_000])
def test_number_literals_longer_than_the_limit_are_refused(digits: int) -> None:
    error = _refused("const A = 0." + "0" * (digits - 3) + "1\n")
    assert (error.code, error.column) == ("FR005", 11)


def test_a_literal_at_the_length_limit_is_read() -> None:
    # 100 characters: "0." then 97 zeros then 1, i.e. 1e-98
    rb = fuzzyrules.loads("const A = 0." + "0" * 97 + "1\n")
    assert rb.constants[0].value == pytest.approx(1e-98, rel=1e-12)


# --- rule bases without inputs ----------------------------------------------------------

@pytest.mark.parametrize(("text", "path"), [("", "f.rules"), ("Engine: e\n", "f.fll")])
def test_a_rule_base_with_nothing_evaluates_to_nothing(text: str, path: str) -> None:
    engine = reads(text, path).compile()
    assert engine.evaluate() == {}
    assert engine.explain().rules == ()
    assert engine.activations().shape == (0,)


def test_outputs_of_a_rule_base_without_inputs_take_their_defaults() -> None:
    # No input, so no proposition and no rule: no rule fires, each output is its default.
    engine = fuzzyrules.loads("output y : weighted_average, default 3\n"
                              "output z : weighted_sum\n").compile()
    with pytest.raises(InputError) as info:
        engine.evaluate()
    assert info.value.code == "FR301"  # 'z' has no default
    engine = fuzzyrules.loads("output y : weighted_average, default 3\n").compile()
    assert engine.evaluate() == {"y": 3.0}
    assert engine.explain().outputs == {"y": 3.0}


# --- line ends --------------------------------------------------------------------------

CR_ONLY = ("input x on [0, 1]:\r    high = ramp(0, 1)\r"
           "output y : weighted_average, default 0\rif x is high then y = 2\r")


def test_a_file_with_cr_line_ends_loads_as_the_rules_it_holds() -> None:
    rb = fuzzyrules.loads(CR_ONLY)
    assert [r.span.line for r in rb.rules] == [4]
    # ramp(0, 1) at 0.75 is 0.75; one rule: y = 2 * 0.75 / 0.75 = 2; at 0 nothing fires: 0
    engine = rb.compile()
    assert engine.evaluate(x=0.75) == {"y": 2.0} and engine.evaluate(x=0.0) == {"y": 0.0}


def test_errors_in_a_cr_file_point_at_their_line(tmp_path: Path) -> None:
    error = _refused(CR_ONLY.replace("is high", "is hihg"))
    assert (error.code, error.line, error.column) == ("FR101", 4, 9)
    assert "4 | if x is hihg" in error.render()
    path = tmp_path / "mac.rules"
    path.write_bytes(CR_ONLY.replace("is high", "is hihg").encode())
    code, out, _ = run_cli("lint", "--no-source", str(path))
    assert code == 1 and f"{path}:4:9: FR101" in out


# --- work bounded before the parser -----------------------------------------------------

def test_a_long_operator_chain_is_refused_at_its_201st_operator() -> None:
    # "const A = " is 10 characters, then "1 + " repeats: the k-th '+' is at column 4k + 9,
    # so the first past the 200-level limit (k = 201) is at column 813, far from the end.
    error = _refused("const A = " + "1 + " * 250_000 + "1\n")
    assert (error.code, error.line, error.column) == ("FR006", 1, 813)


def test_a_long_not_chain_is_refused_at_its_201st_not() -> None:
    # "if " takes columns 1-3; the k-th "not " starts at column 4k, so k = 201 at 804.
    error = _refused("input x on [0, 1]:\n    t = ramp(0, 1)\noutput y : weighted_sum\n"
                     "if " + "not " * 250_000 + "x is t then y = 1\n")
    assert (error.code, error.line, error.column) == ("FR006", 4, 804)


def test_a_mixed_chain_past_the_depth_limit_is_refused_at_its_first_node_too_deep() -> None:
    # Neither chain is long (59 '*' then 150 '+'), but the tree is 212 levels deep: the
    # statement is level 2, the sums 3-152, the products 153-211, each x under them. The
    # first node past level 200 on the way down (the right operand first) is the x that
    # the product at level 200 multiplies by: the 13th, at column 10 + 2 * 12 + 1 = 35. On
    # a later line, after an indent of two, it is the same node.
    const = "const A = " + "*".join(["x"] * 60) + "+1" * 150 + "\n"
    error = _refused(const)
    assert (error.code, error.line, error.column) == ("FR006", 1, 35)
    error = _refused("system s\nconst B = 1\n\n  " + const + "const C = 2\n")
    assert (error.code, error.line, error.column) == ("FR006", 4, 37)


def test_hedges_and_signed_table_cells_are_not_chains() -> None:
    # 300 `not` hedges are one flat list (an even count: mu itself), and a table row of 300
    # negative cells is 300 numbers, not a chain of subtractions.
    hedged = fuzzyrules.loads("input x on [0, 1]:\n    t = ramp(0, 1)\n"
                              "output y : weighted_sum, default 0\n"
                              "if x is " + "not " * 300 + "t then y = 1\n")
    assert hedged.compile().evaluate(x=0.25) == {"y": 0.25}
    table = fuzzyrules.loads("input o[300] on [0, 1]:\n    t = ramp(0, 1)\n"
                             "output y : weighted_sum, default 0\n"
                             "table r[c]: if o[c] is t then y = [\n" + " -1" * 300 + "\n]\n")
    assert len(table.rules) == 300


def test_outputs_and_comparing_families_keep_large_values() -> None:
    # An output's universe only clips, and singleton/rectangle/binary only compare x with
    # their parameters: no arithmetic there can overflow, so no magnitude bound applies.
    rb = fuzzyrules.loads("input x on [0, 1]:\n    t = rectangle(0, 1e300)\n"
                          "output y on [-1e308, 1e308] : weighted_average, default 0, clip\n"
                          "if x is t then y = -1e308\n")
    assert rb.compile().evaluate(x=0.5) == {"y": -1e308}
    assert reads(dumps(rb, ".fll"), "f.fll").outputs[0].terms[0].params == (-1e308,)


@pytest.mark.parametrize("consequent", ["inf", "inf * x", "-inf + 1"])
def test_infinite_consequents_are_refused(consequent: str) -> None:
    # 0 * inf is NaN: an infinite consequent would make y NaN wherever its rule has strength 0
    error = _refused("input x on [0, 1]:\n    t = ramp(0, 1)\noutput y : weighted_average, "
                     f"default 0\nif x is t then y = {consequent}\n")
    assert (error.code, error.line, error.column) == ("FR204", 4, 20)


def test_a_fis_default_with_no_finite_range_around_it_is_refused_on_export() -> None:
    # .fis says a default as its range's midpoint; values 0 and 1 with default 1e308 would
    # need the range [0, 2e308], beyond float range.
    rb = fuzzyrules.loads("input x on [0, 1]:\n    t = ramp(0, 1)\n"
                          "output y : weighted_average, default 1e308\nif x is t then y = 1\n")
    with pytest.raises(fuzzyrules.formats.ExportError):
        dumps(rb, ".fis")


def test_a_fis_name_shared_by_an_input_and_an_output_is_refused() -> None:
    # Both would become the one variable 'y' (the FLL export then crashed on it).
    text = dumps(fuzzyrules.loads("input x on [0, 1]:\n    t = ramp(0, 1)\n"
                                  "output y : weighted_average, default 0\n"
                                  "if x is t then y = 1\n"), ".fis")
    error = _refused(text.replace("Name='x'", "Name='y'"), "f.fis")
    assert error.code == "FR110" and "'y'" in error.message


# --- exports that must read back ----------------------------------------------------------

_DEFAULT_MINUS_INF = ("input x on [0, 1], outside allow:\n    t = ramp(0, 1)\n"
                      "output y : weighted_average, default -inf\nif x is t then y = 1\n")


def test_an_infinite_fcl_default_reads_back_as_fuzzylite_reads_it() -> None:
    # FuzzyLite's FclImporter parses DEFAULT and RANGE values with Op::toScalar, which takes
    # "inf" and "-inf"; x = 0 fires no rule (ramp(0, 1) is 0 there), so y is the default.
    text = dumps(fuzzyrules.loads(_DEFAULT_MINUS_INF), ".fcl")
    assert "DEFAULT := -inf;" in text
    back = reads(text, "f.fcl")
    assert back.outputs[0].default == float("-inf")
    assert back.compile().evaluate(x=0.0) == {"y": float("-inf")}


def test_an_infinite_default_is_refused_where_the_format_cannot_say_it() -> None:
    # IEC 61131-7 numbers are finite literals; .fis says a default as the middle of a range,
    # and no range has -inf in its middle.
    rb = fuzzyrules.loads(_DEFAULT_MINUS_INF)
    with pytest.raises(fuzzyrules.formats.ExportError, match="-inf"):
        fuzzyrules.formats.fcl.dumps(rb, extensions=False)
    with pytest.raises(fuzzyrules.formats.ExportError, match="-inf"):
        dumps(rb, ".fis")


_NOT_X = ("input x on [0, 1]:\n    t = ramp(0, 1)\noutput y : weighted_average, default 0\n"
          "if {} then y = 1\n")


def test_fcl_conditions_carry_no_parentheses_the_left_fold_does_not_need() -> None:
    # 64 levels of parentheses are the most rule text allows, around 65 nested `and`s; the
    # FCL reader allows 64 too, so one pair per inner `and` (none around the whole) reads back.
    condition = "x is t and x is t"
    for _ in range(64):
        condition = f"x is t and ({condition})"
    text = dumps(fuzzyrules.loads(_NOT_X.format(condition)), ".fcl")
    rule = next(line for line in text.splitlines() if "RULE 1" in line)
    assert rule.count("(") == 64 and "if x is t and (" in rule
    reads(text, "f.fcl")
    left = dumps(fuzzyrules.loads(_NOT_X.format("(x is t and x is t) and x is t")), ".fcl")
    assert "if x is t and x is t and x is t then" in left


def test_an_fcl_condition_nested_beyond_the_reader_s_limit_is_refused() -> None:
    # Each `not` is written NOT ( ... ): two levels; 33 of them are 66 > 64.
    rb = fuzzyrules.loads(_NOT_X.format("not " * 33 + "x is t"))
    with pytest.raises(fuzzyrules.formats.ExportError, match="64 levels"):
        dumps(rb, ".fcl")
    reads(dumps(fuzzyrules.loads(_NOT_X.format("not " * 32 + "x is t")), ".fcl"), "f.fcl")


def test_an_input_singleton_survives_fll_as_fuzzylite_evaluates_it() -> None:
    fl = pytest.importorskip("fuzzylite")
    rb = fuzzyrules.loads("input x on [0, 2]:\n    s = singleton(1)\n"
                          "output y : weighted_average, default 0\nif x is s then y = 3\n")
    text = dumps(rb, ".fll")
    assert "Rectangle 1 1" in text
    back = reads(text, "f.fll")
    assert back.inputs[0].terms[0].family == "singleton"
    points = np.array([0.5, 1.0, 1.5])
    engine = fl.FllImporter().from_string(text)
    engine.input_variable("x").value = points
    engine.process()
    theirs = np.asarray(engine.output_variable("y").value, dtype=float)
    assert theirs.tolist() == [0.0, 3.0, 0.0]  # 1 only at x = 1: y = 3, else the default
    assert back.compile().evaluate(x=points)["y"].tolist() == theirs.tolist()
