"""Round trips through every format preserve evaluation: the shipped rule bases, pyfuzzylite's
examples, and generated systems (FCL from `random_systems`, MATLAB from a generator of what
MATLAB can say)."""

from __future__ import annotations

import itertools
from collections.abc import Callable
from importlib.abc import Traversable
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import fuzzyrules
from fuzzyrules import formats
from fuzzyrules.analysis.coverage import sample_domain
from fuzzyrules.formats import ExportError, fcl, fis, fll
from tests.conftest import RULEBASES
from tests.fuzzyrules.random_systems import System, systems
from tests.fuzzyrules.test_formats_fll import EXAMPLES, our_outputs

FOREIGN = (".fll", ".fcl", ".fis")
# what a format cannot say about a shipped rule base: heading's x^21 has no MATLAB function
# MATLAB has no `x is any`, the always-firing antecedent of the linear rewards
REFUSED = {("heading.rules", ".fis"), *((f"reward-{name}.rules", ".fis")
                                       for name in ("linear", "linear-close", "linear-far", "mdp"))}


def assert_same(a: fuzzyrules.RuleBase, b: fuzzyrules.RuleBase, points: np.ndarray,
                where: np.ndarray | None = None) -> None:
    """Equal outputs at ``points`` (inputs in declaration order), optionally only ``where``."""
    for x, y in zip(our_outputs(a, points), our_outputs(b, points), strict=True):
        keep = np.ones(x.shape, dtype=bool) if where is None else where
        np.testing.assert_allclose(y[keep], x[keep], rtol=1e-9, atol=1e-9, equal_nan=True)


@pytest.mark.parametrize("extension", [*FOREIGN, ".rules"])
@pytest.mark.parametrize("path", sorted(RULEBASES.glob("*.rules")), ids=lambda p: p.name)
def test_shipped_rule_bases_survive_each_format(path: Path, extension: str) -> None:
    rb = fuzzyrules.load(path)
    if (path.name, extension) in REFUSED:
        with pytest.raises(ExportError):
            formats.dumps(rb, extension)
        return
    text = formats.dumps(rb, extension)
    back = formats.FORMATS[extension].loads(text, path=f"back{extension}")
    assert_same(rb, back, sample_domain(rb, 300, seed=11))


@pytest.mark.parametrize("example", EXAMPLES, ids=lambda p: p.name)
def test_fuzzylite_examples_survive_each_format_that_can_say_them(example: Traversable) -> None:
    rb = fll.loads(example.read_text(encoding="utf-8"), path=example.name)
    points = sample_domain(rb, 200, seed=3)
    first = our_outputs(rb, points)
    fired = np.all([np.isfinite(y) for y in first], axis=0)  # MATLAB has no NaN default
    written = 0
    for extension in (".rules", ".fll", ".fcl", ".fis"):
        try:
            text = formats.dumps(rb, extension)
        except ExportError:
            assert extension in (".fcl", ".fis")
            continue
        written += 1
        back = formats.FORMATS[extension].loads(text, path=f"back{extension}")
        assert_same(rb, back, points, fired if extension == ".fis" else None)
    assert written >= 2


def test_rule_text_of_an_import_reads_back_identically(tmp_path: Path) -> None:
    for example in EXAMPLES:
        rb = fll.loads(example.read_text(encoding="utf-8"))
        target = tmp_path / (example.name[:-4] + ".rules")
        fuzzyrules.dump(rb, target)
        again = fuzzyrules.load(target)
        assert formats.dumps(again, ".rules") == target.read_text()


@given(systems())
def test_random_systems_survive_fcl(system: System) -> None:
    rb = fuzzyrules.loads(system.rules_text)
    back = fcl.loads(fcl.dumps(rb), path="back.fcl")
    rng = np.random.default_rng(0)
    points = np.array([rng.uniform(*system.universes[v.name], 48) for v in rb.inputs])
    assert_same(rb, back, points)


# --- systems MATLAB can say --------------------------------------------------------------

_FAMILIES = ("gaussian", "triangle", "trapezoid", "bell", "sigmoid", "s_shape", "z_shape",
             "pi_shape", "ramp", "gaussian_product")


