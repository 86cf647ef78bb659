"""A rule base as the arrays `table_kernel.kernel` reads: a register program and the sums.

The program has one instruction per distinct membership, hedged literal and antecedent fold
(equal ones are shared, as in `codegen`), in an order where every operand comes first; the
consequent matrix is kept as its nonzero entries by row. Building is linear in the size of the
rule base, and the kernel that reads the arrays is compiled once, whatever that size.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .. import model as m
from . import table_kernel as k
from .codegen import Output, Source, Unsupported, require_simple
from .consequents import Consequents
from .membership import FloatArray
from .table_kernel import Array

if TYPE_CHECKING:
    from ..rule_base import RuleBase

__all__ = ["Tables", "build_tables"]

_FAMILIES = {"gaussian": k.GAUSSIAN, "triangle": k.PLATEAU, "trapezoid": k.PLATEAU,
             "bell": k.BELL, "sigmoid": k.SIGMOID, "ramp": k.RAMP, "power": k.POWER,
             "singleton": k.SINGLETON, "rectangle": k.RECTANGLE}
_HEDGES = {"very": k.VERY, "somewhat": k.SOMEWHAT, "not": k.NOT, "extremely": k.EXTREMELY,
           "seldom": k.SELDOM}
_CONJUNCTIONS = {"min": k.MIN, "product": k.PRODUCT, "bounded_difference": k.BOUNDED_DIFFERENCE,
                 "drastic_product": k.DRASTIC_PRODUCT, "einstein_product": k.EINSTEIN_PRODUCT,
                 "hamacher_product": k.HAMACHER_PRODUCT,
                 "nilpotent_minimum": k.NILPOTENT_MINIMUM}
_DISJUNCTIONS = {"max": k.MAX, "probsum": k.PROBSUM, "bounded_sum": k.BOUNDED_SUM,
                 "drastic_sum": k.DRASTIC_SUM, "einstein_sum": k.EINSTEIN_SUM,
                 "hamacher_sum": k.HAMACHER_SUM, "nilpotent_maximum": k.NILPOTENT_MAXIMUM,
                 "normalized_sum": k.NORMALIZED_SUM}


def _parameters(family: str, params: tuple[float, ...]) -> tuple[float, float, float, float]:
    """The kernel's four parameters: a triangle is a plateau with b == c, a gaussian's width
    is 2 sigma^2 as `scalar_forms` writes it."""
    if family == "gaussian":
        mean, sigma = params
        return mean, 2.0 * sigma * sigma, 0.0, 0.0
    if family == "triangle":
        return params[0], params[1], params[1], params[2]
    padded = (*params, 0.0, 0.0, 0.0, 0.0)
    return padded[0], padded[1], padded[2], padded[3]


@dataclass(frozen=True)
class Tables:
    """The kernel's arguments (but the points, outputs and slice), in its order."""

    arrays: tuple[Array, ...]
    outputs: tuple[Output, ...]
    inputs: int
    instructions: int
    sums: int

    @property
    def scratch_bytes(self) -> int:
        """The kernel's scratch per thread: registers, clipped inputs and sums of one block."""
        return (self.instructions + self.inputs + self.sums) * k.BLOCK * 8

    def run(self, kernel: Callable[..., int], x: FloatArray, out: FloatArray, start: int,
            stop: int) -> int:
        """The kernel over points ``start:stop``; the count of undecided points."""
        return kernel(x, out, *self.arrays, start, stop)


