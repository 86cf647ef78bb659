"""FuzzyLite Language: conformance with pyfuzzylite's own Takagi-Sugeno examples and their
recorded datasets, export agreement with pyfuzzylite, and the importer's refusals."""

from __future__ import annotations

import math
from collections.abc import Iterator
from importlib import resources
from importlib.abc import Traversable

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import fuzzyrules
from fuzzyrules import RuleBaseError
from fuzzyrules.analysis.coverage import sample_domain, strongest_by_output
from fuzzyrules.formats import fll
from fuzzyrules.formats.names import Names
from tests.conftest import RULEBASES
from tests.fuzzyrules.random_systems import System, systems

fl = pytest.importorskip("fuzzylite")


def _examples(folder: Traversable) -> Iterator[Traversable]:
    for item in sorted(folder.iterdir(), key=lambda p: p.name):
        if item.is_dir():
            yield from _examples(item)
        elif item.name.endswith(".fll"):
            yield item


EXAMPLES = list(_examples(resources.files("fuzzylite.examples") / "takagi_sugeno"))


def test_every_takagi_sugeno_example_is_found() -> None:
    assert len(EXAMPLES) == 21


@pytest.mark.parametrize("example", EXAMPLES, ids=lambda p: p.name)
def test_example_reproduces_its_dataset(example: Traversable) -> None:
    rb = fll.loads(example.read_text(encoding="utf-8"), path=example.name)
    dataset = example.name[:-4] + ".fld"
    lines = (resources.files("fuzzylite.examples") / "takagi_sugeno").joinpath(
        *_relative(example), dataset).read_text().splitlines()
    data = np.array([[float(v) for v in line.split()] for line in lines[1:] if line.strip()])
    assert len(lines[0].split()) == len(rb.inputs) + len(rb.outputs)
    n = len(rb.inputs)
    # the .fld rows are one batch in row order, which matters for lock-previous
    outputs = rb.compile().evaluate(**{v.name: data[:, i] for i, v in enumerate(rb.inputs)})
    for j, output in enumerate(rb.outputs):
        np.testing.assert_allclose(outputs[output.name], data[:, n + j], rtol=0, atol=1e-6,
                                   equal_nan=True, err_msg=f"{example.name}: {output.name}")


def _relative(example: Traversable) -> list[str]:
    """The folders between takagi_sugeno/ and the example (matlab/, octave/ or none)."""
    for folder in ("matlab", "octave"):
        root = resources.files("fuzzylite.examples") / "takagi_sugeno" / folder
        if any(p.name == example.name for p in root.iterdir()):
            return [folder]
    return []


# --- export ------------------------------------------------------------------------------


def fuzzylite_outputs(text: str, points: np.ndarray) -> list[np.ndarray]:
    engine = fl.FllImporter().from_string(text)
    for i, variable in enumerate(engine.input_variables):
        variable.value = points[i]
    with np.errstate(all="ignore"):  # FuzzyLite divides by tiny widths on the way
        engine.process()
    return [np.broadcast_to(np.asarray(v.value, dtype=float), points.shape[1])
            for v in engine.output_variables]


def our_outputs(rb: fuzzyrules.RuleBase, points: np.ndarray) -> list[np.ndarray]:
    """Outputs at the columns of ``points`` (one row per scalar input, arrays included)."""
    shapes = {a.name: a.shape for a in rb.arrays}
    engine = rb.compile()
    arguments = {}
    for name in engine.inputs:
        rows = [i for i, v in enumerate(rb.inputs) if name in (v.name, v.array)]
        values = points[rows]
        arguments[name] = values.T.reshape(-1, *shapes[name]) if name in shapes else values[0]
    results = engine.evaluate(**arguments)
    return [np.asarray(results[o.name]) for o in rb.outputs]


@pytest.mark.parametrize("path", sorted(RULEBASES.glob("*.rules")), ids=lambda p: p.name)
def test_shipped_rule_bases_export_and_agree_with_fuzzylite(path: object) -> None:
    rb = fuzzyrules.load(path)  # type: ignore[arg-type]
    points = sample_domain(rb, 400, seed=7)
    for ours, theirs in zip(our_outputs(rb, points), fuzzylite_outputs(fll.dumps(rb), points),
                            strict=True):
        np.testing.assert_allclose(ours, theirs, rtol=1e-9, atol=1e-9, equal_nan=True)


