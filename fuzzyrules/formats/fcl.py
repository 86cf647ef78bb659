"""IEC 61131-7 Fuzzy Control Language (FCL): `loads` reads the Takagi-Sugeno subset (see
`fcl_reader`), `dumps` writes it.

Standard FCL says a Takagi-Sugeno system with singleton output terms and ``METHOD : COGS``,
point-list and singleton input terms, ``AND``/``OR`` operators, ``ACCU``, ``WITH`` weights,
``NOT``. Anything else is written in the extensions other tools read (FuzzyLite's class names
for other families, ``Linear`` and ``Function`` (formula) output terms, ``COGSS``, ``LOCK``,
hedges), or refused with ``extensions=False``.
"""

from __future__ import annotations

import itertools
import math
import re
from collections.abc import Iterator
from dataclasses import replace

import numpy as np

from .. import model as m
from ..engine.membership import FAMILIES
from ..language.printer import format_number
from ..rule_base import RuleBase
from .fcl_lexer import CONJUNCTIONS, DISJUNCTIONS, KEYWORDS
from .fcl_reader import DEFAULT_RESOLUTION, MAMDANI, loads
from .fll_formula import formula_name_problem, write_formula
from .fll_terms import write_input_term
from .reading import MAX_NESTING
from .writing import ExportError, foreign_names, refuse_power_hedges, widened

__all__ = ["dumps", "loads"]

_AND = {ours: theirs.upper() for theirs, ours in CONJUNCTIONS.items()}
_OR = {ours: theirs.upper() for theirs, ours in DISJUNCTIONS.items()}
_STANDARD_NORMS = frozenset({"MIN", "PROD", "BDIF", "MAX", "ASUM", "BSUM", "NSUM"})
_RESERVED = frozenset(KEYWORDS | {"any"})
_METHODS = {ours: theirs.upper() for theirs, ours in MAMDANI.items()}
_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


def _n(value: float) -> str:
    return format_number(value)


def _points(term: m.Term) -> list[tuple[float, float]] | None:
    """The term as FCL points, when points draw it exactly (finite, increasing x)."""
    p = term.params
    if term.family == "piecewise":
        points = list(zip(p[0::2], p[1::2], strict=True))
    elif term.family == "triangle":
        points = [(p[0], 0.0), (p[1], 1.0), (p[2], 0.0)]
    elif term.family == "trapezoid":
        points = [(p[0], 0.0), (p[1], 1.0), (p[2], 1.0), (p[3], 0.0)]
    elif term.family == "ramp":
        points = [(p[0], 0.0), (p[1], 1.0)] if p[0] < p[1] else [(p[1], 1.0), (p[0], 0.0)]
    else:
        return None
    xs = [x for x, _ in points]
    if all(math.isfinite(x) for x in xs) and all(a < b for a, b in itertools.pairwise(xs)):
        return points
    return None


_LINEAR_PIECES = ("triangle", "trapezoid", "ramp", "rectangle", "piecewise")


def _clipped(v: m.InputVariable) -> dict[str, str] | None:
    """Each term of an input clipped to its universe as FCL points whose first and last lie on
    the universe's ends: both tools hold a point list's end values beyond it, which is the
    membership of the clipped value. None when a term is not piecewise linear or has a
    vertical edge inside the universe, which points cannot draw."""
    low, high = v.universe.low, v.universe.high
    if not (math.isfinite(low) and math.isfinite(high)) or not v.terms:
        return None
    written: dict[str, str] = {}
    for t in v.terms:
        if t.family not in _LINEAR_PIECES:
            return None
        corners = t.params[0::2] if t.family == "piecewise" else t.params
        xs = sorted({low, high, *(x for x in corners if low < x < high)})
        kind = FAMILIES[t.family]
        ys = kind.membership(np.array(xs), t.params)
        # between corners a piecewise-linear term is linear: check it at quarter points
        # (a vertical edge inside the universe is not, and is refused)
        probe = np.array([a + f * (b - a) for a, b in itertools.pairwise(xs)
                          for f in (0.25, 0.5, 0.75)])
        if not np.allclose(kind.membership(probe, t.params), np.interp(probe, xs, ys),
                           rtol=0, atol=1e-12):
            return None
        written[t.name] = " ".join(f"({_n(x)}, {_n(float(y))})"
                                   for x, y in zip(xs, ys, strict=True))
    return written


