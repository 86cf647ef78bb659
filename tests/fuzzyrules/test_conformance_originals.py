"""The MATLAB and Octave originals of the conformance set (conformance/original, SOURCES.md):
the Takagi-Sugeno ones load under their own names and reproduce the points Octave's evalfis
computed for them; each converts to every other format and back with the same outputs; the
Mamdani ones load and reproduce Octave's aggregated sets defuzzified as MATLAB does; what is
not read is refused saying what it is."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

import fuzzyrules
from fuzzyrules import RuleBaseError
from tests.fuzzyrules.test_conformance import dataset, reproduces, survives

ROOT = Path(__file__).parent / "conformance" / "original"
SUGENO = sorted((ROOT / "takagi-sugeno").rglob("*.fis"))
WITH_REFERENCE = [p for p in SUGENO if p.with_suffix(".fld").exists()]
MAMDANI = sorted((ROOT / "mamdani").rglob("*.fis"))
MAMDANI_WITH_REFERENCE = [p for p in MAMDANI if p.with_suffix(".fld").exists()]
# loaded, but Octave 0.4.6 cannot read them, so they have no reference of their own (their
# FuzzyLite exports are in conformance/fuzzylite with FuzzyLite's datasets)
OCTAVE_CANNOT_READ = {
    "approximation.fis": "FuzzyLite's 'function' MFs",
    "SimpleDimmer.fis": "FuzzyLite's Enabled=1 line",
    "fpeaks.fis": "gbellmf with a non-integer b", "invkine1.fis": "gbellmf with a non-integer b",
    "invkine2.fis": "gbellmf with a non-integer b", "membrn1.fis": "gbellmf with a non-integer b",
    "membrn2.fis": "gbellmf with a non-integer b",
    "slcp1.fis": "MF lines numbered out of order", "sltbu.fis": "Range=[-pi/4 pi/4]",
}
REFUSED = {
    # FuzzyLite 4's Tsukamoto example, written as Type='sugeno'; the refusal names its kind
    "tsukamoto.fis": "output MF 'a1' is a rampmf: a Sugeno output takes constant or linear MFs "
                     "(monotonic MFs make a Tsukamoto output, which FuzzyLite writes as "
                     "Type='tsukamoto')",
}


def test_the_set_is_complete() -> None:
    names = {p.name for p in SUGENO}
    assert len(SUGENO) == 21 and len(WITH_REFERENCE) == 12
    assert names == {p.name for p in WITH_REFERENCE} | set(OCTAVE_CANNOT_READ)


@pytest.mark.parametrize("path", [*WITH_REFERENCE, *MAMDANI_WITH_REFERENCE], ids=lambda p: p.name)
def test_each_original_reproduces_its_reference_under_its_own_names(path: Path) -> None:
    """Sugeno: Octave's evalfis; Mamdani: Octave's sets defuzzified as MATLAB does, within 1e-6
    of each output's range on MATLAB's 101 points (docs/interop.md)."""
    reproduces(path)


@pytest.mark.parametrize("path", [*WITH_REFERENCE, *MAMDANI_WITH_REFERENCE], ids=lambda p: p.name)
def test_each_original_survives_every_other_format(path: Path) -> None:
    survives(path)


@pytest.mark.parametrize("name", sorted(OCTAVE_CANNOT_READ))
def test_originals_without_a_reference_load(name: str) -> None:
    path = next(p for p in SUGENO if p.name == name)
    assert fuzzyrules.load(path).outputs


@pytest.mark.parametrize("name", sorted(REFUSED))
def test_what_is_not_read_says_what_it_is(name: str) -> None:
    path = next(p for p in ROOT.rglob(name))
    with pytest.raises(RuleBaseError) as info:
        fuzzyrules.load(path)
    assert REFUSED[name] in str(info.value).splitlines()[0]


# AllTerms.fis (qtfuzzylite's) declares NumMFs=16 above 20 MF lines; its terms all read
# (fis_reader: FuzzyLite's rectmf, cosinemf, spikemf, discretemf), its count does not
MAMDANI_REFUSED = {
    "AllTerms.fis": "NumMFs=16, but [Output1] has 20 MF lines",
}


@pytest.mark.parametrize("path", sorted((ROOT / "mamdani").rglob("*.fis")), ids=lambda p: p.name)
def test_mamdani_originals_load_under_their_own_names(path: Path) -> None:
    if path.name in MAMDANI_REFUSED:
        with pytest.raises(RuleBaseError, match=re.escape(MAMDANI_REFUSED[path.name])):
            fuzzyrules.load(path)
        return
    rb = fuzzyrules.load(path)
    text = path.read_text(encoding="utf-8")
    assert re.search(r"Type\s*=\s*'mamdani'", text)
    assert all(re.search(rf"Name\s*=\s*'{re.escape(o.name)}'", text) for o in rb.outputs)


def test_every_mamdani_original_octave_reads_has_a_reference() -> None:
    # Octave 0.4.6 cannot read FuzzyLite's SimpleDimmer.fis (its Enabled=1 lines)
    assert {p.name for p in MAMDANI} - {p.name for p in MAMDANI_WITH_REFERENCE} == \
        {"SimpleDimmer.fis", *MAMDANI_REFUSED}
    assert len(MAMDANI_WITH_REFERENCE) == 9


def test_fuzzylites_own_approximation_fis_reproduces_its_dataset() -> None:
    # FuzzyLite's original .fis says Default=nan and LockPrevious=1, as its .fll does, so it
    # reproduces the .fll's dataset (FuzzyLite's), rows where no rule fires included
    path = ROOT / "takagi-sugeno" / "approximation.fis"
    names, data = dataset(ROOT.parent / "fuzzylite" / "takagi-sugeno" / "approximation.fll")
    got = fuzzyrules.load(path).compile().evaluate(inputX=data[:, 0])
    for j, output in enumerate(names[1:], start=1):
        np.testing.assert_allclose(got[output], data[:, j], rtol=0, atol=1e-6, equal_nan=True,
                                   err_msg=output)
