"""Hedges, conjunctions (t-norms) and disjunctions (s-norms), each registered by its word.

Binary norms are folded left to right over ``a and b and c``, as FuzzyLite does, so even the
non-associative ones evaluate the same in both tools.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .membership import FloatArray

__all__ = ["CONJUNCTIONS", "DISJUNCTIONS", "HEDGES", "Hedge", "Norm"]

HedgeFn = Callable[[FloatArray], FloatArray]
NormFn = Callable[[FloatArray, FloatArray], FloatArray]


@dataclass(frozen=True)
class Hedge:
    """A modifier of a membership degree; ``exponent`` is set when it is a pure power."""

    name: str
    apply: HedgeFn
    doc: str
    exponent: float | None = None


@dataclass(frozen=True)
class Norm:
    name: str
    apply: NormFn
    doc: str


HEDGES: dict[str, Hedge] = {
    h.name: h
    for h in (
        Hedge("very", np.square, "mu^2", exponent=2.0),
        Hedge("somewhat", np.sqrt, "sqrt(mu)", exponent=0.5),
        Hedge("not", lambda mu: 1.0 - mu, "1 - mu"),
        Hedge("extremely",
              lambda mu: np.where(mu <= 0.5, 2.0 * mu**2, 1.0 - 2.0 * (1.0 - mu) ** 2),
              "2 mu^2 below 0.5, 1 - 2 (1 - mu)^2 above"),
        Hedge("seldom",
              lambda mu: np.where(mu <= 0.5, np.sqrt(0.5 * mu), 1.0 - np.sqrt(0.5 * (1.0 - mu))),
              "sqrt(mu / 2) below 0.5, 1 - sqrt((1 - mu) / 2) above"),
    )
}


def _where(cond: npt.NDArray[np.bool_], a: FloatArray | float, b: FloatArray | float
           ) -> FloatArray:
    return np.where(cond, a, b)


CONJUNCTIONS: dict[str, Norm] = {
    n.name: n
    for n in (
        Norm("min", np.minimum, "min(a, b)"),
        Norm("product", np.multiply, "a b"),
        Norm("bounded_difference", lambda a, b: np.maximum(0.0, a + b - 1.0),
             "max(0, a + b - 1)"),
        Norm("drastic_product",
             lambda a, b: _where(np.maximum(a, b) == 1.0, np.minimum(a, b), 0.0),
             "min(a, b) if max(a, b) = 1, else 0"),
        Norm("einstein_product", lambda a, b: (a * b) / (2.0 - (a + b - a * b)),
             "a b / (2 - (a + b - a b))"),
        Norm("hamacher_product",
             lambda a, b: _where(a + b != 0.0, (a * b) / (a + b - a * b), 0.0),
             "a b / (a + b - a b), 0 when a + b = 0"),
        Norm("nilpotent_minimum", lambda a, b: _where(a + b > 1.0, np.minimum(a, b), 0.0),
             "min(a, b) if a + b > 1, else 0"),
    )
}

DISJUNCTIONS: dict[str, Norm] = {
    n.name: n
    for n in (
        Norm("max", np.maximum, "max(a, b)"),
        Norm("probsum", lambda a, b: a + b - a * b, "a + b - a b (algebraic sum)"),
        Norm("bounded_sum", lambda a, b: np.minimum(1.0, a + b), "min(1, a + b)"),
        Norm("drastic_sum",
             lambda a, b: _where(np.minimum(a, b) == 0.0, np.maximum(a, b), 1.0),
             "max(a, b) if min(a, b) = 0, else 1"),
        Norm("einstein_sum", lambda a, b: (a + b) / (1.0 + a * b), "(a + b) / (1 + a b)"),
        Norm("hamacher_sum",
             lambda a, b: _where(a * b != 1.0, (a + b - 2.0 * a * b) / (1.0 - a * b), 1.0),
             "(a + b - 2 a b) / (1 - a b), 1 when a b = 1"),
        Norm("nilpotent_maximum", lambda a, b: _where(a + b < 1.0, np.maximum(a, b), 1.0),
             "max(a, b) if a + b < 1, else 1"),
        Norm("normalized_sum", lambda a, b: (a + b) / np.maximum(1.0, a + b),
             "(a + b) / max(1, a + b)"),
        Norm("unbounded_sum", np.add, "a + b"),
    )
}
