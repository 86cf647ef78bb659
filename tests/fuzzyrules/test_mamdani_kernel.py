"""The batch forms of Mamdani centroids: numba's kernel and numpy's closed forms.

Both give the sampled set's centroid: numpy's closed forms (`mamdani.Closed`) against the
(points, resolution) grid they replace, numba's kernel against numpy, with numpy's errors.
Equality is to 1e-12 of the output's range, the conformance set's measure; the systems are
`test_mamdani_point`'s, so every defuzzifier, aggregation and implication is drawn, and what
the kernel does not compile must be refused by name.
"""

from __future__ import annotations

import importlib.util
import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import fuzzyrules
from fuzzyrules import InputError
from fuzzyrules.engine import backend as backend_module
from fuzzyrules.engine.backend import BackendError
from fuzzyrules.engine.mamdani import Closed
from tests.fuzzyrules.test_mamdani_point import mamdani_systems

pytestmark = pytest.mark.skipif(importlib.util.find_spec("numba") is None,
                                reason="numba is not installed")

POINTS = st.lists(st.tuples(st.floats(-0.2, 1.2), st.floats(0, 1)), min_size=1, max_size=40)


def _agree(rb: fuzzyrules.RuleBase, points: list[tuple[float, float]],
           compiled: fuzzyrules.Engine | None = None) -> None:
    """``compiled`` (the numba backend) and the numpy backend give the same numbers."""
    compiled = compiled or rb.compile(backend="numba", threads=1)
    numpy_engine = rb.compile(backend="numpy")
    batch = {"u": np.array([u for u, _ in points]), "v": np.array([v for _, v in points])}
    got, want = compiled.evaluate(**batch), numpy_engine.evaluate(**batch)
    one = {"u": points[0][0], "v": points[0][1]}
    got_one, want_one = compiled.evaluate(**one), numpy_engine.evaluate(**one)
    for out in rb.outputs:
        assert out.universe is not None
        scale = 1e-12 * (out.universe.high - out.universe.low)
        np.testing.assert_allclose(got[out.name], want[out.name], rtol=0, atol=scale,
                                   equal_nan=True, err_msg=out.name)
        assert got_one[out.name] == pytest.approx(want_one[out.name], abs=scale, nan_ok=True)


@settings(max_examples=30, deadline=None)
@given(mamdani_systems(centroid_of_max=True), POINTS)
def test_closed_forms_agree_with_the_sampled_grid(text: str,
                                                  points: list[tuple[float, float]]) -> None:
    rb = fuzzyrules.loads(text)
    closed = rb.compile(backend="numpy")
    assert all(o.mamdani is None or o.mamdani.closed is not None or not o.mamdani.conclusions
               for o in closed._consequents.outputs)
    with pytest.MonkeyPatch.context() as patch:  # every output on the (points, grid) path
        patch.setattr(Closed, "of", classmethod(lambda cls, *args: None))
        grid = rb.compile(backend="numpy")
    _agree(rb, points, grid)


@settings(max_examples=20, deadline=None)
@given(mamdani_systems(centroid_of_max=True), POINTS)
def test_centroids_under_max_compile_and_agree_with_numpy(
        text: str, points: list[tuple[float, float]]) -> None:
    _agree(fuzzyrules.loads(text), points)


@settings(max_examples=20, deadline=None)
@given(mamdani_systems(), POINTS)
def test_other_mamdani_outputs_are_refused_by_name(text: str,
                                                   points: list[tuple[float, float]]) -> None:
    rb = fuzzyrules.loads(text)
    concluded = {a.output for rule in rb.rules for a in rule.consequents}  # others never fire
    others = [o for o in rb.outputs if o.name in concluded
              and (o.defuzzifier, o.aggregate) != ("centroid", "max")]
    if not others:
        _agree(rb, points)
        return
    with pytest.raises(BackendError) as refused:
        rb.compile(backend="numba")
    found = re.search(r"a Mamdani output \((\w+)\) other than a centroid of min or product "
                      r"implication under max aggregation \(here (\w+) of (\w+) under (\w+)\)",
                      str(refused.value))
    assert found is not None, str(refused.value)
    first = others[0]
    assert found.groups() == (first.name, first.defuzzifier, first.implication, first.aggregate)
    assert rb.compile().backend == "numpy"  # auto stays on numpy, with no warning


def test_a_batch_of_the_kernel_raises_the_numpy_paths_errors() -> None:
    rb = fuzzyrules.loads("input x on [0, 1]:\n    low = triangle(0, 0, 0.5)\n"
                          "output y on [0, 1] : centroid, resolution 100:\n"
                          "    small = triangle(0, 0, 1)\n"
                          "if x is low then y is small\n")
    engine = rb.compile(backend="numba")
    with pytest.raises(InputError, match=r"FR301.*no rule fired for output 'y' at x=0.75"):
        engine.evaluate(x=np.array([0.0, 0.75]))
    with pytest.raises(InputError, match=r"input 'x' is NaN at index \(1,\)"):
        engine.evaluate(x=np.array([0.0, np.nan]))
    clipped = engine.evaluate(x=np.array([-0.5, 0.25]))["y"]  # -0.5 is clipped to 0
    want = rb.compile(backend="numpy").evaluate(x=np.array([0.0, 0.25]))["y"]
    np.testing.assert_allclose(clipped, want, rtol=0, atol=1e-12)


def test_auto_switches_a_mamdani_rule_base_to_numba_after_enough_points() -> None:
    rb = fuzzyrules.loads("input x on [0, 1]:\n    low = triangle(0, 0, 1)\n"
                          "output y on [0, 1] : centroid, implication product:\n"
                          "    small = triangle(0, 0, 1)\n    big = triangle(0, 1, 1)\n"
                          "if x is low then y is small\nif x is not low then y is big\n")
    engine = rb.compile()
    x = np.linspace(0.0, 1.0, backend_module.AUTO_POINTS)
    first = engine.evaluate(x=x)["y"]  # on numpy; the switch comes after it
    assert engine.backend == "numba"
    np.testing.assert_allclose(engine.evaluate(x=x)["y"], first, rtol=0, atol=1e-12)
    # at x = 0 only small fires: on 100 midpoints the set is 1 - y, centroid 1/3 + 1/60000
    assert engine.evaluate(x=0.0)["y"] == pytest.approx(1 / 3 + 1 / 60000, rel=1e-13)


@pytest.mark.parametrize(("output", "refusal"), [
    ("output y on [0, 1] : centroid, hold:\n    small = triangle(0, 0, 1)\n",
     r"held Mamdani outputs \(y\)"),
    ("output y on [0, 1] : centroid:\n    small = triangle(0, 0, 1)\n"
     "output w : weighted_average, default 0\n", r"Mamdani outputs beside weighted outputs \(w\)"),
])
def test_numba_refuses_held_and_mixed_mamdani_rule_bases_by_name(output: str,
                                                                 refusal: str) -> None:
    rb = fuzzyrules.loads(f"input x on [0, 1]:\n    low = triangle(0, 0, 1)\n{output}"
                          "if x is low then y is small\n")
    with pytest.raises(BackendError, match=f"cannot compile this rule base: it uses {refusal}"):
        rb.compile(backend="numba")
