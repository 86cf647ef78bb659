"""The premise part of a TS rule base as a differentiable function of its term parameters.

The engine evaluates rule strengths; gradient descent also needs their derivatives with
respect to each term's centre and width. `Premises` rebuilds the strengths of one output's
rules from the term parameters (the same numbers the engine computes, tested against
`Engine.activations`) and the gradient of the squared error through them, vectorised over
the data: Python loops run over rules and propositions, never over points.

A term is one parameter slot wherever it is used: a term set shared by several inputs, or an
input array's terms, is tuned as one term, as the file declares it once.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np

from .. import model as m
from ..errors import Span
from ..rule_base import RuleBase
from .data import FloatArray
from .errors import FitError

__all__ = ["TUNABLE", "Premises", "Slot"]

Kernel = Callable[[FloatArray, FloatArray], tuple[FloatArray, FloatArray]]


def _gaussian(x: FloatArray, p: FloatArray) -> tuple[FloatArray, FloatArray]:
    c, s = p
    d = x - c
    mu = np.exp(-d * d / (2.0 * s * s))
    return mu, np.stack([mu * d / (s * s), mu * d * d / (s * s * s)])


def _bell(x: FloatArray, p: FloatArray) -> tuple[FloatArray, FloatArray]:
    c, a, b = p
    z = np.abs((x - c) / a)
    t = np.power(z, 2.0 * b)
    mu = 1.0 / (1.0 + t)
    mu2 = mu * mu
    with np.errstate(divide="ignore", invalid="ignore"):
        dc = np.where(z > 0, mu2 * 2.0 * b * t / (x - c), 0.0)  # d mu / d c
        db = np.where(z > 0, -mu2 * t * 2.0 * np.log(np.where(z > 0, z, 1.0)), 0.0)
    return mu, np.stack([dc, mu2 * 2.0 * b * t / a, db])


def _triangle(x: FloatArray, p: FloatArray) -> tuple[FloatArray, FloatArray]:
    a, b, c = p
    rising = (x > a) & (x < b)
    falling = (x >= b) & (x < c)
    mu = np.where(rising, (x - a) / (b - a), np.where(falling, (c - x) / (c - b), 0.0))
    mu = np.where(x == b, 1.0, mu)
    zero = np.zeros_like(x)
    da = np.where(rising, (x - b) / (b - a) ** 2, zero)
    db = np.where(rising, -(x - a) / (b - a) ** 2, np.where(falling, (c - x) / (c - b) ** 2,
                                                            zero))
    dc = np.where(falling, (x - b) / (c - b) ** 2, zero)
    return mu, np.stack([da, db, dc])


def _sigmoid(x: FloatArray, p: FloatArray) -> tuple[FloatArray, FloatArray]:
    i, s = p
    mu = 1.0 / (1.0 + np.exp(-s * (x - i)))
    slope = mu * (1.0 - mu)
    return mu, np.stack([-s * slope, (x - i) * slope])


@dataclass(frozen=True)
class Tunable:
    """A family gradient descent can move: its kernel (degrees and their derivatives), each
    parameter's unit (1: a position or width, measured in universe widths; -1: a slope,
    in inverse widths; 0: dimensionless) and how to keep parameters legal after a step."""

    kernel: Kernel
    units: tuple[int, ...]
    legal: Callable[[FloatArray, float], FloatArray]


def _positive_from(first: int) -> Callable[[FloatArray, float], FloatArray]:
    def legal(p: FloatArray, width: float) -> FloatArray:
        q = p.copy()
        q[first:] = np.maximum(q[first:], 1e-6 * width)
        return q
    return legal


def _ordered(p: FloatArray, width: float) -> FloatArray:
    q = np.sort(p)
    for k in range(1, len(q)):  # strictly increasing, as the family requires a < b < c
        q[k] = max(q[k], q[k - 1] + 1e-9 * width)
    return q


def _nonzero_slope(p: FloatArray, width: float) -> FloatArray:
    q = p.copy()
    if abs(q[1]) < 1e-6 / width:
        q[1] = np.copysign(1e-6 / width, q[1])
    return q


TUNABLE: dict[str, Tunable] = {
    "gaussian": Tunable(_gaussian, (1, 1), _positive_from(1)),
    "bell": Tunable(_bell, (1, 1, 0), _positive_from(1)),
    "triangle": Tunable(_triangle, (1, 1, 1), _ordered),
    "sigmoid": Tunable(_sigmoid, (1, -1), _nonzero_slope),
}


@dataclass
class Slot:
    """One written term: where it is, its family, its parameters now, and the width of its
    universe (the unit its steps are measured in)."""

    span: Span
    family: str
    params: FloatArray
    width: float

    @property
    def scale(self) -> FloatArray:
        return np.power(self.width, np.array(TUNABLE[self.family].units, dtype=float))


@dataclass(frozen=True)
class _Literal:
    input: int
    slot: int


class Premises:
    """The strengths of the rules that assign ``output``, from the parameters of their terms.

    Only what gradient descent can differentiate is accepted: conjunctions (``and =
    product`` or ``min``) of propositions without hedges or ``not``, over terms of the
    families in `TUNABLE`; anything else is a `FitError` naming the rule.
    """

    def __init__(self, rule_base: RuleBase, rules: tuple[int, ...]) -> None:
        self.slots: list[Slot] = []
        index: dict[Span, int] = {}
        self.literals: list[list[_Literal]] = []
        self.weights = np.array([rule_base.rules[r].weight for r in rules])
        self.conjunctions = []
        self.inputs = tuple(v.name for v in rule_base.inputs)
        self.clip = [(v.universe.low, v.universe.high) if v.outside == "clip" else None
                     for v in rule_base.inputs]
        for r in rules:
            rule = rule_base.rules[r]
            conjunction = rule_base.operators(rule)[0]
            if conjunction not in ("product", "min") and len(m.propositions(rule.antecedent)) > 1:
                raise _refuse(rule, f"its conjunction is {conjunction}; premises are tuned "
                              "for 'and = product' or 'and = min'")
            self.conjunctions.append(conjunction)
            literals = []
            for p in _conjoined(rule):
                if rule_base.is_output(p.variable):
                    raise _refuse(rule, f"it tests output '{p.variable}', whose degree comes "
                                  "from other rules, not from a term of an input")
                variable = rule_base.input(p.variable)
                term = variable.term(p.term)
                if p.term == m.ANY:
                    continue
                assert term is not None  # resolved
                if term.family not in TUNABLE:
                    raise _refuse(rule, f"term '{p.term}' is a {term.family}(); premises "
                                  f"are tuned for {', '.join(TUNABLE)}")
                key = term.span
                if key not in index:
                    index[key] = len(self.slots)
                    self.slots.append(Slot(key, term.family, np.array(term.params, float),
                                           _width(rule_base, variable)))
                literals.append(_Literal(self.inputs.index(variable.name), index[key]))
            self.literals.append(literals)

    def vector(self) -> FloatArray:
        """Every slot's parameters, in units of their universe (what a step moves)."""
        return np.concatenate([s.params / s.scale for s in self.slots]) if self.slots \
            else np.zeros(0)

    def assign(self, vector: FloatArray) -> None:
        """Set the parameters from `vector`, each slot kept legal (positive widths, ordered
        triangle corners)."""
        k = 0
        for s in self.slots:
            n = len(s.params)
            s.params = TUNABLE[s.family].legal(vector[k:k + n] * s.scale, s.width)
            k += n

    def columns(self, data: Mapping[str, FloatArray]) -> FloatArray:
        """The inputs as rows (inputs x points), clipped to their universes as the engine
        clips them."""
        rows = []
        for name, bounds in zip(self.inputs, self.clip, strict=True):
            x = data[name]
            rows.append(np.clip(x, *bounds) if bounds is not None else x)
        return np.array(rows)

    def _degrees(self, x: FloatArray, gradient: bool
                 ) -> dict[tuple[int, int], tuple[FloatArray, FloatArray | None]]:
        """Each (input, slot) pair's degrees, and their parameter derivatives if asked."""
        found: dict[tuple[int, int], tuple[FloatArray, FloatArray | None]] = {}
        for literals in self.literals:
            for lit in literals:
                key = (lit.input, lit.slot)
                if key not in found:
                    s = self.slots[lit.slot]
                    mu, d = TUNABLE[s.family].kernel(x[lit.input], s.params)
                    found[key] = (mu, d if gradient else None)
        return found

    def strengths(self, x: FloatArray) -> FloatArray:
        """Each rule's strength (weight x degree), rules x points."""
        degrees = self._degrees(x, gradient=False)
        out = np.empty((len(self.literals), x.shape[1]))
        for r, literals in enumerate(self.literals):
            out[r] = self.weights[r] * _fold([degrees[(lit.input, lit.slot)][0]
                                              for lit in literals],
                                             self.conjunctions[r], x.shape[1])
        return out

    def gradient(self, x: FloatArray, d_strengths: FloatArray) -> FloatArray:
        """The gradient, in `vector`'s units, of a loss whose derivative with respect to each
        rule's strength at each point is ``d_strengths`` (rules x points)."""
        degrees = self._degrees(x, gradient=True)
        grads = [np.zeros_like(s.params) for s in self.slots]
        for r, literals in enumerate(self.literals):
            mus = [degrees[(lit.input, lit.slot)][0] for lit in literals]
            for j, lit in enumerate(literals):
                if self.conjunctions[r] == "min" and len(mus) > 1:
                    others = (np.argmin(np.array(mus), axis=0) == j).astype(float)
                else:
                    others = _fold(mus[:j] + mus[j + 1:], "product", x.shape[1])
                d_mu = degrees[(lit.input, lit.slot)][1]
                assert d_mu is not None
                grads[lit.slot] += d_mu @ (d_strengths[r] * self.weights[r] * others)
        if not grads:
            return np.zeros(0)
        return np.concatenate([g * s.scale for g, s in zip(grads, self.slots, strict=True)])


def _fold(mus: list[FloatArray], conjunction: str, n: int) -> FloatArray:
    if not mus:
        return np.ones(n)
    out = mus[0].copy()
    for mu in mus[1:]:
        out = out * mu if conjunction == "product" else np.minimum(out, mu)
    return out


def _conjoined(rule: m.Rule) -> tuple[m.Proposition, ...]:
    a = rule.antecedent
    parts = a.operands if isinstance(a, m.And) else (a,)
    if not all(isinstance(p, m.Proposition) and not p.hedges for p in parts):
        raise _refuse(rule, "its condition is not a conjunction of plain propositions (no "
                      "'or', 'not' or hedges)")
    return tuple(p for p in parts if isinstance(p, m.Proposition))


def _width(rule_base: RuleBase, variable: m.InputVariable) -> float:
    universe = variable.universe
    if variable.term_set is not None:
        universe = next(s.universe for s in rule_base.term_sets if s.name == variable.term_set)
    return float(universe.high - universe.low)


def _refuse(rule: m.Rule, why: str) -> FitError:
    return FitError(str(rule.span), f"{rule.label}: cannot tune its premises: {why}; fit "
                     "the consequents alone (method 'lsq' or 'local')")
