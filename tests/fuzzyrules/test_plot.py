"""`fuzzyrules plot`: which term sets and surfaces are drawn, the surface's values and domain
mask, valid PNG files, usage errors, and matplotlib staying optional."""

from __future__ import annotations

import struct
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import fuzzyrules
from fuzzyrules.plot import default_inputs, surface, term_plots
from tests.conftest import RULEBASES, run_cli

pytest.importorskip("matplotlib")

REWARD = RULEBASES / "reward.rules"
INLINE = """\
terms s on [0, 1]:
    low = ramp(1, 0)
    high = ramp(0, 1)
terms out on [-1, 1]:
    neg = singleton(-1)
    pos = singleton(1)
input a, b on [-2, 2]:
    mid = triangle(-1, 0, 1)
input g[2, 2] : s
input k on [1, 3]:
    any_k = ramp(1, 3)
output y : weighted_average, terms out
if a is mid and g[1, 0] is high then y is pos
if k is any_k then y is neg
"""


def cli(*argv: str) -> tuple[int, str, str]:
    return run_cli("plot", *argv)


def png_size(path: Path) -> tuple[int, int]:
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and data[12:16] == b"IHDR"
    width, height = struct.unpack(">II", data[16:24])
    return width, height


# --- what is drawn -----------------------------------------------------------------------


def test_shared_sets_once_inline_terms_per_input_arrays_once() -> None:
    plots = term_plots(fuzzyrules.loads(INLINE))
    assert [(p.stem, p.users) for p in plots] == [
        ("terms-s", ("g",)), ("terms-out", ("y",)), ("input-a", ("a",)), ("input-b", ("b",)),
        ("input-k", ("k",))]


def test_default_inputs_are_the_first_two_the_output_s_rules_read() -> None:
    rb = fuzzyrules.loads(INLINE)
    assert default_inputs(rb, "y") == ("a", "g[1,0]")
    assert default_inputs(rb, "y", fixed=["a"]) == ("g[1,0]", "k")  # a fixed input is held
    everything = {v.name: 0.5 for v in rb.inputs if 0.5 in v.universe}
    with pytest.raises(ValueError, match="every input is fixed"):
        surface(rb, "y", fixed={**everything, "k": 1.0})
    heading = fuzzyrules.load(RULEBASES / "heading.rules")
    assert default_inputs(heading, "phi") == ("value[2,1]", "value[2,2]")


def test_the_reward_surface_fills_the_simplex_with_free_floor() -> None:
    rb = fuzzyrules.load(REWARD)
    s = surface(rb, "reward", resolution=5)
    assert s.inputs == ("obstacle", "danger") and s.values.shape == (5, 5)
    assert s.notes == ("free = 1 - obstacle - danger; other inputs at 0",
                       "grey: outside the declared domain")
    engine = rb.compile()
    for i, danger in enumerate(s.axes[1]):
        for j, obstacle in enumerate(s.axes[0]):
            if obstacle + danger > 1:
                assert np.isnan(s.values[i, j])
            else:
                expected = engine.evaluate(obstacle=obstacle, danger=danger, target=0.0,
                                           free=1 - obstacle - danger)["reward"]
                assert s.values[i, j] == pytest.approx(expected)


def test_fixed_inputs_and_the_low_end_of_universes_without_zero() -> None:
    rb = fuzzyrules.loads(INLINE)
    s = surface(rb, "y", ["a", "b"], {"g[1,0]": 1.0}, resolution=3)
    # k rests at 1, where any_k is 0: only the first rule can fire, where a is mid (a = 0)
    assert s.notes == ("g[1,0] = 1; other inputs at 0 or their universe's low end",
                       "grey: no rule fires")
    assert s.values[:, 1].tolist() == [1.0, 1.0, 1.0]
    assert np.isnan(s.values[:, [0, 2]]).all()
    # at k = 3 the second rule fires fully: y = -1 alone, 0 averaged with the first rule
    assert surface(rb, "y", ["a", "k"], {"g[1,0]": 1.0}, resolution=3).values[2].tolist() == \
        [-1.0, 0.0, -1.0]
    whole = {f"g[{i},{j}]": 1.0 for i in range(2) for j in range(2)}
    assert surface(rb, "y", ["a", "g[1,0]"], whole, resolution=3).notes[0] == \
        "g = 1; other inputs at 0 or their universe's low end"


def test_one_input_gives_a_curve(tmp_path: Path) -> None:
    path = tmp_path / "one.rules"
    path.write_text("input x on [0, 1]:\n    hi = ramp(0, 1)\noutput y : weighted_sum, "
                    "default 0\nif x is hi then y = 2\n", "utf-8")
    assert cli(str(path), "--out", str(tmp_path / "plots"))[0] == 0
    s = surface(fuzzyrules.load(path), "y", resolution=3)
    assert s.inputs == ("x",) and s.values.tolist() == [0.0, 1.0, 2.0]


# --- the command -------------------------------------------------------------------------


