"""What the subcommands share: exit codes, the usage error, the paths they are given and the
coverage options' bounds."""

from __future__ import annotations

import argparse
import os
from collections.abc import Sequence

from ..lint.linter import rule_files

EXIT_OK, EXIT_FAILED, EXIT_USAGE = 0, 1, 2


class UsageError(Exception):
    """A command line that cannot be acted on (exit 2)."""


def check_coverage_options(args: argparse.Namespace) -> None:
    """Refuse a --coverage-threshold or --samples (of lint and check) out of range."""
    if not 0.0 <= args.coverage_threshold <= 1.0:
        raise UsageError(f"--coverage-threshold must lie in [0, 1], found "
                         f"{args.coverage_threshold:g}")
    if not 1 <= args.samples <= 1_000_000:
        raise UsageError(f"--samples must lie in [1, 1000000], found {args.samples}")


def existing_rule_files(paths: Sequence[str]) -> list[str]:
    """The rule files named by ``paths`` (folders searched); a path that does not exist is a
    usage error naming every such path."""
    missing = [p for p in paths if not os.path.exists(p)]
    if missing:
        raise UsageError(f"no such file or folder: {', '.join(missing)}")
    return rule_files(paths)
