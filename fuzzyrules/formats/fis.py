"""MATLAB Fuzzy Logic Toolbox ``.fis`` (text): `loads` reads Sugeno and Mamdani systems
(see `fis_reader`), `dumps` writes them.

MATLAB has one AND and one OR for the whole system, rules that AND or OR their inputs' terms
(each input once, possibly NOT, possibly raised to a power by the Octave fuzzy-logic-toolkit's
hedged MF index, ``1.30``), constant and linear output MFs, and no default: an output no
rule fires for takes the middle of its range, so a default is written as the middle of a
range around it. A Mamdani system is written when every output is a Mamdani output on
MATLAB's grid (``points 101``) with one defuzzifier, implication and aggregation. What MATLAB
cannot say is refused with `ExportError`.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from fractions import Fraction

from .. import model as m
from ..engine.operators import HEDGES, power_hedge_exponent
from ..language.printer import format_number
from ..rule_base import RuleBase
from .fis_reader import FUZZYLITE_ANY, MATLAB_POINTS, MF_TYPES, READ_ONLY, loads
from .fll_formula import formula_name_problem, write_formula
from .writing import ExportError, foreign_names, output_range

__all__ = ["dumps", "loads"]

_TYPES = {family: (kind, order) for kind, (family, order) in MF_TYPES.items()
          if kind not in READ_ONLY}
# MATLAB's names, then the Octave fuzzy-logic-toolkit's for the norms MATLAB does not have
_AND = {"min": "min", "product": "prod", "bounded_difference": "bounded_difference",
        "drastic_product": "drastic_product", "einstein_product": "einstein_product",
        "hamacher_product": "hamacher_product"}
_OR = {"max": "max", "probsum": "probor", "bounded_sum": "bounded_sum",
       "drastic_sum": "drastic_sum", "einstein_sum": "einstein_sum",
       "hamacher_sum": "hamacher_sum"}
_IMP = dict(_AND)  # MATLAB reads min and prod, the Octave toolkit the others too
_AGG = {"unbounded_sum": "sum", **_OR}
_DEFUZZ = {"centroid": "centroid", "bisector": "bisector", "mean_of_maximum": "mom",
           "smallest_of_maximum": "som", "largest_of_maximum": "lom"}


def _n(value: float) -> str:
    return format_number(value)


def _mf(term: m.Term, owner: str) -> str:
    if term.family == "ramp" and term.params[0] > term.params[1]:
        kind, params = "linzmf", [term.params[1], term.params[0]]
    elif term.family in _TYPES:
        kind, order = _TYPES[term.family]
        params = [0.0] * len(order)
        for ours, theirs in enumerate(order):
            params[theirs] = term.params[ours]
    else:
        raise ExportError(f"term '{term.name}' of '{owner}': MATLAB has no membership "
                          f"function for {term.family}()")
    return f"'{term.name}':'{kind}',[{' '.join(map(_n, params))}]"


def _problem(name: str) -> str | None:
    """Why a .fis cannot hold ``name``: MATLAB quotes names with ``'``."""
    return "a .fis name cannot hold a quote" if "'" in name else None


def _variables(rb: RuleBase) -> list[m.InputVariable | m.OutputVariable]:
    return [*rb.inputs, *rb.outputs]


