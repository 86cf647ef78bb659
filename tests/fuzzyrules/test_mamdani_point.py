"""The scalar path of Mamdani rule bases gives the general (array) path's numbers and errors.

A batch of one point (a 1-element array) always takes the general path; a float takes the
point path. Equality is to 1e-12 of the output's range, the conformance set's measure.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import fuzzyrules
from fuzzyrules import InputError

CONFORMANCE = Path(__file__).parent / "conformance"
DEFUZZIFIERS = ["centroid", "bisector", "mean_of_maximum", "smallest_of_maximum",
                "largest_of_maximum"]


def _agree(rb: fuzzyrules.RuleBase, points: list[dict[str, float]]) -> None:
    engine = rb.compile()
    assert engine._accelerator.point is not None  # the point path is taken
    for point in points:
        got = engine.evaluate(**point)
        want = engine.evaluate(**{k: np.array([v]) for k, v in point.items()})
        for out in rb.outputs:
            assert isinstance(got[out.name], float)
            assert out.universe is not None
            scale = 1e-12 * (out.universe.high - out.universe.low)
            expected = float(want[out.name][0])
            assert got[out.name] == pytest.approx(expected, abs=scale, nan_ok=True), point


@st.composite
def mamdani_systems(draw: st.DrawFn, centroid_of_max: bool = False) -> str:
    """Two inputs with 2-3 terms; one or two Mamdani outputs of every defuzzifier, grid,
    implication and aggregation (or only centroids under ``max``, the generated closed forms,
    on grids up to 3,000 points); rules with and/or/not, hedges and weights."""
    families = ["triangle({a!r}, {b!r}, {c!r})", "gaussian({b!r}, {s!r})",
                "trapezoid({a!r}, {b!r}, {b!r}, {c!r})", "bell({b!r}, {s!r}, 2)"]

    def terms(low: float, high: float, count: int) -> list[str]:
        found = []
        for k in range(count):
            b = draw(st.floats(low, high))
            s = draw(st.floats(0.05, 0.5)) * (high - low)
            form = draw(st.sampled_from(families))
            found.append(f"    t{k} = " + form.format(a=b - s, b=b, c=b + s, s=s))
        return found

    lines = []
    for name in ("u", "v"):
        lines += [f"input {name} on [0, 1]:", *terms(0.0, 1.0, draw(st.integers(2, 3)))]
    outputs = []
    for name in ["y", "z"][:draw(st.integers(1, 2))]:
        grid = draw(st.sampled_from(["resolution", "points"]))
        defuzzifiers = ["centroid"] if centroid_of_max else DEFUZZIFIERS
        aggregates = ["max"] if centroid_of_max else ["max", "probsum", "bounded_sum"]
        options = [draw(st.sampled_from(defuzzifiers)),
                   f"implication {draw(st.sampled_from(['min', 'product']))}",
                   f"aggregate {draw(st.sampled_from(aggregates))}",
                   f"{grid} {draw(st.integers(5, 3000 if centroid_of_max else 300))}",
                   "default nan"]
        lines += [f"output {name} on [-2, 3] : {', '.join(options)}:", *terms(-2.0, 3.0, 3)]
        outputs.append(name)
    lines.append(f"and = {draw(st.sampled_from(['min', 'product']))}")
    lines.append(f"or = {draw(st.sampled_from(['max', 'probsum']))}")
    for _ in range(draw(st.integers(1, 6))):
        hedge = draw(st.sampled_from(["", "very ", "somewhat ", "not "]))
        u, v = draw(st.integers(0, 1)), draw(st.integers(0, 1))
        joint = draw(st.sampled_from(["and", "or"]))
        out = draw(st.sampled_from(outputs))
        conclusion = f"{out} is {draw(st.sampled_from(['', 'very ']))}t{draw(st.integers(0, 2))}"
        weight = draw(st.sampled_from(["", " with 0.5", " with 0.25"]))
        lines.append(f"if u is {hedge}t{u} {joint} v is t{v} then {conclusion}{weight}")
    return "\n".join(lines) + "\n"


@settings(max_examples=60, deadline=None)
@given(mamdani_systems(), st.lists(st.tuples(st.floats(-0.2, 1.2), st.floats(0, 1)),
                                   min_size=1, max_size=6))
def test_point_path_agrees_with_the_general_path_on_random_systems(
        text: str, points: list[tuple[float, float]]) -> None:
    _agree(fuzzyrules.loads(text), [{"u": u, "v": v} for u, v in points])


@settings(max_examples=40, deadline=None)
@given(mamdani_systems(centroid_of_max=True),
       st.lists(st.tuples(st.floats(-0.2, 1.2), st.floats(0, 1)), min_size=1, max_size=6))
def test_centroids_under_max_agree_with_the_general_path_on_random_systems(
        text: str, points: list[tuple[float, float]]) -> None:
    _agree(fuzzyrules.loads(text), [{"u": u, "v": v} for u, v in points])


# x = 0.25 gives the first rule 0.25 and the second 0.75. On the grid 0, 1, 2, 3, 4, lo is
# 0, 1, .5, 0, 0 and hi 0, 0, .5, 1, 0: they overlap at 2 only. Under min the aggregated set is
# 0, .25, max(.25, .5), .75, 0: centroid 3.5 / 1.5. Under product 0, .25, max(.125, .375), .75,
# 0: centroid 3.25 / 1.375.
OVERLAP = ("input x on [0, 1]:\n    a = ramp(0, 1)\n"
           "output y on [0, 4] : centroid, implication {}, aggregate max, points 5:\n"
           "    lo = triangle(0, 1, 3)\n    hi = triangle(1, 3, 4)\n"
           "if x is a then y is lo\nif x is not a then y is hi\n")


@pytest.mark.parametrize(("implication", "expected"), [("min", 3.5 / 1.5),
                                                       ("product", 3.25 / 1.375)])
def test_centroid_of_overlapping_terms_by_hand(implication: str, expected: float) -> None:
    engine = fuzzyrules.loads(OVERLAP.format(implication)).compile()
    assert engine.evaluate(x=0.25)["y"] == pytest.approx(expected, rel=1e-14)
    assert engine.evaluate(x=np.array([0.25]))["y"][0] == pytest.approx(expected, rel=1e-14)


@pytest.mark.parametrize("path", sorted(p.relative_to(CONFORMANCE).as_posix() for p in
                                        (CONFORMANCE / "pyfuzzylite" / "mamdani").rglob("*.fll")))
def test_point_path_agrees_on_the_conformance_systems(path: str) -> None:
    rb = fuzzyrules.load(CONFORMANCE / path)
    if rb.chained:
        pytest.skip("conditions on outputs take the general path (test_chained.py)")
    if rb.compile()._accelerator.point is None:
        pytest.skip("a norm or family the generated code does not express")
    rng = np.random.default_rng(0)
    points = [{v.name: float(rng.uniform(v.universe.low, v.universe.high)) for v in rb.inputs}
              for _ in range(20)]
    _agree(rb, points)


TEXT = ("input x on [0, 1]:\n    a = ramp(0, 1)\n"
        "output y on [0, 4] : centroid{}:\n    t = triangle(0, 2, 4)\n"
        "if x is a then y is t\n")


@pytest.mark.parametrize("call", [
    {"x": math.nan}, {"x": math.inf}, {"w": 0.5}, {}, {"x": 0.5, "w": 1.0}, {"x": 0.0},
])
def test_point_path_raises_the_general_paths_errors(call: dict[str, float]) -> None:
    engine = fuzzyrules.loads(TEXT.format("")).compile()
    with pytest.raises(InputError) as scalar:
        engine.evaluate(**call)
    with pytest.raises(InputError) as array:
        engine.evaluate(**{k: np.array([v]) for k, v in call.items()})
    # an array's message says where in the batch: "at index (0,)"
    assert str(scalar.value) == re.sub(r" at index \(\d+,\)", "", str(array.value))
    assert str(scalar.value).startswith("FR")


def test_point_path_takes_the_default_and_clips() -> None:
    engine = fuzzyrules.loads(TEXT.format(", default 7")).compile()
    assert engine.evaluate(x=0.0)["y"] == 7.0
    assert engine.evaluate(x=1.0)["y"] == pytest.approx(2.0)  # the triangle's centre
    assert engine.evaluate(x=np.float32(1.0))["y"] == pytest.approx(2.0)
