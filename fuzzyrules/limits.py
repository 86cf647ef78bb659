"""The bounds on what a rule file may ask of the reader, checked before anything expensive.

Rule files are data: whoever wrote one, reading it must take time linear in its size and
answer with a rule base or a `RuleBaseError`. `prescan` walks the text once with a regular
expression, before the parser, and refuses the inputs that would make the parser or a later
recursive walk slow or deep: parentheses nested too far, operator chains too long, number
literals too long or beyond the range of a float. docs/dsl.md "Limits" lists every bound.
"""

from __future__ import annotations

import math
import re

from .errors import Diagnostic, RuleBaseError

__all__ = [
    "MAX_DEPTH",
    "MAX_NESTING",
    "MAX_NUMBER_CHARS",
    "MAX_SCALE",
    "MAX_SOURCE_CHARS",
    "MIN_SCALE",
    "line_breaks",
    "number_problem",
    "prescan",
]

MAX_SOURCE_CHARS = 2_000_000
MAX_NESTING = 64  # parentheses
MAX_DEPTH = 200  # syntax-tree levels (long chains of operators, repeated `not`)
MAX_NUMBER_CHARS = 100  # a float needs 17 significant digits; 100 leaves room for zeros
# Sigma, width and slope parameters: their squares and reciprocals stay normal floats.
MIN_SCALE = 1e-150
MAX_SCALE = 1e150

_TOKEN = re.compile(r"""
    (?P<comment>\#[^\r\n]*)
  | (?P<continued>\\[\t\f ]*(?:\r\n|\r|\n))
  | (?P<newline>\r\n|\r|\n)
  | (?P<number>(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?)
  | (?P<name>[A-Za-z_][A-Za-z0-9_]*)
  | (?P<op>[-+*/^(),\[\]=<>!:])
""", re.VERBOSE)
_OPERANDS = {"number", "name", ")", "]"}
_CHAINS = {"+": "sum", "-": "sum", "*": "product", "/": "product", "^": "power"}


def line_breaks(text: str) -> str:
    """``text`` with each lone ``\\r`` (old Mac line ends) made ``\\n``; ``\\r\\n`` stays.

    The length and every position stay the same, so diagnostics point into the original.
    """
    return re.sub(r"\r(?!\n)", "\n", text) if "\r" in text else text


def number_problem(literal: str) -> tuple[str, str] | None:
    """(code, message) when a number literal cannot be read as a finite float, else None."""
    if len(literal) > MAX_NUMBER_CHARS:
        return ("FR005", f"number literal of {len(literal):,} characters: the limit is "
                         f"{MAX_NUMBER_CHARS}")
    if not math.isfinite(float(literal)):
        return ("FR204", f"number {literal} is beyond the range of a float (about 1.8e308); "
                         "numbers must be finite")
    return None


class _Level:
    """The chains of one parenthesis level: how long each has grown since it started."""

    def __init__(self) -> None:
        self.counts = {"sum": 0, "product": 0, "power": 0, "unary": 0, "not": 0}

    def reset(self, *kinds: str) -> None:
        for kind in kinds or tuple(self.counts):
            self.counts[kind] = 0

    def grow(self, kind: str) -> tuple[str, str] | None:
        self.counts[kind] += 1
        if self.counts[kind] <= MAX_DEPTH:
            return None
        return ("FR006", f"expression nested deeper than {MAX_DEPTH} levels")


class _Scan:
    """The state of `prescan` within one line: its parenthesis levels and where it is."""

    def __init__(self) -> None:
        self.levels = [_Level()]
        self.previous = ""  # the previous token: "number", "name", or the operator itself
        self.hedges = False  # after `is`, where `not` is a hedge (a flat list, not a level)
        self.table = False  # in the rows of a `table`, where `-1` is a signed cell

    def newline(self) -> None:
        self.table = self.table or self.previous == "["
        self.levels, self.previous, self.hedges = [_Level()], "", False

    def token(self, kind: str, value: str) -> tuple[str, str] | None:
        if self.table and not self.previous and value == "]":
            self.table = False  # the closing `]` starts its line
        problem = self._token(kind, value)
        self.previous = value if kind == "op" else kind
        return problem

    def _token(self, kind: str, value: str) -> tuple[str, str] | None:
        level = self.levels[-1]
        if kind == "number":
            level.reset("unary", "not")
            return number_problem(value)
        if self.table:
            return None
        if kind == "name":
            return self._name(value, level)
        if value == "(":
            self.levels.append(_Level())
            if len(self.levels) - 1 > MAX_NESTING:
                return ("FR006", f"parentheses nested deeper than {MAX_NESTING} levels")
            return None
        self.hedges = False
        if value == ")":
            if len(self.levels) > 1:
                self.levels.pop()
            self.levels[-1].reset("unary", "not")
            return None
        if value in _CHAINS and self.previous in _OPERANDS:
            chain = _CHAINS[value]
            level.reset("unary", *{"sum": ("product", "power"), "product": ("power",),
                                   "power": ()}[chain])
            return level.grow(chain)
        if value in "+-":
            return level.grow("unary")
        level.reset()  # a separator: `,` `=` `[` `]` `:` or a comparison
        return None

    def _name(self, value: str, level: _Level) -> tuple[str, str] | None:
        if value in ("is", "and", "or", "if", "then"):
            self.hedges = value == "is"
        if value == "not" and not self.hedges:
            return level.grow("not")
        if self.previous in _OPERANDS:  # two operands in a row: a new expression starts
            level.reset()
        level.reset("unary", "not")
        return None


# A literal this short, without a three-digit exponent, is a finite float within the length
# limit: what `_within_bounds` looks for to know no number can be refused.
_LONG_NUMBER = re.compile(r"[0-9.]{39,}|[eE][+-]?[0-9]{3,}")


def _within_bounds(text: str) -> bool:
    """Whether no line can break a bound: each holds at most MAX_DEPTH operators and ``not``
    (a chain is no longer than that), at most MAX_NESTING parentheses, and no long number.
    Most files pass, and then the token-by-token scan is not needed."""
    if "\\" in text or _LONG_NUMBER.search(text):
        return False  # a continued line is one line over several: the full scan counts it
    for line in text.split("\n"):
        operators = line.count("+") + line.count("-") + line.count("*") + line.count("/") + \
            line.count("^") + line.count("not")
        if operators > MAX_DEPTH or line.count("(") > MAX_NESTING:
            return False
    return True


def prescan(text: str, path: str) -> None:
    """Refuse, with one diagnostic, text past a bound the parser would only find slowly.

    Each chain counted here (``a + b + ...``, ``not not ...``, ``- - ...``) is at least as
    deep in the syntax tree as it is long, so a refusal here is one the exact depth check
    after parsing would make too; mixed chains are left to that check.
    """
    if _within_bounds(text):
        return
    line, line_start = 1, 0
    scan = _Scan()
    for match in _TOKEN.finditer(text):
        kind = match.lastgroup or ""
        if kind in ("newline", "continued"):
            if kind == "newline":
                scan.newline()
            line, line_start = line + 1, match.end()
            continue
        if kind == "comment":
            continue
        value = match.group()
        problem = scan.token(kind, value)
        if problem is not None:
            column = match.start() - line_start + 1
            raise RuleBaseError([Diagnostic(path, line, column, line, column + len(value),
                                            problem[0], problem[1])], text)
