"""Every load error: its exact path:line:col, code and wording; rendering with a caret."""

from __future__ import annotations

from pathlib import Path

import pytest

import fuzzyrules
from fuzzyrules import RuleBaseError

BASE = """\
terms level on [0, 1]:
    zero = gaussian(0, 0.1)
    big = gaussian(1, 0.1)
input obstacle : level
output reward : weighted_average, default 0
"""
SET = "input x on [0, 1]:\n    t = triangle(0, 0.5, 1)\n"

CASES = [
    # syntax (FR0xx): expected tokens in words, never lark's names or -1 positions
    # a missing `then` is said at the output, where it belongs, not at the `=` after it
    (BASE + "rule 1: if obstacle is big reward = 1\n",
     "6:28: FR001 expected 'then' before 'reward'"),
    (BASE + "if obstacle is very big reward is zero\n",
     "6:25: FR001 expected 'then' before 'reward'"),
    # a missing `:` is said on the declaration's line, not at the first term below it
    ("input x on [0, 1]  # x\n\n    t = triangle(0, 0.5, 1)\n",
     "1:18: FR001 expected ':' at the end of the line, to begin the terms indented below it"),
    (BASE + "rule 1: if obstacle = big then reward = 1\n",
     "6:21: FR001 expected '[' or 'is', found '='"),
    (BASE + "rule 1: if obstacle is", "6:23: FR001 expected 'not' or a name, found end of line"),
    (BASE + "rule 1: if obstacle is big then reward = 1 $\n",
     "6:44: FR002 unexpected character '$'"),
    ("foo bar\n", "1:1: FR001 expected a statement (system, const, terms, input, output, and =, "
                  "or =, rule, if, table, block, domain, expect), found name 'foo'"),
    ("rule 1 if x is a then y = 1\n", "1:8: FR001 expected ':', found 'if'"),
    (BASE + "rule 1: if (obstacle is big then reward = 1\n",
     "6:29: FR001 expected ')', found 'then'"),
    ("const A = (1 +\n",
     "1:15: FR001 expected '(', '+', '-', a name or a number, found end of line"),
    # names and references (FR1xx), with suggestions
    (BASE + "rule 1: if obstacle is bigg then reward = 1\n",
     "6:24: FR101 unknown term 'bigg' of input 'obstacle' (did you mean 'big'?)"),
    (BASE + "rule 1: if obstacel is big then reward = 1\n",
     "6:12: FR102 unknown input 'obstacel' (did you mean 'obstacle'?)"),
    (BASE + "rule 1: if reward is big then reward = 1\n",
     "6:12: FR102 'reward' is an output without terms; a condition tests an input or a "
     "term of an output that earlier rules conclude"),
    (BASE + "const TARGET = 1\nrule 1: if obstacle is big then reward = TARGT\n",
     "7:42: FR103 unknown constant or input 'TARGT' (did you mean 'TARGET'?)"),
    (BASE + "rule 1: if obstacle is big then rewrd = 1\n",
     "6:33: FR104 unknown output 'rewrd' (did you mean 'reward'?)"),
    (BASE + "rule 1: if obstacle is big then obstacle = 1\n",
     "6:33: FR104 'obstacle' is an input; a rule assigns outputs"),
    ("input x : levels\n", "1:11: FR105 unknown term set 'levels'"),
    ("terms level on [0, 1]:\n    zero = gausian(0, 0.1)\n",
     "2:12: FR106 unknown membership family 'gausian' (did you mean 'gaussian'?)"),
    (BASE + "rule 1: if obstacle is vrey big then reward = 1\n",
     "6:24: FR107 unknown hedge 'vrey' (did you mean 'very'?)"),
    (BASE + "rule 1: if obstacle is power(0) big then reward = 1\n",
     "6:24: FR107 power(0): a power hedge needs an exponent above 0, such as power(3) or "
     "power(1/3)"),
    (BASE + "rule 1: if obstacle is root(3) big then reward = 1\n",
     "6:24: FR107 unknown hedge 'root(...)': the hedge with a number is power(p), e.g. "
     "power(3), power(1/3)"),
    ("output y : weighted_avg\n", "1:12: FR108 unknown defuzzifier 'weighted_avg' (did you mean "
                                  "'weighted_average'?); expected 'weighted_average', "
                                  "'weighted_sum', 'centroid', 'bisector', "
                                  "'smallest_of_maximum', 'mean_of_maximum' or "
                                  "'largest_of_maximum'"),
    ("and = prod\n", "1:7: FR108 unknown conjunction 'prod' (did you mean 'product'?); expected "
                     "'min', 'product', 'bounded_difference', 'drastic_product', "
                     "'einstein_product', 'hamacher_product' or 'nilpotent_minimum'"),
    ("output y : weighted_average, defualt 0\n",
     "1:30: FR108 unknown option 'defualt' for an output (did you mean 'default'?); expected "
     "'default', 'terms', 'clip', 'aggregate' or 'hold'"),
    ("const A = sqr(2)\n", "1:11: FR109 unknown function 'sqr' (did you mean 'sqrt'?)"),
    ("const A = 1\nconst A = 2\n", "2:7: FR110 duplicate name 'A': already declared as constant "
                                   "at line 1"),
    (BASE + "input obstacle : level\n",
     "6:7: FR110 duplicate name 'obstacle': already declared as input at line 4"),
    (SET + "    t = triangle(0, 0.5, 1)\n",
     "3:5: FR110 duplicate term 't' in input 'x' (first defined at line 2)"),
    ("const and = 1\n", "1:7: FR111 'and' is a keyword and cannot name a constant"),
    ("const pi = 3\n", "1:7: FR110 'pi' is a built-in constant and cannot name a constant"),
    ("system a\nsystem b\n", "2:1: FR112 a second 'system' declaration (the first is at line 1)"),
    # parameters and universes (FR2xx)
    (SET.replace("triangle(0, 0.5, 1)", "triangle(0.5, 1)"),
     "2:5: FR201 triangle(a, b, c) takes 3 parameters, found 2"),
    ("terms level on [0, 1]:\n    zero = gaussian(0, 0)\n",
     "2:5: FR202 invalid gaussian() for term 'zero': sigma must be positive, found 0"),
    (SET.replace("triangle(0, 0.5, 1)", "triangle(0.5, 0.2, 1)"),
     "2:5: FR202 invalid triangle() for term 't': a must not exceed b: found 0.5 > 0.2"),
    (SET.replace("gaussian", "x").replace("triangle(0, 0.5, 1)", "gaussian(0.5, inf)"),
     "2:23: FR202 gaussian() parameter must be finite, found inf"),
    (SET.replace("[0, 1]", "[1, 1]"), "1:9: FR203 empty universe [1, 1]: its bounds must differ"),
    (SET.replace("[0, 1]", "[2, 1]"),
     "1:9: FR203 inverted universe [2, 1]: the lower bound comes first"),
    ("const A = 1 / 0\n", "1:11: FR204 division by zero"),
    ("const A = sqrt(-1)\n", "1:11: FR204 sqrt() of -1: math domain error"),
    (BASE + "rule 1: if obstacle is big then reward = 1 with 1.5\n",
     "6:49: FR205 rule weight must lie in [0, 1], found 1.5"),
    (SET + "output y : weighted_average\noutput z : weighted_sum\nif x is t then y = z * x\n",
     "5:20: FR206 'y' cannot use output 'z': a consequent may use only outputs declared before "
     "its own"),
    ("input x on [0, 1], outside clamp:\n    t = triangle(0, 0.5, 1)\n",
     "1:28: FR207 invalid value for 'outside': expected 'clip', 'error' or 'allow', found clamp "
     "(did you mean 'clip'?)"),
]