class _Program:
    def __init__(self, rb: RuleBase) -> None:
        self.rb = rb
        self.index = {v.name: i for i, v in enumerate(rb.inputs)}
        self.rows: list[tuple[int, int, int, int, tuple[float, ...]]] = []
        self.operands: list[int] = []
        self.known: dict[object, int] = {}

    def emit(self, key: object, op: int, kind: int, a: int, b: int,
             params: tuple[float, ...] = (0.0, 0.0, 0.0, 0.0)) -> int:
        if key not in self.known:
            self.known[key] = len(self.rows)
            self.rows.append((op, kind, a, b, params))
        return self.known[key]

    def proposition(self, p: m.Proposition) -> int:
        if p.term == m.ANY:
            register = self.emit("one", k.ONE, 0, 0, 0)
        else:
            term = self.rb.input(p.variable).term(p.term)
            assert term is not None  # semantics resolved every reference
            if term.family not in _FAMILIES:
                raise Unsupported(f"the {term.family} family")
            params = _parameters(term.family, tuple(term.params))
            variable = self.index[p.variable]
            register = self.emit(("m", variable, term.family, params), k.MEMBERSHIP,
                                 _FAMILIES[term.family], variable, 0, params)
        for hedge in reversed(p.hedges):
            if hedge not in _HEDGES:
                raise Unsupported(f"the {hedge} hedge")
            register = self.emit(("h", hedge, register), k.HEDGE, _HEDGES[hedge], register, 0)
        return register

    def antecedent(self, a: m.Antecedent, norms: tuple[int, int]) -> int:
        if isinstance(a, m.Proposition):
            return self.proposition(a)
        if isinstance(a, m.Not):
            operand = self.antecedent(a.operand, norms)
            return self.emit(("h", "not", operand), k.HEDGE, k.NOT, operand, 0)
        norm = norms[0] if isinstance(a, m.And) else norms[1]
        registers = tuple(self.antecedent(o, norms) for o in a.operands)
        key = ("f", norm, registers)
        if key in self.known:
            return self.known[key]
        start = len(self.operands)
        self.operands.extend(registers)
        return self.emit(key, k.FOLD, norm, start, len(self.operands))


def _norms(rb: RuleBase, rule: m.Rule) -> tuple[int, int]:
    conjunction, disjunction = rb.operators(rule)
    if conjunction not in _CONJUNCTIONS or disjunction not in _DISJUNCTIONS:
        raise Unsupported(f"the norms {conjunction}/{disjunction}")
    return _CONJUNCTIONS[conjunction], _DISJUNCTIONS[disjunction]


def _ints(values: list[int] | tuple[int, ...]) -> Array:
    return np.array(values, dtype=np.int64).reshape(-1)


def _floats(values: list[float] | tuple[float, ...]) -> FloatArray:
    return np.array(values, dtype=np.float64).reshape(-1)


def build_tables(rb: RuleBase, consequents: Consequents, source: Source) -> Tables:
    """The tables of ``rb``; ``source`` (its generated code) gives the inputs' bounds and the
    outputs' finishing, so both compiled paths decide the same points."""
    require_simple(rb, consequents)
    program = _Program(rb)
    strength = [program.antecedent(rule.antecedent, _norms(rb, rule)) for rule in rb.rules]
    row_start, row_rule, row_coef = [0], [], []
    for row in consequents.matrix.tolist():
        for r, c in enumerate(row):
            if c != 0.0:
                row_rule.append(r)
                row_coef.append(c)
        row_start.append(len(row_rule))
    plans = consequents.outputs
    coef_start, coef_row, coef_input = [0], [], []
    for o in plans:
        for column, i in o.coefs:
            coef_row.append(column)
            coef_input.append(i)
        coef_start.append(len(coef_row))
    rows = program.rows or [(k.ONE, 0, 0, 0, (0.0, 0.0, 0.0, 0.0))]
    outs = source.outputs
    arrays = (
        _floats(source.low), _floats(source.high), _ints([int(s) for s in source.strict]),
        _ints([r[0] for r in rows]), _ints([r[1] for r in rows]), _ints([r[2] for r in rows]),
        _ints([r[3] for r in rows]), np.array([r[4] for r in rows], dtype=np.float64),
        _ints(program.operands or [0]), _ints(row_start), _ints([strength[r] for r in row_rule]),
        _floats(row_coef), _ints([o.const for o in plans]), _ints([o.den for o in plans]),
        _ints(coef_start), _ints(coef_row), _ints(coef_input),
        _ints([int(o.average) for o in outs]), _ints([int(o.default is not None) for o in outs]),
        _floats([o.default if o.default is not None else 0.0 for o in outs]),
        _ints([int(o.clip is not None) for o in outs]),
        _floats([o.clip[0] if o.clip else 0.0 for o in outs]),
        _floats([o.clip[1] if o.clip else 0.0 for o in outs]))
    return Tables(arrays, outs, source.inputs, len(rows), len(row_start) - 1)
