"""The command line as a new user reaches for it: input arrays, stdin, JSON lines, long lines
and shell completion."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import pytest

from fuzzyrules.errors import Diagnostic, render
from tests.conftest import RULEBASES, run_cli

GRID = """\
input cell[2, 2] on [0, 1]:
    low = ramp(1, 0)
    high = ramp(0, 1)
output y : weighted_sum, default 0
if cell[0, 0] is high then y = 10
if cell[1, 1] is high then y = 1
"""


@pytest.fixture
def grid(tmp_path: Path) -> str:
    path = tmp_path / "g.rules"
    path.write_text(GRID)
    return str(path)


def test_eval_takes_array_elements_and_a_fill_for_the_rest(grid: str) -> None:
    # high = ramp(0, 1) is the value itself: 1 * 10 at cell[0,0], 0 * 1 at cell[1,1]
    assert run_cli("eval", grid, "cell[0,0]=1", "cell[*]=0") == (0, "y = 10\n", "")
    assert run_cli("eval", grid, "cell[*]=0.5", "cell[1, 1]=1")[1] == "y = 6\n"
    code, _, err = run_cli("eval", grid, "cell[0,0]=1")
    assert code == 1 and "FR501 missing input elements 'cell[0,1]', 'cell[1,0]'" in err
    code, _, err = run_cli("eval", grid, "cell[2,0]=1", "cell[*]=0")
    assert code == 1 and "FR502 unknown input 'cell[2,0]'" in err


def test_csv_columns_name_array_elements_and_json_gives_json_lines(grid: str) -> None:
    csv = '"cell[0,0]","cell[1,1]",note\n1,0,a\n0.5,1,b\n'
    code, out, err = run_cli("eval", grid, "cell[*]=0", "--csv", "-", stdin=csv)
    assert (code, err) == (0, "")
    assert [line.split(",")[-1] for line in out.splitlines()] == ["y", "10", "6"]
    code, out, _ = run_cli("eval", grid, "cell[*]=0", "--csv", "-", "--format", "json",
                           stdin=csv)
    rows = [json.loads(line) for line in out.splitlines()]
    assert rows[1] == {"row": {"cell[0,0]": "0.5", "cell[1,1]": "1", "note": "b"},
                       "outputs": {"y": 6.0}}
    code, _, err = run_cli("eval", grid, "--csv", "-", stdin="cell[0,0],note\n1,a\n")
    assert code == 1 and "quote a name with commas" in err


def test_every_reading_command_takes_stdin_named_stdin(grid: str) -> None:
    assert run_cli("eval", "-", "cell=1", stdin=GRID) == (0, "y = 11\n", "")
    code, _, err = run_cli("eval", "-", "x=1", stdin=GRID)
    assert code == 1 and err.startswith("<stdin>: error: FR502 unknown input 'x'")
    bad = GRID.replace("high = ramp", "high = rmp")
    code, out, _ = run_cli("lint", "-", stdin=bad)
    assert code == 1 and out.startswith("<stdin>:3:12: FR")
    code, out, _ = run_cli("check", "-", stdin=bad)
    assert code == 1 and out.startswith("<stdin>:3:12: FR")
    code, out, _ = run_cli("convert", "-", "-", "--to", "fll", stdin=GRID)
    assert code == 0 and "InputVariable: cell_0_0" in out
    code, _, err = run_cli("eval", "-", "--csv", "-", stdin=GRID)
    assert code == 2 and "cannot both be stdin" in err


def test_a_diagnostic_on_a_long_line_shows_80_characters_around_the_column() -> None:
    line = "x" * 300 + "^bad" + "y" * 300
    d = Diagnostic("a.rules", 1, 301, 1, 305, "FR001", "here")
    _, shown, caret = render(d, line).splitlines()
    text = shown.split("| ", 1)[1]
    assert text == "..." + "x" * 80 + "^bad" + "y" * 80 + "..."
    assert caret.index("^") - caret.index("|") - 2 == 3 + 80  # under the '^' of the source
    short = Diagnostic("a.rules", 1, 3, 1, 4, "FR001", "here")
    assert render(short, "a = b").splitlines()[1].endswith("| a = b")


def test_completion_scripts_list_the_commands_and_their_options() -> None:
    code, script, _ = run_cli("completion", "bash")
    assert code == 0 and "complete -o filenames -F _fuzzyrules fuzzyrules" in script
    done = subprocess.run(
        ["bash", "-c", script + 'COMP_WORDS=(fuzzyrules lint --format s); COMP_CWORD=3; '
         '_fuzzyrules; echo "${COMPREPLY[@]}"; COMP_WORDS=(fuzzyrules ch); COMP_CWORD=1; '
         '_fuzzyrules; echo "${COMPREPLY[@]}"'], capture_output=True, text=True, check=True)
    assert done.stdout.splitlines() == ["sarif", "check"]
    code, zsh, _ = run_cli("completion", "zsh")
    assert code == 0 and zsh.startswith("autoload -U +X bashcompinit")


def test_version_and_a_repeated_input_stay_as_they_are() -> None:
    code, out, _ = run_cli("--version")
    assert code == 0 and out.startswith("fuzzyrules ")
    code, _, err = run_cli("eval", str(RULEBASES / "reward.rules"), "free=1", "free=2")
    assert code == 2 and "input 'free' is given more than once" in err
