"""Mamdani outputs: implication, aggregation and defuzzification, vectorised over points.

Each output term is sampled once on the output's grid, a (terms, resolution) table. A block of
points then becomes one (points, resolution) aggregated set per output: each conclusion's
strength implied onto its term's row (``implication(w, mu)``), the results folded with the
aggregation s-norm in rule order, as FuzzyLite folds them. Under ``max`` the conclusions of one
term first merge into their largest strength, which gives the same set (every t-norm is
monotonic) from one (points, terms, resolution) array. Points go through in sub-blocks that
keep those arrays near `CELLS` floats, so memory stays bounded whatever the resolution.
One point (`MamdaniOutput.point`, the scalar path of `mamdani_point`) takes the same steps on
the table's rows directly, with no block.
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from .. import model as m
from .defuzzifiers import DEFUZZIFIERS, Defuzzify, PointDefuzzify, grid, point_defuzzifier
from .membership import FAMILIES, FloatArray
from .operators import CONJUNCTIONS, DISJUNCTIONS, NormFn, apply_hedges

if TYPE_CHECKING:
    from ..rule_base import RuleBase

__all__ = ["CELLS", "Conclusion", "MamdaniOutput"]

CELLS = 1 << 18  # floats per temporary array of a sub-block (2 MiB)
QUIET = frozenset({"min", "product", "max", "probsum", "bounded_sum", "unbounded_sum"})


@dataclass(frozen=True)
class Conclusion:
    """``output is [hedges] term`` in rule ``rule`` (an index), with the rule's weight."""

    rule: int
    weight: float
    hedges: tuple[str, ...]
    term: int  # row of the output's table


class MamdaniOutput:
    """One Mamdani output of a rule base, compiled; immutable."""

    def __init__(self, rb: RuleBase, output: m.OutputVariable) -> None:
        assert output.universe is not None and output.resolution is not None
        assert output.implication is not None and output.aggregate is not None
        self.name = output.name
        self.x = grid(output.universe.low, output.universe.high, output.resolution,
                      output.points)
        names = [t.name for t in output.terms]
        self.table = np.array([FAMILIES[t.family].membership(self.x, t.params)
                               for t in output.terms]).reshape(len(names), self.x.size)
        self.conclusions = tuple(
            Conclusion(r, rule.weight, a.hedges, names.index(a.term))
            for r, rule in enumerate(rb.rules) for a in rule.consequents
            if a.output == output.name and a.term is not None)
        self.implication: NormFn = CONJUNCTIONS[output.implication].apply
        self.aggregation: NormFn = DISJUNCTIONS[output.aggregate].apply
        self.grouped = output.aggregate == "max"
        self.defuzzify: Defuzzify = DEFUZZIFIERS[(output.defuzzifier, output.points)]
        self.defuzzify_point: PointDefuzzify = point_defuzzifier(output.defuzzifier,
                                                                 output.points)
        # norms whose numpy forms never warn on degrees in [0, 1]: a point needs no errstate
        self.quiet = output.implication in QUIET and output.aggregate in QUIET

    def point(self, degrees: Sequence[float]) -> float:
        """`evaluate` at one point, from its rules' degrees as floats, with no blocks: the
        same operations on the same grid, so the same number."""
        if not self.conclusions:
            return math.nan
        strengths: list[float] = []
        for c in self.conclusions:
            w: Any = degrees[c.rule] * c.weight  # a hedge gives a numpy scalar
            strengths.append(float(apply_hedges(c.hedges, w)))
        with contextlib.nullcontext() if self.quiet else \
                np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            if self.grouped:
                merged = [0.0] * len(self.table)
                for c, w in zip(self.conclusions, strengths, strict=True):
                    if w > merged[c.term]:
                        merged[c.term] = w
                implied = self.implication(np.array(merged)[:, None], self.table)
                mu = np.max(implied, axis=0, initial=0.0)
            else:
                mu = np.zeros(self.x.size)
                for c, w in zip(self.conclusions, strengths, strict=True):
                    mu = self.aggregation(mu, self.implication(np.asarray(w),
                                                               self.table[c.term]))
            return self.defuzzify_point(self.x, mu)

    def strengths(self, degrees: FloatArray) -> FloatArray:
        """(conclusions, points): each conclusion's weighted, hedged strength."""
        found = np.empty((len(self.conclusions), degrees.shape[1]))
        for k, c in enumerate(self.conclusions):
            found[k] = apply_hedges(c.hedges, degrees[c.rule] * c.weight)
        return found

    def evaluate(self, degrees: FloatArray) -> FloatArray:
        """The defuzzified value at each point of a block of rule degrees (rules, points);
        NaN where the aggregated set is 0 everywhere."""
        n = degrees.shape[1]
        if not self.conclusions:
            return np.full(n, np.nan)
        w = self.strengths(degrees)
        if self.grouped:
            w = self._merged(w)
        step = max(1, CELLS // (self.x.size * (len(w) if self.grouped else 1)))
        out = np.empty(n)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            for start in range(0, n, step):
                part = w[:, start:start + step]
                out[start:start + step] = self.defuzzify(self.x, self.aggregated(part))
        return out

    def _merged(self, w: FloatArray) -> FloatArray:
        """(terms, points): the largest strength of each term's conclusions."""
        merged = np.zeros((len(self.table), w.shape[1]))
        for k, c in enumerate(self.conclusions):
            np.maximum(merged[c.term], w[k], out=merged[c.term])
        return merged

    def aggregated(self, w: FloatArray) -> FloatArray:
        """(points, resolution): the aggregated fuzzy set at each point of ``w``."""
        if self.grouped:  # w is (terms, points)
            implied = self.implication(w.T[:, :, None], self.table[None, :, :])
            return np.asarray(np.max(implied, axis=1, initial=0.0))
        total = np.zeros((w.shape[1], self.x.size))
        for k, c in enumerate(self.conclusions):
            total = self.aggregation(total, self.implication(w[k][:, None],
                                                             self.table[c.term][None, :]))
        return total

    def implied(self, degrees: FloatArray, conclusion: int) -> FloatArray:
        """The value one conclusion's implied set alone defuzzifies to (for explanations)."""
        c = self.conclusions[conclusion]
        w = self.strengths(degrees)[conclusion]
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            return self.defuzzify(self.x, self.implication(w[:, None],
                                                           self.table[c.term][None, :]))
