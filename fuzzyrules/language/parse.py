"""Rule text -> syntax tree, with a position on every node and syntax errors said in words."""

from __future__ import annotations

import contextlib
import functools
import gc
import re
from collections.abc import Callable, Iterable, Iterator
from typing import Any

from lark import Token, Tree
from lark.exceptions import UnexpectedCharacters, UnexpectedEOF, UnexpectedInput, UnexpectedToken

from .. import model as m
from ..errors import Diagnostic, RuleBaseError, Span
from ..limits import MAX_DEPTH, MAX_NESTING, MAX_SOURCE_CHARS, line_breaks, prescan
from . import tree as t
from .grammar import parser, quoted
from .keywords import COVERAGE, statement_starts
from .reduce import Deep, Reduced, SyntaxProblem, reduce

__all__ = ["MAX_NESTING", "MAX_SOURCE_CHARS", "no_cycle_collection", "parse"]


def parse(text: str, path: str = "<string>") -> t.Document:
    """Parse rule text into a `tree.Document`; raise `RuleBaseError` (FR0xx) on bad syntax.

    A lone CR ends a line as LF and CR LF do; the document keeps the text with each lone CR
    made LF, so its lines are the parser's lines.
    """
    text = line_breaks(text)
    if len(text) > MAX_SOURCE_CHARS:
        raise RuleBaseError([Diagnostic(path, 1, 1, 1, 2, "FR005",
                                        f"file too large: {len(text):,} characters, "
                                        f"the limit is {MAX_SOURCE_CHARS:,}")], text)
    prescan(text, path)
    padded = text if text.endswith("\n") else text + "\n"
    with no_cycle_collection():
        result = reduce(parser(), padded, path, _Builder(path).method, _STATEMENTS, MAX_DEPTH)
    if isinstance(result, SyntaxProblem):
        _refuse_tree(padded, text, path)
    elif isinstance(result, Deep):
        # Only the deep statement is reparsed, where it stands: blank lines and spaces before it.
        before = "\n" * (result.line - 1) + " " * (result.column - 1)
        _refuse_tree(before + padded[result.start:result.end], text, path)
        _refuse_tree(padded, text, path)
    if not isinstance(result, Reduced):
        raise AssertionError("the tree parser accepted what the reducing parser refused")
    return t.Document(path, text, tuple(result.statements), tuple(_comments(text)))


# The rules of the grammar's `_statement`: their nodes sit right under the start rule.
_STATEMENTS = frozenset({
    "system_decl", "const_decl", "terms_decl", "input_shared", "input_inline", "input_bare",
    "output_decl", "output_inline", "setting", "rule_decl", "table_decl", "domain_decl",
    "expect_decl", "expect_monotone", "expect_fires", "block_decl"})


@contextlib.contextmanager
def no_cycle_collection() -> Iterator[None]:
    """The cycle collector paused while a rule base is read: its nodes form no cycles, and on
    a large file the collector's passes over the growing tree cost a third of the parse and
    grew faster than the file (resolving 8,000 rules took 28x the time of 1,000)."""
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()


def _refuse_tree(padded: str, text: str, path: str) -> None:
    """Parse with lark's tree parser, which raises the diagnostic: the syntax error it meets,
    or the first node past the depth limit."""
    try:
        parsed = parser().parse(padded)
    except UnexpectedInput as exc:
        raise RuleBaseError([_syntax_diagnostic(exc, text, path)], text) from None
    _check_depth(parsed, text, path)


def _check_depth(parsed: Tree[Token], text: str, path: str) -> None:
    """Refuse trees deeper than MAX_DEPTH before anything walks them recursively."""
    stack = [(parsed, 1)]
    while stack:
        node, depth = stack.pop()
        if depth > MAX_DEPTH:
            line, column = node.meta.line, node.meta.column
            raise RuleBaseError([Diagnostic(path, line, column, line, column + 1, "FR006",
                                            f"expression nested deeper than {MAX_DEPTH} "
                                            "levels")], text)
        stack.extend((child, depth + 1) for child in node.children if isinstance(child, Tree))


def _comments(text: str) -> Iterable[t.Comment]:
    # '#' means nothing else in the language, so every '#' starts a comment.
    for lineno, line in enumerate(text.split("\n"), start=1):
        index = line.find("#")
        if index >= 0:
            yield t.Comment(line[index:].rstrip(), lineno, index + 1,
                            own_line=not line[:index].strip())


