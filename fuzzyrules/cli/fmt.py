"""``fuzzyrules fmt``: rewrite rule files in canonical form, comments kept.

Files are rewritten in place only when they change, atomically (a temporary file beside them,
then a rename). ``--check`` writes nothing: it prints the files that would change and exits 1.
``-`` formats stdin to stdout. A file that does not parse is reported and left alone (exit 1).
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
from pathlib import Path

from ..errors import FuzzyRulesError, RuleBaseError
from ..language.formatter import format_text
from ..loading import read_text
from .common import EXIT_FAILED, EXIT_OK, UsageError, existing_rule_files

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
    for path in existing_rule_files(args.paths):
        try:
            text = read_text(path)
            formatted = format_text(text, path)
        except FuzzyRulesError as exc:  # a syntax error, or a result refused as unsafe
            print(exc.render() if isinstance(exc, RuleBaseError) else f"error: {exc}",
                  file=args.stderr)
            broken += 1
            continue
        if formatted == text:
            unchanged += 1
            continue
        changed += 1
        if args.check:
            print(path, file=args.stdout)
        else:
            _write(path, formatted)
            print(f"reformatted {path}", file=args.stderr)
    verb = "would be reformatted" if args.check else "reformatted"
    print(f"{_files(changed)} {verb}, {_files(unchanged)} already formatted"
          + (f", {_files(broken)} could not be formatted" if broken else "") + ".",
          file=args.stderr)
    return EXIT_FAILED if broken or (args.check and changed) else EXIT_OK


def _stdin(args: argparse.Namespace) -> int:
    text = sys.stdin.read()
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


def _write(path: str, text: str) -> None:
    """Replace the file at once, keeping its permissions: readers never see half a file."""
    target = Path(path)
    fd, temporary = tempfile.mkstemp(dir=target.parent, prefix=f".{target.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as f:
            f.write(text)
        os.chmod(temporary, target.stat().st_mode & 0o7777)
        os.replace(temporary, target)
    except OSError as exc:
        Path(temporary).unlink(missing_ok=True)
        raise UsageError(f"cannot write {path}: {exc.strerror}") from None
