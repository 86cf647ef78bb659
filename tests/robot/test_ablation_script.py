"""bench/ablation.py without running the experiment: its arguments, the configuration files
it writes (each one change from its preset, and loadable as `--planner-config`), the bench
command lines and the table numbers from results.csv rows."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path
from types import ModuleType
from typing import Any

import pytest

from robot.planners.config import load_config, preset

SCRIPT = Path(__file__).resolve().parents[2] / "bench" / "ablation.py"


@pytest.fixture(scope="module")
def ablation() -> ModuleType:
    spec = importlib.util.spec_from_file_location("bench_ablation", SCRIPT)
    assert spec and spec.loader
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up
    spec.loader.exec_module(module)
    return module


def test_defaults_fit_the_budget_and_use_an_untuned_seed(ablation: ModuleType) -> None:
    args = ablation.parse_args(["--out", "x"])
    assert (args.rooms, args.variants, args.workers) == (20, 2, 2)
    assert args.seed not in (1, 2, 3)  # tuning seeds and the earlier held-out one


@pytest.mark.parametrize("argv", [["--rooms", "0"], ["--seed", "-1"], ["--only", "nope"], []])
def test_bad_arguments_are_usage_errors(ablation: ModuleType, argv: list[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        ablation.parse_args([*(["--out", "x"] if argv else []), *argv])
    assert exc.value.code == 2


def test_every_addition_of_default_has_a_row(ablation: ModuleType) -> None:
    assert ablation.uncovered_knobs() == set()
    assert ablation.differing_knobs() - set(ablation.INERT)


def _changed(a: dict[str, Any], b: dict[str, Any]) -> set[str]:
    return {k for k in a if a[k] != b[k]}


def test_config_files_are_one_change_each(ablation: ModuleType, tmp_path: Path) -> None:
    found = ablation.variants()
    paths = ablation.write_configs(found, tmp_path)
    paper, ours = preset("paper").as_dict(), preset("default").as_dict()
    by_slug = {v.slug: v for v in found}
    assert len(by_slug) == len(found) == 2 + len(ablation.ADDITIONS) + len(ablation.REWARDS)
    for v in found:
        loaded = load_config(paths[v.slug], preset(v.preset)).as_dict()
        assert loaded == v.config().as_dict()
        assert load_config(paths[v.slug]).as_dict() == loaded  # every knob is in the file
    assert load_config(paths["paper"]).as_dict() == paper
    assert load_config(paths["default"]).as_dict() == ours
    for addition, knobs in ablation.ADDITIONS.items():
        config = by_slug["no-" + addition.replace(" ", "-")].config().as_dict()
        assert _changed(config, ours) == set(knobs)
        assert all(config[k] == paper[k] for k in knobs)
    for reward in ablation.REWARDS:
        config = by_slug[reward.removesuffix(".rules")].config().as_dict()
        assert _changed(config, ours) == {"reward"} and config["reward"] == reward


def test_dry_run_writes_configs_and_runs_nothing(ablation: ModuleType, tmp_path: Path,
                                                 monkeypatch: pytest.MonkeyPatch,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    def refuse(*args: object, **kwargs: object) -> None:
        raise AssertionError("a dry run started a process")

    monkeypatch.setattr(ablation.subprocess, "run", refuse)
    assert ablation.main(["--out", str(tmp_path), "--dry-run", "--only", "paper",
                          "--only", "no-lateral-guard"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) == 2 and all(line.startswith("robot-nav bench ") for line in lines)
    assert "--preset paper --planner-config" in lines[0] and "--workers 2" in lines[0]
    assert sorted(p.name for p in (tmp_path / "configs").iterdir()) == [
        "no-lateral-guard.yaml", "paper.yaml"]


def _row(name: str, reached: bool, collisions: int = 0, free: str = "3.0",
         needless: float = 0.0, error: str = "") -> dict[str, str]:
    if error:
        return {"scenario": name, "reached": "False", "collisions": "", "spl": "0.0",
                "danger_length_m": "", "needless_danger_m": "", "free_oracle_length_m": "",
                "error": error}
    return {"scenario": name, "reached": str(reached), "collisions": str(collisions),
            "spl": "0.5" if reached else "0.0", "danger_length_m": str(needless + 0.25),
            "needless_danger_m": str(needless), "free_oracle_length_m": free, "error": ""}


def test_summary_counts_success_only_passage_and_needless_danger(ablation: ModuleType) -> None:
    rows = [_row("a", True), _row("b", True, collisions=2), _row("c", True, free=""),
            _row("d", False, free=""), _row("e", True, needless=0.5),
            _row("f", False, error="TimeoutError: late")]
    s = ablation.summarise(rows)
    assert (s.episodes, s.success, s.reached, s.collisions, s.errors) == (6, 3, 4, 2, 1)
    assert (s.only_passage_reached, s.only_passage, s.needless_rooms) == (1, 2, 1)
    # a room another configuration ran shows to have no free way counts, even failed here
    assert ablation.summarise(rows, {"c", "d", "f"}).only_passage == 3
    assert s.needless_m == pytest.approx(0.1)
    assert s.spl == pytest.approx(2.0 / 6)
    assert "| 3/6 (50%) | 2 |" in ablation.table_row("x", s)
