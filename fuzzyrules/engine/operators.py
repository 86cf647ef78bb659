"""Hedges, conjunctions (t-norms) and disjunctions (s-norms), each registered by its word.

Binary norms are folded left to right over ``a and b and c``, as FuzzyLite does, so even the
non-associative ones evaluate the same in both tools.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from fractions import Fraction
from functools import lru_cache

import numpy as np
import numpy.typing as npt

from .membership import FloatArray

__all__ = ["CONJUNCTIONS", "DISJUNCTIONS", "HEDGES", "Hedge", "Norm", "apply_hedges", "hedge",
           "power_hedge", "power_hedge_exponent"]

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


# `power(3)`, `power(1/3)`: a degree raised to a positive rational exponent (Octave's
# fuzzy-logic-toolkit hedged MF indices, whose `.30` cubes)
_POWER = re.compile(r"power\(([0-9]+)(?:/([0-9]+))?\)")


def power_hedge(exponent: Fraction) -> str:
    """The hedge that raises a degree to ``exponent``, in its canonical spelling."""
    if exponent <= 0:
        raise ValueError(f"a power hedge needs an exponent above 0, found {exponent}")
    return f"power({exponent})"


@lru_cache(maxsize=256)
def hedge(name: str) -> Hedge:
    """The hedge called ``name``: a word of `HEDGES` or a power hedge such as ``power(1/3)``;
    `KeyError` for anything else (also a power whose exponent is 0 or not canonical)."""
    if name in HEDGES:
        return HEDGES[name]
    found = _POWER.fullmatch(name)
    if found is None or power_hedge_exponent(name) is None:
        raise KeyError(name)
    exponent = float(Fraction(int(found[1]), int(found[2] or 1)))
    return Hedge(name, lambda mu: np.power(mu, exponent), f"mu^{found[1]}"
                 + (f"/{found[2]}" if found[2] else ""), exponent=exponent)


def apply_hedges(hedges: Sequence[str], mu: FloatArray) -> FloatArray:
    """``mu`` under ``hedges`` as written (``very not``): the innermost, the last, first."""
    for name in reversed(hedges):
        mu = hedge(name).apply(mu)
    return mu


def power_hedge_exponent(name: str) -> Fraction | None:
    """The exponent of a canonically spelled power hedge (``power(3/2)``), else None."""
    found = _POWER.fullmatch(name)
    if found is None or int(found[2] or 1) == 0:
        return None
    exponent = Fraction(int(found[1]), int(found[2] or 1))
    return exponent if exponent > 0 and power_hedge(exponent) == name else None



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
