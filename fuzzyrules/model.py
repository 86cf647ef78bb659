"""The immutable rule-base model: expressions, antecedents, variables, rules.

Every node carries the `Span` it came from; spans never take part in equality, so two rule
bases that say the same thing compare equal however they were written.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Literal, TypeVar

from .errors import Span

__all__ = [
    "ANY",
    "MAMDANI_DEFUZZIFIERS",
    "And",
    "Antecedent",
    "Assignment",
    "Binary",
    "Call",
    "Claim",
    "Constant",
    "Expectation",
    "Expr",
    "Indexed",
    "InputArray",
    "InputVariable",
    "Keyword",
    "Linear",
    "Monotonic",
    "Name",
    "Not",
    "Num",
    "Or",
    "OutputVariable",
    "Point",
    "Proposition",
    "Rule",
    "RuleBlock",
    "Simplex",
    "Term",
    "TermSet",
    "Unary",
    "Unit",
    "Universe",
    "fold_antecedent",
    "propositions",
]

NO_SPAN = Span("<generated>", 1, 1, 1, 2)
ANY = "any"  # the pseudo-term of `x is any`, which holds for every value (FuzzyLite's hedge)


def _span() -> Span:
    """A source position that takes no part in equality or repr."""
    return field(default=NO_SPAN, compare=False, repr=False)


# --- expressions -------------------------------------------------------------------------


@dataclass(frozen=True, slots=True)
class Num:
    """A number literal; ``text`` keeps its spelling for formatting."""

    value: float
    text: str = field(default="", compare=False)
    span: Span = _span()


@dataclass(frozen=True, slots=True)
class Name:
    name: str
    span: Span = _span()


@dataclass(frozen=True, slots=True)
class Unary:
    op: Literal["-", "+"]
    operand: Expr
    span: Span = _span()


@dataclass(frozen=True, slots=True)
class Binary:
    op: Literal["+", "-", "*", "/", "^"]
    left: Expr
    right: Expr
    span: Span = _span()


@dataclass(frozen=True, slots=True)
class Unit:
    """A quantity with a unit suffix, e.g. ``30 deg`` (radians inside the engine)."""

    operand: Expr
    unit: Literal["deg"]
    span: Span = _span()


@dataclass(frozen=True, slots=True)
class Call:
    func: str
    args: tuple[Expr, ...]
    span: Span = _span()


@dataclass(frozen=True, slots=True)
class Indexed:
    """An element of an input array, ``obstacle[2, 3]``; indices are expressions until resolved."""

    name: str
    indices: tuple[Expr, ...]
    span: Span = _span()


@dataclass(frozen=True, slots=True)
class Keyword:
    """``input = value`` inside an output call of an ``expect`` line: ``reward(free=1)``."""

    target: Name | Indexed
    value: Expr
    span: Span = _span()


@dataclass(frozen=True, slots=True)
class Point:
    """An ``(x, y)`` pair, used by point-list membership families."""

    x: Expr
    y: Expr
    span: Span = _span()


Expr = Num | Name | Unary | Binary | Unit | Call | Point | Indexed | Keyword


@dataclass(frozen=True)
class Linear:
    """``constant + sum(coefficient * input)``: a first-order consequent, resolved."""

    constant: float
    coefficients: tuple[tuple[str, float], ...] = ()

    @property
    def is_constant(self) -> bool:
        return not self.coefficients

    def coefficient(self, name: str) -> float:
        return dict(self.coefficients).get(name, 0.0)


# --- antecedents -------------------------------------------------------------------------


@dataclass(frozen=True)
class Proposition:
    """``variable is [hedges] term``; hedges apply right to left (``very not big``)."""

    variable: str
    term: str
    hedges: tuple[str, ...] = ()
    span: Span = _span()
    variable_span: Span = _span()
    term_span: Span = _span()
    hedge_spans: tuple[Span, ...] = field(default=(), compare=False, repr=False)
    indices: tuple[Expr, ...] = field(default=(), compare=False, repr=False)


@dataclass(frozen=True)
class Not:
    operand: Antecedent
    span: Span = _span()


@dataclass(frozen=True)
class And:
    """A left fold of the conjunction operator over its operands."""

    operands: tuple[Antecedent, ...]
    span: Span = _span()


@dataclass(frozen=True)
class Or:
    operands: tuple[Antecedent, ...]
    span: Span = _span()


Antecedent = Proposition | Not | And | Or
_R = TypeVar("_R")


def fold_antecedent(a: Antecedent, proposition: Callable[[Proposition], _R],
                    negation: Callable[[Not, _R], _R],
                    junction: Callable[[And | Or, list[_R]], _R]) -> _R:
    """``a`` folded bottom-up: each node's result made from its operands' results. The one
    walk over antecedents, shared by the engine, the linter and the plots."""
    if isinstance(a, Proposition):
        return proposition(a)
    if isinstance(a, Not):
        return negation(a, fold_antecedent(a.operand, proposition, negation, junction))
    return junction(a, [fold_antecedent(o, proposition, negation, junction)
                        for o in a.operands])


def propositions(a: Antecedent) -> tuple[Proposition, ...]:
    """Every proposition of ``a``, left to right."""
    return fold_antecedent(a, lambda p: (p,), lambda _, inner: inner,
                           lambda _, parts: tuple(p for part in parts for p in part))


# --- declarations ------------------------------------------------------------------------


class _HasTerms:
    """Looking up one of ``terms`` by name in constant time: rules do, once per proposition."""

    terms: tuple[Term, ...]

    def term(self, name: str) -> Term | None:
        return self._terms_by_name.get(name)

    @functools.cached_property
    def _terms_by_name(self) -> dict[str, Term]:
        found: dict[str, Term] = {}
        for term in self.terms:
            found.setdefault(term.name, term)  # the first of a name, as a search would find
        return found


@dataclass(frozen=True)
class Constant:
    name: str
    expr: Expr
    value: float
    span: Span = _span()


@dataclass(frozen=True)
class Universe:
    low: float
    high: float
    low_expr: Expr | None = field(default=None, compare=False)
    high_expr: Expr | None = field(default=None, compare=False)
    span: Span = _span()

    def __contains__(self, x: float) -> bool:
        return self.low <= x <= self.high


@dataclass(frozen=True)
class Term:
    """A named membership function: ``family(params)``; ``args`` keep the written form."""

    name: str
    family: str
    params: tuple[float, ...]
    args: tuple[Expr, ...] = field(default=(), compare=False)
    span: Span = _span()


@dataclass(frozen=True)
class TermSet(_HasTerms):
    name: str
    universe: Universe
    terms: tuple[Term, ...]
    span: Span = _span()



OutsidePolicy = Literal["clip", "error", "allow"]


@dataclass(frozen=True)
class InputVariable(_HasTerms):
    """An input with its universe, its terms, and what happens to values outside the universe."""

    name: str
    universe: Universe
    terms: tuple[Term, ...]
    term_set: str | None = None
    outside: OutsidePolicy = "clip"
    span: Span = _span()
    array: str | None = None
    index: tuple[int, ...] = ()



@dataclass(frozen=True)
class InputArray:
    """``input obstacle[5, 5] : set`` declares one input per element, named ``obstacle[r,c]``."""

    name: str
    shape: tuple[int, ...]
    span: Span = _span()

    def element(self, index: tuple[int, ...]) -> str:
        return f"{self.name}[{','.join(map(str, index))}]"


@dataclass(frozen=True)
class Simplex:
    """Inputs (or input arrays, element-wise) that are fractions summing to one, or to at most
    one when ``partial``. The linter and the tests sample this domain."""

    members: tuple[str, ...]
    partial: bool = False
    span: Span = _span()


@dataclass(frozen=True)
class Expectation:
    """``expect a > b >= c [within tol]``: operands are expressions over output calls, and
    outputs named without a call, which make it a claim about every point of the domain.

    ``spelling`` is how the line was written: ``"fires"`` for ``expect some rule fires
    everywhere``, the readable form of ``coverage > 0``, which it equals.
    """

    operands: tuple[Expr, ...]
    operators: tuple[str, ...]
    tolerance: float = 0.0
    text: str = field(default="", compare=False)
    span: Span = _span()
    spelling: Literal["compare", "fires"] = field(default="compare", compare=False)


@dataclass(frozen=True)
class Monotonic:
    """``expect reward increasing in target [within tol]``: over the domain, raising the input
    (the rest of its simplex shrinking in proportion) never lowers the output by more than
    ``tolerance`` (never raises it, for ``decreasing``)."""

    output: str
    input: str  # a scalar input or an array element: ``cell[1,2]``
    increasing: bool
    tolerance: float = 0.0
    span: Span = _span()


Claim = Expectation | Monotonic


Defuzzifier = Literal["weighted_average", "weighted_sum", "centroid", "bisector",
                      "smallest_of_maximum", "mean_of_maximum", "largest_of_maximum"]
MAMDANI_DEFUZZIFIERS = ("centroid", "bisector", "smallest_of_maximum", "mean_of_maximum",
                        "largest_of_maximum")


@dataclass(frozen=True)
class OutputVariable(_HasTerms):
    """An output: how rules combine, and the value when no rule fires (None means an error).

    A weighted (Takagi-Sugeno) output takes values from its rules: numbers, formulas, the
    values of singleton terms, or the inverses of monotonic terms at the rules' strengths
    (Tsukamoto). A Mamdani output (a defuzzifier in `MAMDANI_DEFUZZIFIERS`) implies its
    fuzzy-set terms by the rules' strengths, aggregates them, and defuzzifies the result over
    ``resolution`` points of its universe: midpoints of that many equal divisions
    (FuzzyLite's grid) or, with ``points``, that many points from end to end (MATLAB's).
    """

    name: str
    defuzzifier: Defuzzifier
    default: float | None = None
    universe: Universe | None = None
    clip: bool = False
    terms: tuple[Term, ...] = ()
    term_set: str | None = None
    span: Span = _span()
    aggregate: str | None = None
    hold: bool = False
    implication: str | None = None  # Mamdani only: the t-norm that implies a term
    resolution: int | None = None  # Mamdani only: how many grid points
    points: bool = False  # Mamdani only: the grid includes both ends (MATLAB) or not


    @property
    def mamdani(self) -> bool:
        return self.defuzzifier in MAMDANI_DEFUZZIFIERS

    @property
    def default_is_nan(self) -> bool:
        return self.default is not None and math.isnan(self.default)


@dataclass(frozen=True)
class Assignment:
    """One consequent: ``output = expr`` or ``output is [hedges] term``.

    ``value`` is its linear form; it is None for a nonlinear expression (or one that uses an
    earlier output), which the engine then evaluates from ``expr``. Hedges modify the rule's
    activation for this output, as in FuzzyLite.
    """

    output: str
    value: Linear | None
    expr: Expr | None = field(default=None, compare=False)
    term: str | None = field(default=None, compare=False)
    span: Span = _span()
    hedges: tuple[str, ...] = ()
    formula: str | None = None  # canonical text of a nonlinear expression, for equality


@dataclass(frozen=True)
class RuleBlock:
    """Rules grouped under their own conjunction and disjunction."""

    name: str
    conjunction: str
    disjunction: str
    span: Span = _span()


@dataclass(frozen=True)
class Rule:
    antecedent: Antecedent
    consequents: tuple[Assignment, ...]
    weight: float = 1.0
    id: str | None = None
    weight_expr: Expr | None = field(default=None, compare=False)
    span: Span = _span()
    block: str | None = None

    @property
    def label(self) -> str:
        """How messages name this rule: ``rule 7``, or ``rule at line 12`` when it has no id."""
        return f"rule {self.id}" if self.id is not None else f"rule at line {self.span.line}"
