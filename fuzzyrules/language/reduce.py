"""Rule text -> nodes in one pass: lark's LALR tables and contextual lexer drive the parse, and
each reduction builds the project's node at once, so no parse tree is kept.

lark's own tree building (a `Tree` per reduction, positions propagated by walking each node's
children, then a `Transformer` pass) cost about two thirds of a load and held the whole tree
in memory: 1.8 GB for 8,000 rules of 95-term sums. Here a node's span is computed the way
lark's ``propagate_positions`` computes it (from the first and last child that takes up text,
parentheses and line ends included), and its height in lark's tree is counted, so the depth
limit refuses exactly what it refused before.

A reduction is given to the method ``build(name)`` returns, with its span and the children
lark's tree would have had (anonymous tokens dropped, ``_rule`` contents spliced in, None
for a missing ``[optional]``). A ``?rule`` with one child passes it through unchanged.

Errors are not said here: on any syntax error, or a statement deeper than the limit, `reduce`
returns the problem's kind and the caller reparses with lark's tree parser, whose exception
and tree are what the diagnostics are made from.
"""

from __future__ import annotations

import functools
import operator
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from lark import Lark, Token, Tree
from lark.parse_tree_builder import maybe_create_child_filter
from lark.parsers.lalr_analysis import Shift

from ..errors import Span

__all__ = ["Deep", "Reduced", "SyntaxProblem", "reduce"]

Build = Callable[[str], Callable[[Span, list[Any]], Any]]

# A value's extent on the stack: line, column, start offset, end line, end column, end offset
# of the text it covers (parentheses included), and its height in lark's tree; None when it
# covers no text (an empty repetition).
_Extent = tuple[int, int, int, int, int, int, int]


@dataclass(frozen=True)
class Reduced:
    """The start rule's children: the statements as nodes."""

    statements: list[Any]


@dataclass(frozen=True)
class SyntaxProblem:
    """The text does not parse: lark's tree parser says where and why."""


@dataclass(frozen=True)
class Deep:
    """A statement's tree is deeper than the limit: its line, column and text offsets."""

    line: int
    column: int
    start: int
    end: int


class _Spliced:
    """The children of a ``_rule``, which lark splices into its parent (``.children``)."""

    __slots__ = ("children",)

    def __init__(self, children: list[Any]) -> None:
        self.children = children


@dataclass(frozen=True)
class _Rule:
    size: int
    name: str
    kind: str  # "node", "expand" (a `?rule`: one child passes through), "splice" (a `_rule`)
    keep: Callable[[list[Any]], list[Any]]  # lark's child filter
    picks: tuple[int, ...] | None  # the children kept, when that is all the filter does
    statement: bool
    origin: str
    unit: bool  # `?a: b`, one symbol kept as it is
    fast: bool  # a node from children picked by position: the case `reduce` makes itself


_height = operator.itemgetter(6)
_new = object.__new__
_SET_PATH, _SET_LINE, _SET_COLUMN, _SET_END_LINE, _SET_END_COLUMN = (
    Span.__dict__[name].__set__ for name in ("path", "line", "column", "end_line", "end_column"))


def _span(path: str, line: int, column: int, end_line: int, end_column: int) -> Span:
    """``Span(path, line, column, end_line, end_column)`` at half the cost: its slots filled
    directly, not through the frozen dataclass's ``__init__``. Every node has one, so on a
    long file this was a tenth of the parse."""
    span = _new(Span)
    _SET_PATH(span, path)
    _SET_LINE(span, line)
    _SET_COLUMN(span, column)
    _SET_END_LINE(span, end_line)
    _SET_END_COLUMN(span, end_column)
    return span


def _identity(children: list[Any]) -> list[Any]:
    return children


