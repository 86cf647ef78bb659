"""The CLI on a tester's matrix of bad inputs: unexpected errors, missing and non-regular files,
repeated inputs, empty rule bases, foreign formats in lint and check, and how fmt and convert
write files (atomically, through symlinks, never over their source)."""

from __future__ import annotations

import os
import signal
import tempfile
from pathlib import Path

import pytest

from fuzzyrules.cli import atomic, evaluate
from tests.conftest import RULEBASES, run_cli

REWARD = str(RULEBASES / "reward.rules")
PURE_FREE = ["obstacle=0", "danger=0", "free=1", "target=0"]
CLEAN = ("input x on [0, 1]:\n    low = ramp(1, 0)\n    high = ramp(0, 1)\n"
         "output y : weighted_average, default 0\nif x is low then y = 0\n"
         "if x is high then y = 1\n")
MESSY = "const  A=1\n"
TIDY = "const A = 1\n"


@pytest.fixture(autouse=True)
def _in_tmp(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)  # relative paths: messages compare exactly


# --- 1. the last resort ------------------------------------------------------------------


@pytest.mark.parametrize(("raised", "said"), [
    (ZeroDivisionError("float division by zero"), "ZeroDivisionError: float division by zero"),
    (RuntimeError("two\nlines"), "RuntimeError: two lines"),
    (MemoryError(), "MemoryError"),
])
def test_an_unexpected_error_is_one_line_and_exit_1(monkeypatch: pytest.MonkeyPatch,
                                                    raised: Exception, said: str) -> None:
    def broken(args: object) -> int:
        raise raised

    monkeypatch.setattr(evaluate, "_eval", broken)
    assert run_cli("eval", REWARD, *PURE_FREE) == (
        1, "", f"fuzzyrules eval: internal error: {said} (please report this with the input "
               "that caused it)\n")


# --- 2. a missing file exits 1 in every subcommand ---------------------------------------

MISSING = "missing.rules:1:1: FR000 no such file\n"


@pytest.mark.parametrize(("argv", "out", "err"), [
    (["eval", "missing.rules"], "", MISSING),
    (["plot", "missing.rules", "--out", "plots"], "", MISSING),
    (["convert", "missing.rules", "out.fll"], "", MISSING),
    (["lint", "missing.rules"], MISSING, "Found 1 problem in 1 of 1 file.\n"),
    (["check", "missing.rules"], MISSING, "Found 1 failure in 1 of 1 file; 0 checks hold.\n"),
    (["fmt", "missing.rules"], "", MISSING + "0 files reformatted, 0 files already formatted, "
                                            "1 file could not be formatted.\n"),
])
def test_a_missing_file_exits_1_in_every_subcommand(argv: list[str], out: str, err: str
                                                    ) -> None:
    if argv[0] == "plot":
        pytest.importorskip("matplotlib")
    assert run_cli(*argv) == (1, out, err)
    assert not Path("out.fll").exists() and not Path("plots").exists()


# --- 3. eval: an input given twice -------------------------------------------------------


def test_an_input_given_twice_is_a_usage_error() -> None:
    assert run_cli("eval", REWARD, "obstacle=1", *PURE_FREE) == (
        2, "", "fuzzyrules eval: error: input 'obstacle' is given more than once\n")


# --- 4. empty rule bases -----------------------------------------------------------------


@pytest.mark.parametrize(("text", "found"), [
    ("", "empty.rules:1:1: FR125 empty rule base: no outputs and no rules, so it computes "
         "nothing\n"),
    ("# output y : weighted_sum\n", "empty.rules:1:1: FR125 empty rule base: no outputs and "
                                    "no rules, so it computes nothing\n"),
    ("output y : weighted_sum, default 0  # noqa: FR124\n",
     "empty.rules:1:1: FR125 empty rule base: no rules, so it computes nothing\n"),
])
def test_an_empty_rule_base_is_reported(text: str, found: str) -> None:
    Path("empty.rules").write_text(text, "utf-8")
    assert run_cli("lint", "empty.rules", "--no-source") == (
        1, found, "Found 1 problem in 1 of 1 file.\n")


# --- 5. lint and check read every format -------------------------------------------------

# `spare` is declared on line 7 and no rule reads it.
SPARE_FLL = """\
Engine: spare
InputVariable: x
  range: 0 1
  term: low Ramp 1 0
  term: high Ramp 0 1
# an input nobody reads
InputVariable: spare
  range: 0 1
  term: low Ramp 1 0
OutputVariable: y
  range: -inf inf
  defuzzifier: WeightedAverage TakagiSugeno
  default: 0
  term: zero Constant 0
  term: one Constant 1
RuleBlock: rules
  rule: if x is low then y is zero
  rule: if x is high then y is one
"""


@pytest.mark.parametrize("extension", [".fll", ".fcl", ".fis"])
def test_lint_and_check_read_a_foreign_file_in_its_format(extension: str) -> None:
    Path("clean.rules").write_text(CLEAN, "utf-8")
    assert run_cli("convert", "clean.rules", f"clean{extension}")[0] == 0
    assert run_cli("lint", f"clean{extension}") == (0, "", "")  # as clean as its source
    assert run_cli("check", f"clean{extension}", "--no-source", "-q") == (0, "", "")


