"""FLL rule lines: ``if <antecedent> then <consequents> [with <weight>]``, as FuzzyLite reads
them (``and`` binds tighter than ``or``, hedges before a term apply right to left, ``any``
ends a proposition), resolved into model nodes with positions in the FLL file.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping
from dataclasses import dataclass

from .. import model as m
from ..engine.operators import HEDGES
from ..language.arithmetic import did_you_mean
from .reading import MAX_NESTING, Cursor, Reader, Token, words

__all__ = ["InputRef", "OutputRef", "RuleParser"]

_FLL_HEDGES = (*HEDGES, m.ANY)


@dataclass(frozen=True)
class InputRef:
    """What a rule may say about one input: FuzzyLite term names -> ours."""

    name: str
    enabled: bool
    terms: Mapping[str, str]


@dataclass(frozen=True)
class OutputRef:
    """What a rule may assign to one output: FuzzyLite term names -> consequent templates."""

    name: str
    enabled: bool
    terms: Mapping[str, m.Assignment]


class RuleParser:
    """Parses the rules of one FLL file; ``used`` keeps the first ``and``/``or`` seen."""

    def __init__(self, reader: Reader, inputs: Mapping[str, InputRef],
                 outputs: Mapping[str, OutputRef]) -> None:
        self.reader, self.inputs, self.outputs = reader, inputs, outputs
        self.at = self.cursor([], Token("", 1, 1))
        self.depth = 0
        self.used: dict[str, Token] = {}
        self.hedges: tuple[str, ...] = ()

    def cursor(self, tokens: list[Token], stop: Token) -> Cursor:
        """A cursor over part of a rule; ``stop`` is what follows it (blamed at its end)."""
        return Cursor(self.reader, tokens, stop, code="FR001", ending="the end of the rule")

    def rule(self, value: Token, block: str | None) -> m.Rule | None:
        """The rule written in ``value``; None when it only assigns disabled outputs."""
        tokens = words(value.text, value.line, value.column, r"\(|\)|[^\s()]+")
        texts = [t.text for t in tokens]
        if not tokens or texts[0] != "if":
            raise self._expected("'if'", tokens[0] if tokens else value)
        if "then" not in texts:
            raise self._expected("'then'", Token("", value.line, value.end))
        then = texts.index("then")
        stop = texts.index("with", then) if "with" in texts[then:] else len(tokens)
        weight = self.weight(tokens[stop:], value) if stop < len(tokens) else 1.0
        self.used = {}
        antecedent = self.antecedent(tokens[1:then], tokens[then])
        end = tokens[stop] if stop < len(tokens) else Token("", value.line, value.end)
        consequents = self.consequents(tokens[then + 1:stop], tokens[then], end)
        if not consequents:
            return None
        span = self.reader.span(tokens[0], tokens[-1])
        return m.Rule(antecedent, consequents, weight, span=span, block=block)

    def _expected(self, what: str, found: Token) -> Exception:
        shown = f"'{found.text}'" if found.text else "the end of the rule"
        return self.reader.fail(found, "FR001", f"expected {what}, found {shown}")

    def weight(self, tokens: list[Token], value: Token) -> float:
        if len(tokens) != 2:
            where = tokens[2] if len(tokens) > 2 else Token("", value.line, value.end)
            raise self._expected("one number after 'with'", where)
        weight = self.reader.number(tokens[1], "a rule weight")
        if not 0.0 <= weight <= 1.0:
            raise self.reader.fail(tokens[1], "FR205", f"rule weight must lie in [0, 1], "
                                   f"found {weight:g}")
        return weight

    # --- antecedents -------------------------------------------------------------------

    def antecedent(self, tokens: list[Token], then: Token) -> m.Antecedent:
        if not tokens:
            raise self._expected("a condition", then)
        self.at = self.cursor(tokens, then)
        node = self.disjunction()
        if not self.at.at_end():
            raise self._expected("'and', 'or' or 'then'", self.at.here())
        return node

    def disjunction(self) -> m.Antecedent:
        return self.chain("or", self.conjunction, m.Or)

    def conjunction(self) -> m.Antecedent:
        return self.chain("and", self.primary, m.And)

    def chain(self, word: str, operand: Callable[[], m.Antecedent],
              node: type[m.And] | type[m.Or]) -> m.Antecedent:
        first = self.at.here()
        parts = [operand()]
        while self.at.word() == word:
            self.used.setdefault(word, self.at.take(word))
            parts.append(operand())
        if len(parts) == 1:
            return parts[0]
        return node(tuple(parts), self.reader.span(first, self.at.last()))

    def primary(self) -> m.Antecedent:
        if self.at.word() != "(":
            return self.proposition()
        opening = self.at.take("'('")
        self.depth += 1
        if self.depth > MAX_NESTING:
            raise self.reader.fail(opening, "FR006", f"parentheses nested deeper than "
                                   f"{MAX_NESTING} levels")
        inner = self.disjunction()
        self.depth -= 1
        self.at.expect(")")
        return inner

    def proposition(self) -> m.Antecedent:
        variable = self.at.take("an input")
        ref = self.input(variable)
        self.at.expect("is")
        hedges: list[Token] = []
        while self.at.word() in _FLL_HEDGES:
            hedges.append(self.at.take("a hedge"))
            if hedges[-1].text == m.ANY:
                return self.anything(ref, variable, hedges)
        term = self.at.take("a term")
        name = ref.terms.get(term.text)
        if name is None:
            kind = "output" if variable.text in self.outputs else "input"
            if kind == "output" and term.text in self.outputs[variable.text].terms:
                raise self.reader.fail(term, "FR101", f"'{term.text}' of output "
                                       f"'{variable.text}' is a Linear or Function term: a "
                                       "condition tests a fuzzy-set or Constant term")
            raise self.reader.fail(term, "FR101", f"unknown term '{term.text}' of {kind} "
                                   f"'{variable.text}'{did_you_mean(term.text, ref.terms)}")
        span = self.reader.span(variable, term)
        if not ref.enabled:  # FuzzyLite: a disabled input fulfils no proposition
            return m.Not(m.Proposition(ref.name, m.ANY, span=span), span)
        return m.Proposition(ref.name, name, tuple(h.text for h in hedges), span,
                             self.reader.span(variable), self.reader.span(term),
                             tuple(self.reader.span(h) for h in hedges))

    def anything(self, ref: InputRef, variable: Token, hedges: list[Token]) -> m.Antecedent:
        """``x is [hedges] any``: 1 under each hedge but ``not``, which makes it 0."""
        span = self.reader.span(variable, hedges[-1])
        holds = ref.enabled and sum(h.text == "not" for h in hedges) % 2 == 0
        plain = m.Proposition(ref.name, m.ANY, (), span, self.reader.span(variable),
                              self.reader.span(hedges[-1]))
        return plain if holds else m.Not(plain, span)

    def input(self, token: Token) -> InputRef:
        if token.text in self.inputs:
            return self.inputs[token.text]
        output = self.outputs.get(token.text)
        if output is not None:  # FuzzyLite reads the activation of the term so far
            return InputRef(output.name, output.enabled,
                            {k: a.term for k, a in output.terms.items() if a.term is not None})
        raise self.reader.fail(token, "FR102", f"unknown input '{token.text}'"
                               f"{did_you_mean(token.text, self.inputs)}")

    # --- consequents -------------------------------------------------------------------

    def consequents(self, tokens: list[Token], then: Token, end: Token
                    ) -> tuple[m.Assignment, ...]:
        if not tokens:
            raise self._expected("a consequent", then)
        self.at = self.cursor(tokens, end)
        found: dict[str, m.Assignment] = {}
        hedges: tuple[str, ...] = ()
        while True:
            output = self.at.take("an output")
            assignment = self.conclusion(output, hedges)
            hedges = self.hedges
            if assignment is not None:
                if assignment.output in found:
                    raise self.reader.fail(output, "FR110", f"output '{output.text}' is "
                                           "assigned twice in this rule")
                found[assignment.output] = assignment
            if self.at.at_end():
                return tuple(found.values())
            self.at.expect("and", "'and' or 'with'")

    def conclusion(self, output: Token, earlier: tuple[str, ...]) -> m.Assignment | None:
        """One ``output is [hedges] term``. FuzzyLite hedges the rule's activation in place, so
        a conclusion's hedges also act on every conclusion after it: ``earlier`` are those
        of the conclusions before, kept in `hedges` with this one's."""
        ref = self.outputs.get(output.text)
        if ref is None:
            known = f"'{output.text}' is an input" if output.text in self.inputs else \
                f"unknown output '{output.text}'{did_you_mean(output.text, self.outputs)}"
            raise self.reader.fail(output, "FR104", known)
        self.at.expect("is")
        hedges: list[Token] = []
        while self.at.word() in _FLL_HEDGES:
            hedges.append(self.at.take("a hedge"))
            if hedges[-1].text == m.ANY:
                raise self.reader.fail(hedges[-1], "FR107", "hedge 'any' in a consequent has "
                                       "no Takagi-Sugeno meaning")
        term = self.at.take("a term")
        template = ref.terms.get(term.text)
        if template is None:
            raise self.reader.fail(term, "FR101", f"unknown term '{term.text}' of output "
                                   f"'{output.text}'{did_you_mean(term.text, ref.terms)}")
        self.hedges = (*(h.text for h in hedges), *earlier)
        if not ref.enabled:
            return None
        return dataclasses.replace(template, span=self.reader.span(output, term),
                                   hedges=self.hedges)
