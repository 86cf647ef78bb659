"""Foreign names are kept: MATLAB's `input` and `output`, `Food-Quality`, spaces, accents.
Each format writes a name as it is or, where it cannot hold it, refuses naming it."""

from __future__ import annotations

import pytest

from fuzzyrules import formats
from fuzzyrules.formats import ExportError, fis


def _fis(first: str, second: str, output: str) -> str:
    mfs = "NumMFs=2\nMF1='bad one':'trimf',[0 0 10]\nMF2='good':'trimf',[0 10 10]\n"
    return f"""[System]
Name='names'
Type='sugeno'
NumInputs=2
NumOutputs=1
NumRules=2
AndMethod='min'
OrMethod='max'
DefuzzMethod='wtaver'

[Input1]
Name='{first}'
Range=[0 10]
{mfs}
[Input2]
Name='{second}'
Range=[0 10]
{mfs}
[Output1]
Name='{output}'
Range=[0 30]
NumMFs=2
MF1='low':'constant',[5]
MF2='high':'linear',[1 2 3]

[Rules]
1 1, 1 (1) : 1
2 2, 2 (1) : 1
"""


NAMES = [("input", "e", "output"), ("Food-Quality", "food quality", "serviço"),
         ("rule", "terms", "pi")]
# at FoodQuality 2, Service 7: min(0.8, 0.3) = 0.3 for 5, min(0.2, 0.7) = 0.2 for 1*2+2*7+3
EXPECTED = (0.3 * 5 + 0.2 * 19) / 0.5


@pytest.mark.parametrize("names", NAMES, ids="-".join)
def test_evaluate_takes_and_gives_the_files_own_names(names: tuple[str, str, str]) -> None:
    rb = fis.loads(_fis(*names))
    assert [v.name for v in rb.inputs] == list(names[:2])
    assert rb.input(names[0]).terms[0].name == "bad one"
    out = rb.compile().evaluate(**{names[0]: 2, names[1]: 7})
    assert out == {names[2]: pytest.approx(EXPECTED)}


@pytest.mark.parametrize("names", NAMES, ids="-".join)
@pytest.mark.parametrize("extension", [".rules", ".fll", ".fcl", ".fis"])
def test_names_survive_every_format_that_can_hold_them(names: tuple[str, str, str],
                                                       extension: str) -> None:
    rb = fis.loads(_fis(*names))
    if extension in (".fll", ".fcl"):  # FuzzyLite's and IEC names: letters, digits, '_'
        with pytest.raises(ExportError, match="cannot hold the name"):
            formats.dumps(rb, extension)
        rb = fis.loads(_fis(*names).replace("bad one", "bad"))
    try:
        text = formats.dumps(rb, extension)
    except ExportError as exc:
        assert extension in (".fll", ".fcl") and "cannot hold the name" in str(exc)
        return
    back = formats.FORMATS[extension].loads(text, path=f"back{extension}")
    assert [v.name for v in back.inputs] == [v.name for v in rb.inputs]
    assert [v.name for v in back.outputs] == [names[2]]
    out = back.compile().evaluate(**{names[0]: 2, names[1]: 7})
    assert out == {names[2]: pytest.approx(EXPECTED)}


MATLAB_NAMES = NAMES[:1]  # MATLAB's default names: every format holds them


def test_matlab_default_names_survive_all_four_formats() -> None:
    rb = fis.loads(_fis(*MATLAB_NAMES[0]).replace("bad one", "bad"))
    for extension in (".rules", ".fll", ".fcl", ".fis"):
        back = formats.FORMATS[extension].loads(formats.dumps(rb, extension), path="b")
        assert [v.name for v in (*back.inputs, *back.outputs)] == ["input", "e", "output"]


@pytest.mark.parametrize(("extension", "name"), [(".fll", "Food-Quality"),
                                                 (".fcl", "Food-Quality"),
                                                 (".fcl", "serviço")])
def test_a_name_the_format_cannot_hold_is_refused_by_name(extension: str, name: str) -> None:
    rb = fis.loads(_fis(name, "b", "y").replace("bad one", "bad"))
    with pytest.raises(ExportError, match=f"cannot hold the name '{name}'"):
        formats.dumps(rb, extension)
