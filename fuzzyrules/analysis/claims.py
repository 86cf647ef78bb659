"""Claims about every point of the domain, judged on a matrix of points.

A comparison that names an output without a call (``expect 0 <= tip <= 30``) holds at every
point; ``expect tip increasing in service`` compares pairs of points that differ only in
``service`` (the rest of its simplex, if it has one, shrinking in proportion, so the pair
stays in the domain). `fuzzyrules check` judges them on sampled points; `fuzzyrules.testing`
on the points hypothesis draws and shrinks. Both call the functions here, so a counterexample
reads the same in both: ``service=1, food=0: tip = 31.2 > 30``.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from .. import model as m
from ..engine.engine import Engine
from ..engine.membership import FloatArray
from ..language.arithmetic import FUNCTIONS
from ..language.printer import format_expr
from ..rule_base import RuleBase, Variables
from .coverage import point_text, simplex_groups, strongest_by_output

__all__ = ["NEGATED", "Counterexample", "along", "coverage_counterexample", "input_range",
           "inputs_of", "is_pointwise", "monotone_counterexample", "nan_engine",
           "pointwise_counterexample"]

NEGATED = {"<": ">=", "<=": ">", ">": "<=", ">=": "<", "==": "!=", "!=": "=="}
Fixed = Callable[[m.Expr], float]  # the value of an operand that names no bare output
_ARITHMETIC: dict[str, Callable[..., Any]] = {"+": np.add, "-": np.subtract, "*": np.multiply,
                                              "^": np.power}
_ORDER: dict[str, Callable[..., Any]] = {"<": np.less, "<=": np.less_equal, ">": np.greater,
                                         ">=": np.greater_equal}


@dataclass(frozen=True)
class Counterexample:
    """Where a claim fails (``service=1, food=0``) and what was seen there."""

    where: str
    detail: str


def nan_engine(rb: RuleBase) -> Engine:
    """An engine whose outputs are NaN where no rule fires and the file gives no default:
    such a point fails every comparison instead of stopping the search with FR301."""
    outputs = Variables(dataclasses.replace(o, default=math.nan) if o.default is None else o
                        for o in rb.outputs)
    return dataclasses.replace(rb, outputs=outputs).compile()


def inputs_of(rb: RuleBase, points: FloatArray) -> dict[str, Any]:
    """`Engine.evaluate` keywords for (scalar inputs, n) points: an input array gets shape
    (n, *shape)."""
    index = {v.name: i for i, v in enumerate(rb.inputs)}
    kwargs: dict[str, Any] = {v.name: points[index[v.name]] for v in rb.inputs if v.array is None}
    for a in rb.arrays:
        rows = [index[a.element(i)] for i in itertools.product(*(range(d) for d in a.shape))]
        kwargs[a.name] = points[rows].T.reshape(points.shape[1], *a.shape)
    return kwargs


def _outputs(rb: RuleBase, engine: Engine, points: FloatArray) -> dict[str, FloatArray]:
    found = engine.evaluate(**inputs_of(rb, points))
    return {name: np.asarray(value, dtype=float).reshape(-1) for name, value in found.items()}


def _column(rb: RuleBase, points: FloatArray, k: int) -> dict[str, float]:
    return {v.name: float(points[i, k]) for i, v in enumerate(rb.inputs)}


# --- comparisons over the domain -----------------------------------------------------------


def is_pointwise(e: m.Expectation, outputs: tuple[str, ...]) -> bool:
    """Whether an operand names an output without calling it."""
    return any(_bare(o, outputs) for o in e.operands)


def _bare(e: m.Expr, outputs: tuple[str, ...]) -> bool:
    if isinstance(e, m.Name):
        return e.name in outputs
    if isinstance(e, (m.Unary, m.Unit)):
        return _bare(e.operand, outputs)
    if isinstance(e, m.Binary):
        return _bare(e.left, outputs) or _bare(e.right, outputs)
    return isinstance(e, m.Call) and e.func in FUNCTIONS and any(_bare(a, outputs)
                                                                 for a in e.args)


def _operand(e: m.Expr, at: dict[str, FloatArray], fixed: Fixed) -> FloatArray | float:
    """``e`` at every point: bare outputs from ``at``, anything else from ``fixed``."""
    if not _bare(e, tuple(at)):
        return fixed(e)
    if isinstance(e, m.Name):
        return at[e.name]
    if isinstance(e, m.Unary):
        value = _operand(e.operand, at, fixed)
        return -value if e.op == "-" else value
    if isinstance(e, m.Unit):
        return np.radians(_operand(e.operand, at, fixed))
    if isinstance(e, m.Binary):
        a, b = _operand(e.left, at, fixed), _operand(e.right, at, fixed)
        with np.errstate(all="ignore"):
            if e.op == "/":
                return np.where(np.asarray(b) != 0, np.divide(a, np.where(b != 0, b, 1)), np.nan)
            return _ARITHMETIC[e.op](a, b)
    assert isinstance(e, m.Call)  # _bare allows nothing else
    with np.errstate(all="ignore"):
        return FUNCTIONS[e.func].vector(*(_operand(a, at, fixed) for a in e.args))


def _fails(op: str, a: FloatArray, b: FloatArray, tolerance: float) -> FloatArray:
    with np.errstate(invalid="ignore"):
        if op == "==":
            return ~(np.abs(a - b) <= tolerance)
        if op == "!=":
            return ~(np.abs(a - b) > tolerance)
        return ~_ORDER[op](a, b)


def pointwise_counterexample(rb: RuleBase, engine: Engine, e: m.Expectation,
                             points: FloatArray, fixed: Fixed) -> Counterexample | None:
    """The first of ``points`` where ``e`` fails, with the failing comparison's values."""
    n = points.shape[1]
    at = _outputs(rb, engine, points)
    values = [np.broadcast_to(np.asarray(_operand(o, at, fixed), dtype=float), (n,))
              for o in e.operands]
    for k, op in enumerate(e.operators):
        failed = np.flatnonzero(_fails(op, values[k], values[k + 1], e.tolerance))
        if len(failed):
            j = int(failed[0])
            within = f" within {e.tolerance:g}" if op in ("==", "!=") else ""
            detail = (f"{_shown(e.operands[k], values[k][j])} {NEGATED[op]} "
                      f"{_shown(e.operands[k + 1], values[k + 1][j])}{within}")
            return Counterexample(point_text(rb, _column(rb, points, j)), detail)
    return None


