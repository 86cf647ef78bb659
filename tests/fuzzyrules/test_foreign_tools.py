"""What this library writes, evaluated by the other tools: our FLL and FCL exports by FuzzyLite
C++ (its command line) and pyfuzzylite, our .fis exports by Octave's evalfis, our FCL by
jFuzzyLogic, each agreeing with this engine within 1e-6. The systems are the conformance set,
the shipped robot rule bases. ``make foreign-tools`` installs the tools;
each test skips, saying which tool is missing, where it is not installed. They take minutes,
so they are marked ``foreign`` and run by ``make foreign-tools``, not ``make test``."""

from __future__ import annotations

from functools import cache
from pathlib import Path

import numpy as np
import pytest

import fuzzyrules
from fuzzyrules import formats
from fuzzyrules.formats import ExportError
from tests.conftest import RULEBASES
from tests.fuzzyrules import foreign_tools as tools
from tests.fuzzyrules.test_conformance import CHAINED, FUZZY, SUGENO, dataset

ROOT = Path(__file__).parent / "conformance"
ORIGINALS = sorted((ROOT / "original" / "takagi-sugeno").rglob("*.fld"))
SYSTEMS = [*SUGENO, *(p.with_suffix(".fis") for p in ORIGINALS),
           *sorted(RULEBASES.glob("*.rules"))]
pytestmark = pytest.mark.foreign
THRESHOLD = 1e-6  # FuzzyLite C++ skips a rule whose activation is not above it (Op::isGt)


def _id(path: Path) -> str:
    return f"{path.parent.name}/{path.name}"


@cache
def case(path: Path) -> tuple[fuzzyrules.RuleBase, np.ndarray]:
    """A system and its rows of inputs: every fourth row of its dataset, else 256 seeded
    random points of its inputs' universes."""
    rb = fuzzyrules.load(path)
    if any(v.array for v in rb.inputs):
        pytest.skip("an input array: the exports name its elements, evaluate takes the array")
    if path.suffix == ".rules":
        rng = np.random.default_rng(13)
        rows = np.column_stack([rng.uniform(v.universe.low, v.universe.high, 256)
                                for v in rb.inputs])
    else:
        rows = dataset(path)[1][::4, :len(rb.inputs)]
    return rb, rows


def ours(rb: fuzzyrules.RuleBase, rows: np.ndarray) -> np.ndarray:
    out = rb.compile().evaluate(**{v.name: rows[:, i] for i, v in enumerate(rb.inputs)})
    return np.column_stack([np.broadcast_to(np.asarray(out[v.name], dtype=float), len(rows))
                            for v in rb.outputs])


def activations(rb: fuzzyrules.RuleBase, rows: np.ndarray) -> np.ndarray:
    """Each output's rules' activations: (outputs, rules, rows), 0 for a rule not
    concluding that output."""
    a = rb.compile().activations(**{v.name: rows[:, i] for i, v in enumerate(rb.inputs)})
    mask = np.array([[any(c.output == o.name for c in r.consequents) for r in rb.rules]
                     for o in rb.outputs], dtype=float)
    return mask[:, :, None] * np.asarray(a).reshape(len(rb.rules), len(rows))[None]


def export(rb: fuzzyrules.RuleBase, extension: str) -> str:
    try:
        return formats.dumps(rb, extension)
    except ExportError as exc:  # what a format cannot say is refused by name: nothing to run
        pytest.skip(f"{extension} cannot hold this system: {exc}")


def assert_agree(mine: np.ndarray, theirs: np.ndarray, compared: np.ndarray, what: str
                 ) -> None:
    np.testing.assert_allclose(theirs[compared], mine[compared], rtol=0, atol=1e-6,
                               equal_nan=True, err_msg=what)


def compare_with_fuzzylite_cpp(rb: fuzzyrules.RuleBase, rows: np.ndarray, kind: str) -> int:
    """Runs FuzzyLite C++ on our export and compares; rows where a rule of an output fires
    at or under FuzzyLite C++'s threshold are left out for that output. Returns how many
    values were compared."""
    text = export(rb, f".{kind}")
    if kind == "fcl" and "LOCK : RANGE;\nEND_FUZZIFY" in text:
        # an input clipped with a term no point list ending on its range says exactly
        # (gaussian, power): no standard FCL construct carries the clipping with the same
        # numbers (docs/interop.md), and FuzzyLite C++'s FclImporter knows no LOCK in
        # FUZZIFY (6.0 and its current source)
        with pytest.raises(AssertionError, match="unexpected token <LOCK>LOCK : RANGE"):
            tools.fuzzylite(text, kind, rows, len(rb.outputs))
        return 0
    theirs = tools.fuzzylite(text, kind, rows, len(rb.outputs))
    mine, weak = ours(rb, rows), activations(rb, rows)
    compared = 0
    for j, output in enumerate(rb.outputs):
        keep = ~((weak[j] > 0) & (weak[j] <= THRESHOLD)).any(axis=0)
        assert_agree(mine[:, j], theirs[:, j], keep, f"{output.name} ({kind})")
        compared += int(keep.sum())
    return compared


