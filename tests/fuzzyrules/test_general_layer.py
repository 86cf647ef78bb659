"""The general strength layer evaluates rules that join literals with one norm in groups (by
norm and length); each rule's degree is still its own left fold, bit for bit."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

import fuzzyrules
from fuzzyrules.engine.strengths import GeneralLayer
from tests.fuzzyrules.random_systems import System, systems

MIXED = """\
input a on [0, 1]:
    t = ramp(0, 1)
input b on [0, 1]:
    t = ramp(0, 1)
input c on [0, 1]:
    t = ramp(0, 1)
output y : weighted_sum, default 0
and = hamacher_product
or = probsum
rule two: if a is t and b is t then y = 1
rule three: if a is t and b is t and c is not t then y = 2
rule also_two: if b is t and c is t then y = 3
rule either: if a is t or c is t then y = 4
rule nested: if a is t and (b is t or not c is t) then y = 5
block hard: and = min
rule hard: if a is t and b is t then y = 6
"""


def _each_rule_is_its_tree(layer: GeneralLayer, block: np.ndarray) -> None:
    """Every rule's degree equals its own antecedent tree's, walked alone (`_run`)."""
    degrees = layer.degrees(block)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        mu = layer._memberships(block)
        for r, program in enumerate(layer.programs):
            # a condition on an output reads the rows before its rule's: `degrees` has them
            np.testing.assert_array_equal(degrees[r], layer._run(program, mu,
                                                                 layer.operators[r], degrees))


def _hamacher(x: float, y: float) -> float:
    return x * y / (x + y - x * y)


def test_each_group_folds_its_rules_left_to_right_with_its_own_norm() -> None:
    layer = GeneralLayer(fuzzyrules.loads(MIXED))
    a, b, c = 0.3, 0.8, 0.6  # ramp(0, 1) is the identity on [0, 1]
    degrees = layer.degrees(np.array([[a], [b], [c]]))[:, 0]
    expected = [_hamacher(a, b), _hamacher(_hamacher(a, b), 1 - c), _hamacher(b, c),
                a + c - a * c, _hamacher(a, b + (1 - c) - b * (1 - c)), min(a, b)]
    np.testing.assert_allclose(degrees, expected, rtol=1e-15)
    # two hamacher groups (length 2: rules 0 and 2; length 3: rule 1), probsum, min
    assert sorted(rules.tolist() for _, rules, _ in layer.flat) == [[0, 2], [1], [3], [5]]
    assert [r for r, _ in layer.compound] == [4]  # not flat: evaluated as its tree


@settings(max_examples=40)
@given(systems(), st.integers(0, 2**32 - 1))
def test_grouped_degrees_are_each_rule_s_own_tree_bit_for_bit(system: System, seed: int
                                                               ) -> None:
    rb = fuzzyrules.loads(system.rules_text)
    layer = GeneralLayer(rb)
    rng = np.random.default_rng(seed)
    block = np.array([rng.uniform(*system.universes[v.name], 64) for v in rb.inputs])
    _each_rule_is_its_tree(layer, block)


NORMS = ("product", "min", "einstein_product", "hamacher_product", "bounded_difference")


@st.composite
def long_conjunctions(draw: st.DrawFn) -> str:
    """Rules of 3 to 6 hedged literals over four inputs, under two norms: products of many
    degrees round differently in another order, so a wrong fold order shows."""
    inputs = [f"input x{i} on [0, 1]:\n    lo = gaussian(0.2, 0.3)\n    hi = ramp(0.1, 0.9)\n"
              for i in range(4)]
    rules = []
    for r in range(draw(st.integers(2, 12))):
        length = draw(st.integers(3, 6))
        literals = [f"x{draw(st.integers(0, 3))} is "
                    f"{draw(st.sampled_from(['', 'very ', 'not ']))}"
                    f"{draw(st.sampled_from(['lo', 'hi']))}" for _ in range(length)]
        rules.append(f"rule r{r}: if {' and '.join(literals)} then y = {r}")
    first, second = draw(st.sampled_from(NORMS)), draw(st.sampled_from(NORMS))
    half = len(rules) // 2
    return ("".join(inputs) + "output y : weighted_sum, default 0\n"
            f"and = {first}\n" + "\n".join(rules[:half])
            + f"\nblock other: and = {second}\n" + "\n".join(rules[half:]) + "\n")


@settings(max_examples=30)
@given(long_conjunctions(), st.integers(0, 2**32 - 1))
def test_long_conjunctions_fold_in_the_rule_s_order(text: str, seed: int) -> None:
    layer = GeneralLayer(fuzzyrules.loads(text))
    block = np.random.default_rng(seed).random((4, 64))
    assert not layer.compound
    _each_rule_is_its_tree(layer, block)
