"""The pytest plugin, as a user runs it: the example project in user_project/ (two rule files
and a test file using fuzzyrules.testing) under ``pytest --fuzzyrules`` in a fresh process,
found through the installed ``pytest11`` entry point (the project has no conftest), in a copy
so that nothing is written into the tree.

The tipping rule base is tip = (10 + 1.5 service + food) / 2 (its comment says why), so a
failing bound or monotonicity can be checked by hand at the point the plugin reports."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from importlib.metadata import entry_points
from pathlib import Path

import pytest

PROJECT = Path(__file__).with_name("user_project")


def _run(folder: Path, *args: str) -> subprocess.CompletedProcess[str]:
    env = {k: v for k, v in os.environ.items() if not k.startswith(("PYTEST", "HYPOTHESIS"))}
    env["CI"] = "1"  # derandomized: the same search on every run
    return subprocess.run([sys.executable, "-m", "pytest", "-p", "no:cacheprovider", "-q",
                           *args], cwd=folder, env=env, capture_output=True, text=True,
                          timeout=300, check=False)


@pytest.fixture
def project(tmp_path: Path) -> Path:
    return Path(shutil.copytree(PROJECT, tmp_path / "project"))


def _tip(service: float, food: float) -> float:
    return (10 + 1.5 * service + food) / 2


def test_the_plugin_is_registered_by_the_installed_entry_point() -> None:
    plugins = {e.name: e.value for e in entry_points(group="pytest11")}
    assert plugins.get("fuzzyrules") == "fuzzyrules.pytest_plugin"


def test_the_example_project_passes(project: Path) -> None:
    done = _run(project, "--fuzzyrules", "-vv")  # -vv and -q: one line per item
    assert done.returncode == 0, done.stdout + done.stderr
    # 5 claims and 1 output in tipping.rules, 4 and 1 in mixing.rules, 3 tests of the user's
    assert re.search(r"\b14 passed\b", done.stdout), done.stdout
    assert "tipping.rules::line 18 PASSED" in done.stdout


def test_without_the_option_no_rule_file_is_collected(project: Path) -> None:
    done = _run(project)
    assert done.returncode == 0 and re.search(r"\b3 passed\b", done.stdout), done.stdout


def test_the_ini_option_turns_it_on_for_the_files_it_lists(project: Path) -> None:
    (project / "pytest.ini").write_text("[pytest]\nfuzzyrules_paths = mixing.rules\n",
                                        encoding="utf-8")
    done = _run(project)
    assert done.returncode == 0 and re.search(r"\b8 passed\b", done.stdout), done.stdout


def test_a_broken_expectation_fails_with_the_shrunk_counterexample(project: Path) -> None:
    rules = project / "tipping.rules"
    lines = rules.read_text(encoding="utf-8").splitlines()
    rules.write_text("\n".join([*lines, "expect tip <= 15", "expect tip decreasing in food"])
                     + "\n", encoding="utf-8")
    done = _run(project, "--fuzzyrules", "tipping.rules")
    assert done.returncode == 1 and re.search(r"\b2 failed\b", done.stdout), done.stdout
    bound = re.search(r"^tipping\.rules:22: expect tip <= 15 failed at service=([0-9.]+), "
                      r"food=([0-9.]+): tip = ([0-9.]+) > 15$", done.stdout, re.MULTILINE)
    assert bound, done.stdout
    service, food, tip = map(float, bound.groups())
    assert tip == pytest.approx(_tip(service, food), abs=1e-3) and tip > 15
    # shrunk: service at its upper bound, the one edge value where the least food suffices
    assert service == 10
    falling = re.search(r"^tipping\.rules:23: expect tip decreasing in food failed at "
                        r"service=([0-9.]+), food=([0-9.]+) -> ([0-9.]+): tip = ([0-9.]+) -> "
                        r"([0-9.]+)$", done.stdout, re.MULTILINE)
    assert falling, done.stdout
    service, a, b, before, after = map(float, falling.groups())
    assert a < b and service == 0  # shrunk to the lower bound: any service shows the rise
    assert (before, after) == pytest.approx((_tip(service, a), _tip(service, b)), abs=1e-3)


def test_a_lint_error_is_an_item_at_its_line(project: Path) -> None:
    (project / "broken.rules").write_text(
        "input x on [0, 1]:\n    low = ramp(1, 0)\noutput y : weighted_average, default 0\n"
        "if x is lowe then y = 1\n", encoding="utf-8")
    done = _run(project, "--fuzzyrules", "broken.rules")
    assert done.returncode == 1, done.stdout
    assert "FAILED broken.rules::line 4: FR101" in done.stdout
    assert "broken.rules:4:9: FR101 unknown term 'lowe' of input 'x'" in done.stdout


def test_docs_testing_md_shows_the_example_project_as_it_is() -> None:
    text = (PROJECT.parents[2] / "docs" / "testing.md").read_text(encoding="utf-8")
    rules, python = re.findall(r"```(?:rules|python)\n(.*?)```", text, re.DOTALL)[:2]
    assert rules == (PROJECT / "tipping.rules").read_text(encoding="utf-8")
    assert python.split("\n", 1)[1] in (PROJECT / "test_tipping.py").read_text(encoding="utf-8")
