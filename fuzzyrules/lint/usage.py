"""Lint checks of declarations: what is never used, and rule ids used twice."""

from __future__ import annotations

import itertools
from collections.abc import Iterator
from typing import Any

from .. import model as m
from ..codes import CODES
from ..errors import Severity, Span
from ..language import tree as t
from ..language.printer import format_number
from ..rule_base import RuleBase
from .check import Finding, LintContext, check, noqa_codes

__all__ = ["duplicate_rule_id", "output_never_assigned", "unused_constant", "unused_input",
           "unused_term", "unused_term_set"]


# --- what is used ------------------------------------------------------------------------


def _read_inputs(rb: RuleBase) -> set[str]:
    """Inputs that a condition tests or a consequent reads (a formula that indexes an input
    array counts as reading all of it)."""
    used = {p.variable for r in rb.rules for p in m.propositions(r.antecedent)}
    for a in (a for r in rb.rules for a in r.consequents):
        if a.value is not None:
            used.update(name for name, _ in a.value.coefficients)
        elif a.expr is not None:
            names = set(_names(a.expr))
            used.update(v.name for v in rb.inputs if v.name in names or v.array in names)
    return used


def _elements(rb: RuleBase, declared: t.Declared) -> list[str]:
    """The scalar inputs one declared name stands for: itself, or an array's elements."""
    name = declared.name.name
    return [v.name for v in rb.inputs if v.array == name] if declared.shape else [name]


@check("FR120", "unused-input", severity=Severity.WARNING)
def unused_input(ctx: LintContext) -> Iterator[Finding]:
    """An input (or an input array, none of whose elements is used) that no rule's condition
    tests and no consequent reads.

    Every caller must still supply it, and it usually means a rule was forgotten or the input
    was renamed. Write the rules that use it, or remove its declaration.
    """
    used = _read_inputs(ctx.rb)
    declarations = (d for s in ctx.doc.statements if isinstance(s, t.InputDecl) for d in s.names)
    for declared in declarations:
        if not used.intersection(_elements(ctx.rb, declared)):
            kind = "input array" if declared.shape else "input"
            name = declared.name
            yield Finding(name.span, f"unused {kind} '{name.name}': no rule reads it")


def _term_owners(ctx: LintContext) -> Iterator[tuple[str, tuple[t.TermDef, ...], list[str],
                                                     list[str]]]:
    """Each place terms are defined: its description, the definitions, the inputs and the
    outputs that use them."""
    rb = ctx.rb
    for s in ctx.doc.statements:
        if isinstance(s, t.TermsDecl):
            name = s.name.name
            inputs = [v.name for v in rb.inputs if v.term_set == name]
            outputs = [o.name for o in rb.outputs if o.term_set == name]
            yield f"term set '{name}'", s.terms, inputs, outputs
        elif isinstance(s, t.InputDecl) and s.term_set is None:
            names = [d.name.name for d in s.names]
            owner = (f"input '{names[0]}'" if len(names) == 1
                     else "inputs " + ", ".join(f"'{n}'" for n in names))
            yield owner, s.terms, [e for d in s.names for e in _elements(rb, d)], []


@check("FR121", "unused-term", severity=Severity.WARNING)
def unused_term(ctx: LintContext) -> Iterator[Finding]:
    """A term that no rule tests (or, for an output's terms, assigns), while the inputs or
    outputs that have it are used.

    A term no rule mentions changes nothing; often a rule meant to test it tests a neighbour
    instead. Write the missing rule, or delete the term.
    """
    rb = ctx.rb
    tested = {(p.variable, p.term) for r in rb.rules for p in m.propositions(r.antecedent)}
    assigned = {(a.output, a.term) for r in rb.rules for a in r.consequents if a.term}
    read = _read_inputs(rb)
    written = {a.output for r in rb.rules for a in r.consequents}
    for owner, terms, inputs, outputs in _term_owners(ctx):
        if not (read.intersection(inputs) or written.intersection(outputs)):
            continue  # FR120, FR123 or FR124 already says so
        for term in terms:
            name = term.name.name
            if not any((i, name) in tested for i in inputs) \
                    and not any((o, name) in assigned for o in outputs):
                yield Finding(term.name.span, f"unused term '{name}' of {owner}: no rule "
                              "uses it")


def _names(e: m.Expr) -> Iterator[str]:
    """Every name an expression refers to (constants, inputs, input arrays, built-ins)."""
    if isinstance(e, (m.Name, m.Indexed)):
        yield e.name
    children: tuple[Any, ...] = ()
    if isinstance(e, (m.Unary, m.Unit)):
        children = (e.operand,)
    elif isinstance(e, m.Binary):
        children = (e.left, e.right)
    elif isinstance(e, m.Call):
        children = e.args
    elif isinstance(e, m.Indexed):
        children = e.indices
    elif isinstance(e, m.Keyword):
        children = (e.value,)
    elif isinstance(e, m.Point):
        children = (e.x, e.y)
    for child in children:
        yield from _names(child)


def _expressions(s: t.Statement) -> Iterator[m.Expr]:
    """Every expression a statement holds, except the consequents of rules and tables (the
    model has those resolved: a table's labels as the constants they name)."""
    universes: list[t.UniverseDecl | None] = []
    if isinstance(s, t.ConstDecl):
        yield s.expr
    elif isinstance(s, (t.TermsDecl, t.InputDecl, t.OutputDecl)):
        universes.append(s.universe)
        if not isinstance(s, t.TermsDecl):
            yield from (e for d in s.names for e in d.shape)
            yield from (o.value for o in s.options if o.value is not None)
        if not isinstance(s, t.OutputDecl):
            yield from (arg for term in s.terms for arg in term.args)
    elif isinstance(s, (t.RuleDecl, t.TableDecl)):
        yield from (i for p in m.propositions(s.antecedent) for i in p.indices)
        if s.weight is not None:
            yield s.weight
    elif isinstance(s, t.ExpectDecl):
        yield from s.operands
        if s.tolerance is not None:
            yield s.tolerance
    elif isinstance(s, t.MonotoneDecl):
        yield s.input
        if s.tolerance is not None:
            yield s.tolerance
    for u in universes:
        if u is not None:
            yield from (u.low, u.high)