def _problem(name: str) -> str | None:
    """Why FCL cannot hold ``name``: IEC 61131-3 identifiers (FuzzyLite and jFuzzyLogic read
    the same) are ASCII letters, digits and ``_``, and no keyword."""
    if not _IDENTIFIER.fullmatch(name):
        return "an FCL name has only ASCII letters, digits and '_', not starting with a digit"
    if name.lower() in _RESERVED:
        return "it is an FCL keyword"
    return None


def _variables(rb: RuleBase) -> list[m.InputVariable | m.OutputVariable]:
    return [*rb.inputs, *rb.outputs]


class _Writer:
    def __init__(self, rb: RuleBase, extensions: bool) -> None:
        self.rb, self.extensions = rb, extensions
        variables = [*(v.name for v in rb.inputs), *(o.name for o in rb.outputs)]
        formulas = any(a.value is None and a.term is None for r in rb.rules
                       for a in r.consequents)
        self.names = foreign_names(variables, lambda n: _problem(n) or (
            formula_name_problem(n) if formulas else None), "FCL")
        self.terms = {v.name: foreign_names([t.name for t in v.terms], _problem, "FCL")
                      for v in _variables(rb)}
        # each distinct consequent without a term: its generated term's name and definition
        self.generated: dict[str, dict[object, tuple[str, str]]] = {o.name: {} for o in
                                                                     rb.outputs}
        # IEC 61131-7 has ACCU in the RULEBLOCK, which FuzzyLite C++ refuses ("keyword <ACCU>
        # not recognized"); in each DEFUZZIFY both FuzzyLite and jFuzzyLogic read it
        aggregates = {o.aggregate for o in rb.outputs}
        self.block_accu = aggregates.pop() if len(aggregates) == 1 and not extensions \
            else None
        for rule in rb.rules:
            for a in rule.consequents:
                if a.term is None:
                    self.generate(a, rule)

    def extension(self, what: str) -> None:
        if not self.extensions:
            raise ExportError(f"{what} is not standard FCL (IEC 61131-7); allow the "
                              "extensions to write it")

    def generate(self, a: m.Assignment, rule: m.Rule) -> None:
        known = self.generated[a.output]
        key = a.formula or a.value
        if key in known:
            return
        if a.value is None:
            assert a.expr is not None  # a nonlinear consequent keeps its expression
            self.extension(f"{rule.label}: a formula consequent (FuzzyLite's Function)")
            constants = {c.name: c.value for c in self.rb.constants}
            shapes = {s.name: s.shape for s in self.rb.arrays}
            text = f"Function {write_formula(a.expr, self.names, constants, shapes)}"
        elif a.value.is_constant:
            text = _n(a.value.constant)
        else:
            self.extension(f"{rule.label}: a first-order consequent (Linear)")
            coefficients = " ".join(_n(a.value.coefficient(v.name)) for v in self.rb.inputs)
            text = f"Linear {coefficients} {_n(a.value.constant)}"
        taken = {t.lower() for t in self.terms[a.output].values()} | \
            {n.lower() for n, _ in known.values()}
        k = len(known) + 1
        while f"{self.names[a.output]}_{k}".lower() in taken:
            k += 1
        known[key] = (f"{self.names[a.output]}_{k}", text)

    # --- sections ----------------------------------------------------------------------

    def header(self) -> Iterator[str]:
        name = self.rb.name or "fuzzyrules"
        if _problem(name) is not None:
            raise ExportError(f"FCL cannot hold the name '{name}': {_problem(name)}")
        yield f"FUNCTION_BLOCK {name}"
        for kind, variables in (("VAR_INPUT", self.rb.inputs), ("VAR_OUTPUT", self.rb.outputs)):
            yield ""
            yield kind
            yield from (f"    {self.names[v.name]} : REAL;" for v in variables)
            yield "END_VAR"

    def fuzzify(self) -> Iterator[str]:
        for v in self.rb.inputs:
            yield from ("", f"FUZZIFY {self.names[v.name]}")
            # clipping by the terms themselves: standard, and read by FuzzyLite and jFuzzyLogic
            clipped = _clipped(v) if v.outside == "clip" else None
            for t in v.terms:
                text = clipped[t.name] if clipped is not None else self.input_term(t, v)
                yield f"    TERM {self.terms[v.name][t.name]} := {text};"
            if v.outside != "allow" and clipped is None:  # IEC's FUZZIFY has no RANGE
                self.extension(f"input '{v.name}' clipped to its range (RANGE and LOCK : "
                               "RANGE in FUZZIFY)")
                yield f"    RANGE := ({_n(v.universe.low)} .. {_n(v.universe.high)});"
                yield "    LOCK : RANGE;"
            yield "END_FUZZIFY"

    def input_term(self, t: m.Term, v: m.InputVariable) -> str:
        if t.family == "singleton":
            return _n(t.params[0])
        points = _points(t)
        if points is not None:
            return " ".join(f"({_n(x)}, {_n(y)})" for x, y in points)
        self.extension(f"term '{t.name}' of input '{v.name}' ({t.family})")
        return write_input_term(t, v)

    def defuzzify(self) -> Iterator[str]:
        for o in self.rb.outputs:
            yield from ("", f"DEFUZZIFY {self.names[o.name]}")
            carrier = m.InputVariable(o.name, o.universe or m.Universe(0.0, 1.0), (), None,
                                      "allow")
            for t in o.terms:
                if t.family == "singleton" and not o.mamdani:
                    text = _n(t.params[0])
                elif o.mamdani:
                    text = self.input_term(t, carrier)
                else:  # Tsukamoto: FuzzyLite's class, which says the term is monotonic
                    self.extension(f"output '{o.name}' with monotonic (Tsukamoto) terms")
                    text = write_input_term(t, carrier)
                yield f"    TERM {self.terms[o.name][t.name]} := {text};"
            if o.mamdani:
                yield from self.mamdani(o)
                continue
            for name, text in self.generated[o.name].values():
                yield f"    TERM {name} := {text};"
            if o.defuzzifier == "weighted_sum":
                self.extension(f"output '{o.name}' as a weighted sum (METHOD : COGSS)")
            yield f"    METHOD : {'COGS' if o.defuzzifier == 'weighted_average' else 'COGSS'};"
            if o.aggregate is not None and self.block_accu is None:
                yield f"    ACCU : {self.norm(_OR, o.aggregate)};"
            yield from self.output_settings(o)
            yield "END_DEFUZZIFY"

    def mamdani(self, o: m.OutputVariable) -> Iterator[str]:
        """METHOD, ACCU and the other settings of a Mamdani output, then its end."""
        assert o.universe is not None and o.resolution is not None
        method = _METHODS[o.defuzzifier]
        if method == "MM":
            self.extension(f"output '{o.name}' defuzzified by mean of maximum (METHOD : MM)")
        yield f"    METHOD : {method};"
        if self.block_accu is None and o.aggregate is not None:
            yield f"    ACCU : {self.norm(_OR, o.aggregate)};"
        universe = o.universe
        if o.points:
            low, high = widened(o)
            universe = m.Universe(low, high)
        settings = list(self.output_settings(replace(o, universe=universe)))
        if o.resolution != DEFAULT_RESOLUTION:
            self.extension(f"output '{o.name}' defuzzified on {o.resolution} divisions "
                           "(RESOLUTION)")
            settings.append(f"    RESOLUTION := {o.resolution};")
        yield from settings
        yield "END_DEFUZZIFY"

    def output_settings(self, o: m.OutputVariable) -> Iterator[str]:
        no_default = o.default is None or math.isnan(o.default)
        if o.hold and no_default:
            # IEC 61131-7's NC; FuzzyLite C++ 6.0 needs a number before it, which jFuzzyLogic
            # (given standard FCL) would not read
            yield "    DEFAULT := nan | NC;" if self.extensions else "    DEFAULT := NC;"
        elif o.default is not None:
            if not math.isfinite(o.default):  # IEC 61131-7 numbers are finite literals
                self.extension(f"output '{o.name}' defaulting to {_n(o.default)}")
            yield f"    DEFAULT := {_n(o.default)};"
        if o.universe is not None:
            yield f"    RANGE := ({_n(o.universe.low)} .. {_n(o.universe.high)});"
        locks = [word for word, on in (("PREVIOUS", o.hold and not no_default),
                                       ("RANGE", o.clip)) if on]
        if locks:
            self.extension(f"output '{o.name}' with LOCK : {', '.join(locks)}")
            yield f"    LOCK : {', '.join(locks)};"

    def norm(self, table: dict[str, str], ours: str) -> str:
        word = table[ours]
        if word not in _STANDARD_NORMS:
            self.extension(f"operator {ours} ({word})")
        return word

    def blocks(self) -> Iterator[str]:
        groups: dict[str | None, list[m.Rule]] = {}
        for rule in self.rb.rules:
            groups.setdefault(rule.block, []).append(rule)
        number = 0
        for label, rules in groups.items():
            block = next((b for b in self.rb.blocks if b.name == label), None)
            conj, disj = (block.conjunction, block.disjunction) if block else \
                (self.rb.conjunction, self.rb.disjunction)
            yield from ("", f"RULEBLOCK {label or 'rules'}",
                        f"    AND : {self.norm(_AND, conj)};", f"    OR : {self.norm(_OR, disj)};",
                        f"    ACT : {_act(self.rb, rules)};")
            if self.block_accu is not None:
                yield f"    ACCU : {self.norm(_OR, self.block_accu)};"
            for rule in rules:
                for a in rule.consequents:
                    number += 1
                    yield f"    {self.rule(rule, a, number)}"
            yield "END_RULEBLOCK"

    def rule(self, rule: m.Rule, a: m.Assignment, number: int) -> str:
        """One conclusion per rule, rule words in lower case: FuzzyLite reads only ``if is
        then and or with not`` and ``and`` between conclusions, jFuzzyLogic only ``,``; both
        add each conclusion to its output, so one rule per conclusion means the same."""
        label = rule.id if rule.id and len(rule.consequents) == 1 and (
            rule.id.isidentifier() or rule.id.isdigit()) and rule.id.lower() not in _RESERVED \
            else str(number)
        weight = f" with {_n(rule.weight)}" if rule.weight != 1.0 else ""
        refuse_power_hedges(rule, "FCL")
        return (f"RULE {label} : if {self.condition(rule.antecedent, rule)} then "
                f"{self.conclusion(a, rule)}{weight};")

    def conclusion(self, a: m.Assignment, rule: m.Rule) -> str:
        if a.hedges:
            self.extension(f"{rule.label}: hedges on a conclusion")
        term = self.terms[a.output][a.term] if a.term is not None else \
            self.generated[a.output][a.formula or a.value][0]
        return " ".join([self.names[a.output], "is", *a.hedges, term])

    def condition(self, a: m.Antecedent, rule: m.Rule, depth: int = 0) -> str:
        """``a`` in FCL, parenthesised only where the reader's left fold needs it: under
        ``NOT`` and around compound operands, except a first operand of the same operator
        (``(a AND b) AND c`` folds as ``a AND b AND c``; ``a AND (b AND c)`` rounds otherwise).
        ``depth`` counts the levels open as the reader does (``NOT`` and ``(`` one each)."""
        if depth > MAX_NESTING:
            raise ExportError(f"{rule.label}: the condition nests deeper than the "
                              f"{MAX_NESTING} levels (NOT and parentheses) FCL is read with")
        if isinstance(a, m.Proposition):
            if a.term == m.ANY or [h for h in a.hedges if h != "not"] or len(a.hedges) > 1:
                self.extension(f"{rule.label}: hedges or 'any' in a condition")
            if self.rb.is_output(a.variable):
                self.extension(f"{rule.label}: a condition on output '{a.variable}' "
                               "(FuzzyLite's chained rules)")
                if (a.variable, a.term) in {(c.output, c.term) for c in rule.consequents} \
                        and len(rule.consequents) > 1:
                    raise ExportError(f"{rule.label}: its condition tests '{a.variable} is "
                                      f"{a.term}', which it concludes beside another output: "
                                      "one FCL rule per conclusion would read the first")
            term = a.term if a.term == m.ANY else self.terms[a.variable][a.term]
            return " ".join([self.names[a.variable], "is", *a.hedges, term])
        if isinstance(a, m.Not):
            return f"not ({self.condition(a.operand, rule, depth + 2)})"
        parts = [self.condition(o, rule, depth) if isinstance(o, (m.Proposition, m.Not)) or
                 (k == 0 and type(o) is type(a)) else f"({self.condition(o, rule, depth + 1)})"
                 for k, o in enumerate(a.operands)]
        return (" and " if isinstance(a, m.And) else " or ").join(parts)


def _act(rb: RuleBase, rules: list[m.Rule]) -> str:
    """The block's ACT: the one implication of the Mamdani outputs its rules conclude."""
    found = {o.implication for r in rules for a in r.consequents
             if (o := rb.output(a.output)).implication is not None}
    if len(found) > 1 or not found <= {"min", "product"}:
        raise ExportError("an FCL rule block implies its outputs with ACT : MIN or PROD, one "
                          f"per block; these rules' outputs use {', '.join(sorted(found))}")
    return "PROD" if found == {"product"} else "MIN"


def dumps(rb: RuleBase, *, extensions: bool = True) -> str:
    """``rb`` as FCL text; with ``extensions=False`` only standard IEC 61131-7 constructs,
    `ExportError` naming the first that is not."""
    writer = _Writer(rb, extensions)
    lines = [*writer.header(), *writer.fuzzify(), *writer.defuzzify(), *writer.blocks(), "",
             "END_FUNCTION_BLOCK"]
    return "\n".join(lines) + "\n"
