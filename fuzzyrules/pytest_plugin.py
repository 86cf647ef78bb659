"""The pytest plugin: rule files as tests, when asked for.

Registered through the ``pytest11`` entry point, so it is loaded wherever fuzzyrules is
installed; it does nothing unless asked: ``pytest --fuzzyrules`` collects every ``.rules``
file pytest walks, and the ini option ``fuzzyrules_paths`` names files and folders that are
collected on every run (and added to a run given no paths). Only then is
`fuzzyrules.testing.collect`, and with it hypothesis, imported, so pytest runs where the
``testing`` extra is not installed.
"""

from __future__ import annotations

from pathlib import Path

import pytest

__all__ = ["pytest_addoption", "pytest_collect_file", "pytest_configure"]


def pytest_addoption(parser: pytest.Parser) -> None:
    group = parser.getgroup("fuzzyrules")
    group.addoption("--fuzzyrules", action="store_true",
                    help="collect every *.rules file as tests: its lint errors, each expect "
                         "line and each output's coverage, searched with hypothesis")
    parser.addini("fuzzyrules_paths", type="paths", default=[],
                  help="rule files and folders to collect as tests on every run")
    parser.addini("fuzzyrules_max_examples", default="",
                  help="hypothesis examples per claim (default: the loaded profile's)")


def pytest_configure(config: pytest.Config) -> None:
    """A run given no paths also collects ``fuzzyrules_paths`` that its paths do not hold.
    (pytest before 7.4 cannot say whether paths were given: there the ini paths are not added,
    and the plugin, loaded in every session of such a pytest, stays out of its way.)"""
    sources = getattr(pytest.Config, "ArgsSource", None)
    if sources is None or config.args_source is sources.ARGS:
        return
    given = [Path(a).resolve() for a in config.args]
    for path in _listed(config):
        if not any(path == g or g in path.parents for g in given):
            config.args.append(str(path))


def pytest_collect_file(file_path: Path, parent: pytest.Collector) -> pytest.Collector | None:
    if file_path.suffix != ".rules":
        return None
    config = parent.config
    wanted = config.getoption("fuzzyrules") or any(
        file_path == p or p in file_path.parents for p in _listed(config))
    if not wanted:
        return None
    from .testing.collect import RulesFile  # hypothesis only when rule files are collected

    return RulesFile.from_parent(parent, path=file_path)


def _listed(config: pytest.Config) -> list[Path]:
    return [Path(p).resolve() for p in config.getini("fuzzyrules_paths")]