@check("FR122", "unused-constant", severity=Severity.WARNING)
def unused_constant(ctx: LintContext) -> Iterator[Finding]:
    """A constant that no expression refers to: not another constant, a membership parameter,
    a universe, a consequent, a weight, a table label or an ``expect`` line.

    It is usually a value someone meant to use, or one left behind by an edit. Use it, or
    delete it.
    """
    consequents = (a.expr for r in ctx.rb.rules for a in r.consequents if a.expr is not None)
    expressions = itertools.chain(consequents, *map(_expressions, ctx.doc.statements))
    used = {name for e in expressions for name in _names(e)}
    for s in ctx.doc.statements:
        if isinstance(s, t.ConstDecl) and s.name.name not in used:
            yield Finding(s.name.span, f"unused constant '{s.name.name}'")


@check("FR123", "unused-term-set", severity=Severity.WARNING)
def unused_term_set(ctx: LintContext) -> Iterator[Finding]:
    """A ``terms`` set that no input declares and no output names with ``terms``.

    Its terms take part in nothing. Declare the inputs that should use it, or delete it.
    """
    users = {v.term_set for v in ctx.rb.inputs} | {o.term_set for o in ctx.rb.outputs}
    for s in ctx.doc.statements:
        if isinstance(s, t.TermsDecl) and s.name.name not in users:
            yield Finding(s.name.span, f"unused term set '{s.name.name}': no input or output "
                          "uses it")


@check("FR124", "output-never-assigned", severity=Severity.WARNING)
def output_never_assigned(ctx: LintContext) -> Iterator[Finding]:
    """An output that no rule assigns.

    It always takes its default, or, without one, every evaluation fails with FR301 (no rule
    fired). Write its rules, or remove the output.
    """
    written = {a.output for r in ctx.rb.rules for a in r.consequents}
    for o in ctx.rb.outputs:
        if o.name not in written:
            outcome = (f"it is always its default {format_number(o.default)}"
                       if o.default is not None else "every evaluation fails with FR301")
            yield Finding(o.span, f"output '{o.name}' is never assigned: no rule sets it, so "
                          f"{outcome}")


@check("FR125", "empty-rule-base", severity=Severity.WARNING)
def empty_rule_base(ctx: LintContext) -> Iterator[Finding]:
    """A rule base with no rules: an empty file, one whose rules were all commented out, or
    one that declares no outputs (a rule needs one).

    The rule checks pass on it vacuously, so without this an empty file lints clean (a file
    with declarations gets only their unused-name findings), though evaluating it gives nothing
    or only defaults. Write its rules, or delete the file.
    """
    if ctx.rb.rules:
        return
    system = next((s for s in ctx.doc.statements if isinstance(s, t.SystemDecl)), None)
    span = system.span if system is not None else Span(ctx.rb.path, 1, 1, 1, 1)
    what = "no outputs and no rules" if not ctx.rb.outputs else "no rules"
    yield Finding(span, f"empty rule base: {what}, so it computes nothing")


# --- rules -------------------------------------------------------------------------------


@check("FR130", "duplicate-rule-id", severity=Severity.ERROR)
def duplicate_rule_id(ctx: LintContext) -> Iterator[Finding]:
    """Two rules with the same id (a table's rules are named ``table[row,col]``).

    Explanations and messages name rules by id, so a repeated id makes them ambiguous. Give
    each rule its own id.
    """
    tables = {cell.span: s.name.span for s in ctx.doc.statements if isinstance(s, t.TableDecl)
              for row in s.rows for cell in row}
    first: dict[str, m.Rule] = {}
    reported: set[Span] = set()  # a repeated table's name, once
    for rule in ctx.rb.rules:
        if rule.id is None:
            continue
        span = tables.get(rule.span) or ctx.rule_span(rule)
        if rule.id not in first:
            first[rule.id] = rule
        elif span not in reported:
            reported.add(span)
            yield Finding(span, f"duplicate rule id '{rule.id}': first used at line "
                          f"{first[rule.id].span.line}")


@check("FR131", "unknown-noqa-code", severity=Severity.WARNING)
def unknown_noqa_code(ctx: LintContext) -> Iterator[Finding]:
    """A ``# noqa:`` comment naming a code that is neither a code nor the start of one.

    It suppresses nothing, so the finding it was meant for is still reported, or was never
    there: a misspelt code (``FR13`` for ``FR130`` is a prefix and fine; ``FR999`` is not).
    Write an existing code (docs/lint-codes.md lists them), or delete the comment.
    """
    for comment in ctx.doc.comments:
        for code in noqa_codes(comment.text) or ():
            if not any(known.startswith(code) for known in CODES):
                text = comment.text.upper()  # the code as written may be lower case
                start = comment.column + text.index(code, text.index("NOQA"))
                span = Span(ctx.rb.path, comment.line, start, comment.line, start + len(code))
                yield Finding(span, f"'# noqa: {code}' names no code, so it suppresses "
                              f"nothing (docs/lint-codes.md lists the codes)")