def test_a_foreign_file_is_linted_at_its_own_lines() -> None:
    Path("spare.fll").write_text(SPARE_FLL, "utf-8")
    assert run_cli("lint", "spare.fll", "--no-source") == (
        1, "spare.fll:7:16: FR120 unused input 'spare': no rule reads it\n",
        "Found 1 problem in 1 of 1 file.\n")


def test_a_broken_foreign_file_gets_its_readers_error() -> None:
    Path("empty.fcl").write_text("", "utf-8")
    assert run_cli("lint", "empty.fcl", "--no-source") == (
        1, "empty.fcl:1:1: FR003 expected 'FUNCTION_BLOCK', found the end of the file\n",
        "Found 1 problem in 1 of 1 file.\n")


def test_a_folder_gives_its_rules_files_only() -> None:
    Path("rules").mkdir()
    Path("rules/clean.rules").write_text(CLEAN, "utf-8")
    Path("rules/spare.fll").write_text(SPARE_FLL, "utf-8")
    assert run_cli("lint", "rules") == (0, "", "")


def test_fmt_refuses_a_foreign_file() -> None:
    Path("spare.fll").write_text(SPARE_FLL, "utf-8")
    assert run_cli("fmt", "spare.fll") == (
        1, "", "spare.fll: error: fmt formats the rule language only, not FuzzyLite Language "
               "(.fll); 'fuzzyrules convert' it to .rules first\n0 files reformatted, 0 files "
               "already formatted, 1 file could not be formatted.\n")
    assert Path("spare.fll").read_text("utf-8") == SPARE_FLL


# --- 6. fmt writes safely ----------------------------------------------------------------


def test_fmt_where_it_cannot_write_says_so_and_leaves_the_file(
        monkeypatch: pytest.MonkeyPatch) -> None:
    Path("messy.rules").write_text(MESSY, "utf-8")

    def read_only_folder(*args: object, **kwargs: object) -> tuple[int, str]:
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr(tempfile, "mkstemp", read_only_folder)
    assert run_cli("fmt", "messy.rules") == (
        1, "", "messy.rules: error: cannot write: Permission denied\n0 files reformatted, 0 "
               "files already formatted, 1 file could not be formatted.\n")
    assert Path("messy.rules").read_text("utf-8") == MESSY


@pytest.mark.skipif(os.name != "posix" or os.geteuid() == 0,
                    reason="needs POSIX permissions that bind (not root)")
def test_fmt_in_a_read_only_folder() -> None:
    Path("ro").mkdir()
    Path("ro/messy.rules").write_text(MESSY, "utf-8")
    Path("ro").chmod(0o555)
    try:
        code, _, err = run_cli("fmt", "ro/messy.rules")
    finally:
        Path("ro").chmod(0o755)
    assert (code, err.splitlines()[0]) == (1, "ro/messy.rules: error: cannot write: "
                                              "Permission denied")
    assert os.listdir("ro") == ["messy.rules"]


def test_fmt_formats_a_symlinks_target_and_keeps_the_link() -> None:
    Path("real.rules").write_text(MESSY, "utf-8")
    Path("link.rules").symlink_to("real.rules")
    assert run_cli("fmt", "link.rules")[0] == 0
    assert Path("link.rules").is_symlink() and os.readlink("link.rules") == "real.rules"
    assert Path("real.rules").read_text("utf-8") == TIDY


def test_fmt_interrupted_before_the_rename_leaves_no_temporary_file(
        monkeypatch: pytest.MonkeyPatch) -> None:
    Path("messy.rules").write_text(MESSY, "utf-8")

    def interrupted(source: str, target: object) -> None:
        raise KeyboardInterrupt

    monkeypatch.setattr(os, "replace", interrupted)
    assert run_cli("fmt", "messy.rules")[0] == 130
    assert os.listdir() == ["messy.rules"]
    assert Path("messy.rules").read_text("utf-8") == MESSY


def test_sigterm_while_writing_removes_the_temporary_file(
        monkeypatch: pytest.MonkeyPatch) -> None:
    Path("messy.rules").write_text(MESSY, "utf-8")
    before = signal.getsignal(signal.SIGTERM)

    def terminated(source: str, target: object) -> None:
        os.kill(os.getpid(), signal.SIGTERM)

    monkeypatch.setattr(os, "replace", terminated)
    with pytest.raises(SystemExit) as stopped:
        atomic.write_atomically("messy.rules", TIDY)
    assert stopped.value.code == 128 + signal.SIGTERM  # as a shell reports a SIGTERM
    assert os.listdir() == ["messy.rules"]
    assert signal.getsignal(signal.SIGTERM) == before


