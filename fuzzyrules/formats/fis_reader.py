"""MATLAB Fuzzy Logic Toolbox ``.fis`` (text) import: Sugeno and Mamdani systems, and
FuzzyLite's Tsukamoto and hybrid exports.

A ``.fis`` file is ``[System]``, ``[Input<i>]``, ``[Output<j>]`` and ``[Rules]`` sections of
``Key=value`` lines. Membership functions keep MATLAB's parameter order (``gaussmf [sigma c]``,
``gbellmf [a b c]``, ``sigmf [a c]``) and are reordered into ours. A rule line lists one MF
index per input (0: not tested, negative: NOT), one per output, the weight in parentheses and
the connective (1: AND, 2: OR). As MATLAB does, an output no rule fires for takes the middle
of its range, and inputs are evaluated as given, even outside their range.

A Mamdani output is defuzzified as MATLAB does: on 101 points from end to end of its range
(``points 101``), with ``ImpMethod`` as the implication and ``AggMethod`` as the aggregation.
``Type='hybrid'`` (FuzzyLite's: Mamdani outputs beside Sugeno ones, told apart by their MFs)
and ``Type='tsukamoto'`` (monotonic output MFs) exist only in FuzzyLite, so their Mamdani
outputs take FuzzyLite's grid: midpoints of `HYBRID_RESOLUTION` divisions. So do FuzzyLite's
``'function'`` output MFs (formulas, read as the FLL reader reads them), its rule index
``0.99`` (``x is any``) and its ``Default``, ``LockPrevious`` and ``LockRange`` output lines; a
file with a ``'function'`` MF is FuzzyLite's alone, so its outputs default to NaN. Hedged MF
indices (``1.30``) are read as the tool that wrote the file reads them: FuzzyLite's hedge
words when its first line is FuzzyLite's, else the Octave fuzzy-logic-toolkit's powers.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field, replace
from fractions import Fraction
from typing import Literal

from .. import model as m
from ..engine.operators import power_hedge
from ..engine.tsukamoto import INVERSES
from ..errors import Span
from ..language.arithmetic import did_you_mean
from ..rule_base import RuleBase
from . import building
from .fis_arithmetic import evaluate
from .fll_formula import function_assignment
from .names import Names, kept
from .reading import Failed, Reader, Token, words

__all__ = ["FUZZYLITE_ANY", "FUZZYLITE_HEDGES", "MF_TYPES", "READ_ONLY", "loads"]

# MATLAB type -> our family, and for each of our parameters its index in MATLAB's list
MF_TYPES: dict[str, tuple[str, tuple[int, ...]]] = {
    "trimf": ("triangle", (0, 1, 2)), "trapmf": ("trapezoid", (0, 1, 2, 3)),
    "gaussmf": ("gaussian", (1, 0)), "gauss2mf": ("gaussian_product", (1, 0, 3, 2)),
    "gbellmf": ("bell", (2, 0, 1)), "sigmf": ("sigmoid", (1, 0)),
    "dsigmf": ("sigmoid_difference", (1, 0, 2, 3)), "psigmf": ("sigmoid_product", (1, 0, 2, 3)),
    "pimf": ("pi_shape", (0, 1, 2, 3)), "smf": ("s_shape", (0, 1)),
    "zmf": ("z_shape", (0, 1)), "linsmf": ("ramp", (0, 1)), "linzmf": ("ramp", (1, 0)),
    "rampmf": ("ramp", (0, 1)),  # FuzzyLite's export of its Ramp
    "concavemf": ("concave", (0, 1)),  # FuzzyLite's export of its Concave
    # FuzzyLite's exports of its Rectangle, Cosine and Spike (Discrete: ``discretemf``)
    "rectmf": ("rectangle", (0, 1)), "cosinemf": ("cosine", (0, 1)),
    "spikemf": ("spike", (0, 1)),
}
READ_ONLY = ("linzmf", "rampmf", "rectmf", "cosinemf", "spikemf")  # not MATLAB's: not written
MATLAB_POINTS = 101  # the points MATLAB's defuzz samples an output's range at
HYBRID_RESOLUTION = 100  # FuzzyLite's default divisions, for the types only it writes
# MATLAB's implications and aggregations, then the Octave fuzzy-logic-toolkit's further norms
_IMPLICATIONS = {"min": "min", "prod": "product", "algebraic_product": "product",
                 "bounded_difference": "bounded_difference", "drastic_product": "drastic_product",
                 "einstein_product": "einstein_product", "hamacher_product": "hamacher_product"}
_AGGREGATIONS = {"max": "max", "sum": "unbounded_sum", "probor": "probsum",
                 "algebraic_sum": "probsum", "bounded_sum": "bounded_sum",
                 "drastic_sum": "drastic_sum", "einstein_sum": "einstein_sum",
                 "hamacher_sum": "hamacher_sum"}
_MAMDANI_DEFUZZ: dict[str, m.Defuzzifier] = {
    "centroid": "centroid", "bisector": "bisector", "mom": "mean_of_maximum",
    "som": "smallest_of_maximum", "lom": "largest_of_maximum"}
# MATLAB's AND and OR, and the Octave fuzzy-logic-toolkit's further norms -> the engine's
_NORMS = {
    "AndMethod": {"min": "min", "prod": "product", "algebraic_product": "product",
                  "bounded_difference": "bounded_difference",
                  "drastic_product": "drastic_product", "einstein_product": "einstein_product",
                  "hamacher_product": "hamacher_product"},
    "OrMethod": {"max": "max", "probor": "probsum", "algebraic_sum": "probsum",
                 "bounded_sum": "bounded_sum", "drastic_sum": "drastic_sum",
                 "einstein_sum": "einstein_sum", "hamacher_sum": "hamacher_sum"},
}
_DEFUZZ = ("wtaver", "wtsum")
# the engine's hedge words that are powers, by the power they raise a degree to; any other
# power of an Octave hedged MF index is a power hedge (`power(3)`)
_POWERS: dict[Fraction, tuple[str, ...]] = {
    Fraction(1): (), Fraction(2): ("very",), Fraction(1, 2): ("somewhat",),
    Fraction(4): ("very", "very"), Fraction(1, 4): ("somewhat", "somewhat")}
# FuzzyLite's hedged MF indices (its FisImporter), by 100 times the index's fraction
FUZZYLITE_HEDGES: dict[int, tuple[str, ...]] = {
    0: (), 1: ("seldom",), 5: ("somewhat",), 20: ("very",), 30: ("extremely",),
    40: ("very", "very")}
# the first line FuzzyLite's FisExporter writes, which tells its hedged indices from Octave's
_FUZZYLITE_HEADER = re.compile(r"\A\s*#\s*Code automatically generated with fuzzylite\b",
                               re.IGNORECASE)
_TYPES = ("sugeno", "mamdani", "tsukamoto", "hybrid")
FUZZYLITE_ANY = 0.99  # FuzzyLite's index of `x is any` (MF 0, hedge .99)
_CONSEQUENTS = ("constant", "linear", "function")  # Sugeno MFs; 'function' is FuzzyLite's
_MF = re.compile(r"\s*'([^']*)'\s*:\s*'([^']*)'\s*,\s*\[([^\]]*)\]\s*$")
_RULE = re.compile(r"^([^,]*),([^(]*)\(([^)]*)\)\s*:\s*(\S+)\s*$")


@dataclass
class _Section:
    head: Token
    values: dict[str, Token] = field(default_factory=dict)
    lines: list[Token] = field(default_factory=list)
    mfs: list[Token] = field(default_factory=list)  # MF<k>= values in file order

    def get(self, reader: Reader, key: str) -> Token:
        if key not in self.values:
            raise reader.fail(self.head, "FR001", f"{self.head.text} has no '{key}'")
        return self.values[key]


def _sections(reader: Reader) -> list[_Section]:
    sections: list[_Section] = []
    for lineno, raw in reader.lines():
        text = raw.strip()
        if not text or text.startswith(("%", "#")):
            continue
        column = raw.index(text[0]) + 1
        if re.fullmatch(r"\[[A-Za-z]+\d*\]", text):
            sections.append(_Section(Token(text, lineno, column)))
        elif not sections:
            reader.fail(Token(text, lineno, column), "FR001", f"expected [System], found "
                        f"'{text}'")
        elif sections[-1].head.text == "[Rules]":
            sections[-1].lines.append(Token(text, lineno, column))
        elif "=" in text:
            key, _, value = text.partition("=")
            offset = raw.index("=") + 1
            lead = len(value) - len(value.lstrip())
            sections[-1].values[key.strip()] = Token(value.strip(), lineno, offset + lead + 1)
            if re.fullmatch(r"MF\d+", key.strip()):
                sections[-1].mfs.append(sections[-1].values[key.strip()])
        else:
            reader.fail(Token(text, lineno, column), "FR001", f"expected Key=value, found "
                        f"'{text}'")
    return sections


def _string(reader: Reader, token: Token) -> str:
    if len(token.text) < 2 or token.text[0] != "'" or token.text[-1] != "'":
        raise reader.fail(token, "FR001", f"expected a quoted name, found {token.text}")
    return token.text[1:-1]


def _numbers(reader: Reader, token: Token, inner: str | None = None) -> list[float]:
    """The numbers of ``[a b c]`` (spaces or commas between them); each may be MATLAB
    arithmetic such as ``-pi/4``."""
    text = inner if inner is not None else token.text.strip()
    if inner is None:
        if not (text.startswith("[") and text.endswith("]")):
            raise reader.fail(token, "FR001", f"expected [numbers], found {token.text}")
        text = text[1:-1]
    return [_number(reader, Token(t.text, token.line, token.column))
            for t in words(text.replace(",", " "), token.line, token.column)]


def _number(reader: Reader, token: Token) -> float:
    try:
        float(token.text)
    except ValueError:
        try:
            return evaluate(token.text)
        except ValueError as exc:
            raise reader.fail(token, "FR001", f"expected a number, found '{token.text[:40]}'"
                              f" ({exc})") from None
    return reader.number(token)


def _parameters(reader: Reader, token: Token, kind: str, params: list[float], arity: int
                ) -> list[float]:
    """``params`` cut to ``arity``: old MATLAB files pad every list with zeros to the longest
    one (``gbellmf [2 4 -4 0]``); a nonzero extra is a mistake."""
    if len(params) < arity or any(p != 0.0 for p in params[arity:]):
        raise reader.fail(token, "FR201", f"{kind} takes {arity} parameters, found "
                          f"{len(params)}" + (" (only zeros may follow them)"
                                              if len(params) > arity else ""))
    return params[:arity]


def _count(reader: Reader, section: _Section, key: str) -> int:
    token = section.get(reader, key)
    value = reader.number(token)
    if not value.is_integer() or value < 0:
        raise reader.fail(token, "FR001", f"expected a count, found {token.text}")
    return int(value)


class _Import:
    def __init__(self, reader: Reader, sections: list[_Section]) -> None:
        self.reader = reader
        self.by_head = {s.head.text: s for s in sections}
        self.names = Names()
        self.inputs: list[m.InputVariable] = []
        self.outputs: list[tuple[m.OutputVariable, list[m.Assignment]]] = []
        self.methods: dict[str, Token] = {}  # where AndMethod and OrMethod are set
        self.norms: dict[str, str | None] = {}
        self.by_fuzzylite = bool(_FUZZYLITE_HEADER.match(reader.text))  # its hedged indices

    def section(self, head: str) -> _Section:
        if head not in self.by_head:
            raise self.reader.fail(self.reader.end_of_file(), "FR003", f"no {head} section")
        return self.by_head[head]

    def system(self) -> dict[str, str | None]:
        """The kind, then the defuzzification, then AND and OR: the first that blocks is
        named. An empty AND or OR (``AndMethod=''``) blocks only a rule that uses it."""
        s = self.section("[System]")
        kind = s.get(self.reader, "Type")
        value = _string(self.reader, kind).lower()
        if value not in _TYPES:
            raise self.reader.fail(kind, "FR108", f"unknown Type={kind.text}: expected "
                                   f"{', '.join(map(repr, _TYPES))}{did_you_mean(value, _TYPES)}")
        token = s.values.get("DefuzzMethod")
        fuzzy = value in ("mamdani", "hybrid")
        defuzz = _string(self.reader, token).lower() if token else \
            "centroid" if fuzzy else "wtaver"
        allowed = [*_MAMDANI_DEFUZZ] if fuzzy else [*_DEFUZZ]
        if defuzz not in allowed:
            raise self.reader.fail(token or s.head, "FR108", f"unsupported DefuzzMethod "
                                   f"'{defuzz}' for Type={kind.text}: expected "
                                   f"{', '.join(allowed)}{did_you_mean(defuzz, allowed)}")
        methods: dict[str, str | None] = {"DefuzzMethod": defuzz, "Type": value}
        for key, table, default in (("ImpMethod", _IMPLICATIONS, "min"),
                                    ("AggMethod", _AGGREGATIONS, "max")):
            token = s.values.get(key)
            word = _string(self.reader, token).lower() if token else default
            if fuzzy and word not in table:
                raise self.reader.fail(token or s.head, "FR108", f"unsupported {key} "
                                       f"'{word}': expected {', '.join(table)}"
                                       f"{did_you_mean(word, table)}")
            methods[key] = table.get(word)
        for key, table in _NORMS.items():
            token = s.values.get(key)
            value = _string(self.reader, token).lower() if token else next(iter(table))
            if value and value not in table:
                raise self.reader.fail(token or s.head, "FR108", f"unsupported {key} "
                                       f"'{value}': expected one of {', '.join(table)}"
                                       f"{did_you_mean(value, table)}")
            methods[key] = table[value] if value else None
            self.methods[key] = token or s.head
        return methods

    def variable(self, s: _Section, *, bounded: bool = True
                 ) -> tuple[str, m.Universe | None, list[tuple[Token, str, str, list[float]]]]:
        token = s.get(self.reader, "Name")
        foreign = _string(self.reader, token)
        if self.names.get(foreign) is not None:  # one name would mean two variables
            raise self.reader.fail(token, "FR110", f"duplicate variable name '{foreign}'")
        name = self.names.add(foreign)
        where = s.get(self.reader, "Range")
        low, high = (_numbers(self.reader, where) + [math.nan] * 2)[:2]
        universe = building.universe(self.reader, low, high, where) if bounded else \
            building.output_universe(self.reader, low, high, where)
        mfs = []
        count = _count(self.reader, s, "NumMFs")
        if len(s.mfs) != count:  # MATLAB reads the MF lines in order, whatever their number
            raise self.reader.fail(s.get(self.reader, "NumMFs"), "FR201", f"NumMFs={count}, "
                                   f"but {s.head.text} has {len(s.mfs)} MF lines")
        for token in s.mfs:
            found = _MF.match(token.text)
            if found is None:
                raise self.reader.fail(token, "FR001", f"expected 'name':'type',[params], "
                                       f"found {token.text}")
            kind = found.group(2).lower()
            # a formula (FuzzyLite's 'function' MF) is read once the earlier outputs are known
            params = [] if kind == "function" else _numbers(self.reader, token, found.group(3))
            mfs.append((token, found.group(1), kind, params))
        return name, universe, mfs

    def input(self, s: _Section) -> None:
        name, universe, mfs = self.variable(s)
        assert universe is not None  # an input's range is bounded
        terms, names = [], Names()
        for token, label, kind, params in mfs:
            terms.append(self.fuzzy_set(token, names.fresh(label), kind, params))
        self.inputs.append(m.InputVariable(name, universe, tuple(terms), None, "allow",
                                           self.reader.span(s.head)))

    def output(self, s: _Section, defuzzifier: Literal["weighted_average", "weighted_sum"],
               n_inputs: int, methods: dict[str, str | None]) -> None:
        name, universe, mfs = self.variable(s, bounded=False)
        kind_of_system = methods["Type"]
        sugeno = all(kind in _CONSEQUENTS for _, _, kind, _ in mfs)
        if kind_of_system == "mamdani" or (kind_of_system == "hybrid" and not sugeno):
            self.mamdani(s, name, universe, mfs, methods)
            return
        singletons, consequents, names = [], [], Names()
        inputs = [v.name for v in self.inputs]
        for token, label, kind, params in mfs:
            span = self.reader.span(token)
            if kind_of_system == "tsukamoto" and kind not in _CONSEQUENTS:
                term = self.fuzzy_set(token, names.fresh(label), kind, params)
                singletons.append(term)
                consequents.append(m.Assignment(name, None, None, term.name, span))
                continue
            if kind in ("constant", "linear"):
                want = 1 if kind == "constant" else n_inputs + 1
                params = _parameters(self.reader, token, kind, params, want)
            if kind == "constant":
                term = building.term(self.reader, names.fresh(label), "singleton", params, span)
                singletons.append(term)
                consequents.append(m.Assignment(name, m.Linear(params[0]), None, term.name,
                                                span))
            elif kind == "linear":
                if not all(math.isfinite(p) for p in params):
                    raise self.reader.fail(token, "FR202", "a linear MF needs finite numbers")
                value = building.linear(params[:-1], params[-1], inputs)
                consequents.append(m.Assignment(name, value, None, None, span))
            elif kind == "function":
                consequents.append(self.function(name, token, span))
            else:
                monotonic = MF_TYPES.get(kind, ("",))[0] in INVERSES
                raise self.reader.fail(token, "FR202", f"output MF '{label}' is a {kind}: "
                                       "a Sugeno output takes constant or linear MFs ("
                                       + ("monotonic MFs make a Tsukamoto output, which "
                                          "FuzzyLite writes as Type='tsukamoto'" if monotonic
                                          else "fuzzy sets make a Mamdani output: "
                                          "Type='mamdani'") + ")")
        middle = 0.5 * (universe.low + universe.high) if universe is not None else \
            _numbers(self.reader, s.get(self.reader, "Range"))[0]
        if self.fuzzylite():
            middle = math.nan  # FuzzyLite's default
        if "Default" in s.values:  # FuzzyLite's lines, which MATLAB does not write
            middle = self.reader.number(s.values["Default"], "a default value")
        hold, clip = (self.flag(s, key) for key in ("LockPrevious", "LockRange"))
        if clip and universe is None:
            raise self.reader.fail(s.values["LockRange"], "FR203", "LockRange=1 needs a range")
        own = kind_of_system == "tsukamoto"  # monotonic terms of its own, not a set
        variable = m.OutputVariable(name, defuzzifier, middle, universe, clip,
                                    terms=tuple(singletons),
                                    term_set=f"{name}_terms" if singletons and not own
                                    else None, span=self.reader.span(s.head), hold=hold)
        self.outputs.append((variable, consequents))

    def flag(self, s: _Section, key: str) -> bool:
        """FuzzyLite's ``LockPrevious=1`` or ``LockRange=1`` (0 or absent: off)."""
        token = s.values.get(key)
        if token is None:
            return False
        value = self.reader.number(token, f"{key} 0 or 1")
        if value not in (0.0, 1.0):
            raise self.reader.fail(token, "FR001", f"expected {key}=0 or 1, found {token.text}")
        return value == 1.0

    def fuzzylite(self) -> bool:
        """Whether an output has a 'function' MF, which only FuzzyLite reads: then the file
        is FuzzyLite's, and no rule fired gives its default (NaN), not MATLAB's."""
        return any((found := _MF.match(t.text)) is not None
                   and found.group(2).lower() == "function"
                   for head, section in self.by_head.items() if head.startswith("[Output")
                   for t in section.mfs)

    def function(self, name: str, token: Token, span: Span) -> m.Assignment:
        """A FuzzyLite 'function' MF: a formula of the inputs and the earlier outputs."""
        found = _MF.match(token.text)
        assert found is not None
        text = Token(found.group(3), token.line, token.column + found.start(3))
        if not text.text.strip():
            raise self.reader.fail(token, "FR003", "expected a formula in a 'function' MF")
        inputs = {v.name for v in self.inputs}
        known = dict(self.names.mapped)
        later = [_string(self.reader, section.values["Name"])
                 for head, section in self.by_head.items()
                 if head.startswith("[Output") and "Name" in section.values]
        return function_assignment(
            self.reader, name, text, {f: o for f, o in known.items() if o in inputs},
            {f: o for f, o in known.items() if o not in inputs and o != name},
            [f for f in later if known.get(f) in (None, name)], span)

    def fuzzy_set(self, token: Token, label: str, kind: str, params: list[float]) -> m.Term:
        if kind == "discretemf":  # FuzzyLite's Discrete: x1 y1 x2 y2 ..., any number of pairs
            return building.term(self.reader, label, "piecewise", params,
                                 self.reader.span(token))
        if kind not in MF_TYPES:
            raise self.reader.fail(token, "FR106", f"unsupported membership function "
                                   f"'{kind}'{did_you_mean(kind, MF_TYPES)}")
        family, order = MF_TYPES[kind]
        params = _parameters(self.reader, token, kind, params, len(order))
        return building.term(self.reader, label, family, [params[i] for i in order],
                             self.reader.span(token))

    def mamdani(self, s: _Section, name: str, universe: m.Universe | None,
                mfs: list[tuple[Token, str, str, list[float]]],
                methods: dict[str, str | None]) -> None:
        """A Mamdani output: its MFs are fuzzy sets; no rule fired gives the middle of its
        range, as MATLAB's defuzz does for a set of zero area."""
        if universe is None:
            raise self.reader.fail(s.get(self.reader, "Range"), "FR203", f"Mamdani output "
                                   f"'{name}' needs a range to defuzzify over")
        names = Names()
        terms = [self.fuzzy_set(token, names.fresh(label), kind, params)
                 for token, label, kind, params in mfs]
        consequents = [m.Assignment(name, None, None, t.name, self.reader.span(token))
                       for t, (token, *_) in zip(terms, mfs, strict=True)]
        matlab = methods["Type"] == "mamdani"
        defuzz = methods["DefuzzMethod"] or "centroid"
        variable = m.OutputVariable(
            name, _MAMDANI_DEFUZZ[defuzz], 0.5 * (universe.low + universe.high), universe,
            terms=tuple(terms), span=self.reader.span(s.head), aggregate=methods["AggMethod"],
            implication=methods["ImpMethod"],
            resolution=MATLAB_POINTS if matlab else HYBRID_RESOLUTION, points=matlab)
        self.outputs.append((variable, consequents))

    # --- rules -------------------------------------------------------------------------

    def indices(self, token: Token, text: str, offset: int, count: int, what: str
                ) -> list[tuple[int, Token, int]]:
        """Each MF index of a rule with its hedge code, 100 times its fraction (both
        toolkits round it so: ``2.20`` is MF 2 with code 20), 0 when the index is 0."""
        found = words(text, token.line, token.column + offset)
        if len(found) != count:
            raise self.reader.fail(found[0] if found else token, "FR201", f"a rule lists one "
                                   f"MF index per {what}: expected {count}, found {len(found)}")
        indices = []
        for t in found:
            value = self.reader.number(t, "an MF index")
            k = int(math.copysign(math.floor(abs(value)), value))
            indices.append((k, t, round(100 * (abs(value) - abs(k))) if k else 0))
        return indices

    def hedges(self, t: Token, code: int, output: bool) -> tuple[str, ...]:
        """The hedges of hedge code ``code``, as the tool that wrote the file reads them.
        FuzzyLite's: its words (``.3`` is its extremely, a contrast). Octave's: the
        membership raised to the code / 10 on an input, the activation to its inverse on a
        Sugeno output (``.20`` is very on an input, somewhat on an output; ``.30`` is
        power(3), power(1/3))."""
        if self.by_fuzzylite:
            if code in FUZZYLITE_HEDGES:
                return FUZZYLITE_HEDGES[code]
            raise self.reader.fail(t, "FR202", f"MF index {t.text} is not one of FuzzyLite's "
                                   "hedged indices (.01 seldom, .05 somewhat, .2 very, "
                                   ".3 extremely, .4 very very, .99 any)")
        if not code:
            return ()
        power = Fraction(10, code) if output else Fraction(code, 10)
        return _POWERS.get(power) or (power_hedge(power),)

    def rule(self, token: Token) -> m.Rule:
        found = _RULE.match(token.text)
        if found is None:
            raise self.reader.fail(token, "FR001", "expected a rule such as '1 2, 1 (1) : 1', "
                                   f"found '{token.text}'")
        conditions = self.indices(token, found.group(1), found.start(1), len(self.inputs),
                                  "input")
        conclusions = self.indices(token, found.group(2), found.start(2), len(self.outputs),
                                   "output")
        weight_at = Token(found.group(3).strip(), token.line, token.column + found.start(3))
        weight = self.reader.number(weight_at, "a rule weight")
        if not 0.0 <= weight <= 1.0:
            raise self.reader.fail(weight_at, "FR205", f"rule weight must lie in [0, 1], "
                                   f"found {weight:g}")
        connective = Token(found.group(4), token.line, token.column + found.start(4))
        if connective.text not in ("1", "2"):
            raise self.reader.fail(connective, "FR001", f"expected 1 (AND) or 2 (OR), found "
                                   f"{connective.text}")
        span = self.reader.span(token, Token("", token.line, token.column + len(token.text)))
        antecedent = self.antecedent(token, conditions, connective.text == "1", span)
        key = "AndMethod" if connective.text == "1" else "OrMethod"
        if isinstance(antecedent, (m.And, m.Or)) and self.norms.get(key) is None:
            where = self.methods[key]
            raise self.reader.fail(connective, "FR108", f"this rule uses {key[:-6].upper()}, "
                                   f"and {key} is empty (line {where.line})")
        assignments = []
        earlier: tuple[str, ...] = ()  # FuzzyLite hedges the activation in place (as in FLL)
        for (output, consequents), (k, t, code) in zip(self.outputs, conclusions,
                                                       strict=True):
            if k < 0 or k > len(consequents):
                raise self.reader.fail(t, "FR101", f"output '{output.name}' has "
                                       f"{len(consequents)} MFs, found index {k}")
            if k and code and output.implication is not None and not self.by_fuzzylite:
                raise self.reader.fail(t, "FR202", f"MF index {t.text} is an Octave fuzzy-logic-"
                                       "toolkit hedge on a Mamdani output, which hedges the "
                                       "output's MF, not the rule's activation as hedges do "
                                       "here")
            if k:
                hedges = self.hedges(t, code, output=True)
                if self.by_fuzzylite:
                    hedges = earlier = (*hedges, *earlier)
                assignments.append(replace(consequents[k - 1], span=self.reader.span(t),
                                           hedges=hedges))
        if not assignments:
            raise self.reader.fail(token, "FR202", "a rule that assigns no output")
        return m.Rule(antecedent, tuple(assignments), weight, span=span)


    def antecedent(self, token: Token, conditions: list[tuple[int, Token, int]],
                   conjunction: bool, span: Span) -> m.Antecedent:
        props: list[m.Antecedent] = []
        for variable, (k, t, code) in zip(self.inputs, conditions, strict=True):
            if k == 0 and self.reader.number(t) == FUZZYLITE_ANY:
                props.append(m.Proposition(variable.name, m.ANY, (), self.reader.span(t)))
            if k == 0:
                continue
            if abs(k) > len(variable.terms):
                raise self.reader.fail(t, "FR101", f"input '{variable.name}' has "
                                       f"{len(variable.terms)} MFs, found index {k}")
            hedges = ("not",) if k < 0 else ()
            props.append(m.Proposition(variable.name, variable.terms[abs(k) - 1].name,
                                       hedges + self.hedges(t, code, output=False),
                                       self.reader.span(t)))
        if not props:
            raise self.reader.fail(token, "FR202", "a rule with no condition (every input "
                                   "index 0) is not supported")
        node = m.And if conjunction else m.Or
        return props[0] if len(props) == 1 else node(tuple(props), span)