@given(systems(), st.integers(0, 2**32 - 1))
def test_export_of_random_systems_agrees_with_fuzzylite_and_reads_back(system: System,
                                                                     seed: int) -> None:
    rb = fuzzyrules.loads(system.rules_text)
    rng = np.random.default_rng(seed)
    points = np.array([rng.uniform(*system.universes[v.name], 32) for v in rb.inputs])
    ours = our_outputs(rb, points)
    text = fll.dumps(rb)
    # where every activation is denormal, a weighted average keeps only a few digits
    best = strongest_by_output(rb, points)
    for output, mine, theirs in zip(rb.outputs, ours, fuzzylite_outputs(text, points),
                                    strict=True):
        normal = (best[output.name] > 1e-290) | (best[output.name] == 0)
        np.testing.assert_allclose(mine[normal], theirs[normal], rtol=1e-9, atol=1e-9,
                                   equal_nan=True)
    for mine, again in zip(ours, our_outputs(fll.loads(text), points), strict=True):
        np.testing.assert_allclose(mine, again, rtol=1e-12, atol=1e-12, equal_nan=True)


def test_formulas_hedged_conclusions_and_arrays_export() -> None:
    rb = fuzzyrules.loads(
        "terms t on [0, 1]:\n  lo = ramp(1, 0)\n  hi = power(2)\ninput x[2] : t\n"
        "input y on [-1, 2], outside allow:\n  a = gaussian(0.5, 0.3)\n"
        "terms out on [0, 1]:\n  low = singleton(0.2)\n  high = singleton(0.9)\n"
        "output u : weighted_average, default 0, terms out\n"
        "output v : weighted_sum, default nan\nand = hamacher_product\n"
        "if x[0] is lo and y is a then u is very high and v = max(x[1], 0.5) - 2 * y\n"
        "if x[1] is hi or y is not a then u is low and v = sin(u) / (1 + x[0])\n")
    text = fll.dumps(rb)
    assert "InputVariable: x_0" in text and "InputVariable: x_1" in text
    assert "u is very high" in text.split("then", 2)[-1] or "very high" in text
    points = np.array([[0.1, 0.5, 0.9, 0.3], [0.0, 0.7, 1.0, 0.2], [-0.5, 0.5, 1.5, 2.0]])
    for mine, theirs in zip(our_outputs(rb, points), fuzzylite_outputs(text, points),
                            strict=True):
        np.testing.assert_allclose(mine, theirs, rtol=1e-12, atol=1e-12)


# --- import ------------------------------------------------------------------------------

HEADER = """Engine: test
InputVariable: x
  enabled: true
  range: 0 1
  lock-range: true
  term: low Ramp 1 0
  term: high Triangle 0 1 2
"""
OUTPUT = """OutputVariable: y
  enabled: true
  range: 0 1
  lock-range: false
  aggregation: none
  defuzzifier: WeightedAverage TakagiSugeno
  default: 0.5
  lock-previous: false
  term: a Constant 0.25
  term: b Linear 2 0.1
"""


def load(text: str) -> fuzzyrules.RuleBase:
    return fll.loads(text, path="t.fll")


def refusal(text: str) -> str:
    with pytest.raises(RuleBaseError) as info:
        load(text)
    return str(info.value).splitlines()[0]


def test_fuzzylite_5_keywords_are_read() -> None:
    text = HEADER + OUTPUT.replace("aggregation: none", "accumulation: Maximum").replace(
        "lock-previous: false", "lock-valid: true") + \
        "RuleBlock:\n  enabled: true\n  conjunction: Minimum\n  disjunction: Maximum\n" \
        "  activation: Minimum\n  rule: if x is low then y is a\n"
    output = load(text).output("y")
    assert output.aggregate == "max" and output.hold


def test_names_are_kept_even_when_they_are_our_keywords() -> None:
    text = HEADER.replace("InputVariable: x", "InputVariable: input") + \
        OUTPUT.replace("OutputVariable: y", "OutputVariable: output") + \
        "RuleBlock:\n  rule: if input is low then output is b with 0.5\n"
    rb = load(text)
    assert [v.name for v in rb.inputs] == ["input"] and rb.outputs[0].name == "output"
    assert rb.rules[0].weight == 0.5
    assert fuzzyrules.loads(fuzzyrules.formats.dumps(rb, ".rules")).inputs == rb.inputs


def test_disabled_parts_evaluate_as_in_fuzzylite() -> None:
    text = HEADER.replace("enabled: true", "enabled: false", 1) + \
        "InputVariable: z\n  range: 0 1\n  term: any_ Triangle 0 0.5 1\n" + OUTPUT + \
        "RuleBlock: a\n  activation: General\n  disjunction: AlgebraicSum\n" \
        "  rule: if x is low or z is any_ then y is a\n" \
        "RuleBlock: b\n  enabled: false\n  rule: if z is any_ then y is b\n"
    rb = load(text)
    assert len(rb.rules) == 1 and rb.rules[0].block == "a"
    points = np.array([[0.0, 0.3, 1.0], [0.0, 0.5, 0.9]])
    for mine, theirs in zip(our_outputs(rb, points), fuzzylite_outputs(text, points),
                            strict=True):
        np.testing.assert_allclose(mine, theirs, rtol=0, atol=1e-12)


