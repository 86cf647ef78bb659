"""Arithmetic in rule files: constant folding and first-order (linear) consequents.

Nothing here executes text as code: expressions are syntax trees, walked by hand.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Callable, Collection, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from .. import model as m
from ..errors import Span

__all__ = ["BUILTINS", "FUNCTIONS", "ExprError", "Function", "did_you_mean", "element_name",
           "evaluate", "linear_form"]

BUILTINS: dict[str, float] = {"pi": math.pi, "e": math.e, "inf": math.inf, "nan": math.nan}

@dataclass(frozen=True)
class Function:
    """A function of the expression language: exact on numbers, vectorised on arrays."""

    arity: int
    scalar: Callable[..., float]
    vector: Callable[..., Any]


FUNCTIONS: dict[str, Function] = {
    "sqrt": Function(1, math.sqrt, np.sqrt),
    "exp": Function(1, math.exp, np.exp),
    "log": Function(1, math.log, np.log),
    "log10": Function(1, math.log10, np.log10),
    "sin": Function(1, math.sin, np.sin),
    "cos": Function(1, math.cos, np.cos),
    "tan": Function(1, math.tan, np.tan),
    "asin": Function(1, math.asin, np.arcsin),
    "acos": Function(1, math.acos, np.arccos),
    "atan": Function(1, math.atan, np.arctan),
    "sinh": Function(1, math.sinh, np.sinh),
    "cosh": Function(1, math.cosh, np.cosh),
    "tanh": Function(1, math.tanh, np.tanh),
    "atan2": Function(2, math.atan2, np.arctan2),
    "abs": Function(1, abs, np.abs),
    "floor": Function(1, math.floor, np.floor),
    "ceil": Function(1, math.ceil, np.ceil),
    "min": Function(2, min, np.minimum),
    "max": Function(2, max, np.maximum),
    "pow": Function(2, math.pow, np.power),
    # the rest of FuzzyLite's functions, so its formulas read here
    "round": Function(1, lambda v: float(np.round(v)), np.round),  # half to even
    "log1p": Function(1, math.log1p, np.log1p),
    "acosh": Function(1, math.acosh, np.arccosh),
    "asinh": Function(1, math.asinh, np.arcsinh),
    "atanh": Function(1, math.atanh, np.arctanh),
    "fmod": Function(2, math.fmod, np.fmod),
}


@dataclass
class ExprError(Exception):
    """An expression that cannot be given a value; `semantics` turns it into a diagnostic."""

    code: str
    message: str
    span: Span


_Form = dict[str, float]  # input name -> coefficient; the key "" holds the constant


Shapes = Mapping[str, tuple[int, ...]]


def evaluate(expr: m.Expr, constants: Mapping[str, float], *, allow_nan: bool = False) -> float:
    """The value of a constant expression; NaN only where ``allow_nan`` (a ``default nan``)."""
    form = _Linearizer(constants, (), {}).visit(expr)
    return _finite(form.get("", 0.0), expr.span, allow_nan=allow_nan)


def element_name(ref: m.Indexed, constants: Mapping[str, float], arrays: Shapes) -> str:
    """The input an indexed reference names, ``obstacle[2,3]``, with its indices checked."""
    shape = arrays.get(ref.name)
    if shape is None:
        raise ExprError("FR102", f"unknown input array '{ref.name}'"
                        f"{did_you_mean(ref.name, arrays)}", ref.span)
    if len(ref.indices) != len(shape):
        raise ExprError("FR202", f"input array '{ref.name}' has {len(shape)} "
                        f"dimension{'s' if len(shape) != 1 else ''}, found {len(ref.indices)} "
                        "indices", ref.span)
    index = []
    for expr, size in zip(ref.indices, shape, strict=True):
        value = evaluate(expr, constants)
        if not value.is_integer() or not 0 <= value < size:
            raise ExprError("FR202", f"index {_short(value)} is out of range for input array "
                            f"'{ref.name}' of shape {shape} (indices start at 0)", expr.span)
        index.append(int(value))
    return f"{ref.name}[{','.join(map(str, index))}]"


def linear_form(expr: m.Expr, constants: Mapping[str, float], variables: Collection[str],
                arrays: Shapes | None = None) -> m.Linear:
    """``expr`` as ``constant + sum(c_i * variable_i)``, or an `ExprError` saying why not.

    The coefficients come in the order of ``variables``; a mapping of each variable to its
    position spares building that order for every consequent."""
    form = _Linearizer(constants, variables, arrays or {}).visit(expr)
    for value in form.values():
        if math.isinf(value):  # would make 0 * inf = NaN where the rule does not fire
            raise ExprError("FR204", f"a consequent needs finite values, found {_short(value)}",
                            expr.span)
        _finite(value, expr.span)
    constant = form.pop("", 0.0)
    position = variables if isinstance(variables, Mapping) \
        else {name: k for k, name in enumerate(variables)}
    ordered = sorted(((name, v) for name, v in form.items() if v != 0.0 and name in position),
                     key=lambda item: position[item[0]])
    return m.Linear(constant, tuple(ordered))


def _finite(value: float, span: Span, *, allow_nan: bool = False) -> float:
    if math.isnan(value) and not allow_nan:
        raise ExprError("FR204", "expression has no numeric value (NaN)", span)
    return value


class _Linearizer:
    def __init__(self, constants: Mapping[str, float], variables: Collection[str],
                 arrays: Shapes) -> None:
        self.constants = constants
        self.variables = variables
        self.arrays = arrays

    def visit(self, e: m.Expr) -> _Form:
        if isinstance(e, m.Num):
            return {"": e.value}
        if isinstance(e, m.Name):
            return self.name(e)
        if isinstance(e, m.Unary):
            inner = self.visit(e.operand)
            return {k: -v for k, v in inner.items()} if e.op == "-" else inner
        if isinstance(e, m.Unit):
            return {k: math.radians(v) for k, v in self.visit(e.operand).items()}
        if isinstance(e, m.Binary):
            return self.binary(e)
        if isinstance(e, m.Call):
            return {"": self.call(e)}
        if isinstance(e, m.Indexed):
            return {element_name(e, self.constants, self.arrays): 1.0}
        if isinstance(e, m.Keyword):
            raise ExprError("FR001", "'name = value' arguments belong in output calls of "
                            "'expect' lines", e.span)
        raise ExprError("FR204", "a point (x, y) is not a number", e.span)

    def name(self, e: m.Name) -> _Form:
        if e.name in self.variables:
            return {e.name: 1.0}
        if e.name in self.arrays:
            raise ExprError("FR102", f"input array '{e.name}' needs an index here, e.g. "
                            f"'{e.name}[{', '.join('0' for _ in self.arrays[e.name])}]'", e.span)
        if e.name in self.constants:
            return {"": self.constants[e.name]}
        if e.name in BUILTINS:
            return {"": BUILTINS[e.name]}
        known = [*self.constants, *self.variables, *BUILTINS]
        what = "constant or input" if self.variables else "constant"
        raise ExprError("FR103", f"unknown {what} '{e.name}'{did_you_mean(e.name, known)}",
                        e.span)

    def constant_of(self, form: _Form, e: m.Expr, why: str) -> float:
        if any(k for k in form if k and form[k] != 0.0):
            raise ExprError("FR206", f"consequent is not linear in the inputs: {why}", e.span)
        return form.get("", 0.0)

    def sum(self, e: m.Binary) -> _Form:
        """A chain ``a + b - c ...`` folded left to right into one form, walking down the
        left-leaning chain in a loop: no recursion, no copy per term."""
        operands: list[tuple[float, m.Expr]] = []
        node: m.Expr = e
        while isinstance(node, m.Binary) and node.op in "+-":
            operands.append((1.0 if node.op == "+" else -1.0, node.right))
            node = node.left
        out = dict(self.visit(node))
        variables = self.variables
        for sign, operand in reversed(operands):
            # a number or an input, most terms of a long sum, added without a form of its own
            if type(operand) is m.Num:
                out[""] = out.get("", 0.0) + sign * operand.value
            elif type(operand) is m.Name and operand.name in variables:
                out[operand.name] = out.get(operand.name, 0.0) + sign * 1.0
            else:
                for k, v in self.visit(operand).items():
                    out[k] = out.get(k, 0.0) + sign * v
        return out

    def binary(self, e: m.Binary) -> _Form:
        if e.op in "+-":
            return self.sum(e)
        left, right = self.visit(e.left), self.visit(e.right)
        try:
            if e.op == "*":
                if any(k for k in left if k):
                    factor = self.constant_of(right, e, "a product of inputs")
                    return {k: v * factor for k, v in left.items()}
                factor = left.get("", 0.0)
                return {k: v * factor for k, v in right.items()}
            if e.op == "/":
                divisor = self.constant_of(right, e, "division by an input")
                if divisor == 0.0:
                    raise ExprError("FR204", "division by zero", e.span)
                return {k: v / divisor for k, v in left.items()}
            base = self.constant_of(left, e, "a power of an input")
            exponent = self.constant_of(right, e, "an input in an exponent")
            value = math.pow(base, exponent)
        except (OverflowError, ValueError) as exc:
            if isinstance(exc, ExprError):
                raise
            raise ExprError("FR204", f"arithmetic error: {_reason(exc)}", e.span) from None
        return {"": _finite(value, e.span)}

    def call(self, e: m.Call) -> float:
        if e.func not in FUNCTIONS:
            raise ExprError("FR109", f"unknown function '{e.func}'"
                            f"{did_you_mean(e.func, FUNCTIONS)}", e.span)
        arity, fn = FUNCTIONS[e.func].arity, FUNCTIONS[e.func].scalar
        if len(e.args) != arity:
            raise ExprError("FR201", f"function '{e.func}' takes {arity} argument"
                            f"{'s' if arity != 1 else ''}, found {len(e.args)}", e.span)
        args = [self.constant_of(self.visit(a), a, f"an input inside {e.func}()")
                for a in e.args]
        try:
            return _finite(float(fn(*args)), e.span)
        except (OverflowError, ValueError) as exc:
            raise ExprError("FR204", f"{e.func}() of {', '.join(map(_short, args))}: "
                            f"{_reason(exc)}", e.span) from None


def _reason(exc: Exception) -> str:
    text = str(exc)
    return "result out of range" if "range" in text else "math domain error"


def _short(x: float) -> str:
    return f"{x:g}"


def did_you_mean(name: str, candidates: Collection[str]) -> str:
    """`` (did you mean 'x'?)`` for the closest candidate, or nothing."""
    close = difflib.get_close_matches(name, list(candidates), n=1, cutoff=0.6)
    return f" (did you mean '{close[0]}'?)" if close else ""
