"""Rule strength layers: from a block of input rows to each rule's antecedent degree.

`GaussianProductLayer` is exact algebra for the common case of product conjunctions of
Gaussian terms (with power hedges): prod_i exp(-h (x_i - c)^2 / (2 s^2)) is exp of a quadratic
in x, so all rules at once are ``exp([x, x^2, 1] @ W)``; a few other literals in those products
(a ramp, a `not`) are factors multiplied in afterwards. `GeneralLayer` handles everything else,
one numpy expression per rule.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np

from .. import model as m
from .membership import FAMILIES, Family, FloatArray
from .operators import CONJUNCTIONS, DISJUNCTIONS, NormFn, apply_hedges, hedge

if TYPE_CHECKING:
    from ..rule_base import RuleBase

__all__ = ["GaussianProductLayer", "GeneralLayer", "Layer", "choose_layer"]

# Largest absolute rounding error tolerated in a rule's log-strength (relative error of mu).
_MAX_LOG_ERROR = 1e-10


class Layer(Protocol):
    """Antecedent degrees (weights not applied) of every rule.

    Inputs arrive as the first rows of a buffer (one column per point) with ``extra`` spare
    rows, so a layer can build its features in place.
    """

    name: str
    extra: int

    def strengths(self, buffer: FloatArray) -> FloatArray:
        """(inputs + extra, points) -> (rules, points)."""
        ...

    def point(self, x: list[float]) -> FloatArray:
        """The degrees of one point given as a list of floats: (rules,)."""
        ...


def choose_layer(rb: RuleBase) -> Layer:
    fast = GaussianProductLayer.build(rb) if not rb.chained else None
    return fast if fast is not None else GeneralLayer(rb)


_Conclusion = tuple[int, float, tuple[str, ...]]  # (rule, weight, hedges)


@dataclass(frozen=True)
class _Read:
    """A condition ``output is [hedges] term``: FuzzyLite's activation degree of that term so
    far, the ``conclusions`` on it of the rules before, their weighted, hedged strengths
    folded by ``aggregate`` (FuzzyLite's grouped terms), then the condition's ``hedges``."""

    hedges: tuple[str, ...]
    conclusions: tuple[_Conclusion, ...]
    aggregate: NormFn

    def degree(self, out: FloatArray) -> FloatArray:
        """The hedged degree from the earlier rows of ``out`` (rules, points)."""
        total = np.zeros(out.shape[1])
        for rule, weight, hedges in self.conclusions:
            total = self.aggregate(total, apply_hedges(hedges, out[rule] * weight))
        return apply_hedges(self.hedges, total)


def _propositions(a: m.Antecedent) -> Iterator[m.Proposition] | None:
    """The propositions of a pure conjunction, or None if ``a`` has or/not."""
    found = m.fold_antecedent(a, lambda p: (p,), lambda _n, _inner: None, _conjoined)
    return None if found is None else iter(found)


def _conjoined(j: m.And | m.Or, parts: list[tuple[m.Proposition, ...] | None]
               ) -> tuple[m.Proposition, ...] | None:
    if isinstance(j, m.Or) or any(p is None for p in parts):
        return None
    return tuple(p for part in parts if part is not None for p in part)


def _negated(_: m.Not, inner: _Node) -> _Node:
    return ("not", inner)


def _joined(j: m.And | m.Or, parts: list[_Node]) -> _Node:
    return ("and" if isinstance(j, m.And) else "or", tuple(parts))


class GaussianProductLayer:
    """Product conjunctions whose literals are mostly Gaussian: the Gaussians (with power
    hedges) as one ``exp`` of a quadratic form, then each other literal (any term, any hedges)
    once per block as a factor of the rules that name it. Each factor costs a numpy call or
    two per block, so the layer takes at most as many of them as there are inputs; past that,
    the general layer, which batches memberships by family, is as quick."""

    name = "gaussian-product"

    def __init__(self, weights: FloatArray, factors: _Factors | None = None) -> None:
        self.weights = np.ascontiguousarray(weights.T)  # (rules, [x, x^2, 1])
        self.n = (weights.shape[0] - 1) // 2
        self.extra = self.n + 1
        self.factors = factors

    @classmethod
    def build(cls, rb: RuleBase) -> GaussianProductLayer | None:
        """The layer for ``rb``, or None when its rules are not (mostly) Gaussian products."""
        if any(rb.operators(rule)[0] != "product" for rule in rb.rules) or not rb.rules:
            return None
        index = {v.name: i for i, v in enumerate(rb.inputs)}
        n = len(rb.inputs)
        weights = np.zeros((2 * n + 1, len(rb.rules)))
        # (input, term, hedges, repeat) -> rules; `repeat` counts the literal's earlier
        # occurrences in the rule, so that no rule is twice in one factor's index
        factors: dict[tuple[int, str, tuple[str, ...], int], list[int]] = {}
        for r, rule in enumerate(rb.rules):
            props = _propositions(rule.antecedent)
            if props is None:
                return None
            error = 0.0
            seen: dict[tuple[int, str, tuple[str, ...]], int] = {}
            for p in props:
                if p.term == m.ANY:  # a factor of 1, unless a hedge such as `not` changes it
                    if any(hedge(h).exponent is None for h in p.hedges):
                        return None
                    continue
                variable = rb.input(p.variable)
                term = variable.term(p.term)
                assert term is not None  # semantics resolved every reference
                i = index[p.variable]
                powers = [hedge(name).exponent for name in p.hedges]
                if term.family != "gaussian" or variable.outside == "allow" or None in powers:
                    literal = (i, p.term, p.hedges)
                    seen[literal] = seen.get(literal, -1) + 1
                    factors.setdefault((*literal, seen[literal]), []).append(r)
                    continue
                h = float(np.prod([e for e in powers if e is not None]))
                mean, sigma = term.params
                q2 = -h / (2.0 * sigma * sigma)
                q1 = h * mean / (sigma * sigma)
                q0 = -h * mean * mean / (2.0 * sigma * sigma)
                weights[i, r] += q1
                weights[n + i, r] += q2
                weights[2 * n, r] += q0
                bound = max(abs(variable.universe.low), abs(variable.universe.high))
                error += abs(q2) * bound * bound + abs(q1) * bound + abs(q0)
            if not error * np.finfo(float).eps <= _MAX_LOG_ERROR:  # too large, inf or NaN
                return None
        if len(factors) > n or not weights.any():
            return None
        return cls(weights, _Factors.of(rb, factors) if factors else None)

    def strengths(self, buffer: FloatArray) -> FloatArray:
        n = self.n
        np.multiply(buffer[:n], buffer[:n], out=buffer[n:2 * n])
        buffer[2 * n] = 1.0
        out = self.weights @ buffer
        np.exp(out, out=out)
        if self.factors is not None:
            self.factors.multiply(out, buffer)
        return out

    def point(self, x: list[float]) -> FloatArray:
        if self.factors is not None:
            buffer = np.empty((self.n + self.extra, 1))
            buffer[:self.n, 0] = x
            return self.strengths(buffer)[:, 0]
        out = self.weights @ np.array([*x, *(v * v for v in x), 1.0])
        return np.exp(out, out=out)


class _Terms:
    """The membership degrees of a list of (input row, term) pairs, one row each: one kernel
    call per batchable family for all its terms (parameters as columns), one call per term
    for the others."""

    def __init__(self, items: list[tuple[Family, int, tuple[float, ...]]]) -> None:
        by_family: dict[str, list[tuple[int, int, tuple[float, ...]]]] = {}
        families = {}
        for row, (family, i, params) in enumerate(items):
            families[family.name] = family
            by_family.setdefault(family.name, []).append((row, i, params))
        self.count = len(items)
        self.groups = [
            (families[name], np.array([r for r, _, _ in group], dtype=np.intp),
             np.array([i for _, i, _ in group], dtype=np.intp), [p for _, _, p in group],
             np.array([p for _, _, p in group]).T[:, :, None]  # (params, terms, 1)
             if families[name].batchable else None)
            for name, group in by_family.items()
        ]

    def into(self, block: FloatArray, out: FloatArray) -> None:
        """Write each term's degrees over ``block``'s points into its row of ``out``."""
        for family, rows, inputs, params, columns in self.groups:
            if columns is not None:
                out[rows] = family.kernel(block[inputs], *columns)
            else:
                for row, i, p in zip(rows, inputs, params, strict=True):
                    out[row] = family.kernel(block[i], *p)


class _Factors:
    """The literals of `GaussianProductLayer`'s rules outside its quadratic form, multiplied
    into the rules' strengths in the order the rules name them. Rows of one table: each term's
    degrees, then each hedged literal's; a step multiplies every rule that has a k-th such
    literal by it (their first, their second, ...): one gather and one product for all."""

    def __init__(self, terms: _Terms, hedged: list[tuple[int, int, tuple[str, ...]]],
                 steps: list[tuple[Any, Any]]) -> None:
        self.terms = terms
        self.hedged = hedged  # (row, the term's row, hedges)
        self.steps = steps  # (rules, their rows)
        self.rows = terms.count + len(hedged)

    @classmethod
    def of(cls, rb: RuleBase, literals: dict[tuple[int, str, tuple[str, ...], int], list[int]]
           ) -> _Factors:
        """From the rules of each (input, term, hedges, repeat) literal, in rule base order."""
        term_rows: dict[tuple[int, str], int] = {}
        uses: list[tuple[int, tuple[str, ...], list[int]]] = []
        for (i, name, hedges, _), rules in literals.items():
            uses.append((term_rows.setdefault((i, name), len(term_rows)), hedges, rules))
        items = []
        for i, name in term_rows:
            term = rb.inputs[i].term(name)
            assert term is not None
            items.append((FAMILIES[term.family], i, term.params))
        hedged: list[tuple[int, int, tuple[str, ...]]] = []
        sequence: dict[int, list[int]] = {}
        # term by term, each term's literals in rule base order: this order of the products
        # fixes their rounding
        for term_row in term_rows.values():
            for row, hedges, rules in uses:
                if row != term_row:
                    continue
                if hedges:
                    hedged.append((len(term_rows) + len(hedged), row, hedges))
                    row = hedged[-1][0]
                for r in rules:
                    sequence.setdefault(r, []).append(row)
        steps = []
        for k in range(max(map(len, sequence.values()))):
            rules = [r for r in sorted(sequence) if len(sequence[r]) > k]
            steps.append((np.array(rules, dtype=np.intp),
                          np.array([sequence[r][k] for r in rules], dtype=np.intp)))
        return cls(_Terms(items), hedged, steps)

    def multiply(self, out: FloatArray, block: FloatArray) -> None:
        """Multiply the factors into ``out`` (rules, points), in place."""
        table = np.empty((self.rows, block.shape[1]))
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            self.terms.into(block, table)
            for row, source, hedges in self.hedged:
                table[row] = apply_hedges(hedges, table[source])
        for rules, rows in self.steps:
            out[rules] *= table[rows]


# ("lit", k) | ("any", hedges) | ("read", _Read) | ("not", node) | ("and"/"or", nodes)
_Node = tuple[str, Any]


class GeneralLayer:
    """Any antecedent. Memberships are computed once per (input, term), one kernel call per
    family for all its terms; hedges once per literal; then the rules that join literals with
    one norm (``a and b and c``), a group of rules per norm and length at once, and one
    expression per other rule."""

    name = "general"
    extra = 0

    def __init__(self, rb: RuleBase) -> None:
        index = {v.name: i for i, v in enumerate(rb.inputs)}
        self.rb = rb
        self.uses: dict[tuple[str, str], int] = {}
        self.literals: dict[tuple[int, tuple[str, ...]], int] = {}
        # conditions on outputs: each rule's, and the conclusions on each term so far
        self.reads: dict[tuple[int, m.Proposition], _Read] = {}
        self._concluded: dict[tuple[str, str], list[_Conclusion]] = {}
        self.programs = []
        chained: list[int] = []
        for r, rule in enumerate(rb.rules):
            self._rule = r
            self.programs.append(self._compile(rule.antecedent))
            if self.reads and next(reversed(self.reads))[0] == r:
                chained.append(r)
            for a in rule.consequents:
                if a.term is not None:
                    self._concluded.setdefault((a.output, a.term), []).append(
                        (r, rule.weight, a.hedges))
        self.operators = [(CONJUNCTIONS[c].apply, DISJUNCTIONS[d].apply)
                          for c, d in map(rb.operators, rb.rules)]
        items = []
        for variable, term_name in self.uses:  # in use order: one row each
            term = rb.input(variable).term(term_name)
            assert term is not None  # semantics resolved every reference
            items.append((FAMILIES[term.family], index[variable], term.params))
        self.terms = _Terms(items)
        self.literal_use = np.array([use for use, _ in self.literals], dtype=np.intp)
        self.hedged = [(k, hedges) for (_, hedges), k in self.literals.items() if hedges]
        # rules that read outputs go last, in rule order: they read the rows before theirs
        reading = set(chained)
        free = [(r, p) for r, p in enumerate(self.programs) if r not in reading]
        singles = [(r, p[1]) for r, p in free if p[0] == "lit"]
        self.single_rules = np.array([r for r, _ in singles], dtype=np.intp)
        self.single_literals = np.array([k for _, k in singles], dtype=np.intp)
        self.flat, self.compound = _flat_groups(rb, self.programs, reading)
        self.compound += [(r, self.programs[r]) for r in chained]

    def _compile(self, a: m.Antecedent) -> _Node:
        return m.fold_antecedent(a, self._literal, _negated, _joined)

    def _literal(self, a: m.Proposition) -> _Node:
        if a.term == m.ANY:
            return ("any", a.hedges)
        if self.rb.is_output(a.variable):
            # FuzzyLite groups with the output's aggregation, or adds without one
            aggregate = self.rb.output(a.variable).aggregate or "unbounded_sum"
            read = _Read(a.hedges, tuple(self._concluded.get((a.variable, a.term), ())),
                         DISJUNCTIONS[aggregate].apply)
            self.reads[(self._rule, a)] = read
            return ("read", read)
        use = self.uses.setdefault((a.variable, a.term), len(self.uses))
        return ("lit", self.literals.setdefault((use, a.hedges), len(self.literals)))

    def _memberships(self, block: FloatArray) -> FloatArray:
        """(literals, points): each literal's hedged membership degree."""
        uses = np.empty((self.terms.count, block.shape[1]))
        self.terms.into(block, uses)
        literals = uses[self.literal_use]
        for k, hedges in self.hedged:
            literals[k] = apply_hedges(hedges, literals[k])
        return literals

    def _run(self, node: _Node, mu: FloatArray, ops: tuple[NormFn, NormFn], out: FloatArray
             ) -> FloatArray:
        kind, arg = node
        if kind == "lit":
            return mu[arg]
        if kind == "read":
            return arg.degree(out)
        if kind == "any":
            return apply_hedges(arg, np.ones(mu.shape[1]))
        if kind == "not":
            return 1.0 - self._run(arg, mu, ops, out)
        fold = ops[0] if kind == "and" else ops[1]
        result = self._run(arg[0], mu, ops, out)
        for operand in arg[1:]:
            result = fold(result, self._run(operand, mu, ops, out))
        return result

    def degrees(self, block: FloatArray) -> FloatArray:
        """(inputs, points) -> (rules, points) antecedent degrees."""
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            mu = self._memberships(block)
            out = np.empty((len(self.programs), block.shape[1]))
            out[self.single_rules] = mu[self.single_literals]
            for fold, rules, literals in self.flat:
                # folded left to right as `_run` folds one rule: the same numbers
                operands = mu[literals]  # (rules, length, points)
                result = operands[:, 0]
                for j in range(1, literals.shape[1]):
                    result = fold(result, operands[:, j])
                out[rules] = result
            for r, program in self.compound:
                out[r] = self._run(program, mu, self.operators[r], out)
        return out

    def read(self, rule: int, p: m.Proposition, degrees: FloatArray) -> FloatArray:
        """The degree of the condition ``p`` on an output in rule ``rule``, from the rules'
        ``degrees`` (rules, points): what an explanation shows."""
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            return self.reads[(rule, p)].degree(degrees)

    def strengths(self, buffer: FloatArray) -> FloatArray:
        return self.degrees(buffer)

    def point(self, x: list[float]) -> FloatArray:
        return self.degrees(np.array(x)[:, None])[:, 0]


def _flat_groups(rb: RuleBase, programs: list[_Node], reading: set[int]
                 ) -> tuple[list[tuple[NormFn, Any, Any]], list[tuple[int, _Node]]]:
    """The rules whose antecedent joins literals with one norm, grouped by that norm and the
    number of literals: (norm, rules (g,), literals (g, length)) per group; and the rules left,
    with their programs. Single literals and the rules ``reading`` outputs are neither."""
    groups: dict[tuple[str, str, int], list[tuple[int, list[int]]]] = {}
    rest = []
    for r, (kind, arg) in enumerate(programs):
        if kind == "lit" or r in reading:
            continue
        if kind in ("and", "or") and arg and all(node[0] == "lit" for node in arg):
            norm = rb.operators(rb.rules[r])[0 if kind == "and" else 1]
            groups.setdefault((kind, norm, len(arg)), []).append((r, [k for _, k in arg]))
        else:
            rest.append((r, (kind, arg)))
    flat = [((CONJUNCTIONS if kind == "and" else DISJUNCTIONS)[norm].apply,
             np.array([r for r, _ in members], dtype=np.intp),
             np.array([k for _, k in members], dtype=np.intp))
            for (kind, norm, _), members in groups.items()]
    return flat, rest