def test_the_new_text_is_synced_before_the_rename(monkeypatch: pytest.MonkeyPatch) -> None:
    Path("messy.rules").write_text(MESSY, "utf-8")
    calls: list[str] = []
    fsync, replace = os.fsync, os.replace

    def synced(fd: int) -> None:
        calls.append("fsync")
        fsync(fd)

    def renamed(source: str, target: str) -> None:
        calls.append("replace")
        replace(source, target)

    monkeypatch.setattr(os, "fsync", synced)
    monkeypatch.setattr(os, "replace", renamed)
    assert run_cli("fmt", "messy.rules")[0] == 0
    assert calls == ["fsync", "replace"]
    assert Path("messy.rules").read_text("utf-8") == TIDY


def test_fmt_keeps_the_files_permissions() -> None:
    Path("messy.rules").write_text(MESSY, "utf-8")
    Path("messy.rules").chmod(0o640)
    assert run_cli("fmt", "messy.rules")[0] == 0
    assert Path("messy.rules").stat().st_mode & 0o777 == 0o640


# --- 7. convert never writes over its source, nor silently over another file -------------


def test_convert_refuses_to_write_over_its_source() -> None:
    Path("a.rules").write_text("# kept\n" + CLEAN, "utf-8")
    Path("b.rules").symlink_to("a.rules")
    for target in ("a.rules", "b.rules", "./a.rules"):
        assert run_cli("convert", "a.rules", target, "--force") == (
            2, "", "fuzzyrules convert: error: IN and OUT are the same file, a.rules: write "
                   "the conversion to another file\n")
    assert Path("a.rules").read_text("utf-8") == "# kept\n" + CLEAN


def test_convert_overwrites_an_existing_file_only_with_force() -> None:
    Path("a.rules").write_text(CLEAN, "utf-8")
    Path("a.fll").write_text("precious\n", "utf-8")
    assert run_cli("convert", "a.rules", "a.fll") == (
        2, "", "fuzzyrules convert: error: a.fll exists: give --force to overwrite it\n")
    assert Path("a.fll").read_text("utf-8") == "precious\n"
    code, _, err = run_cli("convert", "a.rules", "a.fll", "--force")
    assert (code, err) == (0, "wrote a.fll: 1 inputs, 1 outputs, 2 rules\n")
    assert Path("a.fll").read_text("utf-8").startswith("Engine:")
    assert sorted(os.listdir()) == ["a.fll", "a.rules"]


def test_a_new_file_from_convert_gets_the_usual_permissions() -> None:
    Path("a.rules").write_text(CLEAN, "utf-8")
    umask = os.umask(0o022)
    try:
        assert run_cli("convert", "a.rules", "a.fis")[0] == 0
    finally:
        os.umask(umask)
    assert Path("a.fis").stat().st_mode & 0o777 == 0o644  # 0o666 less the umask


# --- 8. CSV that the csv module refuses --------------------------------------------------


def test_a_bare_cr_in_a_csv_field_names_the_file_and_line() -> None:
    Path("points.csv").write_bytes(b"obstacle,danger,free,target\n0,0,1,0\n0,0\r,1,0\n")
    assert run_cli("eval", REWARD, "--csv", "points.csv") == (
        1, "", f"{REWARD}: error: FR508 points.csv:3: not valid CSV: new-line character seen "
               "in unquoted field\n")


# --- 9. files are checked before they are read -------------------------------------------


def test_a_file_over_the_limit_is_refused_by_its_size() -> None:
    with open("huge.rules", "wb") as f:
        f.truncate(2_000_001)  # sparse: the size without the bytes
    assert run_cli("eval", "huge.rules") == (
        1, "", "huge.rules:1:1: FR000 file too large: 2,000,001 bytes, the limit is "
               "2,000,000\n")


def test_a_csv_file_over_the_limit_is_refused_by_its_size() -> None:
    with open("huge.csv", "wb") as f:
        f.truncate(evaluate.MAX_CSV_BYTES + 1)
    assert run_cli("eval", REWARD, "--csv", "huge.csv") == (
        1, "", f"{REWARD}: error: FR508 CSV file huge.csv is too large: 100,000,001 bytes, "
               "the limit is 100,000,000\n")


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs FIFOs")
@pytest.mark.parametrize("argv", [["eval", "fifo"], ["lint", "fifo"], ["check", "fifo"],
                                  ["fmt", "fifo"], ["convert", "fifo", "out.fll"]])
def test_a_fifo_is_refused_without_waiting_for_a_writer(argv: list[str]) -> None:
    os.mkfifo("fifo")
    code, out, err = run_cli(*argv)
    assert code == 1
    assert "fifo:1:1: FR000 not a regular file (a device, FIFO or socket)\n" in out + err


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs FIFOs")
def test_a_fifo_as_csv_is_refused() -> None:
    os.mkfifo("fifo")
    assert run_cli("eval", REWARD, "--csv", "fifo") == (
        1, "", f"{REWARD}: error: FR508 cannot read CSV file fifo: not a regular file (a "
               "device, FIFO or socket)\n")


def test_stdin_is_read_up_to_the_limit() -> None:
    code, out, err = run_cli("fmt", "-", stdin="#" * 2_000_001)
    assert (code, out) == (1, "")
    assert err.startswith("<stdin>:1:1: FR005 file too large: 2,000,001 characters")
