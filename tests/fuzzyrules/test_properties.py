"""Properties of the shipped rule bases on their declared domains, and of the formatter on
generated rule texts full of comments, blocks, tables, continuations and odd spacing.

For every file in robot/rulebases/: the strongest rule fires at or above the file's threshold (a
file that suppresses FR310 is exempt, and must say why); weighted averages stay within the fired
consequents; every expect holds; `fmt` leaves it as it is and round-trips it.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import fuzzyrules
from fuzzyrules.analysis.coverage import DEFAULT_THRESHOLD, sample_domain, strongest_by_output
from fuzzyrules.analysis.expectations import check_expectations, expected_coverage
from fuzzyrules.language.formatter import format_text
from fuzzyrules.language.parse import parse
from fuzzyrules.language.printer import dumps
from fuzzyrules.language.tree import Comment
from tests.conftest import RULEBASES
from tests.fuzzyrules.random_systems import System, systems

NAMES = ("heading", "linguistic", "reward")
SEEDS = st.integers(0, 2**32 - 1)
# each formatter example parses a rule file eight times: half the profile's examples keeps this
# file to a few seconds, and the "thorough" profile still runs hundreds
FEW = max(10, settings().max_examples // 2)
_NOQA_FR310 = re.compile(r"#\s*noqa:[^#]*\bFR310\b")


@dataclass(frozen=True)
class Shipped:
    text: str
    rb: fuzzyrules.RuleBase
    threshold: float
    exempt: dict[str, str]  # output -> why its coverage gap is by design


def _shipped(name: str) -> Shipped:
    text = (RULEBASES / f"{name}.rules").read_text("utf-8")
    rb = fuzzyrules.loads(text, path=f"{name}.rules")
    comments = {c.line: c for c in parse(text).comments}
    exempt = {}
    for output in rb.outputs:
        line = output.span.line
        if line in comments and _NOQA_FR310.search(comments[line].text):
            exempt[output.name] = _reason(comments, line)
    stated = expected_coverage(rb)
    return Shipped(text, rb, stated if stated is not None else DEFAULT_THRESHOLD, exempt)


def _reason(comments: dict[int, Comment], line: int) -> str:
    """Why a line suppresses FR310: the text beside its codes, else the own-line comments just
    above it (above the run of lines that share the suppression, like two outputs)."""
    beside = _NOQA_FR310.sub("", comments[line].text).strip(" -:,")
    if beside:
        return beside
    line -= 1
    while line in comments and not comments[line].own_line \
            and _NOQA_FR310.search(comments[line].text):
        line -= 1
    above = []
    while line in comments and comments[line].own_line:
        above.insert(0, comments[line].text.lstrip("# "))
        line -= 1
    return " ".join(above)


SHIPPED = {name: _shipped(name) for name in NAMES}


def evaluate_kwargs(rb: fuzzyrules.RuleBase, points: np.ndarray) -> dict[str, Any]:
    """`Engine.evaluate` arguments for the columns of ``points`` (a row per scalar input)."""
    rows = {v.name: i for i, v in enumerate(rb.inputs)}
    arrays = {a.name: a for a in rb.arrays}
    kwargs: dict[str, Any] = {}
    for v in rb.inputs:
        if v.array is None:
            kwargs[v.name] = points[rows[v.name]]
        elif v.array not in kwargs:
            array = arrays[v.array]
            index = [rows[e.name] for e in rb.inputs if e.array == v.array]
            kwargs[v.array] = points[index].T.reshape(-1, *array.shape)
    return kwargs


# --- the shipped rule bases --------------------------------------------------------------


@pytest.mark.parametrize("name", NAMES)
@settings(max_examples=25)
@given(seed=SEEDS)
def test_the_strongest_rule_fires_at_or_above_the_threshold(name: str, seed: int) -> None:
    shipped = SHIPPED[name]
    points = sample_domain(shipped.rb, 300, seed)
    for output, strengths in strongest_by_output(shipped.rb, points).items():
        if output not in shipped.exempt:
            assert strengths.min() >= shipped.threshold, (output, seed)


@pytest.mark.parametrize("name", NAMES)
def test_a_coverage_gap_by_design_says_why(name: str) -> None:
    for output, why in SHIPPED[name].exempt.items():
        assert len(why.split()) >= 5 and re.search(r"gap|fires? no|no rule", why), (output, why)


@pytest.mark.parametrize("name", ["heading", "reward"])
@settings(max_examples=25)
@given(seed=SEEDS)
def test_weighted_averages_lie_within_the_fired_consequents(name: str, seed: int) -> None:
    rb = SHIPPED[name].rb
    explanation = rb.compile().explain(**evaluate_kwargs(rb, sample_domain(rb, 200, seed)))
    for output in rb.outputs:
        if output.defuzzifier != "weighted_average":
            continue
        parts = [a for a in explanation.rules if output.name in a.consequents]
        fired = np.array([np.ravel(a.strength) > 0 for a in parts])
        values = np.array([np.ravel(a.consequents[output.name]) for a in parts])
        result = np.ravel(explanation.outputs[output.name])
        low = np.where(fired, values, np.inf).min(axis=0)
        high = np.where(fired, values, -np.inf).max(axis=0)
        some = fired.any(axis=0)
        slack = 1e-9 * (1 + np.abs(values).max())
        assert np.all((low[some] - slack <= result[some]) & (result[some] <= high[some] + slack))
        assert np.all(result[~some] == output.default)


@pytest.mark.parametrize("name", NAMES)
def test_every_expectation_holds(name: str) -> None:
    outcomes = check_expectations(SHIPPED[name].rb)
    assert outcomes and all(o.ok for o in outcomes), [o.message() for o in outcomes]


@pytest.mark.parametrize("name", NAMES)
def test_fmt_leaves_the_shipped_files_as_they_are(name: str) -> None:
    shipped = SHIPPED[name]
    assert format_text(shipped.text) == shipped.text
    assert format_text(dumps(shipped.rb)) == dumps(shipped.rb)
    assert fuzzyrules.loads(format_text(dumps(shipped.rb))) == shipped.rb


# --- generated rule texts ----------------------------------------------------------------

COMMENT = st.text(st.sampled_from("abc xyz-=()[],.:#\\0129"), max_size=20).map(
    lambda s: f"#{s}".rstrip()) | st.just("# noqa: FR310")
TERMS = ("gaussian ( 0.5 , 0.2 )", "triangle ( 0 , .5 , 1 )", "ramp ( 0 , 1 )",
         "ramp ( 1 , 0 )", "trapezoid ( 0 , 0.2 , 0.8 , 1. )", "power ( 2 )",
         "piecewise ( ( 0 , 0 ) , ( 0.5 , 1 ) , ( 1 , 0 ) )", "bell ( 0.5 , ( 0.1 + 0.1 ) , 2 )")
SHARED = ("a", "b", "g [ 0 , 1 ]", "g [ 1 , 1 ]")
HEDGES = ("", "very ", "somewhat ", "not ", "not very ")


@st.composite
def expressions(draw: st.DrawFn, names: tuple[str, ...], depth: int = 0) -> str:
    """A finite constant expression, its tokens apart: numbers, constants, units, calls."""
    if depth >= 2 or draw(st.booleans()):
        leaf = draw(st.sampled_from(["0", "1", "2.5", ".25", "3.", "1e-3", *names]))
        return draw(st.sampled_from([leaf, f"- {leaf}", f"( {leaf} )", f"{leaf} deg"]))
    left, right = draw(expressions(names, depth + 1)), draw(expressions(names, depth + 1))
    form = draw(st.sampled_from(["{} + {}", "{} - {}", "{} * {}", "( {} ) ^ 2",
                                 "max ( {} , {} )", "( {} - {} )"]))
    return form.format(left, right)


@st.composite
def conditions(draw: st.DrawFn, depth: int = 0) -> str:
    if depth >= 2 or draw(st.booleans()):
        variable, terms = draw(st.sampled_from([*((v, "t") for v in SHARED), ("c", "u")]))
        term = f"{terms}{draw(st.integers(0, 1))}" if draw(st.integers(0, 5)) else "any"
        return f"{variable} is {draw(st.sampled_from(HEDGES))}{term}"
    parts = draw(st.lists(conditions(depth + 1), min_size=2, max_size=3))
    word = draw(st.sampled_from([" and ", " or "]))
    joined = word.join(parts)
    return draw(st.sampled_from([f"( {joined} )", f"not ( {joined} )", joined]))


def _linear(draw: st.DrawFn, constants: tuple[str, ...]) -> str:
    coefficient = draw(st.sampled_from(["2", "- 0.5", *constants]))
    variable = draw(st.sampled_from(["a", "c", "g [ 1 , 0 ]"]))
    return f"{coefficient} * {variable} + {draw(expressions(constants, 1))}"


@st.composite
def rule_section(draw: st.DrawFn, constants: tuple[str, ...]) -> list[list[str]]:
    """Rules, tables, blocks and expectations in any order; each a list of logical lines."""
    items: list[list[str]] = []
    for k in range(draw(st.integers(1, 7))):
        kind = draw(st.sampled_from(["rule", "rule", "table", "row", "block", "expect"]))
        if kind == "rule":
            head = draw(st.sampled_from([f"rule r{k} : ", f"rule {k} : ", ""]))
            then = f"y = {_linear(draw, constants)}"
            if draw(st.booleans()):
                then += f" and z = {draw(expressions(constants))}"
            weight = draw(st.sampled_from(["", " with 0.5", " with ( 1 - 0.75 )"]))
            items.append([f"{head}if {draw(conditions())} then {then}{weight}"])
        elif kind in ("table", "row"):
            cells = st.sampled_from(["1", "-2", "+0.5", "1e2", *constants])
            width = draw(st.integers(1, 2))
            rows = [" ".join(draw(st.lists(cells, min_size=width, max_size=width)))
                    for _ in range(2 if kind == "table" else 1)]
            index = "row , col" if kind == "table" else "col"
            cell = "g [ row , col ]" if kind == "table" else "g [ 0 , col ]"
            labels = " labels P" if constants and draw(st.booleans()) else ""
            close = draw(st.sampled_from(["]", "] with 0.25"]))
            items.append([f"table tb{k} [ {index} ]{labels} : if {cell} is t1 then y = [",
                          *rows, close])
        elif kind == "block":
            items.append([draw(st.sampled_from([f"block bk{k}", f"block bk{k} : and = product",
                                                f"block bk{k} : and = min , or = probsum"]))])
        else:
            items.append([draw(st.sampled_from([
                "expect y ( a = 1 , g = 0.5 ) >= - 1000", "expect coverage >= 0",
                "expect y ( g [ 0 , 1 ] = 1 ) == y ( ) within 1e9", "expect z ( ) != 7"]))])
    return items


@st.composite
def documents(draw: st.DrawFn) -> list[list[str]]:
    """A valid rule base as statements, each a list of logical lines of space-separated tokens."""
    statements: list[list[str]] = []
    if draw(st.booleans()):
        statements.append(["system demo"])
    constants: tuple[str, ...] = ()
    for k in range(draw(st.integers(0, 3))):
        statements.append([f"const C{k} = {draw(expressions(constants))}"])
        constants += (f"C{k}",)
    terms = draw(st.lists(st.sampled_from(TERMS), min_size=2, max_size=4))
    statements.append(["terms lv on [ 0 , 1 ] :", *(f"t{i} = {t}" for i, t in enumerate(terms))])
    statements.append(["input a , b : lv"])
    statements.append([draw(st.sampled_from(["input c on [ - 1 , 1 ] :",
                                             "input c on [ -1 , 1 ] , outside error :"])),
                       "u0 = ramp ( -1 , 1 )", "u1 = gaussian ( 0 , 0.5 )"])
    statements.append(["input g [ 2 , 1 + 1 ] : lv"])
    statements.append(["output y : weighted_average , default 0"])
    statements.append([draw(st.sampled_from(["output z : weighted_sum , default nan",
                                             "output z on [ -5 , 5 ] : weighted_sum , clip , "
                                             "default - 1"]))])
    statements += [[s] for s in draw(st.lists(st.sampled_from(["and = product",
                                                              "or = probsum"]), unique=True))]
    if draw(st.booleans()):
        statements.append([draw(st.sampled_from(["domain simplex ( a , b )",
                                                 "domain simplex ( a , b ,... )"]))])
    return statements + draw(rule_section(constants))


@st.composite
def decorated(draw: st.DrawFn) -> str:
    """The text of a generated document, with blank lines, comments everywhere they may go,
    random indentation and spacing, and backslash continuations."""
    gap = st.sampled_from([" ", " ", "  ", "\t", " \\\n   ", "\\\n"])
    out = []
    for statement in draw(documents()):
        for k, line in enumerate(statement):
            out += [""] * draw(st.integers(0, 2))
            for comment in draw(st.lists(COMMENT, max_size=2)):
                out.append(draw(st.sampled_from(["", "  ", "\t"])) + comment)
            tokens = line.split(" ")
            text = tokens[0] + "".join(draw(gap) + t for t in tokens[1:])
            if draw(st.booleans()):
                text += draw(st.sampled_from([" ", "   "])) + draw(COMMENT)
            out.append(draw(st.sampled_from(["", "  ", "    ", "\t"] if k else ["", " "])) + text)
    out += draw(st.lists(COMMENT, max_size=2))
    return "\n".join(out) + draw(st.sampled_from(["", "\n", "\n\n"]))


@settings(max_examples=FEW)
@given(decorated())
def test_fmt_is_idempotent_keeps_the_meaning_and_every_comment(text: str) -> None:
    formatted = format_text(text)
    assert format_text(formatted) == formatted
    assert fuzzyrules.loads(formatted) == fuzzyrules.loads(text)
    before, after = parse(text).comments, parse(formatted).comments
    assert [(c.text, c.own_line) for c in after] == [(c.text, c.own_line) for c in before]
    lines = formatted.split("\n")
    assert lines[-1] == "" and "" not in (lines[0], lines[-2]) and "\n\n\n" not in formatted
    assert all(line == line.rstrip() and not line.startswith("\t") for line in lines)


@settings(max_examples=FEW)
@given(systems())
def test_fmt_round_trips_random_rule_bases_and_their_canonical_text(system: System) -> None:
    rb = fuzzyrules.loads(system.rules_text)
    formatted = format_text(system.rules_text)
    assert format_text(formatted) == formatted and fuzzyrules.loads(formatted) == rb
    assert format_text(dumps(rb)) == dumps(rb)