# --- FuzzyLite C++ ---------------------------------------------------------------------

needs_fuzzylite = pytest.mark.skipif(tools.missing_fuzzylite() is not None,
                                     reason=str(tools.missing_fuzzylite()))


@needs_fuzzylite
@pytest.mark.parametrize("kind", ["fll", "fcl"])
@pytest.mark.parametrize("path", SYSTEMS, ids=_id)
def test_fuzzylite_cpp_reads_our_export_with_the_same_numbers(path: Path, kind: str) -> None:
    rb, rows = case(path)
    compare_with_fuzzylite_cpp(rb, rows, kind)


@needs_fuzzylite
@pytest.mark.parametrize("name", CHAINED)
def test_fuzzylite_cpp_reads_our_chained_rules_as_we_do(name: str) -> None:
    # a condition on an output reads the activation earlier rules gave its term, in C++ 6.0
    # as in pyfuzzylite 8; laundry's Detergent (mean of maximum, no condition on an output)
    # is left out: on its two-plateau sets C++ 6.0 gives another value than pyfuzzylite 8,
    # whose dataset this engine reproduces
    path = next(p for p in FUZZY if p.name == name)
    rb = fuzzyrules.load(path)
    rows = dataset(path)[1][::4, :len(rb.inputs)]
    theirs = tools.fuzzylite(export(rb, ".fll"), "fll", rows, len(rb.outputs))
    mine = ours(rb, rows)
    for j, output in enumerate(rb.outputs):
        if output.name != "Detergent":
            assert_agree(mine[:, j], theirs[:, j], np.ones(len(rows), bool), output.name)


@needs_fuzzylite
def test_fuzzylite_cpp_skips_activations_at_its_threshold() -> None:
    # why rows are left out above: one rule at 1e-7, FuzzyLite C++ gives the default (NaN),
    # this engine the rule's value
    rb = fuzzyrules.loads("input x on [0, 1]:\n    low = ramp(1, 0)\n"
                          "output y : weighted_average, default nan\n"
                          "if x is low then y = 3\n")
    rows = np.array([[1 - 1e-7], [0.5]])
    theirs = tools.fuzzylite(formats.dumps(rb, ".fll"), "fll", rows, 1)
    assert np.isnan(theirs[0, 0]) and theirs[1, 0] == pytest.approx(3)
    assert ours(rb, rows)[:, 0] == pytest.approx([3, 3])


# --- pyfuzzylite -----------------------------------------------------------------------


@pytest.mark.parametrize("path", SYSTEMS, ids=_id)
def test_pyfuzzylite_reads_our_fll_export_with_the_same_numbers(path: Path) -> None:
    fl = pytest.importorskip("fuzzylite")
    rb, rows = case(path)
    engine = fl.FllImporter().from_string(export(rb, ".fll"))
    for i, v in enumerate(engine.input_variables):
        v.value = rows[:, i]
    engine.process()
    theirs = np.column_stack([np.broadcast_to(np.asarray(v.value, dtype=float), len(rows))
                              for v in engine.output_variables])
    assert_agree(ours(rb, rows), theirs, np.ones(len(rows), dtype=bool), "pyfuzzylite")


# --- Octave ----------------------------------------------------------------------------


@cache
def octave_results() -> dict[Path, tuple[np.ndarray | str, np.ndarray]]:
    """Octave's evalfis on our .fis export of every system that has one, in one process,
    with the rows it was given. Octave 0.4.6's evalfis stops with an error ("out of bound
    0") at a row where no rule fires, so it gets only the rows where some rule does."""
    jobs = {}
    for path in SYSTEMS:
        try:  # a system case() skips (input arrays) must not skip every other one
            rb, rows = case(path)
            text = formats.dumps(rb, ".fis")
        except (ExportError, pytest.skip.Exception):
            continue
        some = activations(rb, rows).sum(axis=(0, 1)) > 0
        jobs[path] = (text, rows[some], some)
    results = tools.octave_evalfis([(text, rows) for text, rows, _ in jobs.values()])
    return {path: (result, some)
            for (path, (*_, some)), result in zip(jobs.items(), results, strict=True)}