@pytest.mark.parametrize(("text", "expected"), CASES, ids=[c[1].split(" ")[1] + "-" + str(i)
                                                          for i, c in enumerate(CASES)])
def test_error_position_code_and_wording(text: str, expected: str) -> None:
    with pytest.raises(RuleBaseError) as info:
        fuzzyrules.loads(text, path="t.rules")
    assert str(info.value.primary) == f"t.rules:{expected}"
    line, column = (int(p) for p in expected.split(":")[:2])
    assert (info.value.line, info.value.column) == (line, column)
    assert info.value.code == expected.split(" ")[1]


def test_all_problems_are_reported_in_one_error() -> None:
    text = BASE + ("rule 1: if obstacle is bigg then reward = 1\n"
                   "rule 2: if obstacel is big then reward = 1\n")
    with pytest.raises(RuleBaseError) as info:
        fuzzyrules.loads(text, path="t.rules")
    assert [d.code for d in info.value.diagnostics] == ["FR101", "FR102"]
    assert [d.line for d in info.value.diagnostics] == [6, 7]


def test_render_shows_the_source_line_with_a_caret_under_the_culprit() -> None:
    text = BASE + "rule 1: if obstacle is bigg then reward = 1\n"
    with pytest.raises(RuleBaseError) as info:
        fuzzyrules.loads(text, path="t.rules")
    assert info.value.render() == (
        "t.rules:6:24: FR101 unknown term 'bigg' of input 'obstacle' (did you mean 'big'?)\n"
        "    6 | rule 1: if obstacle is bigg then reward = 1\n"
        "      |                        ^~~~"
    )