def test_hedges_in_conclusions_accumulate_as_in_fuzzylite() -> None:
    out2 = OUTPUT.replace("OutputVariable: y", "OutputVariable: w")
    text = HEADER + OUTPUT + out2 + \
        "RuleBlock:\n  activation: General\n  conjunction: AlgebraicProduct\n" \
        "  rule: if x is high then y is very a and w is b\n" \
        "  rule: if x is not low then y is b and w is somewhat a\n" \
        "  rule: if x is very any then y is a and w is b\n"
    rb = load(text)
    assert rb.rules[0].consequents[1].hedges == ("very",)
    points = np.array([[0.0, 0.2, 0.5, 0.8, 1.0]])
    for mine, theirs in zip(our_outputs(rb, points), fuzzylite_outputs(text, points),
                            strict=True):
        np.testing.assert_allclose(mine, theirs, rtol=0, atol=1e-12)
    assert "very" in fll.dumps(rb)


def test_function_terms_map_fuzzylite_names() -> None:
    text = (HEADER + OUTPUT).replace("x", "z") + OUTPUT.replace(
        "OutputVariable: y", "OutputVariable: w").replace(
        "term: b Linear 2 0.1", "term: f Function fabs(y - 0.5) ** 2 + pow(z, 2) * ~pi") + \
        "RuleBlock:\n  activation: General\n  rule: if z is high then y is b and w is f\n"
    rb = load(text)
    assert rb.rules[0].consequents[1].formula == "abs(y - 0.5) ^ 2 + pow(z, 2) * -pi"
    points = np.array([[0.1, 0.6, 0.95]])
    for mine, theirs in zip(our_outputs(rb, points), fuzzylite_outputs(text, points),
                            strict=True):
        np.testing.assert_allclose(mine, theirs, rtol=0, atol=1e-12)