# --- syntax errors in words --------------------------------------------------------------

_WORDS = {
    "NAME": "a name",
    "NUMBER": "a number",
    "_NL": "end of line",
    "$END": "end of file",
    "SETTING_KEY": "'and' or 'or'",
    "UNIT": "'deg'",
    "NOT": "'not'",
}


@functools.cache
def _terminal_words() -> dict[str, str]:
    words = dict(_WORDS)
    for terminal in parser().terminals:
        if terminal.name not in words and terminal.pattern.type == "str":
            words[terminal.name] = f"'{terminal.pattern.value}'"
    return words


def _expected_words(expected: Iterable[str]) -> str:
    names = set(expected)
    if len(names & statement_starts()) >= 4:
        return ("a statement (system, const, terms, input, output, and =, or =, rule, if, "
                "table, block, domain, expect)")
    words = sorted({_terminal_words().get(n, n.lower()) for n in names})
    if len(words) > 8:
        words = [*words[:7], "..."]
    return words[0] if len(words) == 1 else ", ".join(words[:-1]) + " or " + words[-1]


def _found_words(token: Token) -> str:
    if token.type == "$END":
        return "end of file"
    if token.type == "_NL":
        return "end of line"
    if token.type == "NAME":
        return f"name '{token.value}'"
    if token.type == "NUMBER":
        return f"number {token.value}"
    return f"'{token.value}'"


def _end_of(text: str) -> tuple[int, int]:
    lines = text.rstrip("\n").split("\n")
    return len(lines), len(lines[-1]) + 1


def _syntax_diagnostic(exc: UnexpectedInput, text: str, path: str) -> Diagnostic:
    if isinstance(exc, UnexpectedCharacters):
        pos = exc.pos_in_stream or 0
        char = text[pos] if pos < len(text) else ""
        shown = repr(char) if char.isprintable() and char != "'" else f"U+{ord(char):04X}"
        return Diagnostic(path, exc.line, exc.column, exc.line, exc.column + 1, "FR002",
                          f"unexpected character {shown}")
    if isinstance(exc, UnexpectedToken):
        token = exc.token
        likely = _missing_then(exc, text, path) or _missing_colon(exc, text, path)
        if likely is not None:
            return likely
        # `accepts` is every token the parser state allows once pending reductions are made;
        # `expected` is only what it could shift right now.
        expected = _expected_words(exc.accepts or exc.expected)
        if token.type == "$END" or not token.line or token.line < 1:
            line, col = _end_of(text)
            return Diagnostic(path, line, col, line, col + 1, "FR003",
                              f"expected {expected}, found end of file")
        if token.type == "_NL":
            line, col = token.line, token.column
            return Diagnostic(path, line, col, line, col + 1, "FR001",
                              f"expected {expected}, found end of line")
        end_col = token.end_column if token.end_line == token.line else token.column + 1
        return Diagnostic(path, token.line, token.column, token.line, end_col, "FR001",
                          f"expected {expected}, found {_found_words(token)}")
    if isinstance(exc, UnexpectedEOF):
        line, col = _end_of(text)
        return Diagnostic(path, line, col, line, col + 1, "FR003",
                          f"expected {_expected_words(exc.expected)}, found end of file")
    line, col = max(getattr(exc, "line", 1), 1), max(getattr(exc, "column", 1), 1)
    return Diagnostic(path, line, col, line, col + 1, "FR001", "invalid syntax")


# A consequent's output and its `=` or `is`, after a term (so not the `if x is` that opens).
_CONSEQUENT = re.compile(r"(?<=\w)\s+([A-Za-z_]\w*)\s*(?:=|\bis\b)")
_BLOCK_HEAD = re.compile(r"\s*(?:input|output|terms)\b")
_TERM_LINE = re.compile(r"\s+[A-Za-z_]\w*\s*=")