# what MATLAB reads and Octave 0.4.6 refuses (docs/interop.md): Octave's message -> the MF
# of our .fis it refuses
OCTAVE_REFUSES = {
    "gbellmf's second argument must be a parameter vector": "'gbellmf'",  # a non-integer b
    "unable to find function for @linsmf": "'linsmf'",  # our ramp; Octave has no linsmf
    "unable to find function for @linzmf": "'linzmf'",
    "number of MFs for output": "'function'",  # FuzzyLite's formula MF, which only it reads
}


needs_octave = pytest.mark.skipif(tools.missing_octave() is not None,
                                  reason=str(tools.missing_octave()))


@needs_octave
@pytest.mark.parametrize("path", SYSTEMS, ids=_id)
def test_octave_evalfis_reads_our_fis_export_with_the_same_numbers(path: Path) -> None:
    rb, rows = case(path)
    text = export(rb, ".fis")
    theirs, some = octave_results()[path]
    if isinstance(theirs, str):
        # only for an MF MATLAB reads and Octave does not, which our file then has
        known = [mf for message, mf in OCTAVE_REFUSES.items() if message in theirs]
        assert known and known[0] in text, f"Octave refused our .fis: {theirs}"
        return
    rows = rows[some]
    mine, fired = ours(rb, rows), activations(rb, rows).sum(axis=1) > 0
    for j, output in enumerate(rb.outputs):
        # no rule of an output fired: Octave divides 0 by 0 (NaN), MATLAB and this reader
        # give the middle of the range; that is the only place Octave may give NaN
        assert not np.isnan(theirs[fired[j], j]).any(), output.name
        assert_agree(mine[:, j], theirs[:, j], fired[j], output.name)


@needs_octave
def test_octave_cannot_evaluate_fuzzylites_tsukamoto_and_hybrid_fis() -> None:
    # why our .fis writer refuses them: Octave evaluates every Type but 'mamdani' as Sugeno,
    # calling an output MF that is not constant or linear as mf(params, inputs)
    jobs = [((ROOT / "fuzzylite" / d / f).read_text(encoding="utf-8"), rows) for d, f, rows in (
        ("tsukamoto", "tsukamoto.fis", np.array([[0.5]])),
        ("hybrid", "tipper.fis", np.array([[5.0, 5.0]])))]
    tsukamoto, hybrid = tools.octave_evalfis(jobs)
    assert isinstance(tsukamoto, str) and "@rampmf" in tsukamoto
    assert isinstance(hybrid, str) and "trapmf's second argument must be a parameter vector" \
        in hybrid


@needs_octave
def test_octave_reads_its_hedged_indices_as_we_do() -> None:
    from tests.fuzzyrules.test_formats_fis import HEDGED
    rb = formats.fis.loads(HEDGED)
    rows = np.column_stack([np.linspace(0, 10, 41), np.linspace(10, 0, 41)])
    (theirs,) = tools.octave_evalfis([(HEDGED, rows)])
    assert not isinstance(theirs, str), theirs
    fired = activations(rb, rows).sum(axis=1)[0] > 0
    assert fired.all()
    assert_agree(ours(rb, rows)[:, 0], theirs[:, 0], fired, "tip")


# --- jFuzzyLogic -----------------------------------------------------------------------


@pytest.mark.skipif(tools.missing_jfuzzylogic() is not None,
                    reason=str(tools.missing_jfuzzylogic()))
@pytest.mark.parametrize("path", SYSTEMS, ids=_id)
def test_jfuzzylogic_reads_our_fcl_export_with_the_same_numbers(path: Path) -> None:
    rb, rows = case(path)
    try:  # jFuzzyLogic reads standard FCL only (docs/interop.md)
        text = formats.FORMATS[".fcl"].dumps(rb, extensions=False)  # type: ignore[call-arg]
    except ExportError as exc:
        pytest.skip(f"standard FCL cannot hold this system: {exc}")
    theirs = tools.jfuzzylogic(text, [v.name for v in rb.inputs],
                               [v.name for v in rb.outputs], rows)
    mine, fired = ours(rb, rows), activations(rb, rows).sum(axis=1) > 0
    for j, output in enumerate(rb.outputs):
        assert_agree(mine[:, j], theirs[:, j], fired[j], output.name)
