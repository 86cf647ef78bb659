"""Rule files as pytest test modules: one item per lint error, ``expect`` line and output,
named after its line (``tip.rules::line 12``; names hold no dots, which pytest would show as
``::``).

An item fails with one line, ``tip.rules:12: expect 0 <= tip <= 30 failed at service=10,
food=0: tip = 31 > 30``: hypothesis searches the claim first (its shrunk counterexample is
the one shown), then the sampled check `fuzzyrules check` runs, so an item never passes what
check fails. `fuzzyrules.pytest_plugin` decides which files are collected.
"""

from __future__ import annotations

import functools
import os
from collections.abc import Iterator
from typing import Any

import pytest
from hypothesis import settings

from .. import formats
from .. import model as m
from ..analysis.claims import Counterexample, is_pointwise
from ..analysis.coverage import DEFAULT_THRESHOLD, Coverage, coverage_by_output, point_text
from ..analysis.expectations import check_claim, coverage_floor, expected_coverage, operand_values
from ..errors import Diagnostic, RuleBaseError, Severity
from ..language.parse import parse
from ..language.printer import format_expectation
from ..lint.linter import LintOptions, lint_text, suppressed
from ..loading import read_text
from ..rule_base import RuleBase
from .search import search_coverage, search_monotone, search_pointwise

__all__ = ["ClaimFailed", "RulesFile"]


class ClaimFailed(Exception):
    """An item's failure: its one-line message is the whole report."""


class RulesFile(pytest.File):
    """A ``.rules`` file: lint errors if it has any, else its claims and outputs."""

    def collect(self) -> Iterator[pytest.Item]:
        shown = _shown_path(self.path, self.config)
        try:
            text = read_text(str(self.path))
        except RuleBaseError as exc:  # too large, not UTF-8: an item says so
            text, found = "", list(exc.diagnostics)
        else:
            found = lint_text(text, shown, LintOptions())
        errors = [d for d in found if d.severity is Severity.ERROR]
        for d in errors:
            yield LintItem.from_parent(self, name=f"line {d.line}: {d.code}", diagnostic=d,
                                       source=text)
        if errors:
            return
        try:
            rb = formats.reads(text, shown)
        except RuleBaseError:  # a load error lint let through cannot happen; be safe anyway
            return
        file = _File(rb, _search_settings(self.config))
        for claim in rb.expectations:
            yield ClaimItem.from_parent(self, name=f"line {claim.span.line}", file=file,
                                        claim=claim)
        for name in file.coverage:
            output = rb.output(name)
            yield CoverageItem.from_parent(self, name=f"line {output.span.line}: coverage of "
                                           f"{name}", file=file, output=output)


class _File:
    """What the items of one file share: the rule base, its coverage measured once."""

    def __init__(self, rb: RuleBase, options: settings) -> None:
        self.rb = rb
        self.options = options
        self.doc = parse(rb.source or "", rb.path)

    @functools.cached_property
    def coverage(self) -> dict[str, Coverage]:
        return coverage_by_output(self.rb)

    def key(self, line: int, what: str) -> str:
        return f"fuzzyrules:{self.rb.path}:{line}:{what}"


class _Item(pytest.Item):
    def repr_failure(self, excinfo: pytest.ExceptionInfo[BaseException],
                     style: Any = None) -> str:
        if isinstance(excinfo.value, ClaimFailed):
            return str(excinfo.value)
        return str(super().repr_failure(excinfo, style))


class LintItem(_Item):
    def __init__(self, *, diagnostic: Diagnostic, source: str, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.diagnostic = diagnostic
        self.source = source

    def runtest(self) -> None:
        raise ClaimFailed(str(RuleBaseError([self.diagnostic], self.source).render(
            self.source)))

    def reportinfo(self) -> tuple[Any, int, str]:
        return self.path, self.diagnostic.line - 1, self.name


class ClaimItem(_Item):
    """One ``expect`` line."""

    def __init__(self, *, file: _File, claim: m.Claim, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.file = file
        self.claim = claim

    def runtest(self) -> None:
        f, claim = self.file, self.claim
        found = self._search()
        if found is None:
            found = check_claim(f.rb, claim, coverage=f.coverage).counterexample
        if found is not None:
            raise ClaimFailed(_failure(f.rb.path, claim.span.line, format_expectation(claim),
                                       found))

    def _search(self) -> Counterexample | None:
        f, claim = self.file, self.claim
        key = f.key(claim.span.line, "claim")
        if isinstance(claim, m.Monotonic):
            return search_monotone(f.rb, claim, f.options, key)
        floor = coverage_floor(f.rb, claim)
        if floor is not None:
            return search_coverage(f.rb, tuple(f.coverage), *floor, f.options, key)
        if is_pointwise(claim, tuple(o.name for o in f.rb.outputs)):
            fixed = operand_values(f.rb, coverage=f.coverage)
            return search_pointwise(f.rb, claim, fixed, f.options, key)
        return None  # every input given: nothing to search

    def reportinfo(self) -> tuple[Any, int, str]:
        return self.path, self.claim.span.line - 1, self.name


class CoverageItem(_Item):
    """One output's coverage: the file's ``expect coverage >= t``, else lint's threshold."""

    def __init__(self, *, file: _File, output: m.OutputVariable, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.file = file
        self.output = output

    def runtest(self) -> None:
        f, line, name = self.file, self.output.span.line, self.output.name
        if suppressed(f.doc, line, "FR310"):
            pytest.skip("coverage gap by design ('# noqa: FR310')")
        stated = expected_coverage(f.rb)
        threshold = stated if stated is not None else DEFAULT_THRESHOLD
        found = search_coverage(f.rb, (name,), threshold, False, f.options,
                                f.key(line, "coverage"))
        worst = f.coverage[name]
        if found is None and worst.below(threshold):
            found = Counterexample(point_text(f.rb, worst.point), f"the strongest rule for "
                                   f"'{name}' fires at only {worst.minimum:.3g}, below "
                                   f"{threshold:g}")
        if found is not None:
            whose = "the file's own threshold" if stated is not None else "the lint threshold"
            raise ClaimFailed(_failure(f.rb.path, line, f"coverage of '{name}' >= {threshold:g} "
                                                        f"({whose})", found))

    def reportinfo(self) -> tuple[Any, int, str]:
        return self.path, self.output.span.line - 1, self.name


def _failure(path: str, line: int, what: str, found: Counterexample) -> str:
    at = f" at {found.where}" if found.where else ""
    return f"{path}:{line}: {what} failed{at}: {found.detail}"


def _shown_path(path: Any, config: pytest.Config) -> str:
    """The file relative to where pytest was started, if it lies below it."""
    relative = os.path.relpath(path, config.invocation_params.dir)
    return str(path) if relative.startswith("..") else relative


def _search_settings(config: pytest.Config) -> settings:
    """The loaded hypothesis profile, with no deadline; derandomized, with no example
    database, when the environment says CI, so every CI run searches the same points."""
    base = settings()
    chosen = config.getini("fuzzyrules_max_examples")
    ci = bool(os.environ.get("CI"))
    return settings(base, deadline=None,
                    max_examples=int(chosen) if chosen else base.max_examples,
                    derandomize=base.derandomize or ci,
                    database=None if ci else base.database)
