"""The language's words come from grammar.lark: these pin what the grammar yields today."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

import fuzzyrules
from fuzzyrules import RuleBaseError
from fuzzyrules.language.keywords import COVERAGE, KEYWORDS, RESERVED, STATEMENT_STARTS

GRAMMAR = Path(fuzzyrules.__file__).parent / "language" / "grammar.lark"


def test_keywords_are_the_grammars_literal_words() -> None:
    quoted = set(re.findall(r'"([A-Za-z_]\w*)"', GRAMMAR.read_text(encoding="utf-8")))
    assert quoted == KEYWORDS
    assert {"system", "const", "terms", "on", "input", "output", "and", "or",
                        "block", "rule", "if", "then", "with", "table", "labels", "domain",
                        "expect", "within", "is", "not", "deg", "in", "increasing",
                        "decreasing", "some", "fires", "everywhere"} == KEYWORDS
    assert KEYWORDS | {COVERAGE} == RESERVED


def test_statement_starts_are_the_statement_keywords() -> None:
    assert {"SYSTEM", "CONST", "TERMS", "INPUT", "OUTPUT", "RULE", "IF",
                                "TABLE", "DOMAIN", "EXPECT", "BLOCK"} == STATEMENT_STARTS


@pytest.mark.parametrize("word", sorted(RESERVED))
def test_no_constant_may_take_a_reserved_word(word: str) -> None:
    with pytest.raises(RuleBaseError):
        fuzzyrules.loads(f"const {word} = 1\n")
