"""Resolving rules, tables and expectations against a file's declarations.

`RuleStatements` works for `semantics._Builder`, which owns the declarations and the list of
diagnostics; every method either returns resolved model nodes or records a diagnostic and
raises `Failed` so the caller skips that statement.
"""

from __future__ import annotations

import dataclasses
import re
from collections.abc import Iterator, Mapping
from fractions import Fraction
from typing import Protocol

from .. import model as m
from ..engine.formulas import check_formula
from ..engine.operators import HEDGES, power_hedge
from ..engine.tsukamoto import INVERSES
from ..errors import Span
from . import tree as t
from .arithmetic import FUNCTIONS, ExprError, did_you_mean, element_name, linear_form
from .keywords import COVERAGE
from .printer import format_expr

__all__ = ["Failed", "RuleStatements"]


class Failed(Exception):
    """Raised after a diagnostic was recorded, to skip the broken statement."""


class _Declarations(Protocol):
    inputs: dict[str, m.InputVariable]
    outputs: dict[str, m.OutputVariable]
    arrays: dict[str, m.InputArray]
    declared: dict[str, tuple[str, Span]]
    invalid_terms: set[str]
    constant_values: dict[str, float]

    def error(self, span: Span, code: str, message: str) -> Failed: ...

    def value(self, expr: m.Expr, *, allow_nan: bool = False) -> float: ...


