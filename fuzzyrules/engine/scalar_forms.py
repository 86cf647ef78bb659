"""Scalar source forms of the membership families, hedges and norms, for generated code.

Each form is the numpy kernel of `membership` / `operators` written for one float, with the same
operations in the same order, so generated code gives the numpy path's numbers. Branches take
the place of ``np.where``; a branch whose arithmetic would divide by zero is never taken. Forms
assume degrees in [0, 1] and no NaN, which holds for every norm but ``unbounded_sum``: that one
and the families not listed here are left to the numpy path (`form_of` returns None).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

from .operators import hedge

__all__ = ["CONJUNCTION_FORMS", "DISJUNCTION_FORMS", "HEDGE_FORMS", "difference", "gaussian_form",
           "hedge_form", "literal", "membership_form", "plateau_form"]


def literal(v: float) -> str:
    """A float as exact source text; the generated module defines INF and NAN."""
    if math.isnan(v):
        return "NAN"
    if math.isinf(v):
        return "INF" if v > 0 else "(-INF)"
    return repr(float(v))


def gaussian_form(difference: str, sigma: float) -> str:
    """A gaussian at the name ``difference`` (x - mean): numpy's -(d * d) / (2 sigma^2) as
    (d * d) / -(2 sigma^2), the same number (a sign moves exactly) with one negation less."""
    return f"exp(({difference} * {difference}) / {literal(-(2.0 * sigma * sigma))})"


def difference(x: str, mean: float) -> str:
    """x - mean as source; x itself when mean is 0 (x - 0.0 is x, -0.0 included)."""
    return x if mean == 0.0 else f"{x} - {literal(mean)}"


def _gaussian(x: str, p: Sequence[float]) -> str:
    mean, sigma = p
    return gaussian_form(f"({difference(x, mean)})", sigma)


def _plateau(x: str, a: float, b: float, c: float, d: float) -> str:
    """A trapezoid; with b == c, numpy's triangle (its ``x == b`` top is ``b <= x <= b``)."""
    top = [f"({literal(b)} <= {x} <= {literal(c)})"]
    if a == -math.inf:
        top.append(f"{x} < {literal(b)}")
    if d == math.inf:
        top.append(f"{x} > {literal(c)}")
    inside = (f"(({x} - {literal(a)}) / {literal(b - a)} if {x} < {literal(b)} "
              f"else ({literal(d)} - {x}) / {literal(d - c)})")
    return (f"(0.0 if ({x} < {literal(a)} or {x} > {literal(d)}) else "
            f"(1.0 if ({' or '.join(top)}) else {inside}))")


def _triangle(x: str, p: Sequence[float]) -> str:
    return _plateau(x, p[0], p[1], p[1], p[2])


def _trapezoid(x: str, p: Sequence[float]) -> str:
    return _plateau(x, p[0], p[1], p[2], p[3])


def _bell(x: str, p: Sequence[float]) -> str:
    center, width, slope = p
    return (f"1.0 / (1.0 + pow(abs(({x} - {literal(center)}) / {literal(width)}), "
            f"{literal(2.0 * slope)}))")


def _sigmoid(x: str, p: Sequence[float]) -> str:
    inflection, slope = p
    return f"1.0 / (1.0 + exp({literal(-slope)} * ({x} - {literal(inflection)})))"


def _ramp(x: str, p: Sequence[float]) -> str:
    start, end = p
    v = f"(({x} - {literal(start)}) / {literal(end - start)})"
    return f"(0.0 if {v} < 0.0 else (1.0 if {v} > 1.0 else {v}))"


def _power(x: str, p: Sequence[float]) -> str:
    clipped = f"(0.0 if {x} < 0.0 else (1.0 if {x} > 1.0 else {x}))"
    return f"pow({clipped}, {literal(p[0])})"


def _singleton(x: str, p: Sequence[float]) -> str:
    return f"(1.0 if {x} == {literal(p[0])} else 0.0)"


def _rectangle(x: str, p: Sequence[float]) -> str:
    return f"(1.0 if {literal(p[0])} <= {x} <= {literal(p[1])} else 0.0)"


