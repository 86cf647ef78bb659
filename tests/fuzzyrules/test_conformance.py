"""The conformance set (tests/fuzzyrules/conformance, SOURCES.md): other tools' own files load
with their own names and reproduce their reference datasets; every conversion reads back with
the same outputs and names; Mamdani, Tsukamoto and hybrid files reproduce FuzzyLite's
datasets, or pyfuzzylite on the grid of the file's own tool."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import fuzzyrules
from fuzzyrules import formats
from fuzzyrules.formats import ExportError

ROOT = Path(__file__).parent / "conformance"
SUGENO = sorted(p for p in (ROOT / "fuzzylite" / "takagi-sugeno").rglob("*")
                if p.suffix in (".fll", ".fcl", ".fis"))
# pyfuzzylite's Mamdani, Tsukamoto and hybrid examples, each with FuzzyLite's dataset
FUZZY = sorted((ROOT / "pyfuzzylite").rglob("*.fll"))
# chained systems: a rule tests an output term, the activation earlier rules gave it
CHAINED = ("laundry.fll", "simple_dimmer_chained.fll", "simple_dimmer_inverse.fll")
# FuzzyLite's own exports in three formats; the reference is pyfuzzylite on the .fll, on the
# grid each format's own tool uses (docs/interop.md)
EXPORTS = sorted(p for d in ("mamdani", "tsukamoto", "hybrid")
                 for p in (ROOT / "fuzzylite" / d).rglob("*") if p.suffix in (".fll", ".fcl",
                                                                         ".fis"))
DATASETS = [*SUGENO, *FUZZY]


def dataset(path: Path) -> tuple[list[str], np.ndarray]:
    """The names in a .fld header and its rows: the file's own (``juggler.fis.fld``), else
    the system's."""
    own = path.with_name(path.name + ".fld")
    lines = (own if own.exists() else path.with_suffix(".fld")).read_text(
        encoding="utf-8").splitlines()
    rows = [[float(v) for v in line.split()] for line in lines[1:] if line.strip()]
    return lines[0].split(), np.array(rows)


def expected(rb: fuzzyrules.RuleBase, path: Path, column: np.ndarray, output: str
             ) -> np.ndarray:
    """FuzzyLite's dataset, but where no rule fired (NaN there) a .fis output is MATLAB's
    middle of its range, as the file's own tool has it (docs/interop.md)."""
    if path.suffix != ".fis":
        return column
    return np.where(np.isnan(column), rb.output(output).default, column)


def _tolerance(rb: fuzzyrules.RuleBase, output: str) -> float:
    """1e-6 of the output's range: the datasets keep about nine digits."""
    u = rb.output(output).universe
    return 1e-6 * (u.high - u.low) if u is not None else 1e-6


def evaluate(rb: fuzzyrules.RuleBase, names: list[str], data: np.ndarray
             ) -> dict[str, np.ndarray]:
    n = len(rb.inputs)
    # the .fld rows are one batch in row order, which matters for lock-previous
    return rb.compile().evaluate(**{name: data[:, i] for i, name in enumerate(names[:n])})


def test_the_set_is_complete() -> None:
    assert len(SUGENO) == 63  # 21 systems in three formats, every one read