@st.composite
def matlab_systems(draw: st.DrawFn) -> str:
    """Rule text that MATLAB's Sugeno systems can hold: one AND/OR, flat conditions."""
    names = ["u", "v", "w"][: draw(st.integers(1, 3))]
    lines = []
    for name in names:
        lines.append(f"input {name} on [0, 1], outside allow:")
        for k in range(draw(st.integers(1, 3))):
            xs = sorted(draw(st.lists(st.floats(0, 1), min_size=4, max_size=4, unique=True)))
            if min(b - a for a, b in itertools.pairwise(xs)) < 1e-3:
                xs = [0.1, 0.4, 0.6, 0.9]
            family = draw(st.sampled_from(_FAMILIES))
            params = {"gaussian": (xs[1], 0.2), "triangle": xs[:3], "trapezoid": xs,
                      "bell": (xs[1], 0.2, 2), "sigmoid": (xs[1], -8), "s_shape": xs[1:3],
                      "z_shape": xs[:2], "pi_shape": xs, "ramp": (xs[3], xs[0]),
                      "gaussian_product": (xs[1], 0.1, xs[2], 0.2)}[family]
            lines.append(f"    t{k} = {family}({', '.join(map(repr, map(float, params)))})")
    lines += ["output y on [-5, 5] : weighted_average, default 0",
              "output z on [0, 1] : weighted_average, default 0.5",
              f"and = {draw(st.sampled_from(['min', 'product']))}",
              f"or = {draw(st.sampled_from(['max', 'probsum']))}"]
    for _ in range(draw(st.integers(1, 5))):
        used = draw(st.lists(st.sampled_from(names), min_size=1, unique=True))
        word = draw(st.sampled_from([" and ", " or "]))
        condition = word.join(f"{n} is {'not ' if draw(st.booleans()) else ''}t0" for n in used)
        coefficient = draw(st.floats(-2, 2))
        weight = draw(st.sampled_from([1.0, 0.5, 0.25]))
        lines.append(f"if {condition} then y = {coefficient!r} * {names[0]} + 1 and "
                     f"z = {draw(st.floats(0, 1))!r} with {weight}")
    return "\n".join(lines) + "\n"


@given(matlab_systems())
def test_matlab_systems_survive_fis(text: str) -> None:
    rb = fuzzyrules.loads(text)
    back = fis.loads(fis.dumps(rb), path="back.fis")
    grid = np.linspace(0, 1, 7)
    points = np.array(np.meshgrid(*[grid] * len(rb.inputs))).reshape(len(rb.inputs), -1)
    assert_same(rb, back, points)


def test_rule_blocks_survive_fll_and_fcl_and_matlab_refuses_them() -> None:
    rb = fuzzyrules.loads(
        "input x on [0, 1]:\n  a = triangle(0, 0.3, 0.7)\n  b = gaussian(0.8, 0.2)\n"
        "input y on [0, 1]:\n  c = ramp(0, 1)\noutput z : weighted_average, default 0\n"
        "if x is a and y is c then z = 1\n"
        "block soft: and = einstein_product, or = einstein_sum\n"
        "if x is b and y is c or x is a then z = 2\n"
        "block hard: and = drastic_product\nif x is b and y is not c then z = 3\n")
    points = sample_domain(rb, 200, seed=5)
    for extension in (".fll", ".fcl", ".rules"):
        back = formats.FORMATS[extension].loads(formats.dumps(rb, extension))
        assert [b.conjunction for b in back.blocks][-2:] == ["einstein_product",
                                                             "drastic_product"]
        assert_same(rb, back, points)
    with pytest.raises(ExportError, match="one AND and one OR method per system"):
        fis.dumps(rb)


POWERED = ("terms tips on [0, 30]:\n    cheap = singleton(5)\n    rich = singleton(25)\n"
           "input service on [0, 10]:\n    poor = ramp(10, 0)\n"
           "output tip on [0, 30]: weighted_average, terms tips\n"
           "rule 1: if service is power(3) poor then tip is power(1/3) cheap\n"
           "rule 2: if service is not poor then tip is rich\n")


@pytest.mark.parametrize(("write", "target"), [(fll.dumps, "FLL"), (fcl.dumps, "FCL")])
def test_fuzzylites_formats_refuse_a_power_hedge_naming_it(
        write: Callable[[fuzzyrules.RuleBase], str], target: str) -> None:
    # FuzzyLite's hedges are its words: its `extremely` is a contrast, not a cube
    with pytest.raises(ExportError) as info:
        write(fuzzyrules.loads(POWERED))
    assert str(info.value) == (f"rule 1: {target} has no power hedge 'power(3)' (FuzzyLite's "
                               "hedges are not, very, somewhat, extremely, seldom, any); "
                               "write it to .rules or .fis")


def test_a_power_hedge_survives_rules_and_fis() -> None:
    rb = fuzzyrules.loads(POWERED)
    service = np.linspace(0, 10, 41)
    first = rb.compile().evaluate(service=service)["tip"]
    for extension in (".rules", ".fis"):
        back = formats.FORMATS[extension].loads(formats.dumps(rb, extension))
        assert [r.antecedent for r in back.rules] == [r.antecedent for r in rb.rules]
        np.testing.assert_allclose(back.compile().evaluate(service=service)["tip"], first,
                                   rtol=1e-12, err_msg=extension)
