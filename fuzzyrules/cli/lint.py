"""``fuzzyrules lint``: diagnostics for rule files, as text, JSON or SARIF.

Findings go to stdout; usage errors and the text format's summary go to stderr. Exit 0 when
nothing is found, 1 when something is, 2 on a usage error.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
from collections import Counter
from pathlib import Path, PurePath
from typing import Any
from urllib.parse import quote

from .. import __version__
from ..analysis.coverage import DEFAULT_SAMPLES, DEFAULT_THRESHOLD
from ..codes import CODES
from ..errors import Diagnostic, Severity, render
from ..lint.linter import LintOptions, Report, code_severity, lint_file, lint_text, rule_files
from ..lint.registry import CHECKS
from .common import EXIT_FAILED, EXIT_OK, UsageError, check_coverage_options
from .sources import STDIN, read_source

__all__ = ["register"]

_SARIF_LEVELS = {Severity.ERROR: "error", Severity.WARNING: "warning", Severity.INFO: "note"}
_LINT_CODES = tuple(c for c in CODES.values() if c.when in ("load", "lint"))


def register(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    lint = commands.add_parser(
        "lint", help="check rule files for mistakes, redundancy and coverage gaps",
        description="Report load errors, unused declarations, duplicate, conflicting and "
                    "subsumed rules, coverage gaps and poorly covering terms. Codes are listed "
                    "in docs/lint-codes.md; '# noqa: CODE' on a line suppresses them there.")
    lint.add_argument("paths", metavar="PATH", nargs="+",
                      help="rule file (.rules, .fll, .fcl or .fis), folder searched for "
                           "*.rules files, or '-' for stdin")
    lint.add_argument("--format", choices=("text", "json", "sarif"), default="text")
    lint.add_argument("--select", metavar="CODES", action="append", default=[],
                      help="report only these codes or prefixes, comma-separated (FR3 = FR3xx)")
    lint.add_argument("--ignore", metavar="CODES", action="append", default=[],
                      help="do not report these codes or prefixes, comma-separated")
    lint.add_argument("--coverage-threshold", metavar="T", type=float, default=DEFAULT_THRESHOLD,
                      help="FR310 below this activation, unless a file states 'expect coverage "
                           f">= t' (default {DEFAULT_THRESHOLD:g})")
    lint.add_argument("--samples", metavar="N", type=int, default=DEFAULT_SAMPLES,
                      help=f"domain points sampled for FR310, twice over: on a grid and at "
                           f"random (default {DEFAULT_SAMPLES})")
    lint.add_argument("--epsilon", metavar="E", type=float, default=LintOptions.epsilon,
                      help="FR311 where no term reaches this degree (default "
                           f"{LintOptions.epsilon:g})")
    lint.add_argument("--no-source", action="store_true",
                      help="text format: leave out the source line and caret")
    lint.set_defaults(handler=_lint)


def _prefixes(values: list[str], flag: str) -> tuple[str, ...]:
    prefixes = tuple(p.strip().upper() for v in values for p in v.split(",") if p.strip())
    for prefix in prefixes:
        if not any(c.code.startswith(prefix) for c in _LINT_CODES):
            raise UsageError(f"{flag}: no lint code starts with '{prefix}'")
    return prefixes


def _options(args: argparse.Namespace) -> LintOptions:
    check_coverage_options(args)
    if not 0.0 < args.epsilon <= 1.0:
        raise UsageError(f"--epsilon must lie in (0, 1], found {args.epsilon:g}")
    return LintOptions(coverage_threshold=args.coverage_threshold, samples=args.samples,
                       epsilon=args.epsilon, select=_prefixes(args.select, "--select"),
                       ignore=_prefixes(args.ignore, "--ignore"))


def _lint(args: argparse.Namespace) -> int:
    options = _options(args)
    files = rule_files(args.paths)
    if not files:
        print("fuzzyrules lint: no *.rules files found", file=args.stderr)
        return EXIT_OK
    reports = [_report(path, options) for path in files]
    found = [d for r in reports for d in r.diagnostics]
    if args.format == "json":
        json.dump(_json(reports), args.stdout, indent=2)
        args.stdout.write("\n")
    elif args.format == "sarif":
        json.dump(_sarif(found), args.stdout, indent=2)
        args.stdout.write("\n")
    else:
        for report in reports:
            for d in report.diagnostics:
                print(render(d, report.source, context=not args.no_source), file=args.stdout)
        if found:
            flagged = sum(1 for r in reports if r.diagnostics)
            print(f"Found {_count(len(found), 'problem')} in {flagged} of "
                  f"{_count(len(reports), 'file')}.", file=args.stderr)
    return EXIT_FAILED if found else EXIT_OK


def _report(path: str, options: LintOptions) -> Report:
    if path != "-":
        return lint_file(path, options)
    _, text = read_source(path)
    return Report(STDIN, text, tuple(lint_text(text, STDIN, options)))


def _count(n: int, noun: str) -> str:
    return f"{n} {noun}{'' if n == 1 else 's'}"


def _diagnostic_json(d: Diagnostic) -> dict[str, Any]:
    fields = {f.name: getattr(d, f.name) for f in dataclasses.fields(d)}
    return {**fields, "severity": d.severity.value}


def _json(reports: list[Report]) -> dict[str, Any]:
    found = [d for r in reports for d in r.diagnostics]
    return {
        "version": 1,
        "diagnostics": [_diagnostic_json(d) for d in found],
        "summary": {
            "files": len(reports),
            "files_with_diagnostics": sum(1 for r in reports if r.diagnostics),
            "diagnostics": len(found),
            "by_severity": dict(Counter(d.severity.value for d in found)),
            "by_code": dict(sorted(Counter(d.code for d in found).items())),
        },
    }


def _uri(path: str) -> str:
    if os.path.isabs(path):
        return Path(path).as_uri()
    return quote(PurePath(path).as_posix())


def _sarif(found: list[Diagnostic]) -> dict[str, Any]:
    """A SARIF 2.1.0 log: one run, a rule per load or lint code, a result per diagnostic."""
    index = {c.code: i for i, c in enumerate(_LINT_CODES)}
    rules = [{
        "id": c.code,
        "name": c.name,
        "shortDescription": {"text": c.summary},
        "fullDescription": {"text": CHECKS[c.code].doc.split("\n\n")[0].replace("\n", " ")
                            if c.code in CHECKS else c.summary},
        "defaultConfiguration": {"level": _SARIF_LEVELS[code_severity(c.code)]},
    } for c in _LINT_CODES]
    results = [{
        "ruleId": d.code,
        "ruleIndex": index[d.code],
        "level": _SARIF_LEVELS[d.severity],
        "message": {"text": d.message},
        "locations": [{"physicalLocation": {
            "artifactLocation": {"uri": _uri(d.path)},
            "region": {"startLine": d.line, "startColumn": d.column, "endLine": d.end_line,
                       "endColumn": d.end_column},
        }}],
    } for d in found]
    return {
        "$schema": "https://json.schemastore.org/sarif-2.1.0.json",
        "version": "2.1.0",
        "runs": [{"tool": {"driver": {"name": "fuzzyrules", "version": __version__,
                                      "rules": rules}},
                  "columnKind": "unicodeCodePoints", "results": results}],
    }