def loads(text: str, *, path: str = "<string>") -> RuleBase:
    """The system written in MATLAB ``.fis`` ``text``; `RuleBaseError` otherwise."""
    reader = Reader(text, path)
    try:
        importer = _Import(reader, _sections(reader))
        reader.check()
        return _assemble(importer)
    except Failed:
        raise reader.error() from None


def _assemble(importer: _Import) -> RuleBase:
    reader = importer.reader
    system = importer.section("[System]")
    methods = importer.system()
    importer.norms = methods
    counts = {key: _count(reader, system, key) for key in ("NumInputs", "NumOutputs")}
    for k in range(1, counts["NumInputs"] + 1):
        reader.attempt(importer.input, importer.section(f"[Input{k}]"))
    reader.check()  # linear MFs need every input
    defuzzifier: Literal["weighted_average", "weighted_sum"] = \
        "weighted_sum" if methods["DefuzzMethod"] == "wtsum" else "weighted_average"
    for k in range(1, counts["NumOutputs"] + 1):
        reader.attempt(importer.output, importer.section(f"[Output{k}]"), defuzzifier,
                       counts["NumInputs"], methods)
    reader.check()
    lines = importer.by_head.get("[Rules]", _Section(reader.end_of_file())).lines
    rules = [r for r in (reader.attempt(importer.rule, t) for t in lines)
             if r is not None]
    declared = system.values.get("NumRules")
    if declared is not None and reader.number(declared) != len(lines):
        reader.fail(declared, "FR201", f"NumRules={declared.text}, but [Rules] has "
                    f"{len(lines)} rules")
    reader.check()
    outputs = tuple(o for o, _ in importer.outputs)
    name = _string(reader, system.values["Name"]) if "Name" in system.values else ""
    return RuleBase(
        name=kept(name) if name else None, inputs=tuple(importer.inputs),
        outputs=outputs, rules=tuple(rules),
        conjunction=methods["AndMethod"] or "min", disjunction=methods["OrMethod"] or "max",
        term_sets=tuple(building.output_term_set(o.name, o.terms, o.universe)
                        for o in outputs if o.term_set is not None),
        path=reader.path, source=reader.text)
