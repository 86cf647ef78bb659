"""Nonlinear consequents: expressions of the inputs and of earlier outputs, evaluated on arrays.

A linear consequent folds into the engine's consequent matrix; anything else (``sin(x) / x``,
``abs(approx - exact)``) is checked here at load time and compiled into a small closure tree.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Collection, Mapping

import numpy as np

from .. import model as m
from ..language.arithmetic import BUILTINS, FUNCTIONS, ExprError, did_you_mean, element_name
from .membership import FloatArray

__all__ = ["Formula", "check_formula", "compile_formula"]

Formula = Callable[[FloatArray, Mapping[str, FloatArray]], FloatArray]
_OPS: dict[str, Callable[[FloatArray, FloatArray], FloatArray]] = {
    "+": np.add, "-": np.subtract, "*": np.multiply, "/": np.divide, "^": np.power,
}


class _Scope:
    def __init__(self, constants: Mapping[str, float], inputs: Collection[str],
                 arrays: Mapping[str, tuple[int, ...]], outputs: Collection[str]) -> None:
        self.constants, self.inputs, self.arrays, self.outputs = constants, inputs, arrays, outputs

    def name(self, e: m.Name | m.Indexed) -> tuple[str, str | float]:
        """("input", name) | ("output", name) | ("constant", value)."""
        if isinstance(e, m.Indexed):
            return "input", element_name(e, self.constants, self.arrays)
        if e.name in self.inputs:
            return "input", e.name
        if e.name in self.outputs:
            return "output", e.name
        if e.name in self.constants:
            return "constant", self.constants[e.name]
        if e.name in BUILTINS:
            return "constant", BUILTINS[e.name]
        known = [*self.constants, *self.inputs, *self.outputs]
        raise ExprError("FR103", f"unknown constant, input or earlier output '{e.name}'"
                        f"{did_you_mean(e.name, known)}", e.span)


def check_formula(expr: m.Expr, constants: Mapping[str, float], inputs: Collection[str],
                  arrays: Mapping[str, tuple[int, ...]], outputs: Collection[str]) -> None:
    """Raise `ExprError` unless ``expr`` can be compiled; ``outputs`` are the earlier ones."""
    compile_formula(expr, constants, {name: 0 for name in inputs}, arrays, outputs)


def compile_formula(expr: m.Expr, constants: Mapping[str, float], rows: Mapping[str, int],
                    arrays: Mapping[str, tuple[int, ...]], outputs: Collection[str]) -> Formula:
    """``f(inputs block, outputs so far) -> values``; inputs by row of the block."""
    scope = _Scope(constants, rows, arrays, outputs)
    return _compile(expr, scope, rows)


def _compile(e: m.Expr, scope: _Scope, rows: Mapping[str, int]) -> Formula:
    if isinstance(e, m.Num):
        value = e.value
        return lambda x, out: np.full(x.shape[1], value)
    if isinstance(e, (m.Name, m.Indexed)):
        kind, what = scope.name(e)
        if kind == "input":
            row = rows[str(what)]
            return lambda x, out: x[row]
        if kind == "output":
            name = str(what)
            return lambda x, out: out[name]
        constant = float(what)
        return lambda x, out: np.full(x.shape[1], constant)
    if isinstance(e, m.Unary):
        inner = _compile(e.operand, scope, rows)
        return (lambda x, out: -inner(x, out)) if e.op == "-" else inner
    if isinstance(e, m.Unit):
        inner = _compile(e.operand, scope, rows)
        return lambda x, out: inner(x, out) * (math.pi / 180.0)
    if isinstance(e, m.Binary):
        left, right = _compile(e.left, scope, rows), _compile(e.right, scope, rows)
        op = _OPS[e.op]
        return lambda x, out: op(left(x, out), right(x, out))
    if isinstance(e, m.Call):
        function = FUNCTIONS.get(e.func)
        if function is None:
            raise ExprError("FR109", f"unknown function '{e.func}'"
                            f"{did_you_mean(e.func, FUNCTIONS)}", e.span)
        if len(e.args) != function.arity:
            raise ExprError("FR201", f"function '{e.func}' takes {function.arity} argument"
                            f"{'s' if function.arity != 1 else ''}, found {len(e.args)}", e.span)
        args = [_compile(a, scope, rows) for a in e.args]
        vector = function.vector
        return lambda x, out: vector(*(a(x, out) for a in args))
    raise ExprError("FR204", "this is not a number", e.span)
