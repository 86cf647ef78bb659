"""The generated paths (Python point path, numba kernel) give the numpy path's numbers and errors.

Equality is to 1e-12 relative to the largest output of the batch: an output near zero is a
difference of weighted terms, and its own relative error is that of the terms, not 1e-12.
"""

from __future__ import annotations

import functools
import importlib.util
import math
import pickle
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import fuzzyrules
from fuzzyrules.engine import backend as backend_module
from fuzzyrules.engine import table_kernel
from fuzzyrules.engine.backend import BackendError
from fuzzyrules.engine.codegen import Unsupported
from fuzzyrules.engine.consequents import Consequents
from fuzzyrules.engine.tables import build_tables
from fuzzyrules.errors import InputError
from tests.fuzzyrules.random_systems import System, systems

ROOT = Path(__file__).resolve().parents[2]
HAS_NUMBA = importlib.util.find_spec("numba") is not None
needs_numba = pytest.mark.skipif(not HAS_NUMBA, reason="numba is not installed")
BACKENDS = ["numpy", pytest.param("numba", marks=needs_numba)]


def _close(got: dict[str, object], want: dict[str, object]) -> None:
    assert got.keys() == want.keys()
    for name, value in want.items():
        expected = np.asarray(value, dtype=float)
        scale = float(np.abs(expected[np.isfinite(expected)]).max(initial=1.0))
        np.testing.assert_allclose(np.asarray(got[name], dtype=float), expected, rtol=1e-12,
                                   atol=1e-12 * scale, equal_nan=True, err_msg=name)


def _points(system: System, seed: int, n: int) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(seed)
    found = {}
    for name, (lo, hi) in system.universes.items():
        span = hi - lo
        x = rng.uniform(lo - 0.1 * span, hi + 0.1 * span, n)  # a few beyond: clipped
        x[: n // 8] = rng.choice([lo, hi, 0.5 * (lo + hi)], n // 8)  # edges and peaks
        found[name] = x
    return found


@settings(max_examples=40)
@given(systems(), st.integers(0, 2**32 - 1))
def test_point_path_agrees_with_numpy_on_random_systems(system: System, seed: int) -> None:
    rb = fuzzyrules.loads(system.rules_text)
    numpy_engine = rb.compile(backend="numpy")
    points = _points(system, seed, 16)
    for j in range(16):
        point = {k: float(v[j]) for k, v in points.items()}
        want = {k: np.asarray(v) for k, v in numpy_engine.evaluate(
            **{k: np.array([v]) for k, v in point.items()}).items()}
        got = numpy_engine.evaluate(**point)
        assert all(isinstance(v, float) for v in got.values())
        _close({k: np.asarray([v]) for k, v in got.items()}, want)


@settings(max_examples=40)
@given(systems(), st.integers(0, 2**32 - 1))
def test_one_point_s_activations_are_the_batch_s(system: System, seed: int) -> None:
    # one point's activations come from generated Python; the same as numpy's for a batch
    engine = fuzzyrules.loads(system.rules_text).compile(backend="numpy")
    points = _points(system, seed, 8)
    for j in range(8):
        got = engine.activations(**{k: float(v[j]) for k, v in points.items()})
        want = engine.activations(**{k: v[j:j + 1] for k, v in points.items()})[:, 0]
        assert got.shape == want.shape
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-300)


