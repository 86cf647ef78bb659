"""From rule strengths to outputs: consequents, aggregation, defuzzification, no-fire policy.

Linear consequents of plain outputs fold into one matrix, so ``matrix @ strengths`` yields each
output's weighted constants, weighted input coefficients and total weight at once. The rest
(hedged consequents, outputs that aggregate their terms with an s-norm, nonlinear formulas)
are evaluated per rule, still vectorised over points.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, NoReturn

import numpy as np

from .. import model as m
from ..errors import InputError
from .formulas import Formula, compile_formula
from .mamdani import MamdaniOutput
from .membership import FloatArray
from .operators import DISJUNCTIONS, NormFn, apply_hedges
from .tsukamoto import inverse

if TYPE_CHECKING:
    from ..rule_base import RuleBase

__all__ = ["Consequents", "OutputPlan"]


@dataclass(frozen=True)
class _Special:
    """A consequent evaluated on its own: hedged, aggregated, or a nonlinear formula."""

    rule: int
    weight: float
    hedges: tuple[str, ...]
    value: m.Linear | None
    formula: Formula | None
    key: object  # consequents with equal keys form one group under `aggregate`
    monotonic: m.Term | None = None  # Tsukamoto: the value is this term's inverse at w


@dataclass(frozen=True)
class OutputPlan:
    name: str
    den: int
    const: int
    coefs: tuple[tuple[int, int], ...]  # (matrix row, input row)
    average: bool
    default: float | None
    clip: tuple[float, float] | None
    aggregate: NormFn | None
    hold: bool
    special: tuple[_Special, ...]
    mamdani: MamdaniOutput | None = None


class Consequents:
    """The compiled consequents of a rule base; immutable."""

    def __init__(self, rb: RuleBase) -> None:
        self.inputs = tuple(v.name for v in rb.inputs)
        self.rows = {name: i for i, name in enumerate(self.inputs)}
        self.matrix, self.outputs = self._compile(rb)
        self.simple = all(not o.special and not o.hold and o.mamdani is None
                          for o in self.outputs)

    def _compile(self, rb: RuleBase) -> tuple[FloatArray, tuple[OutputPlan, ...]]:
        columns: list[FloatArray] = []

        def column() -> int:
            columns.append(np.zeros(len(rb.rules)))
            return len(columns) - 1

        constants = {c.name: c.value for c in rb.constants}
        shapes = {a.name: a.shape for a in rb.arrays}
        plans = []
        for k, out in enumerate(rb.outputs):
            den, const = column(), column()
            coefs: dict[str, int] = {}
            special = []
            for r, rule in enumerate(rb.rules):
                for a in rule.consequents:
                    if a.output != out.name or out.mamdani:
                        continue
                    if a.value is None and a.expr is None:  # Tsukamoto
                        term = out.term(a.term or "")
                        special.append(_Special(r, rule.weight, a.hedges, None, None, a.term,
                                                term))
                        continue
                    if a.value is None or a.hedges or out.aggregate is not None:
                        formula = None if a.value is not None or a.expr is None else \
                            compile_formula(a.expr, constants, self.rows, shapes,
                                            [o.name for o in rb.outputs[:k]])
                        key = a.term or a.formula or a.value
                        special.append(_Special(r, rule.weight, a.hedges, a.value, formula, key))
                        continue
                    columns[den][r] = rule.weight
                    columns[const][r] = rule.weight * a.value.constant
                    for name, c in a.value.coefficients:
                        if name not in coefs:
                            coefs[name] = column()
                        columns[coefs[name]][r] = rule.weight * c
            clip = (out.universe.low, out.universe.high) if out.clip and out.universe else None
            aggregate = DISJUNCTIONS[out.aggregate].apply if out.aggregate else None
            plans.append(OutputPlan(out.name, den, const,
                                 tuple((col, self.rows[n]) for n, col in coefs.items()),
                                 out.defuzzifier != "weighted_sum", out.default, clip,
                                 None if out.mamdani else aggregate, out.hold, tuple(special),
                                 MamdaniOutput(rb, out) if out.mamdani else None))
        matrix = np.stack(columns) if columns else np.zeros((0, len(rb.rules)))
        return matrix, tuple(plans)

    # --- evaluation --------------------------------------------------------------------

    def outputs_of(self, strengths: FloatArray, x: FloatArray,
                   carry: dict[str, float]) -> list[FloatArray]:
        """Each output's values for a block; ``carry`` holds `hold` outputs' last values."""
        columns = self.matrix @ strengths
        done: dict[str, FloatArray] = {}
        results = []
        for o in self.outputs:
            num = columns[o.const]
            for column, i in o.coefs:
                num = num + columns[column] * x[i]
            den = columns[o.den]
            if o.mamdani is not None:
                num = o.mamdani.evaluate(strengths)
                den = np.where(np.isnan(num), 0.0, 1.0)
            if not (o.special or o.hold) and den.size and np.minimum.reduce(den) > 0.0:
                value = num / den if o.average else num  # the common case: every point fired
                if o.clip is not None:
                    value = np.clip(value, *o.clip)
            else:
                with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
                    if o.special:
                        num, den = self._special(o, strengths, x, done, num, den)
                    value = self._defuzzify(o, num, den, x, carry)
            done[o.name] = value
            results.append(value)
        return results

    def _special(self, o: OutputPlan, strengths: FloatArray, x: FloatArray,
                 done: dict[str, FloatArray], num: FloatArray, den: FloatArray
                 ) -> tuple[FloatArray, FloatArray]:
        groups: dict[object, tuple[FloatArray, FloatArray | m.Term]] = {}
        z: FloatArray | m.Term
        for s in o.special:
            w = apply_hedges(s.hedges, strengths[s.rule] * s.weight)
            if o.aggregate is not None and s.key in groups:
                previous, z = groups[s.key]
                groups[s.key] = (o.aggregate(previous, w), z)
                continue
            if s.monotonic is not None:
                z = s.monotonic  # its inverse at the group's final strength, below
            elif s.formula is not None:
                z = s.formula(x, done)
            else:
                assert s.value is not None
                z = np.full(x.shape[1], s.value.constant)
                for name, c in s.value.coefficients:
                    z = z + c * x[self.rows[name]]
            groups[s.key if o.aggregate is not None else len(groups)] = (w, z)
        for w, z in groups.values():
            if isinstance(z, m.Term):
                z = inverse(z.family, z.params, w)
            # a rule that does not fire adds nothing, even where its formula has no value (0 x
            # NaN would be NaN), as FuzzyLite activates only the rules that fire
            num = num + np.where(w != 0.0, w * z, 0.0)
            den = den + w
        return num, den

    def _defuzzify(self, o: OutputPlan, num: FloatArray, den: FloatArray, x: FloatArray,
                   carry: dict[str, float]) -> FloatArray:
        # "no rule fired" is a total weight of exactly zero (unbounded norms can make it < 0)
        if den.size and (np.minimum.reduce(den) > 0.0 or (den != 0.0).all()):
            value = num / den if o.average else num
        else:
            fired = den != 0.0
            value = np.where(fired, num / den if o.average else num, np.nan)
            if o.hold:
                value = _hold(value, fired, carry.get(o.name))
                fired = ~np.isnan(value) | fired
            if o.default is None and not fired.all():
                self.no_fire(o.name, x[:, int(np.argmin(fired))])
            value = np.where(fired, value, o.default if o.default is not None else np.nan)
        if o.special and (o.default is None or not np.isnan(o.default)):
            bad = np.isnan(value)  # only a formula can give NaN where rules fired
            if bad.any():
                self._nan(o.name, x[:, int(np.argmax(bad))])
        if o.hold and value.size:
            carry[o.name] = float(value[-1])
        if o.clip is not None:
            value = np.clip(value, *o.clip)
        return value

    def _point(self, point: FloatArray) -> str:
        return ", ".join(f"{n}={v:g}" for n, v in zip(self.inputs, point.tolist(), strict=True))

    def no_fire(self, output: str, point: FloatArray) -> NoReturn:
        raise InputError("FR301", f"no rule fired for output '{output}' at {self._point(point)}, "
                         "and the output has no default; declare one, e.g. ', default 0'")

    def _nan(self, output: str, point: FloatArray) -> NoReturn:
        raise InputError("FR304", f"output '{output}' is NaN at {self._point(point)}: a "
                         "consequent formula has no value there; declare ', default nan' to "
                         "accept NaN")

    def values(self, rule: m.Rule, x: FloatArray, outputs: dict[str, FloatArray],
               rb: RuleBase, degrees: FloatArray) -> dict[str, FloatArray]:
        """Each consequent's value for ``rule`` at the points of ``x`` (for explanations),
        given every rule's degrees there: a Tsukamoto term's inverse at the rule's strength, and
        for a Mamdani output what the rule's implied set alone defuzzifies to."""
        names = [o.name for o in rb.outputs]
        plans = {o.name: o for o in self.outputs}
        r = rb.rules.index(rule)
        found = {}
        for a in rule.consequents:
            mamdani = plans[a.output].mamdani
            if mamdani is not None:
                k = next(k for k, c in enumerate(mamdani.conclusions) if c.rule == r)
                z = mamdani.implied(degrees, k)
            elif a.value is None and a.expr is None:
                term = rb.output(a.output).term(a.term or "")
                assert term is not None
                w = apply_hedges(a.hedges, degrees[r] * rule.weight)
                z = inverse(term.family, term.params, w)
            elif a.value is not None:
                z = np.full(x.shape[1], a.value.constant)
                for name, c in a.value.coefficients:
                    z = z + c * x[self.rows[name]]
            else:
                assert a.expr is not None
                earlier = names[:names.index(a.output)]
                formula = compile_formula(a.expr, {c.name: c.value for c in rb.constants},
                                          self.rows, {s.name: s.shape for s in rb.arrays},
                                          earlier)
                with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
                    z = formula(x, outputs)
            found[a.output] = z
        return found


def _hold(value: FloatArray, fired: FloatArray, previous: float | None) -> FloatArray:
    """Points where no rule fired take the last value before them (FuzzyLite's lock-previous)."""
    index = np.where(fired, np.arange(value.size), -1)
    np.maximum.accumulate(index, out=index)
    held = np.where(index >= 0, value[np.maximum(index, 0)],
                    np.nan if previous is None else previous)
    return np.asarray(held, dtype=float)

