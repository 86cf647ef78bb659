"""The claims about every point: bounds on a bare output, monotonicity, and `expect some rule
fires everywhere`. Parsed into model nodes, printed back, formatted, and judged by `check`.

The rule base here is y = 10 x exactly (weights 1 - x and x on the constants 0 and 10, which
sum to one), so every verdict follows from that line."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

import fuzzyrules
from fuzzyrules import RuleBaseError
from fuzzyrules import model as m
from fuzzyrules.language.formatter import format_text
from tests.conftest import run_cli

LINEAR = """\
input x on [0, 1]:
    low = ramp(1, 0)
    high = ramp(0, 1)
input g[2] on [0, 1]:
    lit = ramp(0, 1)
output y : weighted_average, default 0

if x is low then y = 0
if x is high then y = 10
"""


def test_each_form_resolves_to_its_model_node() -> None:
    rb = fuzzyrules.loads(LINEAR + "expect y increasing in x within 1e-9\n"
                                   "expect y decreasing in g[1]\n"
                                   "expect 0 <= y <= 10\n"
                                   "expect some rule fires everywhere\n")
    increasing, decreasing, bounds, fires = rb.expectations
    assert increasing == m.Monotonic("y", "x", True, 1e-9)
    assert decreasing == m.Monotonic("y", "g[1]", False, 0.0)
    assert isinstance(bounds, m.Expectation) and bounds.operators == ("<=", "<=")
    assert bounds.operands[1] == m.Name("y")
    # the readable spelling is the same claim as `coverage > 0`
    assert fires == fuzzyrules.loads(LINEAR + "expect coverage > 0\n").expectations[0]
    assert isinstance(fires, m.Expectation) and fires.spelling == "fires"


def test_printed_and_formatted_as_written() -> None:
    lines = ["expect y increasing in x within 0.001", "expect y decreasing in g[1]",
             "expect 0 <= y <= 10", "expect some rule fires everywhere"]
    text = LINEAR + "\n" + "\n".join(lines) + "\n"
    rb = fuzzyrules.loads(text)
    assert str(rb).splitlines()[-4:] == lines
    assert fuzzyrules.loads(str(rb)) == rb
    messy = LINEAR + "\nexpect   y  increasing in x   within 0.001\nexpect y decreasing in " \
                     "g[ 1 ]\nexpect 0<=y<=10\nexpect some  rule fires   everywhere\n"
    assert format_text(messy) == text


@pytest.mark.parametrize(("line", "message"), [
    ("expect z increasing in x", "10:8: FR104 unknown output 'z'"),
    ("expect y increasing in w", "10:24: FR102 unknown input 'w'"),
    ("expect y increasing in g", "10:24: FR102 'g' is an input array: name one element, "
                                 "e.g. 'g[0]'"),
    ("expect y increasing in x within -1", "10:33: FR207 tolerance must not be negative"),
    ("expect x <= 1", "10:8: FR103 an expectation uses constants and output calls"),
])
def test_mistakes_are_load_errors_at_their_place(line: str, message: str) -> None:
    with pytest.raises(RuleBaseError) as caught:
        fuzzyrules.loads(LINEAR + line + "\n")
    assert message in str(caught.value.diagnostics[0])


def test_the_new_words_are_reserved() -> None:
    with pytest.raises(RuleBaseError, match="FR111 'increasing' is a keyword"):
        fuzzyrules.loads("const increasing = 1\n")


def _check(tmp_path: Path, lines: str) -> list[str]:
    path = tmp_path / "y.rules"
    path.write_text(LINEAR + lines, encoding="utf-8")
    _, out, _ = run_cli("check", "--no-source", str(path))
    return [line.split(": ", 1)[1] for line in out.splitlines() if not line.startswith(" ")]


def test_check_judges_each_claim_on_the_sampled_domain(tmp_path: Path) -> None:
    results = _check(tmp_path, "expect y increasing in x\nexpect 0 <= y <= 10\n"
                               "expect some rule fires everywhere\n")
    assert results[0].startswith("ok: coverage of 'y'")
    assert re.fullmatch(r"ok: y increasing in x along \d+ lines of 21 points", results[1])
    assert re.fullmatch(r"ok: 0 <= y <= 10 at all \d+ points sampled", results[2])
    assert results[3] == "ok: coverage = 0.5 > 0"  # at x = 0.5 both rules fire at 0.5


def test_check_names_where_a_claim_fails(tmp_path: Path) -> None:
    bound, falling = _check(tmp_path, "expect y <= 9\nexpect y decreasing in x\n")[1:]
    found = re.fullmatch(r"FR320 expectation failed at x=([0-9.]+), g=0: y = ([0-9.]+) > 9",
                         bound)
    assert found, bound
    x, y = map(float, found.groups())
    assert x > 0.9 and y == pytest.approx(10 * x, rel=1e-3)  # y = 10 x exceeds 9 past 0.9
    found = re.fullmatch(r"FR320 expectation failed at x=([0-9.]+) -> ([0-9.]+), g=0: "
                         r"y = ([0-9.]+) -> ([0-9.]+)", falling)
    assert found, falling
    a, b, ya, yb = map(float, found.groups())
    assert a < b and (ya, yb) == pytest.approx((10 * a, 10 * b), rel=1e-3, abs=1e-6)
