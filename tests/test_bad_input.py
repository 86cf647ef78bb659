"""Bad input through the installed console scripts: one message, exit 1 or 2, no traceback."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent
REWARD = str(ROOT / "robot" / "rulebases" / "reward.rules")
FIG06 = str(ROOT / "robot" / "scenarios" / "fig06.yaml")
VALID = ("name: t\narena: {size: [4.0, 3.0]}\nstart: {x: -1.5, y: 0.0, yaw: 0}\n"
         "goal: {x: 1.5, y: 0.0, radius: 0.2}\n")


def files(tmp: Path) -> dict[str, Path]:
    made = {
        "empty.rules": b"",
        "binary.rules": bytes(range(256)),
        "latin1.rules": "const A = 1 # caf\xe9\n".encode("latin-1"),
        "broken.rules": b"input x on [0, 1]:\n    t = triangle(0, 0.5)\n",
        "bad.yaml": b"name: [unclosed\n",
        "unknown-key.yaml": (VALID + "colour: red\n").encode(),
        "wrong-type.yaml": VALID.replace("radius: 0.2", "radius: big").encode(),
        "start-in-obstacle.yaml": (VALID + "obstacles:\n  - {shape: box, center: [-1.5, 0.0], "
                                           "size: [0.4, 0.4, 0.4], yaw: 0}\n").encode(),
        "goal-outside.yaml": VALID.replace("x: 1.5, y: 0.0, radius", "x: 9.0, y: 0.0, radius")
        .encode(),
        "unreachable.yaml": (VALID + "obstacles:\n  - {shape: box, center: [0.0, 0.0], "
                                     "size: [0.3, 3.0, 0.4], yaw: 0}\n").encode(),
        "points.csv": b"obstacle,danger,free,target\n0,0,abc,0\n",
        "cr.csv": b"obstacle,danger,free,target\n0,0\r,1,0\n",
    }
    for name, data in made.items():
        (tmp / name).write_bytes(data)
    return {name: tmp / name for name in made}


CASES = [
    # fuzzyrules
    (["fuzzyrules"], 2, "the following arguments are required"),
    (["fuzzyrules", "eval"], 2, "the following arguments are required: PATH"),
    (["fuzzyrules", "eval", "{missing}"], 1, "FR000 no such file"),
    (["fuzzyrules", "eval", "{tmp}"], 1, "FR000 is a directory"),
    (["fuzzyrules", "eval", "{empty.rules}", "x=1"], 1, "FR502 unknown input 'x'"),
    (["fuzzyrules", "eval", "{binary.rules}"], 1, "FR000 binary file"),
    (["fuzzyrules", "eval", "{latin1.rules}"], 1, "FR004 not UTF-8 text"),
    (["fuzzyrules", "eval", "{broken.rules}", "x=1"], 1, "FR201 triangle(a, b, c) takes 3"),
    (["fuzzyrules", "eval", REWARD, "obstacle"], 2, "expected NAME=VALUE"),
    (["fuzzyrules", "eval", REWARD, "obstacle=nan", "danger=0", "free=1", "target=0"], 1,
     "FR503 input 'obstacle' is NaN"),
    (["fuzzyrules", "eval", REWARD, "obstacle=inf", "danger=0", "free=1", "target=0"], 1,
     "FR503 input 'obstacle' is inf"),
    (["fuzzyrules", "eval", REWARD, "--csv", "{points.csv}"], 1, "expected a number"),
    (["fuzzyrules", "eval", REWARD, "--frobnicate"], 2, "unrecognized arguments"),
    (["fuzzyrules", "eval", REWARD, "--csv", "{cr.csv}"], 1,
     "cr.csv:2: not valid CSV: new-line character seen in unquoted field"),
    (["fuzzyrules", "eval", REWARD, "free=1", "free=0"], 2,
     "fuzzyrules eval: error: input 'free' is given more than once"),
    (["fuzzyrules", "eval", "/dev/zero"], 1,
     "/dev/zero:1:1: FR000 not a regular file (a device, FIFO or socket)"),
    (["fuzzyrules", "eval", "{fifo}"], 1, "FR000 not a regular file"),
    (["fuzzyrules", "lint", "{missing}"], 1, "missing.rules:1:1: FR000 no such file"),
    (["fuzzyrules", "check", "{missing}"], 1, "missing.rules:1:1: FR000 no such file"),
    (["fuzzyrules", "fmt", "{missing}"], 1, "missing.rules:1:1: FR000 no such file"),
    (["fuzzyrules", "fmt", "{fifo}"], 1, "FR000 not a regular file"),
    (["fuzzyrules", "convert", "{missing}", "{out}.fll"], 1,
     "missing.rules:1:1: FR000 no such file"),
    (["fuzzyrules", "convert", REWARD, REWARD], 2, "IN and OUT are the same file"),
    (["fuzzyrules", "convert", REWARD, "{points.csv}", "--to", "fll"], 2,
     "points.csv exists: give --force to overwrite it"),
    (["fuzzyrules", "lint", "{binary.rules}"], 1, "FR000"),
    # robot-nav
    (["robot-nav"], 2, "the following arguments are required"),
    (["robot-nav", "run", "{missing}", "--out", "{out}"], 1, "No such file"),
    (["robot-nav", "run", FIG06, "--out", "{out}", "--planner", "teleport"], 2,
     "invalid choice: 'teleport'"),
    (["robot-nav", "run", FIG06, "--out", "{out}", "--resolution", "100x100"], 2,
     "invalid choice: '100x100'"),
    (["robot-nav", "run", FIG06, "--out", "{out}", "--rulebase", "reward={binary.rules}"], 1,
     "FR000 binary file"),
    (["robot-nav", "run", "{bad.yaml}", "--out", "{out}"], 1, "bad.yaml"),
    (["robot-nav", "run", "{unknown-key.yaml}", "--out", "{out}"], 1, "colour: unknown key"),
    (["robot-nav", "run", "{wrong-type.yaml}", "--out", "{out}"], 1, "goal.radius"),
    (["robot-nav", "run", "{start-in-obstacle.yaml}", "--out", "{out}"], 1, "start"),
    (["robot-nav", "run", "{goal-outside.yaml}", "--out", "{out}"], 1, "goal"),
    (["robot-nav", "run", "{unreachable.yaml}", "--out", "{out}"], 1, "cannot be reached"),
    (["robot-nav", "bench", "{nothing}", "--planner", "mdp", "--out", "{out}"], 2,
     "no *.yaml scenarios"),
    (["robot-nav", "generate", "--seed", "x", "--count", "1", "--out", "{out}"], 2,
     "argument --seed: expected an integer, found 'x'"),
    (["robot-nav", "generate", "--seed", "1", "--count", "0", "--out", "{out}"], 2,
     "argument --count: expected an integer >= 1, found 0"),
    (["robot-nav", "run", FIG06, "--out", "{out}", "--image-sigma", "nan"], 2,
     "argument --image-sigma: expected a number >= 0, found 'nan'"),
    (["robot-nav", "run", FIG06, "--out", "{out}", "--salt-pepper", "1.5"], 2,
     "argument --salt-pepper: expected a number in [0, 1], found '1.5'"),
    (["robot-nav", "run", FIG06, "--out", "{out}", "--brightness", "0"], 2,
     "argument --brightness: expected a number > 0, found '0'"),
    (["robot-nav", "run", FIG06, "--out", "{out}", "--odometry-drift", "inf"], 2,
     "argument --odometry-drift: expected a finite number, found 'inf'"),
    (["robot-nav", "run", FIG06, "--out", "{out}", "--max-steps", "-3"], 2,
     "argument --max-steps: expected an integer >= 1, found -3"),
    (["robot-nav", "bench", "--generate", "1:2", "--planner", "mdp", "--out", "{out}",
      "--workers", "0"], 2, "argument --workers: expected an integer >= 1, found 0"),
]


@pytest.mark.parametrize(("argv", "code", "message"), CASES,
                         ids=[f"{c[0][0]}-{k}" for k, c in enumerate(CASES)])
def test_bad_input_gets_one_clear_message(tmp_path: Path, argv: list[str], code: int,
                                          message: str) -> None:
    paths = {k: str(v) for k, v in files(tmp_path).items()}
    (tmp_path / "nothing").mkdir()
    if hasattr(os, "mkfifo"):
        os.mkfifo(tmp_path / "fifo")
    paths.update(missing=str(tmp_path / "missing.rules"), tmp=str(tmp_path),
                 out=str(tmp_path / "out"), nothing=str(tmp_path / "nothing"),
                 fifo=str(tmp_path / "fifo"))
    command = [str(BIN / argv[0]),
               *(re.sub(r"\{([^}]+)\}", lambda m: paths[m.group(1)], a) for a in argv[1:])]
    result = subprocess.run(command, capture_output=True, text=True, check=False, timeout=120)
    assert result.returncode == code, result.stderr
    assert message in result.stderr + result.stdout
    assert "Traceback" not in result.stderr + result.stdout


def test_an_unexpected_error_is_one_line_without_a_traceback() -> None:
    """A bug in a handler, planted in the console script's process."""
    planted = ("import sys; import fuzzyrules.cli.evaluate as e; "
               "e._eval = lambda args: 1 / 0.0; from fuzzyrules.cli import run; "
               "sys.argv = ['fuzzyrules', 'eval', 'x.rules']; run()")
    result = subprocess.run([sys.executable, "-c", planted], capture_output=True, text=True,
                            check=False, timeout=120)
    assert (result.returncode, result.stdout, result.stderr) == (
        1, "", "fuzzyrules eval: internal error: ZeroDivisionError: float division by zero "
               "(please report this with the input that caused it)\n")


def test_a_reader_that_leaves_early_ends_the_output_quietly(tmp_path: Path) -> None:
    """``fuzzyrules eval ... --csv big.csv | head -1``: exit 141 (SIGPIPE's), nothing on stderr."""
    rows = "\n".join(f"0,0,{k / 40000},0" for k in range(40000))
    (tmp_path / "big.csv").write_text("obstacle,danger,free,target\n" + rows + "\n")
    with subprocess.Popen([str(BIN / "fuzzyrules"), "eval", REWARD, "--csv",
                           str(tmp_path / "big.csv")], stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE) as process:
        assert process.stdout is not None and process.stderr is not None
        assert process.stdout.readline().startswith(b"obstacle,danger,free,target")
        process.stdout.close()
        error = process.stderr.read()
        assert (process.wait(timeout=120), error) == (141, b"")