@needs_numba
def test_compiled_triangles_and_trapezoids_give_the_point_path_s_numbers() -> None:
    # numba takes them without branches (`codegen._PLATEAU`): the point path's arithmetic,
    # so its numbers bit for bit, at every corner and just beside it
    rb = fuzzyrules.loads(
        "input x on [0, 1]:\n    a = trapezoid(0.1, 0.4, 0.6, 0.9)\n"
        "    b = triangle(0.2, 0.5, 0.7)\n    c = trapezoid(0, 0, 0.3, 0.5)\n"  # a shoulder
        "input y on [0, 1]:\n    a = triangle(0, 0.5, 1)\n"
        "output z : weighted_average, default 0\nand = min\nor = max\n"
        "if x is a and y is a then z = 1\nif x is b or y is a then z = 2 * x - y\n"
        "if x is c then z = -1\n")
    python, compiled = rb.compile(backend="numpy"), rb.compile(backend="numba")
    corners = [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.9, 1.0]
    xs = np.clip([*corners, *(np.nextafter(v, 2.0 * side) for v in corners for side in (-1, 1)),
                  *np.random.default_rng(8).random(100)], 0.0, 1.0)
    ys = np.resize([0.0, 0.25, 0.5, np.nextafter(0.5, 1.0), 1.0], xs.size)
    batch = compiled.evaluate(x=xs, y=ys)["z"]
    for k, (x, y) in enumerate(zip(xs.tolist(), ys.tolist(), strict=True)):
        want = python.evaluate(x=x, y=y)["z"]
        assert compiled.evaluate(x=x, y=y)["z"] == want == batch[k], (x, y)


@needs_numba
@settings(max_examples=25, deadline=None)
@given(systems(), st.integers(0, 2**32 - 1))
def test_numba_kernel_agrees_with_numpy_on_random_systems(system: System, seed: int) -> None:
    rb = fuzzyrules.loads(system.rules_text)
    try:
        compiled = rb.compile(backend="numba")
    except BackendError as e:
        assert "only the numpy backend" in str(e)  # e.g. piecewise terms
        return
    points = _points(system, seed, 300)
    _close(compiled.evaluate(**points), rb.compile(backend="numpy").evaluate(**points))
    one = {k: float(v[0]) for k, v in points.items()}
    _close(compiled.evaluate(**one), rb.compile(backend="numpy").evaluate(**one))


NO_DEFAULT = """input x on [0, 10]:
    low = triangle(0, 2, 4)
    high = triangle(6, 8, 10)
output y : weighted_average{default}
and = min
if x is low then y = x
if x is high then y = 2 * x - 1 with 0.5
"""


@pytest.mark.parametrize("backend", BACKENDS)
def test_no_rule_fired_is_fr301_or_the_default_on_every_path(backend: str) -> None:
    engine = fuzzyrules.loads(NO_DEFAULT.format(default="")).compile(backend=backend)
    reference = fuzzyrules.loads(NO_DEFAULT.format(default="")).compile(backend="numpy")
    for x in (5.0, np.array([1.0, 5.0]), np.full(3000, 5.0)):
        with pytest.raises(InputError, match="FR301") as got:
            engine.evaluate(x=x)
        with pytest.raises(InputError) as want:
            reference.evaluate(x=x)
        assert str(got.value) == str(want.value)
    for default in ("nan", "-1"):
        text = NO_DEFAULT.format(default=f", default {default}")
        x = np.linspace(-1.0, 11.0, 4001)
        _close(fuzzyrules.loads(text).compile(backend=backend).evaluate(x=x),
               fuzzyrules.loads(text).compile(backend="numpy").evaluate(x=x))
        assert np.isnan(fuzzyrules.loads(text).compile(backend=backend).evaluate(x=5.0)["y"]) \
            == (default == "nan")


OUTSIDE = """input x on [0, 10]{policy}:
    mid = gaussian(5, 3)
output y : weighted_sum
if x is mid then y = x
"""


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("policy", ["", ", outside clip", ", outside error", ", outside allow"])
def test_outside_policies_and_bad_inputs_match_numpy(backend: str, policy: str) -> None:
    text = OUTSIDE.format(policy=policy)
    engine, reference = (fuzzyrules.loads(text).compile(backend=b) for b in (backend, "numpy"))
    for x in (12.0, -3, np.array([1.0, 12.0]), np.linspace(-5, 15, 2000), float("nan"),
              np.array([1.0, np.inf]), 7, np.float32(3.5)):
        try:
            want = reference.evaluate(x=x)
        except InputError as e:
            with pytest.raises(InputError) as got:
                engine.evaluate(x=x)
            assert str(got.value) == str(e)
            continue
        _close(engine.evaluate(x=x), want)


