"""Lint checks of rules against one another: rules that repeat, contradict, only narrow one
another, or never fire. Conditions are compared structurally, conjunctions and disjunctions as
sets, so ``a and b`` is the same condition as ``b and a``. A condition on an output term
reads the conclusions on it of the rules before (FuzzyLite's chained rules), so it is the same
condition only where as many of those precede.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Hashable, Iterator, Mapping
from dataclasses import dataclass

from .. import model as m
from ..errors import Severity
from ..language.printer import format_expr
from ..rule_base import RuleBase
from .check import Finding, LintContext, check

__all__ = ["conflicting_rules", "dead_rule", "duplicate_rule", "read_before_concluded",
           "subsumed_rule"]

# (variable, hedges, term, conclusions before it: an output term's, else 0)
_Literal = tuple[str, tuple[str, ...], str, int]


@dataclass(frozen=True)
class _Junction:
    kind: str  # "and" or "or"
    operands: frozenset[_Key]


@dataclass(frozen=True)
class _Negation:
    operand: _Key


_Key = _Literal | _Junction | _Negation
_ALWAYS: _Literal = ("", (), m.ANY, 0)  # every unhedged `x is any`, whatever x


def _key(a: m.Antecedent, before: Mapping[tuple[str, str], int]) -> _Key:
    """A condition's structure, blind to positions and to the order and repetition of ``and``
    and ``or`` operands; ``not (x is t)`` is ``x is not t``; ``x is any`` always holds.
    ``before``: how many conclusions on each output term precede the rule."""
    def literal(p: m.Proposition) -> _Key:
        if p.term == m.ANY and not p.hedges:
            return _ALWAYS
        return (p.variable, p.hedges, p.term, before.get((p.variable, p.term), 0))
    return m.fold_antecedent(a, literal, _negated_key, _junction_key)


def _negated_key(_: m.Not, inner: _Key) -> _Key:
    return (inner[0], ("not", *inner[1]), inner[2], inner[3]) if isinstance(inner, tuple) \
        else _Negation(inner)


def _junction_key(a: m.And | m.Or, operands: list[_Key]) -> _Key:
    kind = "and" if isinstance(a, m.And) else "or"
    keys: set[_Key] = set()
    for key in operands:
        keys.update(key.operands if isinstance(key, _Junction) and key.kind == kind else (key,))
    if kind == "and" and len(keys) > 1:
        keys.discard(_ALWAYS)  # t(1, x) = x for every t-norm
    return next(iter(keys)) if len(keys) == 1 else _Junction(kind, frozenset(keys))


def _condition(rb: RuleBase, rule: m.Rule, key: _Key) -> Hashable:
    """A rule's condition (``key``, its antecedent's) with the operators that evaluate it,
    where they matter."""
    return key if isinstance(key, tuple) else (key, rb.operators(rule))


def _literals(key: _Key) -> frozenset[_Literal] | None:
    """The literals of a pure conjunction (a single literal counts; `any` is none), else None."""
    if isinstance(key, tuple):
        return frozenset() if key == _ALWAYS else frozenset((key,))
    if isinstance(key, _Junction) and key.kind == "and" \
            and all(isinstance(k, tuple) for k in key.operands):
        return frozenset(k for k in key.operands if isinstance(k, tuple))
    return None


def _value(a: m.Assignment) -> Hashable:
    """What a consequent gives its output: its linear form or formula, and its hedges."""
    value = (a.value.constant, tuple(sorted(a.value.coefficients))) if a.value is not None \
        else a.formula
    return value, a.hedges


def _values(rule: m.Rule) -> frozenset[Hashable]:
    return frozenset((a.output, _value(a)) for a in rule.consequents)


def _say(a: m.Assignment) -> str:
    if a.term is not None:
        return " ".join([a.output, "is", *a.hedges, a.term])
    return f"{a.output} = {format_expr(a.expr) if a.expr is not None else a.formula}"


@dataclass(frozen=True)
class _Live:
    """A rule of positive weight, with what the checks compare, derived once per lint."""

    rule: m.Rule
    condition: Hashable
    values: frozenset[Hashable]
    literals: frozenset[_Literal] | None


def _live(ctx: LintContext) -> list[_Live]:
    rb = ctx.rb
    live = []
    before: Counter[tuple[str, str]] = Counter()
    for r in rb.rules:
        if r.weight > 0:
            key = _key(r.antecedent, before)
            live.append(_Live(r, _condition(rb, r, key), _values(r), _literals(key)))
        before.update((a.output, a.term) for a in r.consequents if a.term is not None)
    return live


def _same_condition(ctx: LintContext) -> Iterator[tuple[_Live, list[_Live]]]:
    """Each live rule with the live rules before it that have the same condition."""
    seen: dict[Hashable, list[_Live]] = {}
    for live in ctx.shared(_live):
        earlier = seen.setdefault(live.condition, [])
        if earlier:
            yield live, list(earlier)
        earlier.append(live)


@check("FR401", "duplicate-rule", severity=Severity.WARNING)
def duplicate_rule(ctx: LintContext) -> Iterator[Finding]:
    """A rule with the same condition and the same consequents as an earlier one.

    It counts that rule twice (or, for an output that aggregates, changes nothing), which is
    rarely meant and easily missed. Delete one of them; to weight a rule, write
    ``with <weight>``.
    """
    for live, earlier in _same_condition(ctx):
        rule = live.rule
        twin = next((e.rule for e in earlier if e.values == live.values), None)
        if twin is not None:
            weights = f", with weight {rule.weight:g} against {twin.weight:g}" \
                if rule.weight != twin.weight else ""
            yield Finding(ctx.rule_span(rule),
                          f"duplicate rule: {rule.label} repeats {twin.label}{weights}")


@check("FR402", "conflicting-rules", severity=Severity.ERROR)
def conflicting_rules(ctx: LintContext) -> Iterator[Finding]:
    """Two rules with the same condition that assign one output different values.

    Wherever they fire the output is a compromise neither rule states: usually one of them has
    a wrong label or a wrong condition. Correct it, or merge the two into one rule.
    """
    for live, earlier in _same_condition(ctx):
        if any(e.values == live.values for e in earlier):
            continue  # FR401 reports it
        rule = live.rule
        for other in (e.rule for e in earlier):
            mine = {a.output: a for a in rule.consequents}
            differ = [(a, mine[a.output]) for a in other.consequents
                      if a.output in mine and _value(a) != _value(mine[a.output])]
            if differ:
                theirs = ", ".join(_say(a) for a, _ in differ)
                ours = ", ".join(_say(b) for _, b in differ)
                yield Finding(ctx.rule_span(rule),
                              f"conflict: {other.label} and {rule.label} have the same "
                              f"condition but assign different values ({theirs} and {ours})")
                break


@check("FR403", "subsumed-rule", severity=Severity.WARNING)
def subsumed_rule(ctx: LintContext) -> Iterator[Finding]:
    """A rule whose condition is another rule's conjunction with more literals, assigning the
    same values with no more weight.

    Wherever it fires the more general rule fires at least as strongly with the same values,
    so it only adds weight there, which is rarely meant. Delete it, or give it other values.
    """
    rb = ctx.rb
    # live conjunctions by (values, number of literals): only fewer literals can subsume
    alike: dict[tuple[frozenset[Hashable], int], list[tuple[m.Rule, frozenset[_Literal]]]] = {}
    for live in ctx.shared(_live):
        if (lits := live.literals) is not None:
            alike.setdefault((live.values, len(lits)), []).append((live.rule, lits))
    # each candidate under its values and its least literal, which a narrower rule must have;
    # (size, position) is the order the candidates are tried in
    anchored: dict[tuple[frozenset[Hashable], _Literal | None],
                   list[tuple[tuple[int, int], m.Rule, frozenset[_Literal]]]] = {}
    for (values, size), group in alike.items():
        for position, (r, lits) in enumerate(group):
            anchor = min(lits) if lits else None
            anchored.setdefault((values, anchor), []).append(((size, position), r, lits))

    def weaker(rule: m.Rule, literals: frozenset[_Literal], general: m.Rule,
               fewer: frozenset[_Literal]) -> bool:
        """Whether ``rule`` never fires more than ``general`` with the same values: any t-norm
        of more literals is at most the same t-norm, or the minimum, of fewer."""
        conjunction = rb.operators(general)[0]
        return fewer < literals and rule.weight <= general.weight \
            and (len(fewer) <= 1 or conjunction in ("min", rb.operators(rule)[0]))

    for (values, size), group in alike.items():
        for rule, literals in group:
            candidates = (c for anchor in (None, *literals)
                          for c in anchored.get((values, anchor), ()) if c[0][0] < size)
            general = min((c for c in candidates if weaker(rule, literals, c[1], c[2])),
                          key=lambda c: c[0], default=None)
            if general is not None:
                added = " and ".join(" ".join([v, "is", *hedges, term])
                                     for v, hedges, term, _ in sorted(literals - general[2]))
                yield Finding(ctx.rule_span(rule),
                              f"subsumed rule: {rule.label} narrows {general[1].label} (adding "
                              f"'{added}') and assigns the same values")


@check("FR404", "dead-rule", severity=Severity.WARNING)
def dead_rule(ctx: LintContext) -> Iterator[Finding]:
    """A rule with weight 0.

    It never contributes to any output. Delete it, or give it a positive weight; to keep it
    for reference, comment it out.
    """
    for rule in ctx.rb.rules:
        if rule.weight == 0:
            span = rule.weight_expr.span if rule.weight_expr is not None \
                else ctx.rule_span(rule)
            yield Finding(span, "dead rule: weight 0, so it never contributes to an output")


@check("FR405", "read-before-concluded", severity=Severity.WARNING)
def read_before_concluded(ctx: LintContext) -> Iterator[Finding]:
    """A condition on an output term that no rule before it concludes.

    A condition on an output reads the conclusions on that term of the rules before it, as
    FuzzyLite evaluates rules in order (docs/dsl.md, "Conditions on outputs"): with none before
    it, its degree is 0 at every point (1 under ``not``), so the rule never fires as written,
    or always does. Move the rule below one that concludes the term.
    """
    concluded: set[tuple[str, str | None]] = set()
    for rule in ctx.rb.rules:
        for p in m.propositions(rule.antecedent):
            if ctx.rb.is_output(p.variable) and p.term != m.ANY \
                    and (p.variable, p.term) not in concluded:
                yield Finding(p.span, f"'{p.variable} is {p.term}' is read before any rule "
                              "concludes it, so its degree is always 0 here: a condition on "
                              "an output reads the rules before it")
        concluded.update((a.output, a.term) for a in rule.consequents)
