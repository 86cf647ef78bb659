"""``fuzzyrules convert`` and the library's `load`/`dump`: formats by extension, exit codes."""

from __future__ import annotations

import io
from importlib import resources
from pathlib import Path

import pytest

import fuzzyrules
from fuzzyrules import formats
from fuzzyrules.cli import main
from fuzzyrules.formats import ExportError, fcl
from tests.conftest import RULEBASES
from tests.fuzzyrules.test_formats_fll import EXAMPLES


def run(*argv: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    code = main(list(argv), stdout=out, stderr=err)
    return code, out.getvalue(), err.getvalue()


def test_convert_writes_the_format_its_extension_names(tmp_path: Path) -> None:
    for extension in (".fll", ".fcl", ".fis", ".rules"):
        target = tmp_path / f"reward{extension}"
        code, _, err = run("convert", str(RULEBASES / "reward.rules"), str(target))
        assert code == 0 and err.startswith(f"wrote {target}: 4 inputs, 1 outputs, 34 rules")
        assert fuzzyrules.load(target).inputs[0].name == "obstacle"


def test_convert_to_stdout_with_to() -> None:
    source = next(p for p in EXAMPLES if p.name == "sugeno1.fll")
    with resources.as_file(source) as path:
        code, out, _ = run("convert", str(path), "-", "--to", "rules")
    assert code == 0 and out.startswith("system sugeno1\n")
    assert "input `input` on [-5, 5], outside allow:" in out  # MATLAB's name, quoted


def test_convert_writes_what_the_foreign_tools_are_run_on() -> None:
    # test_foreign_tools.py runs FuzzyLite, pyfuzzylite, Octave and jFuzzyLogic on
    # formats.dumps (FCL: also extensions=False): convert writes exactly that text
    source = RULEBASES / "reward.rules"
    rb = fuzzyrules.load(source)
    for to, want in (("fll", formats.dumps(rb, ".fll")), ("fcl", formats.dumps(rb, ".fcl")),
                     ("fis", formats.dumps(rb, ".fis"))):
        assert run("convert", str(source), "-", "--to", to)[:2] == (0, want)
    tipper = Path(__file__).parent / "conformance" / "jfuzzylogic" / "tipper.fcl"
    standard = fcl.dumps(fuzzyrules.load(tipper), extensions=False)
    assert run("convert", str(tipper), "-", "--to", "fcl", "--no-extensions")[:2] == \
        (0, standard)


def test_what_a_format_cannot_say_exits_1(tmp_path: Path) -> None:
    code, _, err = run("convert", str(RULEBASES / "heading.rules"), str(tmp_path / "h.fis"))
    assert code == 1
    assert err.startswith(f"error: {RULEBASES / 'heading.rules'}: cannot write .fis: term 'best'")
    code, _, err = run("convert", str(RULEBASES / "reward.rules"), "-", "--to", "fcl",
                       "--no-extensions")
    assert code == 1 and "is not standard FCL (IEC 61131-7)" in err


def test_bad_input_files_exit_1_with_their_position(tmp_path: Path) -> None:
    bad = tmp_path / "bad.fis"
    bad.write_text("[System]\nName='x'\nType='fuzzy'\n")
    code, _, err = run("convert", str(bad), "-", "--to", "fll")
    assert code == 1
    assert err.startswith(f"{bad}:3:6: FR108 unknown Type='fuzzy'")
    code, _, err = run("convert", str(tmp_path / "missing.fll"), "-", "--to", "fll")
    assert code == 1 and "FR000 no such file" in err


def test_usage_errors_exit_2(tmp_path: Path) -> None:
    code, _, err = run("convert", str(RULEBASES / "reward.rules"), str(tmp_path / "r.txt"))
    assert code == 2 and "cannot tell the format of" in err
    code, _, err = run("convert", str(RULEBASES / "reward.rules"), str(tmp_path / "no/r.fll"))
    assert (code, err) == (1, f"{tmp_path / 'no/r.fll'}: error: cannot write: No such file or "
                              "directory\n")
    code, _, _ = run("convert", str(RULEBASES / "reward.rules"))
    assert code == 2


def test_load_and_dump_dispatch_on_the_extension(tmp_path: Path) -> None:
    rb = fuzzyrules.load(RULEBASES / "linguistic.rules")
    fuzzyrules.dump(rb, tmp_path / "L.FLL")
    back = fuzzyrules.load(tmp_path / "L.FLL")
    assert [v.name for v in back.inputs][:2] == ["obstacle_0_0", "obstacle_0_1"]
    with pytest.raises(ExportError, match=r"unknown format '\.xml'"):
        fuzzyrules.dump(rb, tmp_path / "l.xml")
    other = tmp_path / "rules.txt"  # any other extension is rule text
    other.write_text((RULEBASES / "reward.rules").read_text())
    assert fuzzyrules.load(other).name == "reward"