@functools.cache
def _rules(lark: Lark, statements: frozenset[str]) -> dict[Any, _Rule]:
    """Each grammar rule as what a reduction by it does, from lark's own rule options."""
    table = {}
    for rule in lark.rules:
        options = rule.options
        name = rule.alias or options.template_source or rule.origin.name
        keep = maybe_create_child_filter(
            rule.expansion, options.keep_all_tokens, False,
            list(options.empty_indices) if lark.options.maybe_placeholders else [])
        kind = "splice" if rule.origin.name.startswith("_") else \
            "expand" if options.expand1 and not rule.alias else "node"
        size = len(rule.expansion)
        picks = _picks(rule, lark.options.maybe_placeholders)
        table[rule] = _Rule(size, name, kind, keep(_identity) if keep is not None else _identity,
                            picks, name in statements, rule.origin.name,
                            kind == "expand" and size == 1 and keep is None,
                            kind == "node" and size > 0 and picks is not None)
    return table


def _picks(rule: Any, placeholders: bool) -> tuple[int, ...] | None:
    """The positions of the children lark's filter keeps, when it only drops tokens (no
    ``_rule`` spliced in, no None for a missing ``[optional]``): a plain pick, cheaper than
    the filter's loop. None when the filter does more."""
    if placeholders and any(rule.options.empty_indices):
        return None
    picks = []
    for index, symbol in enumerate(rule.expansion):
        if not symbol.is_term and symbol.name.startswith("_"):
            return None
        if rule.options.keep_all_tokens or not (symbol.is_term and symbol.filter_out):
            picks.append(index)
    return tuple(picks)


@dataclass(frozen=True)
class _Scanner:
    """A lark lexer's compiled form: its terminals as regular expressions, in lark's order,
    and its callbacks (keywords told from names, backquotes dropped)."""

    patterns: tuple[Any, ...]
    callbacks: dict[str, Callable[[Token], Token]]


def _scanner(lexer: Any) -> _Scanner:
    return _Scanner(tuple(lexer.scanner._mres), dict(lexer.callback))


class _Lexers:
    """The contextual lexer, read with one regular expression: every terminal (lark's root
    lexer) is tried first, and only when what it finds is not a terminal the parser's state
    accepts is that state's own lexer compiled and tried. Both try terminals in the same
    order, so a match the state accepts is the one the state's lexer would find; a fresh
    process compiles a few expressions instead of one per state."""

    def __init__(self, lark: Lark) -> None:
        contextual = lark.parser.lexer
        self.lexers = contextual.lexers
        self.root = _scanner(contextual.root_lexer)
        self.newlines = frozenset(contextual.root_lexer.newline_types)
        self.ignore = frozenset(contextual.root_lexer.ignore_types)
        self.accepted: dict[int, frozenset[str]] = {}
        self.states: dict[int, _Scanner] = {}

    def accepts(self, state: int) -> frozenset[str]:
        found = self.accepted.get(state)
        if found is None:
            found = self.accepted[state] = frozenset(t.name for t in self.lexers[state].terminals)
        return found

    def scanner(self, state: int) -> _Scanner:
        found = self.states.get(state)
        if found is None:
            found = self.states[state] = _scanner(self.lexers[state])
        return found


class _Actions(dict[int, dict[str, Any]]):
    """lark's parse table, a state's row made on first use: each terminal's next state (a
    shift) or `_Rule` (a reduction; lark's rule objects hash by a Python method)."""

    def __init__(self, lark: Lark, rules: dict[Any, _Rule]) -> None:
        super().__init__()
        self.table = lark.parser.parser.parser.parse_table.states
        self.rules = rules
        self.gotos: dict[int, dict[str, int]] = {}
        self.chains: dict[tuple[int, int, str], int] = {}

    def __missing__(self, state: int) -> dict[str, Any]:
        row = self.table[state]
        self[state] = {kind: arg if action is Shift else self.rules[arg]
                       for kind, (action, arg) in row.items()}
        self.gotos[state] = {kind: arg for kind, (action, arg) in row.items()
                             if action is Shift}
        return self[state]

    def units(self, below: int, top: int, kind: str) -> int:
        """The state after every unit reduction (`?a: b`) due on ``kind`` from ``top`` over
        ``below``: a chain like product -> sum, taken once per pair of states."""
        key = (below, top, kind)
        found = self.chains.get(key)
        if found is None:
            found = top
            rule = self[found].get(kind)
            while isinstance(rule, _Rule) and rule.unit:
                found = self.gotos[below][rule.origin]
                rule = self[found].get(kind)
            self.chains[key] = found
        return found