def test_every_fuzzylite_function_reads() -> None:
    formula = ("round(z * 1.5) + log1p(z) - fmod(z, 1.5) + asinh(z) + atanh(z / 5) + "
               "acosh(z + 1) + atan2(z, 2) + sqrt(z) * floor(z) - ceil(z) ^ 2 / exp(z)")
    text = (HEADER + OUTPUT).replace("x", "z").replace("range: 0 1\n  lock-range: false",
                                                       "range: -100 100\n  lock-range: false")
    text = text.replace("term: b Linear 2 0.1", f"term: b Function {formula}") + \
        "RuleBlock:\n  activation: General\n  rule: if z is high then y is b\n"
    rb = load(text)
    points = np.array([np.linspace(0.05, 0.95, 9)])
    for mine, theirs in zip(our_outputs(rb, points), fuzzylite_outputs(text, points),
                            strict=True):
        np.testing.assert_allclose(mine, theirs, rtol=1e-12, atol=1e-12)
    for mine, theirs in zip(our_outputs(rb, points), fuzzylite_outputs(fll.dumps(rb), points),
                            strict=True):
        np.testing.assert_allclose(mine, theirs, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize(("change", "message"), [
    (("aggregation: none\n  defuzzifier: WeightedAverage TakagiSugeno",
      "aggregation: none\n  defuzzifier: Centroid 100"),
     "t.fll:12:16: FR108 output 'y' is defuzzified by Centroid and needs an aggregation (an "
     "s-norm such as Maximum)"),
    (("WeightedAverage TakagiSugeno", "Centroid 1.5"),
     "t.fll:13:16: FR207 the resolution of Centroid is a whole number from 1 to 1,000,000, "
     "found 1.5"),
    (("WeightedAverage TakagiSugeno", "WeightedAverage Inverse"),
     "t.fll:13:16: FR108 unknown type 'Inverse' of WeightedAverage: expected Automatic, "
     "TakagiSugeno or Tsukamoto"),
    (("term: a Constant 0.25", "term: a Triangle 0 0.5 1"),
     "t.fll:16:11: FR202 term 'a' of a weighted output is Triangle: FuzzyLite evaluates it at "
     "the rule's activation, which has no meaning here; use Constant, Linear, Function or a "
     "monotonic term (Ramp, Sigmoid, SShape, ZShape, Concave, Arc)"),
    (("term: low Ramp 1 0", "term: low Triangle 0 0.5 1 0.5"),
     "t.fll:6:30: FR202 term 'low': height 0.5 is not supported (terms here reach 1); scale "
     "the consequent weights instead"),
    (("term: low Ramp 1 0", "term: low Gaussian 0.5 -1"),
     "t.fll:6:13: FR202 invalid gaussian() for term 'low': sigma must be positive, found -1"),
    (("term: b Linear 2 0.1", "term: b Linear 2 0.1 3"),
     "t.fll:17:11: FR201 Linear term 'b' takes 1 coefficients (one per input) and an optional "
     "constant, found 3"),
    (("range: 0 1\n  lock-range: true", "range: 1 0\n  lock-range: true"),
     "t.fll:4:10: FR203 range [1, 0]: the lower bound must be below the upper one"),
])
def test_refusals_name_the_construct_and_its_line(change: tuple[str, str], message: str) -> None:
    text = (HEADER + OUTPUT).replace(*change) + "RuleBlock:\n  rule: if x is low then y is a\n"
    assert refusal(text) == message


@pytest.mark.parametrize(("rules", "message"), [
    ("  activation: Proportional\n  rule: if x is low then y is a\n",
     "t.fll:19:15: FR108 activation method Proportional is not supported: every rule of a "
     "rule base here fires (General)"),
    ("  rule: if x is low and x is high then y is a\n",
     "t.fll:19:21: FR108 this rule uses 'and', but its rule block has no conjunction (line 18)"),
    ("  rule: if y is b then y is a\n",
     "t.fll:19:17: FR101 'b' of output 'y' is a Linear or Function term: a condition tests a "
     "fuzzy-set or Constant term"),
    ("  rule: if y is c then y is a\n", "t.fll:19:17: FR101 unknown term 'c' of output 'y'"),
    ("  rule: if x is lo then y is a\n",
     "t.fll:19:17: FR101 unknown term 'lo' of input 'x' (did you mean 'low'?)"),
    ("  rule: if x is low then y is a with 2\n",
     "t.fll:19:38: FR205 rule weight must lie in [0, 1], found 2"),
    ("  rule: if (x is low then y is a\n", "t.fll:19:22: FR001 expected ')', found 'then'"),
    ("  rule: x is low then y is a\n", "t.fll:19:9: FR001 expected 'if', found 'x'"),
])
def test_rule_errors_point_at_the_token(rules: str, message: str) -> None:
    assert refusal(HEADER + OUTPUT + "RuleBlock:\n" + rules) == message


WORDS = [*"abxy:(),.-+*/^#\n 0123456789", "InputVariable: ", "OutputVariable: ", "RuleBlock:",
         "term: ", "rule: ", "range: ", "if ", "then ", "is ", "and ", "Triangle ", "Constant ",
         "Function ", "Linear ", "defuzzifier: ", "WeightedAverage", "\n  ", "default: "]


@given(st.lists(st.sampled_from(WORDS), max_size=80).map("".join))
def test_junk_raises_only_rule_base_errors(text: str) -> None:
    try:
        load(text)
    except RuleBaseError as error:
        assert all(d.line >= 1 and d.column >= 1 for d in error.diagnostics)


def test_huge_files_are_refused() -> None:
    assert "FR005" in refusal("#" * 2_000_001)


def test_the_activation_degree_x_of_an_output_function_is_refused() -> None:
    text = (HEADER + OUTPUT).replace("x", "z").replace("term: b Linear 2 0.1",
                                                       "term: b Function 2 * x") + \
        "RuleBlock:\n  rule: if z is low then y is b\n"
    assert refusal(text) == ("t.fll:17:24: FR103 'x' in an output Function is the rule's "
                             "activation degree, which a consequent cannot read here")


def test_nan_default_and_no_rule_fired_give_nan() -> None:
    text = HEADER + OUTPUT.replace("default: 0.5", "default: nan") + \
        "RuleBlock:\n  rule: if x is low then y is a\n"
    assert math.isnan(load(text).compile().evaluate(x=1.0)["y"])


@pytest.mark.parametrize("foreign", ["input", "pi", "température", "2x", "ok_1", "a b"])
def test_foreign_names_are_kept(foreign: str) -> None:
    assert Names().add(foreign) == foreign


def test_names_stay_one_to_one() -> None:
    space = Names()
    assert [space.add(n) for n in ("a", "a", "a`b", "")] == ["a", "a", "a'b", "_"]
    assert Names(["out1mf"]).add("out1mf") == "out1mf_2"


def test_errors_render_the_fll_line_with_a_caret() -> None:
    with pytest.raises(RuleBaseError) as info:
        load(HEADER.replace("Ramp 1 0", "Ramp 1 one") + OUTPUT)
    assert info.value.render().splitlines()[1:] == [
        "    6 |   term: low Ramp 1 one", "      |                    ^~~"]
