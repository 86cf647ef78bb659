"""``fuzzyrules fmt``: rewrite rule files in canonical form, comments kept.

Files are rewritten in place only when they change, atomically (`atomic.write_atomically`); a
symlink's target is rewritten, the link kept. ``--check`` writes nothing: it prints the files
that would change and exits 1. ``-`` formats stdin to stdout. A file that does not parse, or
cannot be read or written, is reported and left alone (exit 1).
"""

from __future__ import annotations

import argparse
import sys

from .. import formats
from ..errors import FuzzyRulesError, RuleBaseError
from ..language.formatter import format_text
from ..language.parse import MAX_SOURCE_CHARS
from ..lint.linter import rule_files
from ..loading import read_text
from .atomic import write_atomically
from .common import EXIT_FAILED, EXIT_OK, FileError, UsageError

__all__ = ["register"]


def register(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    fm = commands.add_parser(
        "fmt", help="format rule files canonically, keeping their comments",
        description="Rewrite each rule file in canonical form: one statement per line, "
                    "four-space blocks, aligned table columns, comments where they were. "
                    "Only files that change are written.")
    fm.add_argument("paths", metavar="PATH", nargs="+",
                    help="rule file, folder searched for *.rules files, or '-' for stdin")
    fm.add_argument("--check", action="store_true",
                    help="write nothing; print the files that would change and exit 1 if any")
    fm.set_defaults(handler=_fmt)


def _fmt(args: argparse.Namespace) -> int:
    if "-" in args.paths and len(args.paths) > 1:
        raise UsageError("'-' (stdin) cannot be combined with other paths")
    if args.paths == ["-"]:
        return _stdin(args)
    changed = unchanged = broken = 0
    for path in rule_files(args.paths):
        try:
            text = _read(path)
            formatted = format_text(text, path)
            if formatted == text:
                unchanged += 1
                continue
            if not args.check:
                write_atomically(path, formatted)
        except FuzzyRulesError as exc:  # a syntax error, or a result refused as unsafe
            print(exc.render() if isinstance(exc, RuleBaseError) else f"error: {exc}",
                  file=args.stderr)
            broken += 1
            continue
        except FileError as exc:
            print(exc, file=args.stderr)
            broken += 1
            continue
        changed += 1
        if args.check:
            print(path, file=args.stdout)
        else:
            print(f"reformatted {path}", file=args.stderr)
    verb = "would be reformatted" if args.check else "reformatted"
    print(f"{_files(changed)} {verb}, {_files(unchanged)} already formatted"
          + (f", {_files(broken)} could not be formatted" if broken else "") + ".",
          file=args.stderr)
    return EXIT_FAILED if broken or (args.check and changed) else EXIT_OK


def _read(path: str) -> str:
    """A rule file's text; the other formats are not formatted (there is no canonical form of
    them to keep comments in), they are refused."""
    found = formats.format_for(path)
    if found is not None and found.extension != ".rules":
        raise FileError(path, f"fmt formats the rule language only, not {found.name} "
                              f"({found.extension}); 'fuzzyrules convert' it to .rules first")
    return read_text(path)


def _stdin(args: argparse.Namespace) -> int:
    text = sys.stdin.read(MAX_SOURCE_CHARS + 1)  # format_text refuses more (FR005)
    formatted = format_text(text, "<stdin>")  # main renders a RuleBaseError
    if args.check:
        if formatted != text:
            print("-", file=args.stdout)
            return EXIT_FAILED
        return EXIT_OK
    args.stdout.write(formatted)
    return EXIT_OK


def _files(n: int) -> str:
    return f"{n} file{'' if n == 1 else 's'}"
