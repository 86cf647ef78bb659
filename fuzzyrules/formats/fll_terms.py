"""FuzzyLite's term classes and ours: one table, read and written by the FLL and FCL formats.

Our families take their parameters in FuzzyLite's order, so a term maps parameter for
parameter. FuzzyLite's optional trailing ``height`` is accepted when it is 1 (our families
have no height). ``power(n)`` has no class of its own: it is written as a ``Function`` of
``x`` and read back from exactly those formulas.
"""

from __future__ import annotations

import re
from collections.abc import Sequence

from .. import model as m
from ..engine.membership import FAMILIES
from ..language.arithmetic import did_you_mean
from ..language.printer import format_number
from . import building
from .fll_formula import write_number
from .reading import Reader, Token
from .writing import ExportError

__all__ = ["CLASSES", "OUTPUT_CLASSES", "SNORMS", "TNORMS", "read_input_term", "write_input_term"]

CLASSES = {
    "Triangle": "triangle", "Trapezoid": "trapezoid", "Rectangle": "rectangle",
    "Gaussian": "gaussian", "GaussianProduct": "gaussian_product", "Bell": "bell",
    "Sigmoid": "sigmoid", "SigmoidDifference": "sigmoid_difference",
    "SigmoidProduct": "sigmoid_product", "PiShape": "pi_shape", "SShape": "s_shape",
    "ZShape": "z_shape", "Ramp": "ramp", "Cosine": "cosine", "Spike": "spike",
    "Concave": "concave", "Discrete": "piecewise", "Binary": "binary", "Constant": "constant",
    "Arc": "arc", "SemiEllipse": "semi_ellipse",
}
_FAMILIES = {family: name for name, family in CLASSES.items()}
TNORMS = {
    "Minimum": "min", "AlgebraicProduct": "product", "BoundedDifference": "bounded_difference",
    "DrasticProduct": "drastic_product", "EinsteinProduct": "einstein_product",
    "HamacherProduct": "hamacher_product", "NilpotentMinimum": "nilpotent_minimum",
}
SNORMS = {
    "Maximum": "max", "AlgebraicSum": "probsum", "BoundedSum": "bounded_sum",
    "DrasticSum": "drastic_sum", "EinsteinSum": "einstein_sum", "HamacherSum": "hamacher_sum",
    "NilpotentMaximum": "nilpotent_maximum", "NormalizedSum": "normalized_sum",
    "UnboundedSum": "unbounded_sum",
}
OUTPUT_CLASSES = ("Constant", "Linear", "Function")
# min(max(x, 0), 1) in FuzzyLite's vectorised functions (its min and max are Python's)
_CLAMPED = "x * gt(x, 0) * lt(x, 1) + ge(x, 1)"


def _height(reader: Reader, name: str, params: list[float], arity: int,
            tokens: Sequence[Token]) -> list[float]:
    """``params`` without a trailing height of 1; any other height is refused."""
    if len(params) == arity + 1:
        if params[-1] != 1.0:
            raise reader.fail(tokens[-1], "FR202", f"term '{name}': height {params[-1]:g} is "
                              "not supported (terms here reach 1); scale the consequent "
                              "weights instead")
        return params[:-1]
    return params


def read_input_term(reader: Reader, name: str, cls: Token, params: Sequence[Token],
                    variable: m.InputVariable) -> m.Term:
    """An input term given as FuzzyLite's ``Class p1 p2 ...``."""
    where = reader.span(cls, params[-1] if params else cls)
    if cls.text == "Function":
        return _power(reader, name, cls, params, variable)
    if cls.text not in CLASSES:
        hint = did_you_mean(cls.text, [*CLASSES, "Function"])
        if cls.text in OUTPUT_CLASSES:
            raise reader.fail(cls, "FR202", f"term '{name}': a {cls.text} term belongs to an "
                              "output of a Takagi-Sugeno system, not to an input")
        raise reader.fail(cls, "FR106", f"unknown FuzzyLite term class '{cls.text}'{hint}")
    family = CLASSES[cls.text]
    values = [reader.number(p) for p in params]
    arity = FAMILIES[family].arity
    if family == "piecewise":
        values = _height(reader, name, values, len(values) - 1, params) \
            if len(values) % 2 else values
    elif family == "constant":
        pass  # FuzzyLite's Constant has no height
    elif arity is not None:
        values = _height(reader, name, values, arity, params)
    if family == "rectangle" and len(values) == 2 and values[0] > values[1]:
        values.reverse()  # FuzzyLite orders the ends itself
    if family == "rectangle" and len(values) == 2 and values[0] == values[1]:
        family, values = "singleton", values[:1]  # FuzzyLite: 1 at v, 0 elsewhere
    return building.term(reader, name, family, values, where)


def _power(reader: Reader, name: str, cls: Token, params: Sequence[Token],
           variable: m.InputVariable) -> m.Term:
    formula = " ".join(p.text for p in params)
    flat = formula.replace(" ", "")
    u = variable.universe
    clipped = variable.outside == "clip" and u.low >= 0.0 and u.high <= 1.0
    for base in ("x", f"({_CLAMPED.replace(' ', '')})"):
        match = re.fullmatch(re.escape(base) + r"(?:\^|\*\*)(\d+\.?\d*|\.\d+)", flat)
        if match and (base != "x" or clipped):
            where = reader.span(cls, params[-1])
            return building.term(reader, name, "power", [float(match.group(1))], where)
    raise reader.fail(cls, "FR202", f"term '{name}': Function terms of inputs have no "
                      "equivalent here, except x^n on an input clipped to [0, 1] (the "
                      f"power family); found 'Function {formula}'")


def write_input_term(term: m.Term, variable: m.InputVariable) -> str:
    """``Class p1 p2 ...`` (or a ``Function``) that FuzzyLite evaluates as ``term``."""
    if term.family in _FAMILIES:
        return " ".join([_FAMILIES[term.family], *map(format_number, term.params)])
    if term.family == "singleton":
        value = format_number(term.params[0])
        return f"Rectangle {value} {value}"
    if term.family == "power":
        u = variable.universe
        clipped = variable.outside == "clip" and u.low >= 0.0 and u.high <= 1.0
        base = "x" if clipped else f"( {_CLAMPED} )"
        return f"Function {base} ^ {write_number(term.params[0])}"
    raise ExportError(f"term '{term.name}': FuzzyLite has no class for {term.family}()")
