"""FuzzyLite Language (FLL): `loads` reads it (see `fll_reader`), `dumps` writes a rule base
that pyfuzzylite evaluates as this library does.

Each distinct consequent becomes one ``Constant``, ``Linear`` or ``Function`` output term
(singleton terms keep their names); antecedents are fully parenthesised, so FuzzyLite's own
precedence never matters. FuzzyLite hedges a rule's activation in place, so a hedged
conclusion would also hedge every conclusion after it: such rules are written as several
rules with the same condition. A Mamdani output on MATLAB's grid (``points N``) is written
on FuzzyLite's with the same points: N divisions of its range widened by half a step at each
end, whose midpoints are MATLAB's points (for the defuzzifiers both tools define alike).
"""

from __future__ import annotations

from collections.abc import Iterator

from .. import model as m
from ..language.printer import format_number
from ..rule_base import RuleBase
from .fll_formula import FORMULA_WORDS, write_formula
from .fll_reader import MAMDANI, loads
from .fll_sections import fuzzylite_identifier
from .fll_terms import SNORMS, TNORMS, write_input_term
from .writing import ExportError, foreign_names, refuse_power_hedges, widened

__all__ = ["ExportError", "dumps", "loads"]

_CONJUNCTIONS = {ours: theirs for theirs, ours in TNORMS.items()}
_DISJUNCTIONS = {ours: theirs for theirs, ours in SNORMS.items()}
_DEFUZZIFIERS = {"weighted_average": "WeightedAverage", "weighted_sum": "WeightedSum",
                 **{ours: theirs for theirs, ours in MAMDANI.items()}}
_TERM_WORDS = frozenset({"not", "very", "somewhat", "extremely", "seldom", "any"})
# FuzzyLite splits a rule at these words wherever they stand, names included
_RULE_WORDS = frozenset({"if", "is", "then", "and", "or", "with"})


def _n(value: float) -> str:
    return format_number(value)


def _problem(name: str, words: frozenset[str], what: str) -> str | None:
    """Why FuzzyLite would not read ``name`` back as itself: it keeps only letters, digits
    and ``_``, and reads its own words as what they are."""
    if fuzzylite_identifier(name) != name:
        return "FuzzyLite keeps only letters, digits and '_' in names"
    if name in _RULE_WORDS:
        return "FuzzyLite reads it as a word of its rules"
    if name in words:
        return f"FuzzyLite reads it as {what}"
    return None


def _variables(rb: RuleBase) -> list[m.InputVariable | m.OutputVariable]:
    return [*rb.inputs, *rb.outputs]