def _missing_then(exc: UnexpectedToken, text: str, path: str) -> Diagnostic | None:
    """``if food is poor tip = 5``: the parser reads ``poor tip`` as a hedge and a term and
    stops at ``=``; the word to point at is the output, where ``then`` belongs."""
    token = exc.token
    if "THEN" not in (exc.accepts or exc.expected) or token.type not in ("EQUAL", "_NL") \
            or not token.line:
        return None
    line = text.split("\n")[token.line - 1][:token.column if token.type == "EQUAL" else None]
    found = list(_CONSEQUENT.finditer(line))
    if len(found) < 2 and token.type == "_NL":  # the only `x is` is the one after `if`
        return None
    if not found:
        return None
    start, end = found[-1].span(1)
    return Diagnostic(path, token.line, start + 1, token.line, end + 1, "FR001",
                      f"expected 'then' before '{found[-1][1]}'")


def _missing_colon(exc: UnexpectedToken, text: str, path: str) -> Diagnostic | None:
    """``input x on [0, 10]`` then indented terms: the declaration was complete without a
    ``:``, so the parser stops at the first term; the missing ``:`` is on the line above."""
    token = exc.token
    if token.type != "NAME" or not token.line or token.line < 2:
        return None
    lines = text.split("\n")
    if not _TERM_LINE.match(lines[token.line - 1]):
        return None
    above = next((n for n in range(token.line - 1, 0, -1)
                  if lines[n - 1].split("#", 1)[0].strip()), None)
    if above is None:
        return None
    code = lines[above - 1].split("#", 1)[0].rstrip()
    if not _BLOCK_HEAD.match(code) or code.endswith(":"):
        return None
    end = len(code) + 1
    return Diagnostic(path, above, end, above, end + 1, "FR001",
                      "expected ':' at the end of the line, to begin the terms indented "
                      "below it")


# --- tree building -----------------------------------------------------------------------


def _tree(rule: str, span: Span, children: list[Any]) -> Tree[Any]:
    return Tree(rule, children)