@pytest.mark.parametrize(("name", "files"), [
    ("reward", ["surface-reward.png", "terms-level.png"]),
    ("heading", ["surface-phi.png", "terms-normalised.png"]),
    ("linguistic", ["surface-fx.png", "surface-fy.png", "terms-fraction.png"]),
])
def test_plot_writes_one_png_per_term_set_and_output(name: str, files: list[str],
                                                      tmp_path: Path) -> None:
    out = tmp_path / "new" / "folder"
    code, stdout, stderr = cli(str(RULEBASES / f"{name}.rules"), "--out", str(out),
                               "--resolution", "41")
    assert (code, stdout) == (0, "")
    assert sorted(p.name for p in out.iterdir()) == files
    assert stderr == "".join(f"wrote {out / f}\n" for f in sorted(
        files, key=lambda f: (not f.startswith("terms"), f)))
    for f in files:
        width, height = png_size(out / f)
        assert 700 <= width <= 1200 and 400 <= height <= 900
        assert (out / f).stat().st_size > 10_000


def test_plot_inputs_and_fix_select_the_surface(tmp_path: Path) -> None:
    code, _, _ = cli(str(RULEBASES / "linguistic.rules"), "--out", str(tmp_path),
                     "--inputs", "obstacle[4, 1]", "target[0,4]", "--fix", "obstacle=0.1",
                     "--fix", "obstacle[4,2]=0.5", "--resolution", "11")
    assert code == 0 and png_size(tmp_path / "surface-fy.png")[0] > 700


@pytest.mark.parametrize(("argv", "message"), [
    (["--inputs", "obstacle", "danger"], "--inputs: input array 'obstacle' needs an index "
                                         "here, e.g. 'obstacle[0,0]'"),
    (["--inputs", "obstacle[0,0]", "obstacel[0,1]"], "--inputs: unknown input 'obstacel[0,1]' "
                                                     "(did you mean 'obstacle'?)"),
    (["--inputs", "obstacle[0,0]", "obstacle[0, 0]"], "--inputs: give two different inputs, "
                                                      "found 'obstacle[0,0]' twice"),
    (["--fix", "target=2"], "--fix: target[0,0] = 2 lies outside its universe [0, 1]"),
    (["--fix", "target"], "--fix: expected NAME=VALUE with a finite number, found 'target'"),
    (["--fix", "target=nan"], "--fix: expected NAME=VALUE with a finite number, found "
                              "'target=nan'"),
    (["--inputs", "obstacle[0,0]", "target[0,0]", "--fix", "target[0,0]=0.5"],
     "'target[0,0]' is both plotted (--inputs) and fixed (--fix)"),
    (["--resolution", "1"], "--resolution must lie in [2, 2000], found 1"),
])
def test_plot_usage_errors(argv: list[str], message: str, tmp_path: Path) -> None:
    code, out, err = cli(str(RULEBASES / "linguistic.rules"), "--out", str(tmp_path), *argv)
    assert (code, out) == (2, "")
    assert err.startswith(f"fuzzyrules plot: error: {message}")
    assert not list(tmp_path.iterdir())


def test_a_simplex_with_no_member_left_to_take_the_rest(tmp_path: Path) -> None:
    code, _, err = cli(str(REWARD), "--out", str(tmp_path), "--fix", "free=0", "--fix",
                       "target=0")
    assert (code, err) == (2, "fuzzyrules plot: error: simplex(obstacle, danger, free, target) "
                              "sums to one: leave one of its members neither plotted nor "
                              "fixed, to take the rest\n")
    assert not list(tmp_path.iterdir())


def test_a_bad_rule_file_is_reported_without_a_traceback(tmp_path: Path) -> None:
    bad = tmp_path / "bad.rules"
    bad.write_text("input x : nowhere\n", "utf-8")
    code, _, err = cli(str(bad), "--out", str(tmp_path / "plots"))
    assert code == 1 and err.startswith(f"{bad}:1:11: FR105 ")


def test_without_matplotlib_the_command_says_what_to_install(
        monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    monkeypatch.setattr("importlib.util.find_spec", lambda name: None)
    assert cli(str(REWARD), "--out", str(tmp_path)) == (
        2, "", "fuzzyrules plot: error: plotting needs matplotlib: pip install "
               "'fuzzyrules[plot]'\n")


def test_the_plot_modules_import_without_matplotlib() -> None:
    code = ("import sys, fuzzyrules.plot, fuzzyrules.cli; "
            "print([m for m in sys.modules if m.startswith('matplotlib')])")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            check=True)
    assert result.stdout.strip() == "[]"


def test_an_out_folder_that_cannot_be_made_is_a_bad_input_not_a_usage_error(
        tmp_path: Path) -> None:
    taken = tmp_path / "taken"
    taken.write_text("a file, not a folder")
    code, _, err = run_cli("plot", str(RULEBASES / "reward.rules"), "--out", str(taken))
    assert (code, err) == (1, f"{taken}: error: cannot write into it: File exists\n")
