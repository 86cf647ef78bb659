"""The language's constructs: constants and units, arrays, tables, domains, expectations."""

from __future__ import annotations

import math

import numpy as np
import pytest

import fuzzyrules
from fuzzyrules import RuleBaseError
from fuzzyrules.analysis.expectations import check_expectations
from tests.conftest import RULEBASES

PRESENCE = "terms fraction on [0, 1]:\n    present = ramp(0, 1)\n"


def load(text: str) -> fuzzyrules.RuleBase:
    return fuzzyrules.loads(text, path="t.rules")


def error(text: str) -> str:
    with pytest.raises(RuleBaseError) as info:
        load(text)
    return str(info.value.primary)


def test_constants_fold_arithmetic_units_and_builtins() -> None:
    rb = load("const A = 30 deg\nconst B = 2 * A + pi / 6\nconst C = -2 ^ 2\n"
              "const D = sqrt(16) - max(1, 3)\nconst E = (1 + 2) deg\n")
    values = {c.name: c.value for c in rb.constants}
    assert values["A"] == pytest.approx(math.pi / 6)
    assert values["B"] == pytest.approx(math.pi / 2)
    assert values["C"] == -4.0  # the power binds tighter than the sign
    assert values["D"] == 1.0
    assert values["E"] == pytest.approx(math.radians(3))


def test_lines_continue_after_a_backslash_and_comments_are_free() -> None:
    rb = load("# header\ninput x on [0, 1]:  # inline\n    t = ramp(0, 1)\n"
              "output y : weighted_sum\nif x is t \\\n   then y = 1  # why\n")
    assert len(rb.rules) == 1 and rb.rules[0].span.line == 5


def test_shared_sets_inline_terms_and_output_singletons() -> None:
    rb = load("terms level on [0, 1]:\n    low = triangle(0, 0, 1)\n    high = triangle(0, 1, 1)\n"
              "terms power on [0, 10]:\n    weak = singleton(1)\n    strong = singleton(9)\n"
              "input a, b : level\noutput p : weighted_average, terms power\n"
              "if a is high and b is high then p is strong\nif a is low then p is weak\n")
    assert [v.term_set for v in rb.inputs] == ["level", "level"]
    e = rb.compile()
    assert e.evaluate(a=1.0, b=1.0)["p"] == 9.0
    assert e.evaluate(a=0.0, b=0.0)["p"] == 1.0


def test_input_arrays_evaluate_from_arrays_with_batch_dimensions() -> None:
    rb = load(PRESENCE + "input cell[2, 3] : fraction\noutput y : weighted_sum, default 0\n"
              "rule a: if cell[0, 2] is present then y = 10\n"
              "rule b: if cell[1, 0] is present then y = 2 * cell[1, 0] + 1\n")
    e = rb.compile()
    assert e.inputs == ("cell",) and e.input_shapes == {"cell": (2, 3)}
    grid = np.zeros((2, 3))
    grid[0, 2], grid[1, 0] = 0.5, 0.25
    expected = 0.5 * 10 + 0.25 * (2 * 0.25 + 1)
    assert e.evaluate(cell=grid)["y"] == pytest.approx(expected)
    batch = e.evaluate(cell=np.stack([grid, np.zeros((2, 3))]))["y"]
    assert batch.tolist() == pytest.approx([expected, 0.0])
    assert e.evaluate(cell=0.0)["y"] == 0.0
    with pytest.raises(fuzzyrules.InputError, match=r"FR504 input 'cell' must have shape "
                                                    r"\(\.\.\., 2, 3\) or be a number, found "
                                                    r"shape \(3,\)"):
        e.evaluate(cell=np.zeros(3))