def test_render_keeps_tabs_so_the_caret_lines_up() -> None:
    text = BASE + "rule 1:\tif obstacle is bigg then reward = 1\n"
    with pytest.raises(RuleBaseError) as info:
        fuzzyrules.loads(text, path="t.rules")
    assert info.value.render().splitlines()[-1] == "      |        \t               ^~~~"


def test_error_at_end_of_file_points_at_the_last_line() -> None:
    with pytest.raises(RuleBaseError) as info:
        fuzzyrules.loads("terms level on [0, 1]:\n", path="t.rules")
    assert str(info.value) == "t.rules:1:23: FR003 expected a name, found end of file"


def test_rule_base_error_is_a_value_error_with_its_diagnostics() -> None:
    with pytest.raises(ValueError) as info:
        fuzzyrules.loads("const A = 1 / 0\n")
    error = info.value
    assert isinstance(error, RuleBaseError)
    assert error.path == "<string>" and error.message == "division by zero"


def test_unreadable_files(tmp_path: Path) -> None:
    with pytest.raises(RuleBaseError, match=r"missing\.rules:1:1: FR000 no such file"):
        fuzzyrules.load(tmp_path / "missing.rules")
    with pytest.raises(RuleBaseError, match="FR000 is a directory, not a rule file"):
        fuzzyrules.load(tmp_path)
    binary = tmp_path / "binary.rules"
    binary.write_bytes(b"const A = 1\n\x00\x01\x02")
    with pytest.raises(RuleBaseError, match="FR000 binary file"):
        fuzzyrules.load(binary)
    latin = tmp_path / "latin.rules"
    latin.write_bytes(b"const A = 1\n# caf\xe9\n")
    with pytest.raises(RuleBaseError, match=r"latin\.rules:2:6: FR004 not UTF-8 text: byte 0xe9"):
        fuzzyrules.load(latin)


def test_deep_nesting_and_huge_text_are_refused() -> None:
    deep = "const A = " + "(" * 100 + "1" + ")" * 100 + "\n"
    with pytest.raises(RuleBaseError, match="1:75: FR006 parentheses nested deeper than 64"):
        fuzzyrules.loads(deep)
    with pytest.raises(RuleBaseError, match="FR005 file too large"):
        fuzzyrules.loads("#" * 2_000_001)


def test_an_invalid_term_is_reported_once_not_again_at_each_use() -> None:
    text = ("input x on [0, 10]:\n    low = triangle(5, 2, 8)\noutput y : weighted_average\n"
            "if x is low then y = 1\nif x is not low then y = 2\n")
    with pytest.raises(RuleBaseError) as caught:
        fuzzyrules.loads(text, path="t.rules")
    assert [str(d) for d in caught.value.diagnostics] == [
        "t.rules:2:5: FR202 invalid triangle() for term 'low': a must not exceed b: found 5 > 2"]