class _Writer:
    def __init__(self, rb: RuleBase) -> None:
        self.rb = rb
        formulas = any(a.value is None and a.term is None for r in rb.rules
                       for a in r.consequents) or \
            any(t.family == "power" for v in rb.inputs for t in v.terms)
        words = FORMULA_WORDS if formulas else frozenset()
        self.names = foreign_names([*(v.name for v in rb.inputs),
                                    *(o.name for o in rb.outputs)],
                                   lambda n: _problem(n, words, "a function of FuzzyLite's "
                                                      "formulas"), "FLL")
        self.terms = {v.name: foreign_names([t.name for t in v.terms],
                                            lambda n: _problem(n, _TERM_WORDS, "a hedge"),
                                            "FLL")
                      for v in _variables(rb)}
        self.generated: dict[str, dict[object, tuple[str, str]]] = {o.name: {} for o in
                                                                     rb.outputs}
        for rule in rb.rules:
            for a in rule.consequents:
                if a.term is None:
                    self.consequent_term(a)

    def consequent_term(self, a: m.Assignment) -> None:
        """The generated output term of a consequent that names no term."""
        known = self.generated[a.output]
        key = a.formula or a.value
        if key in known:
            return
        base = self.names[a.output]
        taken = set(self.terms[a.output].values()) | {n for n, _ in known.values()}
        k = len(known) + 1
        while f"{base}_{k}" in taken:
            k += 1
        known[key] = (f"{base}_{k}", self.term_text(a))

    def term_text(self, a: m.Assignment) -> str:
        if a.value is not None and a.value.is_constant:
            return f"Constant {_n(a.value.constant)}"
        if a.value is not None:
            coefficients = " ".join(_n(a.value.coefficient(v.name)) for v in self.rb.inputs)
            return f"Linear {coefficients} {_n(a.value.constant)}"
        assert a.expr is not None  # a nonlinear consequent keeps its expression
        constants = {c.name: c.value for c in self.rb.constants}
        shapes = {s.name: s.shape for s in self.rb.arrays}
        return f"Function {write_formula(a.expr, self.names, constants, shapes)}"

    def term_of(self, a: m.Assignment) -> str:
        if a.term is not None:
            return self.terms[a.output][a.term]
        return self.generated[a.output][a.formula or a.value][0]

    # --- sections ----------------------------------------------------------------------

    def inputs(self) -> Iterator[str]:
        for v in self.rb.inputs:
            yield from (f"InputVariable: {self.names[v.name]}", "  enabled: true",
                        f"  range: {_n(v.universe.low)} {_n(v.universe.high)}",
                        f"  lock-range: {'false' if v.outside == 'allow' else 'true'}")
            for t in v.terms:
                yield f"  term: {self.terms[v.name][t.name]} {write_input_term(t, v)}"

    def outputs(self) -> Iterator[str]:
        for o in self.rb.outputs:
            low, high = (_n(o.universe.low), _n(o.universe.high)) if o.universe else \
                ("-inf", "inf")
            if o.points and o.universe and o.resolution:
                low, high = map(_n, widened(o))
            default = "nan" if o.default is None else _n(o.default)
            aggregation = _DISJUNCTIONS[o.aggregate] if o.aggregate else "none"
            yield from (f"OutputVariable: {self.names[o.name]}", "  enabled: true",
                        f"  range: {low} {high}",
                        f"  lock-range: {'true' if o.clip else 'false'}",
                        f"  aggregation: {aggregation}",
                        f"  defuzzifier: {_DEFUZZIFIERS[o.defuzzifier]} {_kind(o)}",
                        f"  default: {default}",
                        f"  lock-previous: {'true' if o.hold else 'false'}")
            carrier = m.InputVariable(o.name, o.universe or m.Universe(0.0, 1.0), (), None,
                                      "allow")
            for t in o.terms:
                text = f"Constant {_n(t.params[0])}" if t.family == "singleton" and \
                    not o.mamdani else write_input_term(t, carrier)
                yield f"  term: {self.terms[o.name][t.name]} {text}"
            for name, text in self.generated[o.name].values():
                yield f"  term: {name} {text}"

    def blocks(self) -> Iterator[str]:
        groups: dict[str | None, list[m.Rule]] = {}
        for rule in self.rb.rules:
            groups.setdefault(rule.block, []).append(rule)
        for label, rules in groups.items():
            block = next((b for b in self.rb.blocks if b.name == label), None)
            conjunction, disjunction = (block.conjunction, block.disjunction) if block else \
                (self.rb.conjunction, self.rb.disjunction)
            implication = self.implication(rules)
            yield from (f"RuleBlock: {label or 'rules'}", "  enabled: true",
                        f"  conjunction: {_CONJUNCTIONS[conjunction]}",
                        f"  disjunction: {_DISJUNCTIONS[disjunction]}",
                        f"  implication: {implication}", "  activation: General")
            for rule in rules:
                yield from self.rule(rule)

    def implication(self, rules: list[m.Rule]) -> str:
        """The one implication of the Mamdani outputs these rules conclude, or none."""
        found = {o.implication for r in rules for a in r.consequents
                 if (o := self.rb.output(a.output)).implication is not None}
        if len(found) > 1:
            raise ExportError("one FuzzyLite rule block implies its Mamdani outputs with one "
                              f"t-norm, and these rules' outputs use {', '.join(sorted(found))}:"
                              " put them in rule blocks of their own")
        return _CONJUNCTIONS[found.pop()] if found else "none"

    def rule(self, rule: m.Rule) -> Iterator[str]:
        refuse_power_hedges(rule, "FLL")
        condition = self.antecedent(rule.antecedent, rule)
        weight = f" with {_n(rule.weight)}" if rule.weight != 1.0 else ""
        for group in _conclusion_groups(rule.consequents):
            then = " and ".join(" ".join([self.names[a.output], "is", *a.hedges,
                                          self.term_of(a)]) for a in group)
            yield f"  rule: if {condition} then {then}{weight}"

    def antecedent(self, a: m.Antecedent, rule: m.Rule, nots: int = 0) -> str:
        if isinstance(a, m.Proposition):
            term = a.term if a.term == m.ANY else self.terms[a.variable][a.term]
            return " ".join([self.names[a.variable], "is", *["not"] * nots, *a.hedges, term])
        if isinstance(a, m.Not):
            if isinstance(a.operand, (m.Proposition, m.Not)):
                return self.antecedent(a.operand, rule, nots + 1)
            raise ExportError(f"{rule.label}: FuzzyLite has no 'not' over a compound "
                              "condition; write 'x is not a' on each proposition instead")
        word = " and " if isinstance(a, m.And) else " or "
        return "(" + word.join(self.antecedent(o, rule) for o in a.operands) + ")"


def _conclusion_groups(consequents: tuple[m.Assignment, ...]
                       ) -> Iterator[tuple[m.Assignment, ...]]:
    """Conclusions in rules of their own wherever a hedge would act on the ones after it."""
    plain = tuple(a for a in consequents if not a.hedges)
    hedged = [a for a in consequents if a.hedges]
    if not hedged:
        yield plain
        return
    yield (*plain, hedged[0])
    for a in hedged[1:]:
        yield (a,)


def _kind(o: m.OutputVariable) -> str:
    """A weighted defuzzifier's type: TakagiSugeno, or Tsukamoto for monotonic terms (which
    FuzzyLite cannot mix with constants in one output); a Mamdani one's resolution."""
    if o.mamdani:
        return str(o.resolution)
    monotonic = {t.family != "singleton" for t in o.terms}
    if monotonic == {True, False}:
        raise ExportError(f"output '{o.name}' has singleton and monotonic (Tsukamoto) terms, "
                          "which FuzzyLite defuzzifies only one kind at a time")
    return "Tsukamoto" if monotonic == {True} else "TakagiSugeno"


def dumps(rb: RuleBase) -> str:
    """``rb`` as FLL text that FuzzyLite evaluates as this library does."""
    writer = _Writer(rb)
    lines = [f"Engine: {rb.name or ''}".rstrip(), *writer.inputs(), *writer.outputs(),
             *writer.blocks()]
    return "\n".join(lines) + "\n"
