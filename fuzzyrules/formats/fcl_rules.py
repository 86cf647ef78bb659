"""FCL rule blocks: operators, and ``RULE n : IF <condition> THEN <conclusions> [WITH w]``.

``AND`` binds tighter than ``OR``; ``NOT`` negates a condition, ``IS NOT`` a term; words
between ``IS`` and the term are hedges. An operator given alone brings its dual (``AND :
PROD`` means ``OR : ASUM``). A ``WITH`` after the last conclusion weights the rule; weights
after earlier conclusions split the rule into one rule per weight.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace

from .. import model as m
from ..engine.operators import HEDGES
from ..language.arithmetic import did_you_mean
from .fcl_lexer import ACCUMULATIONS, CONJUNCTIONS, DISJUNCTIONS, DUALS
from .names import Names
from .reading import MAX_NESTING, Cursor, Reader, Token

__all__ = ["Condition", "Vocabulary"]

_ENDS = frozenset({"and", "or", "then", "with", "rule", "end_ruleblock"})


@dataclass(frozen=True)
class Vocabulary:
    """FCL names -> ours: inputs with their terms; outputs with singleton and linear terms."""

    inputs: Mapping[str, tuple[str, Mapping[str, str]]]
    outputs: Mapping[str, tuple[str, Mapping[str, m.Term], Mapping[str, m.Linear]]]
    fuzzy: Mapping[str, Mapping[str, m.Term]] = field(default_factory=dict)  # Mamdani, Tsukamoto
    formulas: Mapping[str, Mapping[str, m.Assignment]] = field(default_factory=dict)  # Function


class Condition:
    """Parses one RULEBLOCK from the cursor's position (just after the keyword)."""

    def __init__(self, reader: Reader, cursor: Cursor, vocabulary: Vocabulary) -> None:
        self.reader, self.at, self.words = reader, cursor, vocabulary
        self.depth = 0

    def block(self, labels: Names, several: bool
              ) -> tuple[m.RuleBlock, list[m.Rule], dict[str, set[str | None]],
                         dict[str, set[str]]]:
        """The block, its rules, and the ACCU and ACT of each output its rules conclude."""
        head = self.at.last()
        if self.at.word() not in ("and", "or", "act", "accu", "rule", "end_ruleblock"):
            head = self.at.name("a rule block name")
        label = labels.add(head.text if head.lower() != "ruleblock" else "rules") \
            if several else None
        settings: dict[str, Token] = {}
        rules: list[m.Rule] = []
        while not self.at.optional("end_ruleblock"):
            key = self.at.take("AND, OR, ACT, ACCU, RULE or END_RULEBLOCK")
            if key.lower() in ("and", "or", "act", "accu"):
                self.at.expect(":")
                settings[key.lower()] = self.at.name("an operator")
                self.at.optional(";")
            elif key.lower() == "rule":
                rules += self.reader.attempt(self.rule, label) or self.recover()
            else:
                raise self.reader.fail(key, "FR001", "expected AND, OR, ACT, ACCU, RULE or "
                                       f"END_RULEBLOCK, found '{key.text}'")
        conjunction, disjunction = self.operators(settings)
        accu = self.choice(settings.get("accu"), ACCUMULATIONS, "ACCU")
        act = self.choice(settings.get("act"), {"min": "min", "prod": "product"}, "ACT")
        concluded: dict[str, set[str | None]] = {}
        implied: dict[str, set[str]] = {}
        for rule in rules:
            for a in rule.consequents:
                concluded.setdefault(a.output, set()).add(accu)
                implied.setdefault(a.output, set()).add(act or "min")
        block = m.RuleBlock(label or "rules", conjunction, disjunction, self.reader.span(head))
        return block, rules, concluded, implied

    def recover(self) -> list[m.Rule]:
        """After a broken rule, skip to the end of it."""
        while self.at.word() not in ("", ";", "rule", "end_ruleblock"):
            self.at.i += 1
        self.at.optional(";")
        return []

    def choice(self, token: Token | None, table: Mapping[str, str], key: str) -> str | None:
        if token is None:
            return None
        if token.lower() not in table:
            raise self.reader.fail(token, "FR108", f"unknown {key} '{token.text}'"
                                   f"{did_you_mean(token.lower(), table)}")
        return table[token.lower()]

    def operators(self, settings: Mapping[str, Token]) -> tuple[str, str]:
        conj, disj = settings.get("and"), settings.get("or")
        and_word = conj.lower() if conj else next(
            (a for a, o in DUALS.items() if disj and o == disj.lower()), "min")
        or_word = disj.lower() if disj else DUALS.get(and_word, "max")
        conjunction = self.choice(conj, CONJUNCTIONS, "AND") or CONJUNCTIONS[and_word]
        disjunction = self.choice(disj, DISJUNCTIONS, "OR") or DISJUNCTIONS[or_word]
        return conjunction, disjunction

    # --- rules -------------------------------------------------------------------------

    def rule(self, block: str | None) -> list[m.Rule]:
        label = self.at.take("a rule number")
        self.at.expect(":")
        start = self.at.expect("if")
        antecedent = self.disjunction()
        self.at.expect("then", "'THEN', 'AND' or 'OR'")
        conclusions = self.conclusions()
        end = self.at.last()
        self.at.optional(";")
        span = self.reader.span(start, end)
        rule_id = label.text if label.text.replace(".", "", 1).isdigit() or \
            label.text.isidentifier() else None
        weights = [w for _, w in conclusions]
        if all(w is None for w in weights[:-1]):  # a WITH at the end weights the whole rule
            weight = weights[-1] if weights[-1] is not None else 1.0
            conclusions = [(a, weight) for a, _ in conclusions]
        return [m.Rule(antecedent, tuple(group), w, rule_id, span=span, block=block)
                for w, group in _split(conclusions)]

    def disjunction(self) -> m.Antecedent:
        return self.chain("or", self.conjunction, m.Or)

    def conjunction(self) -> m.Antecedent:
        return self.chain("and", self.negation, m.And)

    def chain(self, word: str, operand: Callable[[], m.Antecedent],
              node: type[m.And] | type[m.Or]) -> m.Antecedent:
        first = self.at.here()
        parts = [operand()]
        while self.at.optional(word):
            parts.append(operand())
        if len(parts) == 1:
            return parts[0]
        return node(tuple(parts), self.reader.span(first, self.at.last()))

    def negation(self) -> m.Antecedent:
        first = self.at.here()
        if self.at.optional("not"):
            inner = self.nested(self.negation)
            return m.Not(inner, self.reader.span(first, self.at.last()))
        if self.at.optional("("):
            inner = self.nested(self.disjunction)
            self.at.expect(")")
            return inner
        return self.proposition()

    def nested(self, rule: Callable[[], m.Antecedent]) -> m.Antecedent:
        self.depth += 1
        if self.depth > MAX_NESTING:
            raise self.reader.fail(self.at.last(), "FR006",
                                   f"conditions nested deeper than {MAX_NESTING} levels")
        try:
            return rule()
        finally:
            self.depth -= 1

    def modified(self) -> tuple[list[Token], Token]:
        """``IS [hedges] term``: the hedges and the term."""
        self.at.expect("is")
        found: list[Token] = []
        while self.at.word() and self.at.word() not in _ENDS and \
                (self.at.word()[0].isalpha() or self.at.word()[0] == "_"):
            found.append(self.at.take("a term"))
        if not found:
            raise self.reader.fail(self.at.take("a term"), "FR001", "expected a term")
        for hedge in found[:-1]:
            if hedge.lower() not in HEDGES:
                raise self.reader.fail(hedge, "FR107", f"unknown hedge '{hedge.text}'"
                                       f"{did_you_mean(hedge.lower(), HEDGES)}")
        return found[:-1], found[-1]

    def proposition(self) -> m.Antecedent:
        variable = self.at.name("an input")
        known = self.words.inputs.get(variable.text) or self.output_terms(variable.text)
        if known is None:
            raise self.reader.fail(variable, "FR102", f"'{variable.text}' is not an input"
                                   f"{did_you_mean(variable.text, self.words.inputs)}")
        name, terms = known
        hedges, term = self.modified()
        span = self.reader.span(variable, term)
        words = tuple(h.lower() for h in hedges)
        if term.lower() == m.ANY and term.text not in terms:
            plain = m.Proposition(name, m.ANY, (), span, self.reader.span(variable),
                                  self.reader.span(term))
            return plain if words.count("not") % 2 == 0 else m.Not(plain, span)
        if term.text not in terms:
            kind = "input" if variable.text in self.words.inputs else "output"
            if kind == "output" and (term.text in self.words.outputs[variable.text][2] or
                                     term.text in self.words.formulas.get(variable.text, {})):
                raise self.reader.fail(term, "FR101", f"'{term.text}' of output "
                                       f"'{variable.text}' is a Linear or Function term: a "
                                       "condition tests a fuzzy-set or singleton term")
            raise self.reader.fail(term, "FR101", f"unknown term '{term.text}' of {kind} "
                                   f"'{variable.text}'{did_you_mean(term.text, terms)}")
        return m.Proposition(name, terms[term.text], words, span, self.reader.span(variable),
                             self.reader.span(term), tuple(self.reader.span(h) for h in hedges))

    def output_terms(self, fcl: str) -> tuple[str, Mapping[str, str]] | None:
        """An output a condition tests (FuzzyLite's chained rules, as its FclImporter reads
        them): its name and the terms that name a fuzzy set or a singleton."""
        known = self.words.outputs.get(fcl)
        if known is None:
            return None
        name, singletons, _ = known
        terms = {k: t.name for k, t in (*self.words.fuzzy.get(fcl, {}).items(),
                                        *singletons.items())}
        return name, terms

    def conclusions(self) -> list[tuple[m.Assignment, float | None]]:
        """FuzzyLite hedges the rule's activation in place, so a conclusion's hedges also act
        on every conclusion after it (as the FLL reader does)."""
        found: list[tuple[m.Assignment, float | None]] = []
        carried: tuple[str, ...] = ()
        while True:
            output = self.at.name("an output")
            assignment = self.conclusion(output, carried)
            carried = assignment.hedges
            weight = self.weight() if self.at.optional("with") else None
            found.append((assignment, weight))
            if not (self.at.optional(",") or self.at.optional("and")):
                return found

    def weight(self) -> float:
        token = self.at.take("a weight")
        weight = self.reader.number(token, "a rule weight")
        if not 0.0 <= weight <= 1.0:
            raise self.reader.fail(token, "FR205", f"rule weight must lie in [0, 1], found "
                                   f"{weight:g}")
        return weight

    def conclusion(self, output: Token, carried: tuple[str, ...]) -> m.Assignment:
        known = self.words.outputs.get(output.text)
        if known is None:
            hint = "is an input; a rule assigns outputs" if output.text in self.words.inputs \
                else f"is not an output{did_you_mean(output.text, self.words.outputs)}"
            raise self.reader.fail(output, "FR104", f"'{output.text}' {hint}")
        name, singletons, linear = known
        hedges, term = self.modified()
        span = self.reader.span(output, term)
        words = (*(h.lower() for h in hedges), *carried)
        fuzzy = self.words.fuzzy.get(output.text, {})
        if term.text in fuzzy:
            return m.Assignment(name, None, None, fuzzy[term.text].name, span, words)
        if term.text in singletons:
            t = singletons[term.text]
            return m.Assignment(name, m.Linear(t.params[0]), None, t.name, span, words)
        if term.text in linear:
            return m.Assignment(name, linear[term.text], None, None, span, words)
        formulas = self.words.formulas.get(output.text, {})
        if term.text in formulas:
            return replace(formulas[term.text], span=span, hedges=words)
        terms = [*singletons, *linear, *formulas]
        raise self.reader.fail(term, "FR101", f"unknown term '{term.text}' of output "
                               f"'{output.text}'{did_you_mean(term.text, terms)}")



def _split(conclusions: list[tuple[m.Assignment, float | None]]
           ) -> list[tuple[float, list[m.Assignment]]]:
    """Conclusions as groups of one weight that assign each output once: a ``WITH`` after an
    earlier conclusion, or an output concluded twice (jFuzzyLogic's tests do it), makes a
    rule of each group; both tools add every conclusion to its output, as these rules do.
    A rule without those is one group."""
    groups: list[tuple[float, list[m.Assignment]]] = []
    for a, w in conclusions:
        weight = 1.0 if w is None else w
        group = next((g for v, g in groups if v == weight
                      and all(b.output != a.output for b in g)), None)
        if group is None:
            groups.append((weight, [a]))
        else:
            group.append(a)
    return groups
