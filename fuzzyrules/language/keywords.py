"""The language's words, read from the grammar's terminals rather than listed by hand, so a
keyword added to `grammar.lark` is reserved, and named in syntax errors, with no other edit."""

from __future__ import annotations

import re

from lark import Lark
from lark.grammar import NonTerminal, Symbol

from .grammar import parser

__all__ = ["COVERAGE", "KEYWORDS", "RESERVED", "STATEMENT_STARTS"]

COVERAGE = "coverage"  # not a keyword, but the name `expect` lines give the rule's coverage
_WORD = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


def _keywords(grammar: Lark) -> frozenset[str]:
    """Every literal word of the grammar: ``system``, ``if``, ``and``, ``deg``, ..."""
    return frozenset(t.pattern.value for t in grammar.terminals
                     if t.pattern.type == "str" and _WORD.fullmatch(t.pattern.value))


def _first_terminals(grammar: Lark, origin: str) -> frozenset[str]:
    """The terminals a rule named ``origin`` can start with."""
    found: set[str] = set()
    pending: list[Symbol] = [NonTerminal(origin)]
    seen: set[str] = set()
    while pending:
        symbol = pending.pop()
        if not isinstance(symbol, NonTerminal):
            found.add(symbol.name)
        elif symbol.name not in seen:
            seen.add(symbol.name)
            pending.extend(r.expansion[0] for r in grammar.rules
                           if r.origin.name == symbol.name and r.expansion)
    return frozenset(found)


def _statement_starts(grammar: Lark) -> frozenset[str]:
    """The keyword terminals (``SYSTEM``, ``IF``, ...) that start a statement."""
    literal = {t.name for t in grammar.terminals
               if t.pattern.type == "str" and _WORD.fullmatch(t.pattern.value)}
    return _first_terminals(grammar, "_statement") & literal


KEYWORDS = _keywords(parser())
RESERVED = KEYWORDS | {COVERAGE}  # what no constant, input or output may be called
STATEMENT_STARTS = _statement_starts(parser())
