"""Generate straight-line source for one rule base: a point function and a batch kernel.

The source evaluates one point with no arrays and no temporaries beyond local floats: each
(input, term) membership once, each hedged literal once, each rule's antecedent as a fold of
its norm, then each output's weighted constants, input coefficients and total weight, read
from the numpy path's own consequent matrix so both paths sum the same numbers. ``core``
returns (numerator, denominator) per output; ``kernel`` loops over a slice of points, clips
the inputs and defuzzifies, and counts the points it cannot decide (a non-finite input, an
``outside error`` value beyond its universe, no rule fired without a default) so the caller can
let the numpy path raise the exact error. What the forms cannot express raises `Unsupported`.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass
from typing import TYPE_CHECKING

from .. import model as m
from .consequents import Consequents
from .scalar_forms import (
    CONJUNCTION_FORMS,
    DISJUNCTION_FORMS,
    difference,
    gaussian_form,
    hedge_form,
    literal,
    membership_form,
    plateau_form,
)

if TYPE_CHECKING:
    from ..rule_base import RuleBase

__all__ = ["Output", "Source", "Unsupported", "degrees", "generate", "source"]

_LARGEST = sys.float_info.max  # finite bounds of an `outside allow` input: NaN and inf fail


_CHUNK = 64  # terms per generated sum expression


class Unsupported(Exception):
    """A rule base feature only the numpy path evaluates; the message names it."""


@dataclass(frozen=True)
class Output:
    """How an output is finished from its (numerator, denominator)."""

    name: str
    average: bool
    default: float | None
    clip: tuple[float, float] | None


@dataclass(frozen=True)
class Source:
    """The generated function bodies and what the callers need to know about them."""

    body: tuple[str, ...]  # statements from x0.. to n0, d0, ...
    inputs: int
    outputs: tuple[Output, ...]
    low: tuple[float, ...]
    high: tuple[float, ...]
    strict: tuple[bool, ...]
    strengths: tuple[str, ...] = ()  # each rule's degree after the body, for activations
    # body lines numba compiles otherwise: (line, statement), the same numbers (`plateau`)
    compiled_lines: tuple[tuple[int, str], ...] = ()

    def module(self, header: str) -> str:
        """A module defining ``core`` and ``kernel``, decorated by ``header``'s ``*_jit``."""
        xs = ", ".join(f"x{i}" for i in range(self.inputs))
        nd = "".join(f"n{k}, d{k}, " for k in range(len(self.outputs)))
        body = list(self.body)
        for line, statement in self.compiled_lines:
            body[line] = statement
        lines = [header, "", ""]
        if self.compiled_lines:
            lines += [*_PLATEAU, ""]
        lines += ["@core_jit", f"def core({xs}):"]
        lines += [f"    {s}" for s in body]
        lines += [f"    return ({nd})", ""]
        arrays = ", ".join([*(f"a{i}" for i in range(self.inputs)),
                            *(f"o{k}" for k in range(len(self.outputs)))])
        lines += ["", "@kernel_jit", f"def kernel({arrays}, start, stop):", "    bad = 0",
                  "    for j in range(start, stop):"]
        lines += [f"        {s}" for s in self._clipped_inputs()]
        lines += [f"        {s}" for s in body]
        for k, out in enumerate(self.outputs):
            lines += [f"        {s}" for s in finish_lines(k, out, f"o{k}[j]", "bad += 1")]
        lines += ["    return bad", ""]
        return "\n".join(lines)

    def _clipped_inputs(self) -> list[str]:
        lines = []
        for i in range(self.inputs):
            low, high = literal(self.low[i]), literal(self.high[i])
            lines += [f"x{i} = a{i}[j]", f"if not ({low} <= x{i} <= {high}):"]
            lines.append(f"    if {'True' if self.strict[i] else f'x{i} != x{i}'} or "
                         f"x{i} == INF or x{i} == -INF:")
            lines += ["        bad += 1", "        continue",
                      f"    x{i} = {low} if x{i} < {low} else {high}"]
        return lines


