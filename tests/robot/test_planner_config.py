"""The MDP family's configuration: presets as files, one clear error for a bad file, the
`planners` listing, and metrics.json recording what ran."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import pytest

from robot.cli import main
from robot.core.yaml_keys import SettingsError, loads_settings
from robot.planners import FAMILY, make_planner
from robot.planners.config import PRESET_DIR, ConfigError, MDPConfig, load_config, preset
from robot.planners.mdp import MDPPlanner

ROOT = Path(__file__).resolve().parents[2]
FIG06 = str(ROOT / "robot" / "scenarios" / "fig06.yaml")
KNOBS = [f.name for f in dataclasses.fields(MDPConfig)]


def test_the_dataclass_defaults_are_the_default_preset() -> None:
    assert preset("default") == MDPConfig()


@pytest.mark.parametrize("name", sorted(p.stem for p in PRESET_DIR.glob("*.yaml")))
def test_every_preset_sets_every_knob(name: str) -> None:
    # a new knob must be decided for each preset, so an ablation never inherits one silently
    written = loads_settings((PRESET_DIR / f"{name}.yaml").read_text())
    assert list(written) == KNOBS


def test_the_paper_preset_turns_every_addition_off() -> None:
    paper = preset("paper")
    assert (paper.subtarget_search, paper.stalled_horizon, paper.guard_steps,
            paper.memory_frames) \
        == (0, 0, 0, 0)
    assert not (paper.virtual_target or paper.split_modes or paper.careful)
    assert paper.max_turn is None and paper.step_limit is None
    assert (paper.reward, paper.heading, paper.action) == ("reward.rules", "heading.rules",
                                                          "heading")


def test_the_planner_names_stand_for_presets() -> None:
    for name, preset_name in FAMILY.items():
        planner = make_planner(name)
        assert isinstance(planner, MDPPlanner) and planner.name == name
        assert planner.config == preset(preset_name)


def test_a_file_overrides_only_the_knobs_it_names(tmp_path: Path) -> None:
    path = tmp_path / "mine.yaml"
    path.write_text("# fewer additions\nguard_steps: 0\nmax_turn: 0.5\n")
    config = load_config(path, preset("default"))
    assert config == dataclasses.replace(MDPConfig(), guard_steps=0, max_turn=0.5)


@pytest.mark.parametrize(("text", "message"), [
    ("max_turn: 0.3\ngard_steps: 2\n", ":2: unknown key 'gard_steps' (did you mean "
                                        "'guard_steps'?)"),
    ("\n\nsplit_modes: 1\n", ":3: split_modes: expected true or false, found 1"),
    ("memory_frames: -1\n", ":1: memory_frames: expected an integer >= 0, found -1"),
    ("action: straight\n", ":1: action: expected one of heading, near-cells, found 'straight'"),
    ("gamma: .inf\n", ":1: gamma: expected a number in [0, 1], found inf"),
    ("max_turn: 0.3\nmax_turn: 0.2\n", ":2: 'max_turn' given twice (first on line 1)"),
    ("- max_turn\n", ":1: expected a mapping of settings (key: value lines)"),
    ("max_turn: [0.3\n", ":2: invalid YAML"),
    ("sweeps: " + "1" * 5000 + "\n", ":1: invalid YAML: a number of 5000 characters (at most "
                                     "100)"),  # int() itself would refuse it with a ValueError
    ("cap: " + "[" * 40 + "]" * 40 + "\n", ":1: invalid YAML: nested more than 32 levels deep"),
])
def test_a_bad_file_is_one_error_at_its_line(tmp_path: Path, text: str, message: str) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    with pytest.raises(SettingsError) as caught:  # ConfigError is one
        load_config(path)
    assert str(caught.value).startswith(f"{path}{message}")


def test_the_command_line_refuses_a_bad_configuration_before_any_episode(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text("max_turn: fast\n")
    out = tmp_path / "out"
    assert main(["run", FIG06, "--planner-config", str(path), "--out", str(out)]) == 1
    assert capsys.readouterr().err == (f"robot-nav run: {path}:1: max_turn: expected an angle "
                                       "in rad > 0 or null, found 'fast'\n")
    assert not out.exists()


@pytest.mark.parametrize(("argv", "message"), [
    (["--preset", "fast"], "argument --preset: invalid choice: 'fast'"),
    (["--planner", "bug2", "--preset", "paper"],
     "--preset and --planner-config set the MDP planners (mdp, mdp-linear, fuzzy-mdp); none "
     "of them is chosen"),
])
def test_an_unknown_preset_or_one_for_no_mdp_planner_is_a_usage_error(
        tmp_path: Path, argv: list[str], message: str,
        capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["run", FIG06, "--out", str(tmp_path / "out"), *argv]) == 2
    assert message in capsys.readouterr().err


def test_unknown_presets_are_refused_by_name() -> None:
    with pytest.raises(ConfigError, match="unknown preset 'fast'; the presets are default, "):
        preset("fast")


def test_planners_lists_planners_presets_and_every_knob_with_its_default(
        capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["planners"]) == 0
    listing = capsys.readouterr().out
    assert "  fuzzy-mdp  (MDP family, preset default)" in listing
    for name in ("paper", "default", "mdp", "mdp-linear"):
        assert f"\n  {name}" in listing
    for name in KNOBS:
        default = getattr(MDPConfig(), name)
        shown = "null" if default is None else str(default).lower() \
            if isinstance(default, bool) else str(default)
        assert f"\n  {name} = {shown}: " in listing


def test_metrics_record_the_preset_and_the_whole_configuration(tmp_path: Path) -> None:
    knobs = tmp_path / "knobs.yaml"
    knobs.write_text("max_turn: 0.5\n")
    out = tmp_path / "out"
    assert main(["run", FIG06, "--preset", "paper", "--planner-config", str(knobs),
                 "--out", str(out)]) == 0
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["preset"] == "paper" and metrics["planner_config_file"] == str(knobs)
    assert metrics["planner_config"] == {**preset("paper").as_dict(), "max_turn": 0.5}