def test_a_table_expands_to_one_rule_per_cell_at_the_cell_position() -> None:
    text = ("const LOW = 1\nconst F_LOW = 2\nconst HIGH = 3\n" + PRESENCE +
            "input cell[2, 2] : fraction\noutput y : weighted_sum, default 0\n"
            "table push[r, c] labels F: if cell[r, c] is present then y = [\n"
            "    LOW   HIGH\n"
            "    -4    HIGH\n"
            "]\n")
    rb = load(text)
    assert [r.id for r in rb.rules] == ["push[0,0]", "push[0,1]", "push[1,0]", "push[1,1]"]
    assert [r.consequents[0].value.constant for r in rb.rules] == [2.0, 3.0, -4.0, 3.0]
    assert [(r.span.line, r.span.column) for r in rb.rules] == [(9, 5), (9, 11), (10, 5), (10, 11)]
    assert [r.antecedent.variable for r in rb.rules] == [  # type: ignore[union-attr]
        "cell[0,0]", "cell[0,1]", "cell[1,0]", "cell[1,1]"]


@pytest.mark.parametrize(("body", "message"), [
    ("    1 2\n    3\n", "t.rules:7:5: FR202 table row has 1 cells, expected 2 like the first row"),
    ("    1 2 3\n    1 2 3\n", "t.rules:5:27: FR202 index 2 is out of range for input array "
                               "'cell' of shape (2, 2) (indices start at 0)"),
    ("    1 NOPE\n    1 2\n", "t.rules:6:7: FR103 unknown constant or input 'NOPE'"),
])
def test_table_errors(body: str, message: str) -> None:
    text = (PRESENCE + "input cell[2, 2] : fraction\noutput y : weighted_sum\n"
            "table t[r, c]: if cell[r, c] is present then y = [\n" + body + "]\n")
    assert error(text) == message


def test_linguistic_tables_give_the_paper_s_100_rules_with_corrected_cells() -> None:
    rb = fuzzyrules.load(RULEBASES / "linguistic.rules")
    assert len(rb.rules) == 100
    by_id = {r.id: r.consequents[0].value.constant for r in rb.rules}
    assert by_id["obstacle_x[2,0]"] == -400  # printed SP; read SN (NOTES sec. 5)
    assert by_id["obstacle_y[0,0]"] == by_id["obstacle_y[0,1]"] == -400  # printed VSP
    assert by_id["target_y[4,4]"] == 10_000  # printed BP; read MP
    assert by_id["target_x[4,1]"] == 35_000 and by_id["obstacle_y[3,2]"] == -4000


def test_rule_counts_of_the_shipped_rule_bases() -> None:
    counts = {name: len(fuzzyrules.load(RULEBASES / f"{name}.rules").rules)
              for name in ("reward", "heading", "linguistic")}
    assert counts == {"reward": 34, "heading": 13, "linguistic": 100}


@pytest.mark.parametrize(("text", "message"), [
    ("domain simplx(a, b)\n", "t.rules:4:8: FR108 unknown domain 'simplx' (did you mean "
                              "'simplex'?); expected 'simplex'"),
    ("domain simplex(a, zz)\n", "t.rules:4:19: FR102 unknown input 'zz'"),
    ("domain simplex(a, b)\ndomain simplex(b)\n", "t.rules:5:16: FR110 'b' is already in a "
                                                  "domain"),
])
def test_domain_errors(text: str, message: str) -> None:
    assert error(PRESENCE + "input a, b : fraction\n" + text) == message


def test_a_simplex_needs_unit_universes() -> None:
    text = "input a on [0.5, 2]:\n    t = ramp(0.5, 1)\ndomain simplex(a)\n"
    assert error(text) == ("t.rules:3:16: FR203 'a' is in a simplex, so its universe must "
                           "contain [0, 1], found [0.5, 2]")


def test_expectations_hold_or_fail_with_the_values_seen() -> None:
    rb = load(PRESENCE + "input x : fraction\noutput y : weighted_sum, default 0\n"
              "if x is present then y = 2\n"
              "expect y(x=1) > y(x=0.5) > 0\n"
              "expect y(x=0.5) == 1.1 within 0.05\n"
              "expect y(x=0.25) != 0.5\n")
    outcomes = check_expectations(rb)
    assert [o.ok for o in outcomes] == [True, False, False]
    assert outcomes[1].message() == ("expectation failed: y(x=0.5) = 1 is not == 1.1 "
                                     "within 0.05")
    assert outcomes[2].values == (0.5, 0.5)