# A triangle's or trapezoid's degree (finite a < b <= c < d) as the point path's
# conditional form computes it (`scalar_forms`), but with both sides divided first and the
# tests joined by bitwise operators, so the compiled kernel selects rather than branches:
# the same numbers, and no branch to mispredict where points fall at random across terms.
_PLATEAU = ["@core_jit", "def plateau(x, a, b, c, d, rise, fall):",
            "    v = (x - a) / rise if x < b else (d - x) / fall",
            "    v = 1.0 if (b <= x) & (x <= c) else v",
            "    return 0.0 if (x < a) | (x > d) else v", ""]


def finish_lines(k: int, out: Output, target: str, no_fire: str) -> list[str]:
    """Statements setting ``target`` to output ``k``'s value, ``no_fire`` when none fired."""
    value = f"n{k} / d{k}" if out.average else f"n{k}"
    fallback = no_fire if out.default is None else f"{target} = {literal(out.default)}"
    lines = [f"if d{k} != 0.0:", f"    {target} = {value}", "else:", f"    {fallback}"]
    if out.clip is not None:
        low, high = literal(out.clip[0]), literal(out.clip[1])
        lines += [f"if {target} < {low}:", f"    {target} = {low}",
                  f"elif {target} > {high}:", f"    {target} = {high}"]
    return lines


class _Builder:
    def __init__(self, rb: RuleBase) -> None:
        self.rb = rb
        self.index = {v.name: i for i, v in enumerate(rb.inputs)}
        self.lines: list[str] = []
        self.named: dict[str, str] = {}
        self.compiled: list[tuple[int, str]] = []  # `Source.compiled_lines`

    def fresh(self, prefix: str, expr: str) -> str:
        """A local holding ``expr``, shared by every equal expression (rules of a grid share
        their memberships and the partial folds of their common first propositions)."""
        if expr not in self.named:
            self.named[expr] = f"{prefix}{len(self.named)}"
            self.lines.append(f"{self.named[expr]} = {expr}")
        return self.named[expr]

    def membership(self, p: m.Proposition) -> str:
        term = self.rb.input(p.variable).term(p.term)
        assert term is not None  # semantics resolved every reference
        x = f"x{self.index[p.variable]}"
        if term.family == "gaussian":  # terms of one mean share x - mean
            mean, sigma = term.params
            d = difference(x, mean)
            return self.fresh("m", gaussian_form(d if d == x else self.fresh("u", d), sigma))
        form = membership_form(term.family, x, term.params)
        if form is None:
            raise Unsupported(f"the {term.family} family")
        known = form in self.named
        local = self.fresh("m", form)
        compiled = None if known else plateau_form(term.family, x, term.params)
        if compiled is not None:
            self.compiled.append((len(self.lines) - 1, f"{local} = {compiled}"))
        return local

    def hedged(self, degree: str, hedges: tuple[str, ...]) -> str:
        for hedge in reversed(hedges):
            degree = self.fresh("h", hedge_form(hedge).format(m=degree))
        return degree

    def proposition(self, p: m.Proposition) -> str:
        return self.hedged("1.0" if p.term == m.ANY else self.membership(p), p.hedges)

    def antecedent(self, a: m.Antecedent, norms: tuple[str, str]) -> str:
        if isinstance(a, m.Proposition):
            return self.proposition(a)
        if isinstance(a, m.Not):
            return self.fresh("t", f"1.0 - {self.antecedent(a.operand, norms)}")
        form = norms[0] if isinstance(a, m.And) else norms[1]
        result = self.antecedent(a.operands[0], norms)
        for operand in a.operands[1:]:
            result = self.fresh("t", form.format(a=result, b=self.antecedent(operand, norms)))
        return result


