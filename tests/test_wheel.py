"""The built wheel works outside the repository: its rule bases, vision settings and scenarios
are package data, found through importlib.resources, never through the checkout."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
FIND = "import importlib.resources as r; print(r.files({!r}).joinpath({!r}))"


def _run(*argv: str | Path, cwd: Path, timeout: float = 900) -> subprocess.CompletedProcess[str]:
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    return subprocess.run([str(a) for a in argv], cwd=cwd, env=env, capture_output=True,
                          text=True, timeout=timeout, check=False)


def _ok(result: subprocess.CompletedProcess[str]) -> str:
    assert result.returncode == 0, f"{result.args}:\n{result.stdout}\n{result.stderr}"
    return result.stdout.strip()


@pytest.mark.slow
def test_an_installed_wheel_lints_its_rule_bases_and_runs_a_scenario(tmp_path: Path) -> None:
    work = tmp_path / "work"
    work.mkdir()
    _ok(_run(sys.executable, "-m", "pip", "wheel", ROOT, "--no-deps", "--quiet",
             "-w", tmp_path / "wheel", cwd=work))
    [wheel] = (tmp_path / "wheel").glob("*.whl")
    _ok(_run(sys.executable, "-m", "venv", tmp_path / "venv", cwd=work))
    bin_dir = tmp_path / "venv" / "bin"
    _ok(_run(bin_dir / "python", "-m", "pip", "install", "--quiet", f"{wheel}[sim]", cwd=work))

    rulebases = Path(_ok(_run(bin_dir / "python", "-c", FIND.format("robot.rulebases", ""),
                              cwd=work)))
    assert ROOT not in rulebases.parents  # the installed copy, not the checkout's
    assert sorted(p.name for p in rulebases.glob("*.rules")) == sorted(
        p.name for p in (ROOT / "robot" / "rulebases").glob("*.rules"))
    _ok(_run(bin_dir / "fuzzyrules", "lint", rulebases, cwd=work))

    scenario = _ok(_run(bin_dir / "python", "-c", FIND.format("robot", "scenarios/fig06.yaml"),
                        cwd=work))
    out = work / "out"
    _ok(_run(bin_dir / "robot-nav", "run", scenario, "--planner", "fuzzy-mdp", "--preset",
             "paper", "--out", out, cwd=work))
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["preset"] == "paper" and metrics["planner_config"]["max_turn"] is None