@pytest.mark.parametrize("backend", BACKENDS)
def test_input_arrays_and_shipped_rule_bases_match_numpy(backend: str) -> None:
    rng = np.random.default_rng(1)
    for path in sorted((ROOT / "robot" / "rulebases").glob("*.rules")):
        rb = fuzzyrules.load(path)
        engine, reference = rb.compile(backend=backend), rb.compile(backend="numpy")
        inputs = {name: rng.uniform(0, 1, (7, *shape)) for name, shape in
                  engine.input_shapes.items()}
        _close(engine.evaluate(**inputs), reference.evaluate(**inputs))


@pytest.mark.parametrize("backend", BACKENDS)
def test_input_arrays_at_their_declared_shape_are_one_point(backend: str) -> None:
    # taken without arrays: floats, the batch of that one point's numbers, clipped alike
    rng = np.random.default_rng(4)
    for name in ("heading", "linguistic"):
        engine = fuzzyrules.load(ROOT / "robot" / "rulebases" / f"{name}.rules").compile(
            backend=backend)
        for _ in range(40):  # beyond the universes on both sides: clipped
            point = {k: rng.uniform(-0.2, 1.2, shape) for k, shape in
                     engine.input_shapes.items()}
            got = engine.evaluate(**point)
            assert all(type(v) is float for v in got.values())
            batch = engine.evaluate(**{k: v[None] for k, v in point.items()})
            _close(got, {k: v[0] for k, v in batch.items()})
    heading = fuzzyrules.load(ROOT / "robot" / "rulebases" / "heading.rules").compile(
        backend=backend)
    value = np.zeros((5, 5))
    value[3, 0] = 1.0  # only rule A4 fires: phi = MEDIUM, 45 degrees
    assert heading.evaluate(value=value)["phi"] == pytest.approx(math.pi / 4, rel=1e-15)
    value[2, 1] = np.nan
    with pytest.raises(InputError, match=r"input 'value\[2,1\]' is NaN; inputs must be"):
        heading.evaluate(value=value)
    with pytest.raises(InputError, match="must have shape"):  # still the batch path's check
        heading.evaluate(value=np.zeros((5, 4)))


def test_a_backend_is_chosen_by_name_and_numba_refuses_what_it_cannot_compile() -> None:
    rb = fuzzyrules.loads("input x on [0, 1]:\n    t = piecewise((0, 0), (1, 1))\n"
                          "output y : weighted_average, default 0, hold\nif x is t then y = x\n")
    with pytest.raises(BackendError, match="unknown backend 'fast'"):
        rb.compile(backend="fast")
    with pytest.raises(BackendError, match="threads"):
        rb.compile(threads=0)
    assert rb.compile().backend == "numpy"  # auto falls back silently
    if HAS_NUMBA:
        with pytest.raises(BackendError, match="only the numpy backend"):
            rb.compile(backend="numba")


def test_a_mamdani_centroid_runs_on_numba_and_numba_says_why_not_for_other_outputs() -> None:
    text = ("input x on [0, 1]:\n    low = triangle(0, 0, 1)\n"
            "output y on [0, 1] : {}, resolution 10:\n    small = triangle(0, 0, 1)\n"
            "if x is low then y is small\n")
    rb = fuzzyrules.loads(text.format("centroid"))
    assert rb.compile().backend == "numpy"  # auto starts on numpy
    # at x = 0 the set is 1 - y on the midpoints (i + 0.5) / 10: sum(1 - y) = 5 and
    # sum(y (1 - y)) = 5 - (10 / 3 - 1 / 120), so the centroid is 1 / 3 + 1 / 600
    expected = 1.0 / 3.0 + 1.0 / 600.0
    for backend in ["numpy", "numba"] if HAS_NUMBA else ["numpy"]:
        engine = rb.compile(backend=backend)
        assert engine.backend == backend
        assert engine.evaluate(x=0.0)["y"] == pytest.approx(expected, rel=1e-14)
        assert engine.evaluate(x=np.zeros(3))["y"] == pytest.approx([expected] * 3, rel=1e-14)
    bisector = fuzzyrules.loads(text.format("bisector"))
    if HAS_NUMBA:
        with pytest.raises(BackendError, match=r"a Mamdani output \(y\) other than a centroid "
                           r"of min or product implication under max aggregation \(here "
                           r"bisector of min under max\), which only the numpy backend"):
            bisector.compile(backend="numba")
    with pytest.raises(Unsupported, match=r"Mamdani outputs \(y\)"):
        build_tables(rb, Consequents(rb), None)  # type: ignore[arg-type]