@pytest.mark.parametrize(("line", "message"), [
    ("expect 1 > 0\n", "t.rules:5:1: FR302 an expectation compares outputs or 'coverage': call "
                       "one, e.g. 'y(free=1)'"),
    ("expect y(0.5) > 0\n", "t.rules:5:10: FR001 give inputs by name: 'y(input=value, ...)'"),
    ("expect y(z=1) > 0\n", "t.rules:5:10: FR102 unknown input 'z'"),
    ("expect x > 0\n", "t.rules:5:8: FR103 an expectation uses constants and output calls; "
                       "give inputs as arguments, e.g. 'reward(free=1)'"),
])
def test_expectation_errors(line: str, message: str) -> None:
    text = PRESENCE + "input x : fraction\noutput y : weighted_sum\n" + line
    assert error(text).replace("'reward(free=1)'", "'y(free=1)'", 1) == \
        message.replace("'reward(free=1)'", "'y(free=1)'", 1)


def test_an_unspecified_input_must_admit_zero() -> None:
    text = "input x on [1, 2]:\n    t = ramp(1, 2)\noutput y : weighted_sum\nexpect y() > 0\n"
    assert error(text) == ("t.rules:4:8: FR303 input 'x' is not given, and its universe "
                           "[1, 2] does not contain the default 0; give it a value")


@pytest.mark.parametrize("name", ["reward", "heading", "linguistic"])
def test_every_shipped_expectation_holds(name: str) -> None:
    outcomes = check_expectations(fuzzyrules.load(RULEBASES / f"{name}.rules"))
    assert outcomes and all(o.ok for o in outcomes), [o.message() for o in outcomes]


@pytest.mark.parametrize("name", ["reward", "heading", "linguistic"])
def test_canonical_text_reads_back_as_the_same_rule_base(name: str) -> None:
    rb = fuzzyrules.load(RULEBASES / f"{name}.rules")
    assert fuzzyrules.loads(str(rb)) == rb


def test_an_input_without_terms_serves_first_order_consequents() -> None:
    rb = load(PRESENCE + "input x : fraction\ninput gain on [0, 10]\n"
              "output y : weighted_sum\nif x is present then y = 2 * gain\n")
    assert rb.input("gain").terms == ()
    assert rb.compile().evaluate(x=0.5, gain=3.0)["y"] == pytest.approx(3.0)
    assert fuzzyrules.loads(str(rb)) == rb
    assert error(PRESENCE + "input gain on [0, 10]\noutput y : weighted_sum\n"
                 "if gain is present then y = 1\n") == \
        "t.rules:5:12: FR101 unknown term 'present' of input 'gain'"


def test_a_node_spans_its_text_and_a_parenthesised_operand_its_parentheses() -> None:
    rb = fuzzyrules.loads("const A = (1 + 2) * 3\ninput x on [0, 1]:\n    t = ramp(0, 1)\n"
                          "output y : weighted_sum, default 0\nif x is t then y = -(x) + A  # c\n")
    product = rb.constants[0].expr
    # "const A = " is 10 characters: "(1 + 2) * 3" is columns 11-21, "1 + 2" columns 12-16;
    # end columns are exclusive.
    assert (product.span.line, product.span.column, product.span.end_column) == (1, 11, 22)
    assert (product.left.span.column, product.left.span.end_column) == (12, 17)
    assert (product.right.span.column, product.right.span.end_column) == (21, 22)
    # "if x is t then " is 15 characters: "y = -(x) + A" starts at 16, its sum at 20, and the
    # condition "x is t" at 4.
    rule = rb.rules[0]
    consequent = rule.consequents[0]
    assert (consequent.span.column, consequent.span.end_column) == (16, 28)
    assert (consequent.expr.span.column, consequent.expr.span.end_column) == (20, 28)
    assert (consequent.expr.left.span.column, consequent.expr.left.span.end_column) == (20, 24)
    assert (rule.antecedent.span.column, rule.antecedent.span.end_column) == (4, 10)
    # A statement runs to the start of the next line: its line end (and comment) belong to it.
    assert (rule.span.line, rule.span.column, rule.span.end_line, rule.span.end_column) == \
        (5, 1, 6, 1)