class _Builder:
    """Builds `tree` and `model` nodes only, one per reduction of the parser (`reduce`); all
    meaning is checked later, in `resolve`. A method is named after its grammar rule (or the
    rule's alias) and is given the node's span and its children."""

    def __init__(self, path: str) -> None:
        self.path = path

    def method(self, rule: str) -> Callable[[Span, list[Any]], Any]:
        """The method that builds a node of ``rule``; a plain `Tree` for a rule with none."""
        found = getattr(self, rule, None) if not rule.startswith("_") else None
        if found is None:
            return functools.partial(_tree, rule)
        return found  # type: ignore[no-any-return]

    def _tok(self, token: Token) -> Span:
        return Span(self.path, token.line or 1, token.column or 1,
                    token.end_line or token.line or 1, token.end_column or (token.column or 1) + 1)

    def _ident(self, token: Token) -> t.Ident:
        return t.Ident(str(token), self._tok(token), token.type == "NAME" and quoted(token))

    # statements
    def system_decl(self, span: Span, c: list[Any]) -> t.SystemDecl:
        return t.SystemDecl(self._ident(c[0]), span)

    def const_decl(self, span: Span, c: list[Any]) -> t.ConstDecl:
        return t.ConstDecl(self._ident(c[0]), c[1], span)

    def terms_decl(self, span: Span, c: list[Any]) -> t.TermsDecl:
        return t.TermsDecl(self._ident(c[0]), c[1], tuple(c[2]), span)

    def term_defs(self, span: Span, c: list[Any]) -> list[t.TermDef]:
        return list(c)

    def term_def(self, span: Span, c: list[Any]) -> t.TermDef:
        args = tuple(c[2]) if c[2] is not None else ()
        return t.TermDef(self._ident(c[0]), self._ident(c[1]), args, span)

    def family_args(self, span: Span, c: list[Any]) -> list[m.Expr]:
        return list(c)

    def point(self, span: Span, c: list[Any]) -> m.Point:
        return m.Point(c[0], c[1], span)

    def universe(self, span: Span, c: list[Any]) -> t.UniverseDecl:
        return t.UniverseDecl(c[0], c[1], span)

    def input_shared(self, span: Span, c: list[Any]) -> t.InputDecl:
        names, set_name, options = c
        return t.InputDecl(tuple(names), self._ident(set_name), None, tuple(options), (),
                           span)

    def input_inline(self, span: Span, c: list[Any]) -> t.InputDecl:
        names, universe, options, terms = c
        return t.InputDecl(tuple(names), None, universe, tuple(options), tuple(terms),
                           span)

    def input_bare(self, span: Span, c: list[Any]) -> t.InputDecl:
        names, universe, options = c
        return t.InputDecl(tuple(names), None, universe, tuple(options), (), span)

    def output_decl(self, span: Span, c: list[Any]) -> t.OutputDecl:
        names, universe, defuzzifier, options = c
        return t.OutputDecl(tuple(names), universe, self._ident(defuzzifier), tuple(options),
                            span)

    def output_inline(self, span: Span, c: list[Any]) -> t.OutputDecl:
        names, universe, defuzzifier, options, terms = c
        return t.OutputDecl(tuple(names), universe, self._ident(defuzzifier), tuple(options),
                            span, tuple(terms))

    def names(self, span: Span, c: list[t.Declared]) -> list[t.Declared]:
        return list(c)

    def declared(self, span: Span, c: list[Any]) -> t.Declared:
        shape = tuple(x for x in c[1:] if x is not None)
        return t.Declared(self._ident(c[0]), shape, span)

    def options(self, span: Span, c: list[t.Option]) -> list[t.Option]:
        return list(c)

    def option(self, span: Span, c: list[Any]) -> t.Option:
        return t.Option(self._ident(c[0]), c[1], span)

    def setting(self, span: Span, c: list[Token]) -> t.SettingDecl:
        return t.SettingDecl(self._ident(c[0]), self._ident(c[1]), span)

    def rule_decl(self, span: Span, c: list[Any]) -> t.RuleDecl:
        rule_id, antecedent, consequents, weight = c
        return t.RuleDecl(rule_id, antecedent, tuple(consequents), weight, span)

    def rule_id(self, span: Span, c: list[Token | None]) -> t.Ident:
        first, *index = [tok for tok in c if tok is not None]
        name = f"{first}[{','.join(str(i) for i in index)}]" if index else str(first)
        return t.Ident(name, span)

    def weight(self, span: Span, c: list[Any]) -> m.Expr:
        return c[0]  # type: ignore[no-any-return]

    # antecedents
    def disjunction(self, span: Span, c: list[m.Antecedent]) -> m.Or:
        return m.Or(tuple(c), span)

    def conjunction(self, span: Span, c: list[m.Antecedent]) -> m.And:
        return m.And(tuple(c), span)

    def negated(self, span: Span, c: list[Any]) -> m.Not:
        operand = next(x for x in c if not isinstance(x, Token))
        return m.Not(operand, span)

    def proposition(self, span: Span, c: list[Any]) -> m.Proposition:
        ref, *modifiers, term = c
        name, indices = (ref.name, ref.indices) if isinstance(ref, m.Indexed) else (ref.name, ())
        return m.Proposition(
            name, str(term), tuple(str(h) for h in modifiers), span,
            variable_span=ref.span, term_span=self._tok(term),
            hedge_spans=tuple(self._tok(h) for h in modifiers), indices=indices,
        )

    def modifier(self, span: Span, c: list[Token]) -> Token:
        return c[0]

    def power_modifier(self, span: Span, c: list[Token | None]) -> Token:
        """``power(3)``, ``power(1/3)``: one hedge token spelled as written, its span the
        whole call (resolution checks the word and the exponent)."""
        word, numerator, denominator = c
        assert word is not None and numerator is not None
        text = f"{word}({numerator}" + (f"/{denominator})" if denominator else ")")
        return Token("NAME", text, line=span.line, column=span.column, end_line=span.end_line,
                     end_column=span.end_column)

    # consequents
    def consequents(self, span: Span, c: list[t.ConsequentDecl]) -> list[t.ConsequentDecl]:
        return list(c)

    def assign_expr(self, span: Span, c: list[Any]) -> t.ConsequentDecl:
        return t.ConsequentDecl(self._ident(c[0]), c[1], None, span)

    def assign_term(self, span: Span, c: list[Any]) -> t.ConsequentDecl:
        output, *hedges, term = c
        return t.ConsequentDecl(self._ident(output), None, self._ident(term), span,
                                tuple(self._ident(h) for h in hedges))

    def block_decl(self, span: Span, c: list[Any]) -> t.BlockDecl:
        name, *settings = c
        return t.BlockDecl(self._ident(name), tuple(x for x in settings if x is not None),
                           span)

    def block_setting(self, span: Span, c: list[Token]) -> t.SettingDecl:
        return t.SettingDecl(self._ident(c[0]), self._ident(c[1]), span)

    # expressions
    def number(self, span: Span, c: list[Token]) -> m.Num:
        return m.Num(float(c[0]), str(c[0]), span)

    def name(self, span: Span, c: list[Token]) -> m.Name:
        return m.Name(str(c[0]), span)

    def indexed(self, span: Span, c: list[Any]) -> m.Indexed:
        return m.Indexed(str(c[0]), tuple(c[1:]), span)

    def keyword(self, span: Span, c: list[Any]) -> m.Keyword:
        return m.Keyword(c[0], c[1], span)

    # tables, domains, expectations
    def table_decl(self, span: Span, c: list[Any]) -> t.TableDecl:
        name, *rest = c
        weight = rest.pop()
        rows = rest.pop()
        output = rest.pop()
        antecedent = rest.pop()
        labels = rest.pop()
        return t.TableDecl(self._ident(name), tuple(self._ident(i) for i in rest), labels,
                           antecedent, self._ident(output), tuple(rows), weight,
                           span)

    def labels(self, span: Span, c: list[Token]) -> t.Ident:
        return self._ident(c[0])

    def table_rows(self, span: Span, c: list[Any]) -> list[tuple[t.TableCell, ...]]:
        return list(c)

    def table_row(self, span: Span, c: list[t.TableCell]) -> tuple[t.TableCell, ...]:
        return tuple(c)

    def table_cell(self, span: Span, c: list[Token]) -> t.TableCell:
        token = c[0]
        span = self._tok(token)
        value: m.Expr = (m.Name(str(token), span) if token.type == "NAME"
                         else m.Num(float(token), str(token), span))
        return t.TableCell(value, span)

    def domain_decl(self, span: Span, c: list[Any]) -> t.DomainDecl:
        kind, *members = c
        partial = members[-1] is not None and isinstance(members[-1], Token) \
            and members[-1].type == "ELLIPSIS"
        names = tuple(self._ident(x) for x in members if isinstance(x, Token)
                      and x.type == "NAME")
        return t.DomainDecl(self._ident(kind), names, partial, span)

    def expect_decl(self, span: Span, c: list[Any]) -> t.ExpectDecl:
        tolerance = c[-1]
        items = c[:-1]
        operands = tuple(x for x in items if not (isinstance(x, Token) and x.type == "COMPARE"))
        operators = tuple(str(x) for x in items if isinstance(x, Token) and x.type == "COMPARE")
        return t.ExpectDecl(operands, operators, tolerance, span)

    def expect_monotone(self, span: Span, c: list[Any]) -> t.MonotoneDecl:
        output, direction, ref, tolerance = c
        return t.MonotoneDecl(self._ident(output), direction == "increasing", ref, tolerance,
                              span)

    def direction(self, span: Span, c: list[Token]) -> str:
        return str(c[0])

    def expect_fires(self, span: Span, c: list[Any]) -> t.ExpectDecl:
        return t.ExpectDecl((m.Name(COVERAGE, span), m.Num(0.0, "0", span)), (">",), None, span,
                            spelling="fires")

    def tolerance(self, span: Span, c: list[Any]) -> m.Expr:
        return c[0]  # type: ignore[no-any-return]

    def call(self, span: Span, c: list[Any]) -> m.Call:
        args = tuple(x for x in c[1:] if x is not None)
        return m.Call(str(c[0]), args, span)

    def unit(self, span: Span, c: list[Any]) -> m.Unit:
        return m.Unit(c[0], "deg", span)

    def neg(self, span: Span, c: list[Any]) -> m.Unary:
        return m.Unary("-", c[0], span)

    def pos(self, span: Span, c: list[Any]) -> m.Unary:
        return m.Unary("+", c[0], span)

    # one constructor call each: a long sum makes one of these per term
    def add(self, span: Span, c: list[Any]) -> m.Binary:
        return m.Binary("+", c[0], c[1], span)

    def sub(self, span: Span, c: list[Any]) -> m.Binary:
        return m.Binary("-", c[0], c[1], span)

    def mul(self, span: Span, c: list[Any]) -> m.Binary:
        return m.Binary("*", c[0], c[1], span)

    def div(self, span: Span, c: list[Any]) -> m.Binary:
        return m.Binary("/", c[0], c[1], span)

    def pow(self, span: Span, c: list[Any]) -> m.Binary:
        return m.Binary("^", c[0], c[1], span)