@needs_numba
@settings(max_examples=15, deadline=None)
@given(systems(), st.integers(0, 2**32 - 1))
def test_table_kernel_agrees_with_numpy_on_random_systems(system: System, seed: int) -> None:
    rb = fuzzyrules.loads(system.rules_text)
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(backend_module, "NUMBA_RULES", 0)  # every rule base past the limit
        try:
            compiled = rb.compile(backend="numba")
        except BackendError as e:
            assert "only the numpy backend" in str(e)
            return
    assert compiled._accelerator.tables is not None
    points = _points(system, seed, 300)  # several blocks of the kernel, the last one partial
    numpy_engine = rb.compile(backend="numpy")
    _close(compiled.evaluate(**points), numpy_engine.evaluate(**points))
    one = {k: float(v[0]) for k, v in points.items()}  # one point, through the kernel too
    _close(compiled.evaluate(**one), numpy_engine.evaluate(**one))


@settings(max_examples=10, deadline=None)
@given(systems(), st.integers(0, 2**32 - 1))
def test_table_kernel_as_plain_python_agrees_with_numpy(system: System, seed: int) -> None:
    """The same loop without numba: what numba compiles is this Python's meaning."""
    rb = fuzzyrules.loads(system.rules_text)
    source = rb.compile(backend="numpy")._accelerator.source
    try:
        tables = build_tables(rb, Consequents(rb), source) if source else None
    except Unsupported:
        tables = None
    if tables is None:
        return
    points = _points(system, seed, 70)
    rows = np.array([points[v.name] for v in rb.inputs])
    out = np.empty((len(rb.outputs), 70))
    want = rb.compile(backend="numpy").evaluate(**points)
    if tables.run(table_kernel.kernel, rows, out, 0, 70) == 0:
        _close(dict(zip(want, out, strict=True)), want)