class RuleStatements:
    def __init__(self, owner: _Declarations) -> None:
        self.owner = owner
        self.shapes = {name: a.shape for name, a in owner.arrays.items()}
        # every input by its position, built once: consequents list coefficients in this order
        self.variables = {name: k for k, name in enumerate(owner.inputs)}

    def _fail(self, exc: ExprError) -> Failed:
        return self.owner.error(exc.span, exc.code, exc.message)

    # --- rules -------------------------------------------------------------------------

    def rule(self, r: t.RuleDecl, block: str | None = None) -> m.Rule:
        constants = self.owner.constant_values
        antecedent = self.antecedent(r.antecedent, constants)
        consequents: list[m.Assignment] = []
        seen: set[str] = set()
        for c in r.consequents:
            if c.output.name in seen:
                raise self.owner.error(c.output.span, "FR110", f"output '{c.output.name}' is "
                                       "assigned twice in this rule")
            seen.add(c.output.name)
            consequents.append(self.consequent(c, constants))
        weight = self.weight(r.weight)
        return m.Rule(antecedent, tuple(consequents), weight,
                      r.id.name if r.id is not None else None, r.weight, r.span, block)

    def weight(self, expr: m.Expr | None) -> float:
        if expr is None:
            return 1.0
        weight = self.owner.value(expr)
        if not 0.0 <= weight <= 1.0:
            raise self.owner.error(expr.span, "FR205",
                                   f"rule weight must lie in [0, 1], found {weight:g}")
        return weight

    def antecedent(self, a: m.Antecedent, constants: Mapping[str, float]) -> m.Antecedent:
        """``a`` with every input reference resolved (``obstacle[row, col]`` -> ``[2,3]``)."""
        if isinstance(a, m.Proposition):
            return self.proposition(a, constants)
        if isinstance(a, m.Not):
            nots = []  # a chain of `not` in a loop: nothing to resolve in the nots themselves
            while isinstance(a, m.Not):
                nots.append(a)
                a = a.operand
            resolved_operand = self.antecedent(a, constants)
            for n in reversed(nots):
                resolved_operand = m.Not(resolved_operand, n.span)
            return resolved_operand
        resolved, failed = [], False
        for operand in a.operands:
            try:
                resolved.append(self.antecedent(operand, constants))
            except Failed:
                failed = True
        if failed:
            raise Failed()
        return dataclasses.replace(a, operands=tuple(resolved))

    def proposition(self, p: m.Proposition, constants: Mapping[str, float]) -> m.Proposition:
        name = p.variable
        if p.indices:
            try:
                name = element_name(m.Indexed(p.variable, p.indices, p.variable_span),
                                    constants, self.shapes)
            except ExprError as exc:
                raise self._fail(exc) from None
        variable: m.InputVariable | m.OutputVariable | None = self.owner.inputs.get(name)
        if variable is None and not p.indices:
            variable = self.owner.outputs.get(name)  # FuzzyLite's chained rules (docs/dsl.md)
        if variable is None:
            self._unknown_input(p)
        assert variable is not None
        known = [*HEDGES, *(tm.name for tm in variable.terms)]
        hedges = tuple(self.hedge(h, span, known)
                       for h, span in zip(p.hedges, p.hedge_spans, strict=True))
        if variable.term(p.term) is None and p.term != m.ANY:
            if p.term in self.owner.invalid_terms:  # its definition's error says enough
                raise Failed
            names = [x.name for x in variable.terms]
            kind = "input" if isinstance(variable, m.InputVariable) else "output"
            if not names and kind == "output":
                raise self.owner.error(p.variable_span, "FR102", f"'{name}' is an output "
                                       "without terms; a condition tests an input or a term "
                                       "of an output that earlier rules conclude")
            raise self.owner.error(p.term_span, "FR101", f"unknown term '{p.term}' of {kind} "
                                   f"'{name}'{did_you_mean(p.term, names)}")
        return dataclasses.replace(p, variable=name, indices=(), hedges=hedges)

    def hedge(self, name: str, span: Span, known: list[str]) -> str:
        """A hedge word, or a power hedge in its canonical spelling (``power(1.5)`` is
        ``power(3/2)``); FR107 for anything else."""
        if name in HEDGES:
            return name
        found = re.fullmatch(r"(\w+)\(([0-9.eE+-]+)(?:/([0-9.eE+-]+))?\)", name)
        if found is None:
            raise self.owner.error(span, "FR107", f"unknown hedge '{name}'"
                                   f"{did_you_mean(name, known)}")
        if found[1] != "power":
            raise self.owner.error(span, "FR107", f"unknown hedge '{found[1]}(...)': the "
                                   "hedge with a number is power(p), e.g. power(3), power(1/3)")
        try:
            exponent = Fraction(found[2]) / Fraction(found[3] or 1)
            return power_hedge(exponent)
        except (ValueError, ZeroDivisionError):
            raise self.owner.error(span, "FR107", f"{name}: a power hedge needs an exponent "
                                   "above 0, such as power(3) or power(1/3)") from None

    def _unknown_input(self, p: m.Proposition) -> None:
        if p.variable in self.owner.arrays:
            shape = self.owner.arrays[p.variable].shape
            raise self.owner.error(p.variable_span, "FR102", f"input array '{p.variable}' "
                                   f"needs an index here, e.g. '{p.variable}"
                                   f"[{', '.join('0' for _ in shape)}]'")
        names = [n for n in self.owner.inputs if "[" not in n] + list(self.owner.arrays)
        raise self.owner.error(p.variable_span, "FR102", f"unknown input '{p.variable}'"
                               f"{did_you_mean(p.variable, names)}")

    def consequent(self, c: t.ConsequentDecl, constants: Mapping[str, float]) -> m.Assignment:
        output = self.output(c.output)
        hedges = tuple(self.hedge(h.name, h.span, [*HEDGES]) for h in c.hedges)
        if c.term is not None:
            term = output.term(c.term.name)
            if term is None and c.term.name in self.owner.invalid_terms:
                raise Failed
            if term is None:
                names = [x.name for x in output.terms]
                raise self.owner.error(c.term.span, "FR101", f"unknown term '{c.term.name}' "
                                       f"of output '{output.name}'"
                                       f"{did_you_mean(c.term.name, names)}")
            if output.mamdani or term.family in INVERSES:  # a fuzzy set, or Tsukamoto's
                return m.Assignment(output.name, None, None, c.term.name, c.span, hedges)
            if term.family != "singleton":
                raise self.owner.error(c.term.span, "FR202", f"term '{term.name}' is a "
                                       f"{term.family}(); a term of a {output.defuzzifier} "
                                       "output is a singleton(value) or monotonic (Tsukamoto: "
                                       f"{', '.join(INVERSES)})")
            return m.Assignment(output.name, m.Linear(term.params[0]), None, c.term.name,
                                c.span, hedges)
        assert c.expr is not None
        if output.mamdani:
            raise self.owner.error(c.span, "FR202", f"'{output.name}' is a "
                                   f"{output.defuzzifier} output: its rules choose one of its "
                                   f"terms ('{output.name} is TERM'), not a value")
        value = self.consequent_value(c.expr, constants, output.name)
        formula = format_expr(c.expr) if value is None else None
        return m.Assignment(output.name, value, c.expr, None, c.span, formula=formula)

    def consequent_value(self, expr: m.Expr, constants: Mapping[str, float],
                         output: str) -> m.Linear | None:
        """The linear form of ``expr``, or None for a valid nonlinear formula."""
        try:
            return linear_form(expr, constants, self.variables, self.shapes)
        except ExprError as exc:
            if exc.code not in ("FR103", "FR206"):
                raise self._fail(exc) from None
            linear_error = exc
        names = list(self.owner.outputs)
        earlier = names[:names.index(output)]
        later = _mentioned(expr, set(names[names.index(output):]))
        if later:
            raise self.owner.error(later.span, "FR206", f"'{output}' cannot use output "
                                   f"'{later.name}': a consequent may use only outputs "
                                   "declared before its own")
        try:
            check_formula(expr, constants, self.owner.inputs, self.shapes, earlier)
        except ExprError as exc:
            raise self._fail(linear_error if exc.code == "FR103" and not earlier else exc) \
                from None
        return None

    def output(self, ident: t.Ident) -> m.OutputVariable:
        output = self.owner.outputs.get(ident.name)
        if output is None:
            if ident.name in self.owner.inputs or ident.name in self.owner.arrays:
                raise self.owner.error(ident.span, "FR104", f"'{ident.name}' is an input; "
                                       "a rule assigns outputs")
            raise self.owner.error(ident.span, "FR104", f"unknown output '{ident.name}'"
                                   f"{did_you_mean(ident.name, self.owner.outputs)}")
        return output

    def linear(self, expr: m.Expr, constants: Mapping[str, float]) -> m.Linear:
        try:
            return linear_form(expr, constants, self.variables, self.shapes)
        except ExprError as exc:
            raise self._fail(exc) from None

    # --- tables ------------------------------------------------------------------------

    def table(self, s: t.TableDecl) -> list[m.Rule]:
        """One rule per cell; each keeps its cell's position for messages and explanations."""
        output = self.output(s.output)
        if output.mamdani:
            raise self.owner.error(s.output.span, "FR202", f"'{output.name}' is a "
                                   f"{output.defuzzifier} output: a table gives values, which "
                                   "only weighted outputs take")
        if len(s.indices) > 2:
            raise self.owner.error(s.span, "FR202", "a table has one or two indices")
        for ident in s.indices:
            if ident.name in self.owner.declared:
                raise self.owner.error(ident.span, "FR110", f"table index '{ident.name}' "
                                       "hides a name declared elsewhere")
        if len(s.indices) == 1 and len(s.rows) != 1:
            raise self.owner.error(s.span, "FR202", f"a table with one index has one row, "
                                   f"found {len(s.rows)}")
        width = len(s.rows[0])
        for row in s.rows:
            if len(row) != width:
                raise self.owner.error(row[0].span, "FR202", f"table row has {len(row)} "
                                       f"cells, expected {width} like the first row")
        weight = self.weight(s.weight)
        rules = []
        for r, c, cell in _cells(s.rows):
            names = [i.name for i in s.indices]
            position = dict(zip(names, (float(r), float(c)) if len(names) == 2 else (float(c),),
                                strict=True))
            constants = {**self.owner.constant_values, **position}
            antecedent = self.antecedent(s.antecedent, constants)
            expr = self.label(cell.value, s.labels)
            value = self.linear(expr, constants)
            label = ",".join(str(int(v)) for v in position.values())
            assignment = m.Assignment(output.name, value, expr, None, cell.span)
            rules.append(m.Rule(antecedent, (assignment,), weight, f"{s.name.name}[{label}]",
                                s.weight, cell.span))
        return rules

    def label(self, value: m.Expr, prefix: t.Ident | None) -> m.Expr:
        """A cell's name, qualified by the table's ``labels`` prefix where that names a constant."""
        if prefix is None or not isinstance(value, m.Name):
            return value
        qualified = f"{prefix.name}_{value.name}"
        if qualified in self.owner.constant_values:
            return m.Name(qualified, value.span)
        if value.name in self.owner.constant_values:
            return value
        raise self.owner.error(value.span, "FR103", f"unknown label '{value.name}': no constant "
                               f"'{qualified}' or '{value.name}'")

    # --- expectations ------------------------------------------------------------------

    def expectation(self, s: t.ExpectDecl) -> m.Expectation:
        """A comparison; a bare output name makes it a claim about every point."""
        for operand in s.operands:
            self.check_expect_expr(operand)
        tolerance = self._tolerance(s.tolerance, s.span)
        outputs = {*self.owner.outputs, COVERAGE}
        if not any(any(self._calls(o)) or _mentioned(o, outputs) for o in s.operands):
            raise self.owner.error(s.span, "FR302", "an expectation compares outputs or "
                                   "'coverage': call one, e.g. 'reward(free=1)'")
        return m.Expectation(s.operands, s.operators, tolerance, span=s.span,
                             spelling=s.spelling)

    def monotonic(self, s: t.MonotoneDecl) -> m.Monotonic:
        """``expect y increasing in x``: an output, and one scalar input or array element."""
        if s.output.name not in self.owner.outputs:
            raise self.owner.error(s.output.span, "FR104", f"unknown output '{s.output.name}'"
                                   f"{did_you_mean(s.output.name, self.owner.outputs)}")
        name = self._element(s.input) if isinstance(s.input, m.Indexed) else s.input.name
        if name in self.owner.arrays:
            first = ", ".join(["0"] * len(self.shapes[name]))
            raise self.owner.error(s.input.span, "FR102", f"'{name}' is an input array: name "
                                   f"one element, e.g. '{name}[{first}]'")
        if name not in self.owner.inputs:
            names = [n for n in self.owner.inputs if "[" not in n]
            raise self.owner.error(s.input.span, "FR102", f"unknown input '{name}'"
                                   f"{did_you_mean(name, names)}")
        tolerance = self._tolerance(s.tolerance, s.span)
        return m.Monotonic(s.output.name, name, s.increasing, tolerance, s.span)

    def _tolerance(self, expr: m.Expr | None, span: Span) -> float:
        tolerance = self.owner.value(expr) if expr is not None else 0.0
        if tolerance < 0:
            raise self.owner.error(expr.span if expr else span, "FR207",
                                   f"tolerance must not be negative, found {tolerance:g}")
        return tolerance

    def _element(self, target: m.Indexed) -> str:
        try:
            return element_name(target, self.owner.constant_values, self.shapes)
        except ExprError as exc:
            raise self._fail(exc) from None

    def _calls(self, e: m.Expr) -> Iterator[m.Call]:
        if isinstance(e, m.Call) and e.func in self.owner.outputs:
            yield e
        for child in _children(e):
            yield from self._calls(child)

    def check_expect_expr(self, e: m.Expr) -> None:
        if isinstance(e, m.Call) and e.func in self.owner.outputs:
            self.output_call(e)
            return
        if isinstance(e, m.Call) and e.func not in FUNCTIONS:
            raise self.owner.error(e.span, "FR104", f"unknown output '{e.func}'"
                                   f"{did_you_mean(e.func, [*self.owner.outputs, *FUNCTIONS])}")
        if isinstance(e, (m.Name, m.Indexed)):
            known = self.owner.constant_values
            if isinstance(e, m.Name) and (e.name in known or e.name in EXPECT_NAMES
                                          or e.name in self.owner.outputs):
                return  # a bare output: its value at every point of the domain
            raise self.owner.error(e.span, "FR103", "an expectation uses constants and output "
                                   "calls; give inputs as arguments, e.g. 'reward(free=1)'")
        for child in _children(e):
            self.check_expect_expr(child)

    def output_call(self, call: m.Call) -> None:
        given = set()
        for arg in call.args:
            if not isinstance(arg, m.Keyword):
                raise self.owner.error(arg.span, "FR001", f"give inputs by name: "
                                       f"'{call.func}(input=value, ...)'")
            target = arg.target
            if isinstance(target, m.Indexed):
                name = self._element(target)
            elif target.name in self.owner.inputs or target.name in self.owner.arrays:
                name = target.name
            else:
                names = [n for n in self.owner.inputs if "[" not in n] + list(self.owner.arrays)
                raise self.owner.error(target.span, "FR102", f"unknown input '{target.name}'"
                                       f"{did_you_mean(target.name, names)}")
            if name in given:
                raise self.owner.error(target.span, "FR110", f"input '{name}' given twice")
            given.add(name)
            self.owner.value(arg.value)
        for variable in self.owner.inputs.values():
            if variable.name in given or variable.array in given:
                continue
            if not variable.universe.low <= 0.0 <= variable.universe.high:
                u = variable.universe
                raise self.owner.error(call.span, "FR303", f"input '{variable.name}' is not "
                                       f"given, and its universe [{u.low:g}, {u.high:g}] does "
                                       "not contain the default 0; give it a value")


EXPECT_NAMES = ("pi", "e", "inf", COVERAGE)


def _mentioned(e: m.Expr, names: set[str]) -> m.Name | None:
    """The first Name in ``e`` that is one of ``names``."""
    if isinstance(e, m.Name) and e.name in names:
        return e
    return next((found for c in _children(e) if (found := _mentioned(c, names))), None)


def _cells(rows: tuple[tuple[t.TableCell, ...], ...]) -> Iterator[tuple[int, int, t.TableCell]]:
    for r, row in enumerate(rows):
        for c, cell in enumerate(row):
            yield r, c, cell


def _children(e: m.Expr) -> tuple[m.Expr, ...]:
    if isinstance(e, (m.Unary, m.Unit)):
        return (e.operand,)
    if isinstance(e, m.Binary):
        return (e.left, e.right)
    if isinstance(e, m.Call):
        return e.args
    if isinstance(e, m.Keyword):
        return (e.value,)
    return ()