def _sum(builder: _Builder, terms: list[str]) -> str:
    """A sum left to right, in chunks short enough for Python's compiler (no deep nesting)."""
    if not terms:
        return "0.0"
    total = ""
    for start in range(0, len(terms), _CHUNK):
        chunk = " + ".join(terms[start:start + _CHUNK])
        total = builder.fresh("s", f"{total} + {chunk}" if total else chunk)
    return total


def _norms(rb: RuleBase, rule: m.Rule) -> tuple[str, str]:
    conjunction, disjunction = rb.operators(rule)
    if conjunction not in CONJUNCTION_FORMS or disjunction not in DISJUNCTION_FORMS:
        raise Unsupported(f"the norms {conjunction}/{disjunction}")
    return CONJUNCTION_FORMS[conjunction], DISJUNCTION_FORMS[disjunction]


def require_simple(rb: RuleBase, consequents: Consequents) -> None:
    """Raise `Unsupported` naming why ``rb``'s consequents are not one matrix product."""
    if rb.chained:
        raise Unsupported("conditions on outputs (chained rules)")
    mamdani = [o.name for o in rb.outputs if o.mamdani]
    if mamdani:
        raise Unsupported(f"Mamdani outputs ({', '.join(mamdani)}): fuzzy-set consequents")
    if not consequents.simple:
        raise Unsupported("hedged, aggregated, held or nonlinear consequents")


def degrees(rb: RuleBase) -> tuple[list[str], list[str], list[tuple[int, str]]]:
    """Statements computing every rule's antecedent degree from x0.., the expression of each
    rule's degree (a local or ``1.0``), and the lines of those statements numba compiles
    otherwise (`Source.compiled_lines`); raises `Unsupported` as `generate` does."""
    builder, found = _degrees(rb)
    return builder.lines, found, builder.compiled


def _degrees(rb: RuleBase) -> tuple[_Builder, list[str]]:
    if rb.chained:  # a condition on an output reads rule rows, which the statements do not keep
        raise Unsupported("conditions on outputs (chained rules)")
    builder = _Builder(rb)
    return builder, [builder.antecedent(rule.antecedent, _norms(rb, rule)) for rule in rb.rules]


def generate(rb: RuleBase, consequents: Consequents) -> Source:
    """The source of ``rb``; raises `Unsupported` naming what only numpy evaluates."""
    require_simple(rb, consequents)
    builder, strengths = _degrees(rb)
    matrix = consequents.matrix.tolist()
    lines = builder.lines
    sums = [_sum(builder, [s if c == 1.0 else f"{literal(c)} * {s}"  # 1.0 * s is s
                           for c, s in zip(row, strengths, strict=True) if c != 0.0])
            for row in matrix]
    outputs = []
    for k, o in enumerate(consequents.outputs):
        # the numpy path's order: weighted constants, then each coefficient times its input
        num = [sums[o.const], *(f"{sums[col]} * x{i}" for col, i in o.coefs)]
        lines += [f"n{k} = " + " + ".join(num), f"d{k} = {sums[o.den]}"]
        outputs.append(Output(o.name, o.average, o.default, o.clip))
    return source(rb, lines, outputs, strengths, builder.compiled)


def source(rb: RuleBase, body: list[str], outputs: list[Output],
           strengths: list[str] | None = None,
           compiled: list[tuple[int, str]] | None = None) -> Source:
    """A `Source` of ``body`` with ``rb``'s input bounds (finite ones for `outside allow`)."""
    return Source(tuple(body), len(rb.inputs), tuple(outputs),
                  tuple(-_LARGEST if v.outside == "allow" else v.universe.low
                        for v in rb.inputs),
                  tuple(_LARGEST if v.outside == "allow" else v.universe.high
                        for v in rb.inputs),
                  tuple(v.outside == "error" for v in rb.inputs), tuple(strengths or ()),
                  tuple(compiled or ()))