_FAMILIES: dict[str, Callable[[str, Sequence[float]], str]] = {
    "gaussian": _gaussian, "triangle": _triangle, "trapezoid": _trapezoid, "bell": _bell,
    "sigmoid": _sigmoid, "ramp": _ramp, "power": _power, "singleton": _singleton,
    "rectangle": _rectangle,
}


def membership_form(family: str, x: str, params: Sequence[float]) -> str | None:
    """The degree of term ``family(params)`` at the variable ``x``, or None if not compiled."""
    form = _FAMILIES.get(family)
    return None if form is None else form(x, params)


def plateau_form(family: str, x: str, params: Sequence[float]) -> str | None:
    """A triangle's or trapezoid's degree as a call of the numba module's ``plateau``
    (`codegen._PLATEAU`), `_plateau`'s numbers without its branches; None for other terms,
    and for corners beyond the universe or sides without a slope, which keep `_plateau`."""
    if family not in ("triangle", "trapezoid"):
        return None
    a, b, c, d = params if family == "trapezoid" else (params[0], params[1], params[1],
                                                       params[2])
    if not (math.isfinite(a) and math.isfinite(d) and a < b and c < d):
        return None
    return f"plateau({x}, {', '.join(literal(v) for v in (a, b, c, d, b - a, d - c))})"


# Hedges of a degree named {m}; norms of two degrees named {a} and {b} (names, so repeating
# them in a form costs nothing). The text repeats numpy's expression, operator by operator.
HEDGE_FORMS: dict[str, str] = {
    "very": "{m} * {m}",
    "somewhat": "sqrt({m})",
    "not": "1.0 - {m}",
    "extremely": "(2.0 * ({m} * {m}) if {m} <= 0.5 else 1.0 - 2.0 * ((1.0 - {m}) * (1.0 - {m})))",
    "seldom": "(sqrt(0.5 * {m}) if {m} <= 0.5 else 1.0 - sqrt(0.5 * (1.0 - {m})))",
}



def hedge_form(name: str) -> str:
    """The form of hedge ``name``: a word of `HEDGE_FORMS` or a power hedge."""
    if name in HEDGE_FORMS:
        return HEDGE_FORMS[name]
    return f"{{m}} ** {literal(hedge(name).exponent or 0.0)}"


_MIN = "({a} if {a} < {b} else {b})"
_MAX = "({a} if {a} > {b} else {b})"

CONJUNCTION_FORMS: dict[str, str] = {
    "min": _MIN,
    "product": "{a} * {b}",
    "bounded_difference": "(0.0 if {a} + {b} - 1.0 < 0.0 else {a} + {b} - 1.0)",
    "drastic_product": f"({_MIN} if ({{a}} == 1.0 or {{b}} == 1.0) else 0.0)",
    "einstein_product": "({a} * {b}) / (2.0 - ({a} + {b} - {a} * {b}))",
    "hamacher_product": "(({a} * {b}) / ({a} + {b} - {a} * {b}) if {a} + {b} != 0.0 else 0.0)",
    "nilpotent_minimum": f"({_MIN} if {{a}} + {{b}} > 1.0 else 0.0)",
}

DISJUNCTION_FORMS: dict[str, str] = {
    "max": _MAX,
    "probsum": "{a} + {b} - {a} * {b}",
    "bounded_sum": "(1.0 if {a} + {b} > 1.0 else {a} + {b})",
    "drastic_sum": f"({_MAX} if ({{a}} == 0.0 or {{b}} == 0.0) else 1.0)",
    "einstein_sum": "({a} + {b}) / (1.0 + {a} * {b})",
    "hamacher_sum": "(({a} + {b} - 2.0 * {a} * {b}) / (1.0 - {a} * {b}) "
                    "if {a} * {b} != 1.0 else 1.0)",
    "nilpotent_maximum": f"({_MAX} if {{a}} + {{b}} < 1.0 else 1.0)",
    "normalized_sum": "({a} + {b}) / (1.0 if 1.0 >= {a} + {b} else {a} + {b})",
}