def _shown(operand: m.Expr, value: float) -> str:
    text = format_expr(operand)
    return text if isinstance(operand, m.Num) else f"{text} = {value:.6g}"


# --- monotonicity ----------------------------------------------------------------------------


def input_range(rb: RuleBase, name: str) -> tuple[float, float]:
    """The values ``name`` takes in the domain: its universe, within [0, 1] in a simplex."""
    u = rb.input(name).universe
    if _group(rb, name) is None:
        return u.low, u.high
    return max(u.low, 0.0), min(u.high, 1.0)


def _group(rb: RuleBase, name: str) -> tuple[list[int], bool] | None:
    """The rows of the simplex ``name`` belongs to, and whether it is partial."""
    row = next(i for i, v in enumerate(rb.inputs) if v.name == name)
    return next(((g, partial) for g, partial in simplex_groups(rb) if row in g), None)


def along(rb: RuleBase, name: str, points: FloatArray, values: FloatArray) -> FloatArray:
    """``points`` with input ``name`` set to ``values``; the other parts of its simplex (the
    slack of a partial one included) share the rest in their old proportions, or equally
    where ``name`` took everything."""
    row = next(i for i, v in enumerate(rb.inputs) if v.name == name)
    moved = points.copy()
    moved[row] = values
    group = _group(rb, name)
    if group is None:
        return moved
    rows, partial = group
    others = [r for r in rows if r != row]
    if not others and not partial:
        return moved
    rest = 1.0 - points[row]
    with np.errstate(all="ignore"):
        scale = np.where(rest > 0, (1.0 - values) / np.where(rest > 0, rest, 1.0), 0.0)
    equal = (1.0 - values) / (len(others) + int(partial))
    for r in others:
        moved[r] = np.where(rest > 0, points[r] * scale, equal)
    return moved


def monotone_counterexample(rb: RuleBase, engine: Engine, claim: m.Monotonic,
                            points: FloatArray, low: FloatArray, high: FloatArray
                            ) -> Counterexample | None:
    """The first pair (``points`` moved to ``low``, then to ``high`` >= ``low``) where the
    output moves against the claim by more than its tolerance."""
    p, q = along(rb, claim.input, points, low), along(rb, claim.input, points, high)
    a = _outputs(rb, engine, p)[claim.output]
    b = _outputs(rb, engine, q)[claim.output]
    with np.errstate(invalid="ignore"):
        holds = b >= a - claim.tolerance if claim.increasing else b <= a + claim.tolerance
    failed = np.flatnonzero(~holds)
    if not len(failed):
        return None
    j = int(failed[0])
    where = point_text(rb, _column(rb, p, j), _column(rb, q, j))
    return Counterexample(where, f"{claim.output} = {a[j]:.6g} -> {b[j]:.6g}")


# --- coverage ----------------------------------------------------------------------------------


def coverage_counterexample(rb: RuleBase, points: FloatArray, outputs: tuple[str, ...],
                            threshold: float, strict: bool = False) -> Counterexample | None:
    """The first of ``points`` where the strongest rule for one of ``outputs`` fires below
    ``threshold`` (at or below it when ``strict``: ``coverage > t``)."""
    strongest = strongest_by_output(rb, points)
    degrees = np.array([strongest[name] for name in outputs]).reshape(len(outputs), -1)
    low = (degrees <= threshold) if strict else (degrees < threshold)
    failed = np.flatnonzero(low.any(axis=0))
    if not len(failed):
        return None
    k = int(failed[0])
    which = int(np.flatnonzero(low[:, k])[0])
    name, degree = outputs[which], float(degrees[which, k])
    fires = (f"no rule for '{name}' fires" if degree == 0 else
             f"the strongest rule for '{name}' fires at only {degree:.3g}")
    return Counterexample(point_text(rb, _column(rb, points, k)),
                          f"{fires}, {'at or ' if strict else ''}below {threshold:g}")
