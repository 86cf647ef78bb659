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

The common output, a centroid under ``max`` of ``min`` or ``product`` implication, needs no
(points, resolution) set at all (`Closed`): where one term alone is positive, its implied
set's area and moment are closed forms of its strength (`Solo`), and only the grid points
where terms overlap are sampled (`Overlap`). The batch, the scalar path and the numba kernel
(`mamdani_kernel`) all take these forms; the sums are the grid's in another order, so they
agree with the sampled set's centroid to rounding (1e-12 of the range).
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

__all__ = ["CELLS", "Closed", "Conclusion", "MamdaniOutput", "Overlap", "Solo"]

CELLS = 1 << 18  # floats per temporary array of a sub-block (2 MiB)
# `Overlap`'s implications, written in place
_UFUNCS: dict[str, np.ufunc] = {"min": np.minimum, "product": np.multiply}
QUIET = frozenset({"min", "product", "max", "probsum", "bounded_sum", "unbounded_sum"})


@dataclass(frozen=True)
class Conclusion:
    """``output is [hedges] term`` in rule ``rule`` (an index), with the rule's weight."""

    rule: int
    weight: float
    hedges: tuple[str, ...]
    term: int  # row of the output's table


@dataclass(frozen=True)
class Solo:
    """The grid points where one term alone is positive, for its implied set's area and
    moment as closed forms of the strength ``g``. Under ``min``: the points are sorted by the
    term's value ``v``; the ``j`` below ``g`` (``searchsorted`` in ``values``) give ``v``, the
    others ``g``, so area = below[j] + g * (count - j) and moment = below_moment[j] + g *
    above_x[j] (prefix sums of v and v x, suffix sums of x). Under ``product``: g * area and
    g * moment."""

    values: FloatArray
    below: FloatArray
    below_moment: FloatArray
    above_x: FloatArray
    area: float
    moment: float

    @classmethod
    def of(cls, v: FloatArray, x: FloatArray) -> Solo:
        order = np.argsort(v, kind="stable")
        v, x = v[order], x[order]
        zero = np.zeros(1)
        return cls(v, np.concatenate([zero, np.cumsum(v)]),
                   np.concatenate([zero, np.cumsum(v * x)]),
                   np.concatenate([np.cumsum(x[::-1])[::-1], zero]),
                   float(v.sum()), float(v @ x))

    def sums(self, g: FloatArray, product: bool) -> tuple[FloatArray, FloatArray]:
        """The area and moment of the implied set at each strength of ``g`` (points,)."""
        if product:
            return g * self.area, g * self.moment
        j = np.searchsorted(self.values, g)
        return self.below[j] + g * (self.values.size - j), self.below_moment[j] + g * \
            self.above_x[j]


@dataclass(frozen=True)
class Overlap:
    """The area and moment of the aggregated set over the grid points where terms overlap,
    from those terms' strengths (the rows of ``table``, sampled at ``x``); ``implication``
    names the norm, for code generated from it (`mamdani_kernel`)."""

    table: FloatArray
    x: FloatArray
    implication: str

    def __call__(self, *strengths: float) -> tuple[float, float]:
        implied = CONJUNCTIONS[self.implication].apply(np.array(strengths)[:, None], self.table)
        mu = np.max(implied, axis=0, initial=0.0)
        return float(mu.sum()), float(mu @ self.x)

    def sums(self, w: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Both sums at each point of ``w`` (terms, points): the aggregated set folded term
        by term into one (points, grid) buffer of at most `CELLS` floats, the same maxima as
        numpy's over a (points, terms, grid) array without it."""
        n = w.shape[1]
        area, moment = np.empty(n), np.empty(n)
        step = max(1, min(n, CELLS // self.x.size))
        implication = _UFUNCS[self.implication]
        mu, implied = np.empty((step, self.x.size)), np.empty((step, self.x.size))
        for start in range(0, n, step):
            part = w[:, start:start + step]
            size = part.shape[1]
            into, each = mu[:size], implied[:size]
            into.fill(0.0)  # numpy's ``initial``
            for row, g in zip(self.table, part, strict=True):
                np.maximum(into, implication(g[:, None], row[None, :], out=each), out=into)
            area[start:start + step] = into.sum(axis=1)
            moment[start:start + step] = into @ self.x
        return area, moment


@dataclass(frozen=True)
class Closed:
    """A centroid under ``max`` of ``min`` or ``product`` implication as closed forms: each
    concluded term's `Solo` (by table row, in the order the conclusions first name them) and
    the `Overlap` of the ``shared`` rows where terms overlap."""

    solos: tuple[tuple[int, Solo], ...]
    shared: tuple[int, ...]
    overlap: Overlap | None
    implication: str

    @classmethod
    def of(cls, output: MamdaniOutput, variable: m.OutputVariable) -> Closed | None:
        """None for other outputs, no conclusions, or a table with a value not finite."""
        table = output.table
        if (variable.defuzzifier != "centroid" or variable.aggregate != "max"
                or variable.implication not in ("min", "product") or not output.conclusions
                or not np.isfinite(table).all()):
            return None
        terms = list(dict.fromkeys(c.term for c in output.conclusions))
        concluded = np.zeros(len(table), dtype=bool)
        concluded[terms] = True
        positive = (table > 0.0) & concluded[:, None]
        count = positive.sum(axis=0)
        solos = []
        for t in terms:
            alone = positive[t] & (count == 1)
            if alone.any():
                solos.append((t, Solo.of(table[t, alone], output.x[alone])))
        shared = count > 1
        rows = tuple(t for t in terms if positive[t, shared].any())
        # a column mask gives a Fortran-ordered array; the loops read it row by row
        overlap = Overlap(np.ascontiguousarray(table[list(rows)][:, shared]), output.x[shared],
                          variable.implication) if rows else None
        return cls(tuple(solos), rows, overlap, variable.implication)

    def evaluate(self, merged: FloatArray) -> FloatArray:
        """The centroid at each point from each term's largest strength (terms, points); NaN
        where the area is 0 (no rule fired)."""
        product = self.implication == "product"
        area, moment = np.zeros(merged.shape[1]), np.zeros(merged.shape[1])
        for t, solo in self.solos:
            a, q = solo.sums(merged[t], product)
            area += a
            moment += q
        if self.overlap is not None:
            a, q = self.overlap.sums(merged[list(self.shared)])
            area += a
            moment += q
        return np.divide(moment, area, out=np.full(area.shape, np.nan), where=area > 0.0)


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
        self.closed = Closed.of(self, output)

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
        if self.closed is not None:
            return self.closed.evaluate(w)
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
