"""What the subcommands share: exit codes, the usage and file errors, and the coverage options'
bounds."""

from __future__ import annotations

import argparse

EXIT_OK, EXIT_FAILED, EXIT_USAGE = 0, 1, 2


class UsageError(Exception):
    """A command line that cannot be acted on (exit 2)."""


class FileError(Exception):
    """A file that cannot be read or written (exit 1, like any bad input): ``path: error: ...``."""

    def __init__(self, path: str, message: str) -> None:
        self.path, self.message = path, message
        super().__init__(f"{path}: error: {message}")

    def __reduce__(self) -> tuple[type[FileError], tuple[str, str]]:
        return type(self), (self.path, self.message)


def check_coverage_options(args: argparse.Namespace) -> None:
    """Refuse a --coverage-threshold or --samples (of lint and check) out of range."""
    if not 0.0 <= args.coverage_threshold <= 1.0:
        raise UsageError(f"--coverage-threshold must lie in [0, 1], found "
                         f"{args.coverage_threshold:g}")
    if not 1 <= args.samples <= 1_000_000:
        raise UsageError(f"--samples must lie in [1, 1000000], found {args.samples}")