@pytest.mark.parametrize("path", DATASETS, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_each_file_reproduces_its_dataset_under_its_own_names(path: Path) -> None:
    reproduces(path)


def reproduces(path: Path) -> None:
    """The file loads under its dataset's names and gives its outputs within 1e-6 (of the
    range for a fuzzy-set output: FuzzyLite's datasets, MATLAB's Mamdani originals)."""
    rb = fuzzyrules.load(path)
    names, data = dataset(path)
    assert [v.name for v in (*rb.inputs, *rb.outputs)] == names
    got = evaluate(rb, names, data)
    for j, output in enumerate(names[len(rb.inputs):], start=len(rb.inputs)):
        fuzzy = path in FUZZY or rb.output(output).implication is not None
        atol = _tolerance(rb, output) if fuzzy else 1e-6
        np.testing.assert_allclose(got[output], expected(rb, path, data[:, j], output),
                                   rtol=0, atol=atol, equal_nan=True, err_msg=output)


@pytest.mark.parametrize("path", DATASETS, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_each_file_survives_every_other_format(path: Path) -> None:
    survives(path)


def survives(path: Path) -> None:
    """The file converts to every other format and back with its names and outputs."""
    rb = fuzzyrules.load(path)
    names, data = dataset(path)
    first = evaluate(rb, names, data)
    for extension in (".rules", ".fll", ".fcl", ".fis"):
        try:
            text = formats.dumps(rb, extension)
        except ExportError as exc:
            # what a format cannot say, by name (FLL: names other than FuzzyLite's, Octave's
            # power hedges)
            assert extension in (".fcl", ".fis") or "cannot hold the name" in str(exc) or \
                "has no power hedge" in str(exc), exc
            continue
        back = formats.FORMATS[extension].loads(text, path=f"back{extension}")
        assert [v.name for v in (*back.inputs, *back.outputs)] == names
        again = evaluate(back, names, data)
        for output in names[len(rb.inputs):]:
            keep = np.isfinite(first[output]) if extension == ".fis" else slice(None)
            np.testing.assert_allclose(again[output][keep], first[output][keep], rtol=1e-9,
                                       atol=1e-9, equal_nan=True, err_msg=extension)


def test_the_fuzzy_set_is_complete() -> None:
    assert len(FUZZY) == 18 and len(EXPORTS) == 12


def _reference(path: Path, points: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """pyfuzzylite on the .fll of ``path``'s system, on the grid of ``path``'s own tool: for
    FCL FuzzyLite's default 100 divisions, for a MATLAB .fis 101 points end to end (100 + 1
    divisions of the range widened by half a step, whose midpoints those are)."""
    fl = pytest.importorskip("fuzzylite")
    engine = fl.FllImporter().from_file(path.with_suffix(".fll"))
    kind = path.read_text(encoding="utf-8").split("Type='")[1].split("'")[0] \
        if path.suffix == ".fis" else ""
    for o in engine.output_variables:
        if not isinstance(o.defuzzifier, fl.IntegralDefuzzifier):
            continue
        if path.suffix == ".fcl" or kind == "hybrid":
            o.defuzzifier.resolution = 100
        elif kind == "mamdani":
            half = 0.5 * (o.maximum - o.minimum) / 100
            o.range = (o.minimum - half, o.maximum + half)
            o.defuzzifier.resolution = 101
    for v in engine.input_variables:
        v.value = points[v.name]
    engine.process()
    return {o.name: np.asarray(o.value, dtype=float) for o in engine.output_variables}


@pytest.mark.parametrize("path", EXPORTS, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_fuzzylite_exports_agree_with_fuzzylite_on_their_own_tools_grid(path: Path) -> None:
    rb = fuzzyrules.load(path)
    rng = np.random.default_rng(17)
    points = {v.name: rng.uniform(v.universe.low, v.universe.high, 500) for v in rb.inputs}
    got = rb.compile().evaluate(**points)
    want = _reference(path, points)
    for o in rb.outputs:
        # where no rule fires a .fis output is MATLAB's middle of its range
        expect = np.where(np.isnan(want[o.name]), o.default if path.suffix == ".fis"
                          else np.nan, want[o.name])
        np.testing.assert_allclose(got[o.name], expect, rtol=0, atol=_tolerance(rb, o.name),
                                   equal_nan=True, err_msg=o.name)


def test_every_non_sugeno_file_of_the_set_is_listed() -> None:
    files = {p for p in ROOT.rglob("*") if p.suffix in (".fll", ".fcl", ".fis")
             and "takagi-sugeno" not in p.parts
             and "original" not in p.parts}  # the originals: test_conformance_originals.py
    known = {*FUZZY, *EXPORTS, ROOT / "jfuzzylogic" / "junit3.fcl",
             ROOT / "jfuzzylogic" / "tipper.fcl"}
    assert files == known


@pytest.mark.parametrize("name", CHAINED)
def test_chained_systems_test_outputs_and_cannot_go_to_a_fis(name: str) -> None:
    # they reproduce their datasets above; here: they do test an output, and MATLAB's rules,
    # one MF index per input, cannot say so
    rb = fuzzyrules.load(next(p for p in FUZZY if p.name == name))
    assert rb.chained
    with pytest.raises(ExportError, match=r"a rule tests output '\w+' \(FuzzyLite's chained "
                                          r"rules\): a MATLAB rule gives one MF index per input"):
        formats.dumps(rb, ".fis")


@pytest.mark.parametrize(("system", "why"), [
    ("tsukamoto/tsukamoto.fll", "output 'Ramps' is a Tsukamoto output (a rule gives the "
     "inverse of its monotonic term at the rule's strength): a MATLAB Sugeno output MF is a "
     "constant or linear in the inputs, and Octave calls any other MF type with the inputs, "
     "never the strength, so no .fis says it with these numbers; FLL and FCL hold it"),
    ("hybrid/tipper.fll", "a hybrid system ('mTip' is a Mamdani output, 'tsTip' a weighted "
     "one): MATLAB and Octave evaluate a whole .fis as one Type, Octave every Type but "
     "'mamdani' as Sugeno, so no .fis says it with these numbers; FLL and FCL hold it"),
])
def test_tsukamoto_and_hybrid_systems_are_not_written_to_fis_saying_why(system: str,
                                                                        why: str) -> None:
    rb = fuzzyrules.load(ROOT / "fuzzylite" / system)
    with pytest.raises(ExportError) as info:
        formats.dumps(rb, ".fis")
    assert str(info.value) == why


def test_the_chained_dimmer_reads_the_power_its_first_rules_concluded() -> None:
    # at Ambient 0.25: DARK 1, MEDIUM and BRIGHT 0, so Power gets HIGH at 1 and nothing else;
    # the rule "if Power is HIGH then InversePower is LOW" then reads 1, the other two 0.
    # Power is the centroid of the triangle (0.5, 0.75, 1), 0.75 (the 1000 midpoints are
    # symmetric about it); InversePower that of LOW alone, as if concluded directly.
    rb = fuzzyrules.load(ROOT / "pyfuzzylite" / "mamdani" / "simple_dimmer_chained.fll")
    out = rb.compile().evaluate(Ambient=0.25)
    assert out["Power"] == pytest.approx(0.75, abs=1e-12)
    direct = fuzzyrules.loads(str(rb).replace("if Power is HIGH then", "if Ambient is DARK then"))
    assert out["InversePower"] == pytest.approx(direct.compile().evaluate(Ambient=0.25)[
        "InversePower"], abs=1e-12)


def test_jfuzzylogic_tipper_takes_its_universe_from_its_terms() -> None:
    # tipper.fcl's DEFUZZIFY has no RANGE: as jFuzzyLogic, the universe spans the terms'
    # points, 0 to 30. At service 9, food 2: poor 0, good 0, excellent 1; rancid 0.5 (halfway
    # down (1, 1)-(3, 0)), delicious 0. Rule 1 cuts cheap, the triangle (0, 5, 10), at 0.5;
    # rules 2 and 3 give 0. The cut triangle is symmetric about 5, so its centroid is 5; the
    # 100 midpoints (0.15 + 0.3 k) are not symmetric about 5, which moves it by under 0.01.
    rb = fuzzyrules.load(ROOT / "jfuzzylogic" / "tipper.fcl")
    tip = rb.output("tip")
    assert tip.universe is not None and (tip.universe.low, tip.universe.high) == (0.0, 30.0)
    assert (tip.defuzzifier, tip.resolution, tip.implication) == ("centroid", 100, "min")
    assert rb.compile().evaluate(service=9, food=2)["tip"] == pytest.approx(5.0, abs=0.01)


def test_jfuzzylogic_junit3_concludes_one_output_twice_under_one_weight() -> None:
    # jFuzzyLogic's grammar: `rule : RULE name ':' if then (with)? ';'`, so the WITH 0.8 of
    # rule 5 weights both conclusions, each implied on its own (Rule.evaluate); ACCU MAX
    # then keeps the larger activation of each term. At temp 15, pressure 75: cold = hot =
    # 0.5, low = high = 0.5; rule 5 is max(min(0.5, 0.5), 0.5) * 0.8 = 0.4 for drainage and
    # closed; rules 1-4 give inlet 0.5, closed max(0.4, 0.5, 0.4) = 0.5, drainage 0.5.
    rb = fuzzyrules.load(ROOT / "jfuzzylogic" / "junit3.fcl")
    out = rb.compile().evaluate(temp=15, pressure=75)
    assert out["valve"] == pytest.approx((0.5 * 100 + 0.5 * 0 + 0.5 * -100) / 1.5)
    # at temp 27, pressure 95: hot 1, high 1, low 0: rule 4 gives drainage 1, rule 5 gives
    # drainage and closed 0.8 -> drainage max(1, 0.8), closed 0.8
    out = rb.compile().evaluate(temp=27, pressure=95)
    assert out["valve"] == pytest.approx((1.0 * -100 + 0.8 * 0) / 1.8)