@functools.cache
def _tables(lark: Lark, statements: frozenset[str]) -> tuple[_Actions, _Lexers]:
    return _Actions(lark, _rules(lark, statements)), _Lexers(lark)


@functools.cache
def _kept_terminals(lark: Lark) -> frozenset[str]:
    """The terminals some rule keeps as a child; the others only need their extent."""
    return frozenset(sym.name for rule in lark.rules for sym in rule.expansion
                     if sym.is_term and (rule.options.keep_all_tokens
                                            or not getattr(sym, "filter_out", False)))


def _match(scanner: _Scanner, text: str, pos: int) -> Any:
    for pattern in scanner.patterns:
        match = pattern.match(text, pos)
        if match:
            return match
    return None


def _called(callback: Callable[[Token], Token], kind: str, value: str) -> tuple[str, str]:
    """What a lexer callback makes of a token: its terminal and text. lark's callbacks here
    read only the token's text (a keyword told from a name, backquotes dropped), so within
    one scanner the same text always gets the same answer, which is remembered."""
    token = callback(Token(kind, value))
    return token.type, token.value


def reduce(lark: Lark, text: str, path: str, build: Build, statements: frozenset[str],
           max_depth: int) -> Reduced | SyntaxProblem | Deep:
    """Parse ``text`` with ``lark``'s tables and lexers, building nodes with ``build``.
    ``statements`` names the rules whose nodes sit at depth 2 (under the start rule), where a
    tree deeper than ``max_depth`` is noticed."""
    actions, lexers = _tables(lark, statements)
    methods = {rule.name: build(rule.name) for rule in actions.rules.values()}
    gotos, chains = actions.gotos, actions.chains
    root, newlines, ignore, accepted = lexers.root, lexers.newlines, lexers.ignore, lexers.accepted
    root_match = root.patterns[0].match if len(root.patterns) == 1 else \
        functools.partial(_match, root)
    kept = _kept_terminals(lark)
    told: dict[tuple[int, str, str], tuple[str, str]] = {}  # a callback's answers, this text
    new_token, make_span = str.__new__, _span
    table = lark.parser.parser.parser.parse_table
    end = table.end_states["start"]
    state_stack = [table.start_states["start"]]
    values: list[Any] = []
    extents: list[Any] = []  # each an `_Extent` or None; the fast path reads them unchecked
    span: _Extent | None
    deep: Deep | None = None
    pos, line, line_start, size = 0, 1, 0, len(text)
    while True:
        token: Token | None = None
        kind = "$END"
        while pos < size:  # the next token, as lark's lexer for this state reads it
            state = state_stack[-1]
            scanner = root
            while True:
                match = root_match(text, pos) if scanner is root else _match(scanner, text, pos)
                if match is None:
                    return SyntaxProblem()
                value, kind = match.group(0), match.lastgroup
                end_line, end_start = line, line_start
                if kind in newlines:
                    count = value.count("\n")
                    if count:
                        end_line += count
                        end_start = pos + value.rindex("\n") + 1
                end_pos = pos + len(value)
                callback = scanner.callbacks.get(kind)
                if callback is not None:
                    key = (id(scanner), kind, value)
                    called = told.get(key)
                    if called is None:
                        called = told[key] = _called(callback, kind, value)
                    kind, value = called
                if scanner is root and kind not in (accepted.get(state)
                                                    or lexers.accepts(state)):
                    scanner = lexers.scanner(state)
                    continue
                if kind in kept:  # lark's Token, made without its constructor's layers
                    token = new_token(Token, value)
                    token.type, token.value, token.start_pos, token.end_pos = \
                        kind, value, pos, end_pos
                    token.line, token.column, token.end_line, token.end_column = \
                        line, pos - line_start + 1, end_line, end_pos - end_start + 1
                break
            if kind in ignore:
                pos, line, line_start = end_pos, end_line, end_start
                kind, token = "$END", None
                continue
            extent = (line, pos - line_start + 1, pos, end_line, end_pos - end_start + 1,
                      end_pos, 0)
            pos, line, line_start = end_pos, end_line, end_start
            break
        while True:
            rule = actions[state_stack[-1]].get(kind)
            if rule is None:
                return SyntaxProblem()
            if type(rule) is int:  # a shift
                if kind == "$END":
                    return SyntaxProblem()
                state_stack.append(rule)
                values.append(token)
                extents.append(extent)
                break
            if rule.unit:  # `?a: b`: the value and its extent stay, only the state changes
                below, top = state_stack[-2], state_stack[-1]
                found = chains.get((below, top, kind))
                state_stack[-1] = found if found is not None else actions.units(below, top, kind)
                continue
            arity = rule.size
            if arity:
                raw, spans = values[-arity:], extents[-arity:]
                del values[-arity:], extents[-arity:], state_stack[-arity:]
            else:
                raw, spans = [], []
            if rule.fast and None not in spans:  # most reductions: a node over located text
                first, last = spans[0], spans[-1]
                picks = rule.picks
                node = methods[rule.name](
                    make_span(path, first[0], first[1], last[3], last[4]),
                    raw if len(picks) == arity else [raw[index] for index in picks])
                span = (first[0], first[1], first[2], last[3], last[4], last[5],
                        (max(map(_height, spans)) if arity > 1 else first[6]) + 1)
            else:
                node, span = _reduce(rule, raw, spans, methods, path)
            if rule.statement and span is not None and span[6] >= max_depth:
                deep = Deep(span[0], span[1], span[2], span[5])
            state_stack.append(gotos[state_stack[-1]][rule.origin])
            values.append(node)
            extents.append(span)
            if kind == "$END" and state_stack[-1] == end:
                if deep is not None:
                    return deep
                return Reduced(node.children if isinstance(node, Tree) else list(node))