class _Writer:
    def __init__(self, rb: RuleBase) -> None:
        self.rb = rb
        names = [rb.name or "", *(v.name for v in rb.inputs), *(o.name for o in rb.outputs),
                 *(t.name for v in _variables(rb) for t in v.terms)]
        # a formula consequent is FuzzyLite's 'function' MF, which only FuzzyLite reads
        self.fuzzylite = any(a.value is None and a.term is None for r in rb.rules
                             for a in r.consequents)
        variables = {v.name for v in _variables(rb)}
        self.names = foreign_names(names, lambda n: _problem(n) or (
            formula_name_problem(n) if self.fuzzylite and n in variables else None), ".fis")
        self.check_system()
        self.mfs: dict[str, list[tuple[str, str]]] = {}  # each output's MF names and types
        for o in rb.outputs:
            self.mfs[o.name] = [(t.name, self.consequent_mf(m.Linear(t.params[0]), None))
                                for t in o.terms]
        self.index: dict[tuple[str, object], int] = {}
        for rule in rb.rules:
            for a in rule.consequents:
                self.register(a, rule)

    def check_system(self) -> None:
        rb = self.rb
        tested = [p.variable for r in rb.rules for p in m.propositions(r.antecedent)
                  if rb.is_output(p.variable)]
        if tested:
            raise ExportError(f"a rule tests output '{tested[0]}' (FuzzyLite's chained "
                              "rules): a MATLAB rule gives one MF index per input, none to "
                              "an output's MFs")
        fuzzy = [o.name for o in rb.outputs if o.mamdani]
        weighted = [o.name for o in rb.outputs if not o.mamdani]
        if fuzzy and weighted:
            raise ExportError(f"a hybrid system ('{fuzzy[0]}' is a Mamdani output, "
                              f"'{weighted[0]}' a weighted one): MATLAB and Octave evaluate a "
                              "whole .fis as one Type, Octave every Type but 'mamdani' as "
                              "Sugeno, so no .fis says it with these numbers; FLL and FCL "
                              "hold it")
        if any((b.conjunction, b.disjunction) != (rb.conjunction, rb.disjunction)
               for b in rb.blocks if any(r.block == b.name for r in rb.rules)):
            raise ExportError("MATLAB has one AND and one OR method per system; the rule "
                              "blocks here use others")
        if rb.conjunction not in _AND or rb.disjunction not in _OR:
            raise ExportError(f"MATLAB's AND is min or prod and its OR max or probor (Octave "
                              "adds the bounded, drastic, Einstein and Hamacher norms); found "
                              f"and = {rb.conjunction}, or = {rb.disjunction}")
        if len({o.defuzzifier for o in rb.outputs}) > 1:
            raise ExportError("MATLAB has one defuzzification method per system; the outputs "
                              "here mix " + " and ".join(sorted({o.defuzzifier
                                                                 for o in rb.outputs})))
        self.mamdani = any(o.mamdani for o in rb.outputs)
        if self.mamdani:
            self.check_mamdani()
            return
        for o in rb.outputs:
            if any(t.family != "singleton" for t in o.terms):
                raise ExportError(f"output '{o.name}' is a Tsukamoto output (a rule gives "
                                  "the inverse of its monotonic term at the rule's strength): "
                                  "a MATLAB Sugeno output MF is a constant or linear in the "
                                  "inputs, and Octave calls any other MF type with the inputs, "
                                  "never the strength, so no .fis says it with these numbers; "
                                  "FLL and FCL hold it")
            # FuzzyLite's .fis says hold and clip (LockPrevious, LockRange); MATLAB's does not
            for flag, what in ((o.aggregate, f"aggregate {o.aggregate}"),
                               (o.hold and not self.fuzzylite, "hold"),
                               (o.clip and not self.fuzzylite, "clip")):
                if flag:
                    raise ExportError(f"output '{o.name}': MATLAB has no equivalent of "
                                      f"'{what}' for Sugeno outputs")

    def check_mamdani(self) -> None:
        """One implication and aggregation, MATLAB's grid, no default but the middle."""
        for o in self.rb.outputs:
            assert o.universe is not None and o.implication and o.aggregate
            if not o.points or o.resolution != MATLAB_POINTS:
                grid = f"{'points' if o.points else 'resolution'} {o.resolution}"
                raise ExportError(f"output '{o.name}': MATLAB defuzzifies on {MATLAB_POINTS} "
                                  f"points from end to end of the range, and this output on "
                                  f"'{grid}'; declare 'points {MATLAB_POINTS}' to write it")
            middle = 0.5 * (o.universe.low + o.universe.high)
            if o.default is not None and o.default != middle:
                raise ExportError(f"output '{o.name}': where no rule fires MATLAB gives the "
                                  f"middle of the range, {_n(middle)}, not {_n(o.default)}")
            for flag, what in ((o.hold, "hold"), (o.clip, "clip"),
                               (o.implication not in _IMP, f"implication {o.implication}"),
                               (o.aggregate not in _AGG, f"aggregate {o.aggregate}")):
                if flag:
                    raise ExportError(f"output '{o.name}': MATLAB has no equivalent of "
                                      f"'{what}' (implication {', '.join(_IMP)}; aggregate "
                                      f"{', '.join(_AGG)})")
        for key in ("implication", "aggregate"):
            if len({getattr(o, key) for o in self.rb.outputs}) > 1:
                raise ExportError(f"MATLAB has one {key} per system; the outputs here differ")

    def register(self, a: m.Assignment, rule: m.Rule) -> None:
        if a.hedges and self.mamdani:
            raise ExportError(f"{rule.label}: a hedged MF index on a Mamdani output hedges "
                              "the output's MF in Octave, not the rule's activation")
        if self.mamdani:
            self.index[(a.output, a.term)] = [t.name for t in
                                              self.rb.output(a.output).terms].index(
                                                  a.term or "") + 1
            return
        key = (a.output, a.term if a.term is not None else a.formula or a.value)
        if key in self.index:
            return
        mfs = self.mfs[a.output]
        if a.term is not None:
            self.index[key] = next(k for k, (n, _) in enumerate(mfs, 1) if n == a.term)
            return
        taken = {n for n, _ in mfs}
        k = len(mfs) + 1
        while f"{a.output}_{k}" in taken:
            k += 1
        mfs.append((f"{a.output}_{k}", self.consequent_mf(a.value, a.expr)))
        self.index[key] = len(mfs)

    def consequent_mf(self, value: m.Linear | None, expr: m.Expr | None) -> str:
        """A Sugeno output MF's type and parameters: constant, linear, or FuzzyLite's
        'function' with the formula in its own language."""
        if value is None:
            assert expr is not None  # a nonlinear consequent keeps its expression
            constants = {c.name: c.value for c in self.rb.constants}
            shapes = {s.name: s.shape for s in self.rb.arrays}
            return f"'function',[{write_formula(expr, self.names, constants, shapes)}]"
        if value.is_constant:
            return f"'constant',[{_n(value.constant)}]"
        coefficients = [_n(value.coefficient(v.name)) for v in self.rb.inputs]
        return f"'linear',[{' '.join(coefficients)} {_n(value.constant)}]"

    # --- sections ----------------------------------------------------------------------

    def system(self) -> Iterator[str]:
        rb = self.rb
        defuzz = "wtsum" if rb.outputs and rb.outputs[0].defuzzifier == "weighted_sum" \
            else "wtaver"
        kind, imp, agg = "sugeno", "prod", "sum"
        if self.mamdani:
            first = rb.outputs[0]
            assert first.implication and first.aggregate
            kind, imp, agg = "mamdani", _IMP[first.implication], _AGG[first.aggregate]
            defuzz = _DEFUZZ[first.defuzzifier]
        yield from ("[System]", f"Name='{rb.name or 'fuzzyrules'}'", f"Type='{kind}'",
                    "Version=2.0", f"NumInputs={len(rb.inputs)}",
                    f"NumOutputs={len(rb.outputs)}", f"NumRules={len(rb.rules)}",
                    f"AndMethod='{_AND[rb.conjunction]}'", f"OrMethod='{_OR[rb.disjunction]}'",
                    f"ImpMethod='{imp}'", f"AggMethod='{agg}'", f"DefuzzMethod='{defuzz}'")

    def inputs(self) -> Iterator[str]:
        for k, v in enumerate(self.rb.inputs, 1):
            yield from ("", f"[Input{k}]", f"Name='{self.names[v.name]}'",
                        f"Range=[{_n(v.universe.low)} {_n(v.universe.high)}]",
                        f"NumMFs={len(v.terms)}")
            yield from (f"MF{j}={_mf(t, v.name)}" for j, t in enumerate(v.terms, 1))

    def outputs(self) -> Iterator[str]:
        for k, o in enumerate(self.rb.outputs, 1):
            if o.mamdani:
                assert o.universe is not None
                yield from ("", f"[Output{k}]", f"Name='{self.names[o.name]}'",
                            f"Range=[{_n(o.universe.low)} {_n(o.universe.high)}]",
                            f"NumMFs={len(o.terms)}")
                yield from (f"MF{j}={_mf(t, o.name)}" for j, t in enumerate(o.terms, 1))
                continue
            low, high = output_range(self.rb, o)
            if self.fuzzylite:  # FuzzyLite's file: its Default line says the default
                yield from self.fuzzylite_output(k, o, low, high)
                continue
            if o.default is not None and math.isinf(o.default):
                raise ExportError(f"output '{o.name}': .fis writes a default as the middle "
                                  f"of the output's range, and no range has {_n(o.default)} "
                                  "in its middle")
            if o.default is not None and math.isfinite(o.default) \
                    and o.default != 0.5 * (low + high):
                radius = max(abs(low - o.default), abs(high - o.default), 1.0)
                low, high = o.default - radius, o.default + radius
                if not (math.isfinite(low) and math.isfinite(high)):
                    raise ExportError(f"output '{o.name}': .fis writes a default as the middle "
                                      f"of the output's range, and no finite range has "
                                      f"{o.default:g} in its middle")
            yield from ("", f"[Output{k}]", f"Name='{self.names[o.name]}'",
                        f"Range=[{_n(low)} {_n(high)}]")
            yield from self.mf_lines(o)

    def fuzzylite_output(self, k: int, o: m.OutputVariable, low: float, high: float
                         ) -> Iterator[str]:
        """An output in FuzzyLite's .fis: its Default, LockPrevious and LockRange lines."""
        if o.clip and o.universe is None:
            raise ExportError(f"output '{o.name}': LockRange needs a range")
        default = math.nan if o.default is None else o.default
        yield from ("", f"[Output{k}]", f"Name='{self.names[o.name]}'",
                    f"Range=[{_n(low)} {_n(high)}]", f"Default={_n(default)}")
        yield from (f"{key}=1" for key, on in (("LockPrevious", o.hold),
                                               ("LockRange", o.clip)) if on)
        yield from self.mf_lines(o)

    def mf_lines(self, o: m.OutputVariable) -> Iterator[str]:
        mfs = self.mfs[o.name]
        yield f"NumMFs={len(mfs)}"
        yield from (f"MF{j}='{name}':{mf}" for j, (name, mf) in enumerate(mfs, 1))

    def rules(self) -> Iterator[str]:
        yield from ("", "[Rules]")
        for rule in self.rb.rules:
            connective, literals = self.condition(rule)
            conditions = [str(literals.get(v.name, 0)) for v in self.rb.inputs]
            assigned = {a.output: a for a in rule.consequents}
            conclusions = [_indexed(self.index[(o.name, a.term if a.term is not None
                                                else a.formula or a.value)],
                                    self.hedge_code(a.hedges, rule, output=True))
                           if (a := assigned.get(o.name)) else "0" for o in self.rb.outputs]
            yield f"{' '.join(conditions)}, {' '.join(conclusions)} ({_n(rule.weight)}) : " \
                  f"{connective}"

    def condition(self, rule: m.Rule) -> tuple[int, dict[str, float | str]]:
        """(1 for AND, 2 for OR) and each input's signed MF index with its hedge code
        (``-2.30``: not power(3) of MF 2); in FuzzyLite's .fis a rule of ``x is any`` alone
        has index 0.99 for ``x``."""
        a = rule.antecedent
        operands = a.operands if isinstance(a, (m.And, m.Or)) else (a,)
        literals: dict[str, float | str] = {}
        anys: list[str] = []
        refused = ExportError(f"{rule.label}: MATLAB rules AND or OR one term per input, "
                              "each possibly NOT; this condition is not one of those")
        for operand in operands:
            negated = isinstance(operand, m.Not)
            p = operand.operand if isinstance(operand, m.Not) else operand
            if not isinstance(p, m.Proposition) or p.variable in literals:
                raise refused
            powers = p.hedges[1:] if p.hedges[:1] == ("not",) else p.hedges
            negated ^= powers != p.hedges
            if p.term == m.ANY and powers:
                raise refused
            if p.term == m.ANY and not negated and not isinstance(a, m.Or):
                anys.append(p.variable)
                continue  # 'x is any' leaves a conjunction as it is
            if p.term == m.ANY:
                raise refused
            index = [t.name for t in self.rb.input(p.variable).terms].index(p.term) + 1
            literals[p.variable] = _indexed(-index if negated else index,
                                            self.hedge_code(powers, rule, output=False))
        if not literals and anys and self.fuzzylite:
            literals = dict.fromkeys(anys, FUZZYLITE_ANY)
        if not literals:
            raise refused
        return (2 if isinstance(a, m.Or) else 1), literals

    def hedge_code(self, hedges: tuple[str, ...], rule: m.Rule, output: bool) -> int:
        """The hedge of an MF index, 100 times its fraction, as Octave's fuzzy-logic-toolkit
        reads it: the code / 10 is the power of the membership on an input and the inverse
        power of the activation on an output (``.30``: power(3), power(1/3)); 0 for none.
        FuzzyLite reads the codes as its own hedges, which agree on inputs' .05, .20, .40."""
        exponent = Fraction(1)
        for name in hedges:
            word = HEDGES.get(name)  # very and somewhat are powers too
            power = Fraction(word.exponent) if word is not None and word.exponent else \
                power_hedge_exponent(name)
            if power is None:
                raise ExportError(f"{rule.label}: .fis has no hedge '{name}' (its hedged MF "
                                  "indices raise a degree to a power)")
            exponent *= power
        code = (10 / exponent if output else 10 * exponent) if exponent != 1 else Fraction(0)
        where = "the activation of an output" if output else "an input's degree"
        if code.denominator != 1 or not 0 <= code < 100:
            raise ExportError(f"{rule.label}: .fis cannot raise {where} to the power "
                              f"{exponent} (its hedged MF indices k.01 to k.99 raise it to "
                              + ("10 / 1 ... 10 / 99)" if output else "0.1 ... 9.9)"))
        if self.fuzzylite and (code not in (0, 5, 20, 40) or (output and code)):
            raise ExportError(f"{rule.label}: FuzzyLite, the one tool that reads this .fis "
                              "('function' MFs), reads hedged MF indices as its own hedges: "
                              "only very and somewhat on an input mean the same there")
        return int(code)


def _indexed(k: int, code: int) -> str:
    """MF index ``k`` with hedge code ``code`` (``1.30``), or ``k`` itself without one."""
    return f"{k}.{code:02d}" if code else str(k)


def dumps(rb: RuleBase) -> str:
    """``rb`` as a MATLAB ``.fis`` Sugeno system; `ExportError` if MATLAB cannot say it."""
    writer = _Writer(rb)
    lines = [*writer.system(), *writer.inputs(), *writer.outputs(), *writer.rules()]
    return "\n".join(lines) + "\n"