def test_rule_bases_past_the_numba_limit_use_the_table_kernel(
        monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(backend_module, "NUMBA_RULES", 1)
    monkeypatch.setattr(backend_module, "AUTO_POINTS", 10)
    monkeypatch.setattr(backend_module, "THREAD_POINTS", 100)  # 1,000 points: two slices
    rb = fuzzyrules.loads(NO_DEFAULT.format(default=", default 0"))
    engine = rb.compile(threads=2)
    assert engine._accelerator.tables is not None
    x = np.linspace(-1, 11, 1000)
    _close(engine.evaluate(x=x), rb.compile(backend="numpy").evaluate(x=x))
    assert engine.backend == ("numba" if HAS_NUMBA else "numpy")
    assert engine.evaluate(x=1.0)["y"] == pytest.approx(1.0)  # 1 at x = 1: only 'low' fires
    assert engine.evaluate(x=5.0) == {"y": 0.0}  # no rule fires: the default
    for bad in (np.array([1.0, np.nan]), float("nan"), "1"):  # undecided: numpy's error
        with pytest.raises(InputError, match=r"FR503|FR506"):
            engine.evaluate(x=bad)


@needs_numba
def test_auto_switches_to_numba_after_enough_points_and_threads_agree(
        monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(backend_module, "AUTO_POINTS", 5000)
    monkeypatch.setattr(backend_module, "THREAD_POINTS", 1000)
    rb = fuzzyrules.load(ROOT / "robot" / "rulebases" / "reward.rules")
    engine = rb.compile(threads=2)
    x = {name: np.random.default_rng(2).uniform(0, 1, 6000) for name in engine.inputs}
    first = engine.evaluate(**x)
    assert engine.backend == "numba"
    _close(engine.evaluate(**x), first)


def test_auto_stays_on_numpy_when_numba_fails_to_import(monkeypatch: pytest.MonkeyPatch) -> None:
    from fuzzyrules.engine import compiled
    monkeypatch.setattr(backend_module, "AUTO_POINTS", 10)
    monkeypatch.setattr(backend_module, "numba_available", lambda: True)  # found, but broken:
    monkeypatch.setitem(sys.modules, "numba", None)  # `import numba` raises ImportError
    monkeypatch.setattr(compiled, "_modules", {})
    rb = fuzzyrules.loads(NO_DEFAULT.format(default=", default 0"))
    engine = rb.compile()
    x = np.linspace(0, 10, 100)
    with pytest.warns(RuntimeWarning, match="numba failed to import"):
        got = engine.evaluate(x=x)
    assert engine.backend == "numpy"
    _close(got, rb.compile(backend="numpy").evaluate(x=x))
    with pytest.raises(BackendError, match="numba, which failed to import"):
        rb.compile(backend="numba")


def test_the_numba_cache_name_covers_the_whole_module_text_and_numba_version(
        monkeypatch: pytest.MonkeyPatch) -> None:
    from fuzzyrules.engine import compiled
    monkeypatch.setattr(compiled, "numba_version", lambda: "1.0")
    names = {compiled.numba_key("a"), compiled.numba_key("a\n# other header")}
    monkeypatch.setattr(compiled, "numba_version", lambda: "1.1")
    names.add(compiled.numba_key("a"))
    assert len(names) == 3


@needs_numba
def test_a_change_of_the_generated_module_compiles_a_new_one(
        monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    from fuzzyrules.engine import compiled
    monkeypatch.setenv("FUZZYRULES_CACHE", str(tmp_path))
    rb = fuzzyrules.loads(NO_DEFAULT.format(default=", default 0"))
    x = np.linspace(0, 10, 50)
    want = rb.compile(backend="numpy").evaluate(x=x)
    _close(rb.compile(backend="numba").evaluate(x=x), want)
    first = set(tmp_path.glob("rules_*.py"))
    monkeypatch.setattr(compiled, "_NUMBA_HEADER", compiled._NUMBA_HEADER + "\n# changed")
    _close(rb.compile(backend="numba").evaluate(x=x), want)
    second = set(tmp_path.glob("rules_*.py"))
    assert len(first) == 1 and first < second and len(second) == 2
    [new] = second - first
    assert new.read_text().count("# changed") == 1


@needs_numba
def test_auto_switches_to_numba_after_enough_scalar_calls(monkeypatch: pytest.MonkeyPatch
                                                          ) -> None:
    monkeypatch.setattr(backend_module, "AUTO_POINTS", 20)
    rb = fuzzyrules.load(ROOT / "robot" / "rulebases" / "reward.rules")
    engine = rb.compile()
    numpy_engine = rb.compile(backend="numpy")
    rng = np.random.default_rng(5)
    for call in range(40):
        point = {name: float(v) for name, v in zip(engine.inputs, rng.uniform(0, 1, 4),
                                                   strict=True)}
        assert engine.backend == ("numpy" if call < 20 else "numba")
        _close({k: np.asarray(v) for k, v in engine.evaluate(**point).items()},
               {k: np.asarray(v) for k, v in numpy_engine.evaluate(**point).items()})
    assert numpy_engine.backend == "numpy"
    with pytest.raises(InputError, match="FR503 input 'obstacle' is NaN"):
        engine.evaluate(obstacle=math.nan, danger=0.0, free=0.0, target=0.0)


def test_point_path_nests_long_folds_only_so_deep() -> None:
    # 40 propositions fold into 39 single-use locals: written inline up to a depth, then kept
    chain = " and ".join(f"x is {'very ' * (k % 3)}a" for k in range(40))
    rb = fuzzyrules.loads("input x on [0, 1]:\n    a = triangle(0, 1, 2)\n"
                          f"output y : weighted_average, default 0\nand = product\n"
                          f"if {chain} then y = 1 + 2 * x\nif x is not a then y = 3\n")
    engine = rb.compile(backend="numpy")
    for x in (0.0, 0.3, 0.97, 1.0):
        _close({k: np.asarray([v]) for k, v in engine.evaluate(x=x).items()},
               engine.evaluate(x=np.array([x])))  # an array: the general path


POINT = {"obstacle": 0.2, "danger": 0.7, "free": 0.4, "target": 0.9}


def _same_outcome(engine: fuzzyrules.Engine, *args: object, **inputs: object) -> None:
    """``engine.evaluate`` (after the first call, its keyword twin) answers as the class's
    method does: the same values, or the same exception and message."""
    method = functools.partial(fuzzyrules.Engine.evaluate, engine)
    try:
        want = method(*args, **inputs)
    except Exception as e:  # any error: the twin must raise the same one
        with pytest.raises(type(e)) as got:
            engine.evaluate(*args, **inputs)
        assert str(got.value) == str(e)
        return
    found = engine.evaluate(*args, **inputs)
    assert found.keys() == want.keys()
    for name, value in want.items():
        assert type(found[name]) is type(value)
        np.testing.assert_array_equal(found[name], value)


def test_scalar_calls_after_the_first_bind_their_keywords_and_answer_as_before() -> None:
    engine = fuzzyrules.load(ROOT / "robot" / "rulebases" / "reward.rules").compile(
        backend="numpy")
    first = engine.evaluate(**POINT)
    assert "evaluate" in vars(engine)  # later calls take the keyword twin
    assert engine.evaluate(**POINT) == first
    for changed in [{"obstacle": np.float32(0.25)}, {"danger": 1}, {"free": np.array(0.5)},
                    {"target": 2.0}, {"target": -0.5}, {"free": np.array([0.1, 0.5])},
                    {"obstacle": math.nan}, {"danger": math.inf}, {"free": "0.3"},
                    {"speed": 1.0}, {"_from_point_": True}]:
        _same_outcome(engine, **{**POINT, **changed})
    _same_outcome(engine, **{k: v for k, v in POINT.items() if k != "free"})
    _same_outcome(engine, 0.2, **POINT)
    assert pickle.loads(pickle.dumps(engine)).evaluate(**POINT) == first


@pytest.mark.parametrize(("names", "twin"), [(("x1", "x0"), True), (("a", "s"), True),
                                              (("x0", "float"), False),
                                              (("n0", "d0"), False)])
def test_inputs_named_like_the_generated_code_are_evaluated_alike(names: tuple[str, str],
                                                                 twin: bool) -> None:
    a, b = names  # a builtin's or a generated local's name keeps the dictionary path
    rb = fuzzyrules.loads(f"input {a}, {b} on [0, 1]:\n    t = ramp(0, 1)\n"
                          "output y : weighted_average, default 0\n"
                          f"if {a} is t and {b} is t then y = 2\nif {a} is not t then y = 1\n")
    engine = rb.compile(backend="numpy")
    # and = min: weight min(0.5, 0.25) for 2 and 1 - 0.5 for 1: (0.5 + 0.5) / 0.75
    for _ in range(2):
        assert engine.evaluate(**{a: 0.5, b: 0.25})["y"] == pytest.approx(4 / 3, rel=1e-15)
    assert ("evaluate" in vars(engine)) is twin
    _same_outcome(engine, **{a: 0.5, b: 2.0})
    _same_outcome(engine, **{a: 0.5})


@needs_numba
def test_the_keyword_twin_follows_autos_switch_to_numba(monkeypatch: pytest.MonkeyPatch
                                                        ) -> None:
    monkeypatch.setattr(backend_module, "AUTO_POINTS", 5)
    engine = fuzzyrules.load(ROOT / "robot" / "rulebases" / "reward.rules").compile()
    for _ in range(6):
        engine.evaluate(**POINT)
    assert engine.backend == "numba"
    assert vars(engine)["evaluate"].__globals__["core"] is not None  # the twin calls numba's
    _same_outcome(engine, **POINT)
    _same_outcome(engine, **{**POINT, "danger": math.nan})