def _reduce(rule: _Rule, raw: list[Any], spans: list[_Extent | None],
            methods: dict[str, Callable[[Span, list[Any]], Any]],
            path: str) -> tuple[Any, _Extent | None]:
    """One rule's node and extent from the children popped off the stacks, in every case
    (a ``_rule`` spliced, a ``?rule`` passing its child through, children covering no text);
    the loop in `reduce` makes the common node itself."""
    size = rule.size
    located = [span for span in spans if span is not None]
    first, last = (located[0], located[-1]) if located else (None, None)
    height = max([span[6] for span in located], default=0)
    picks = rule.picks
    if picks is None:
        children = rule.keep(raw)
    elif len(picks) == size:
        children = raw
    else:
        children = [raw[index] for index in picks]
    if rule.kind == "splice":
        extent = None if first is None or last is None else \
            (first[0], first[1], first[2], last[3], last[4], last[5], height)
        return _Spliced(children), extent
    if rule.kind == "expand" and len(children) == 1:
        child = children[0]
        if isinstance(child, Token):  # its own extent: lark gives tokens no container
            return child, next(span for item, span in zip(raw, spans, strict=True)
                               if item is child)
        if first is None or last is None:
            return child, None
        return child, (first[0], first[1], first[2], last[3], last[4], last[5], height)
    method = methods[rule.name]
    if first is None or last is None:
        return method(Span(path, 1, 1, 1, 2), children), None
    node = method(Span(path, first[0], first[1], last[3], last[4]), children)
    return node, (first[0], first[1], first[2], last[3], last[4], last[5], height + 1)
