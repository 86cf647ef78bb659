"""Reading rule bases from files and text."""

from __future__ import annotations

import os
from pathlib import Path

from . import formats
from .errors import Diagnostic, RuleBaseError
from .language import parse as syntax
from .language.text import loads
from .rule_base import RuleBase

__all__ = ["dump", "load", "loads", "read_text"]


def load(path: str | os.PathLike[str]) -> RuleBase:
    """Load a rule file, in the format its extension names (``.rules``, ``.fll``, ``.fcl``,
    ``.fis``; any other is rule text); `RuleBaseError` with the file's position on any
    problem."""
    name = os.fspath(path)
    return formats.reads(read_text(name), name)


def dump(rule_base: RuleBase, path: str | os.PathLike[str]) -> None:
    """Write a rule base to ``path`` in the format its extension names; `ExportError` (a
    `FuzzyRulesError`) when that format cannot express it."""
    formats.dump(rule_base, path)


def read_text(path: str) -> str:
    """A rule file's text, or a `RuleBaseError` (FR000) saying why it cannot be read."""
    file = Path(path)
    try:
        if file.is_dir():
            raise _unreadable(path, "is a directory, not a rule file")
        data = file.read_bytes()
    except FileNotFoundError:
        raise _unreadable(path, "no such file") from None
    except OSError as exc:
        raise _unreadable(path, exc.strerror or "cannot be read") from None
    if len(data) > syntax.MAX_SOURCE_CHARS:
        raise _unreadable(path, f"file too large: {len(data):,} bytes, the limit is "
                          f"{syntax.MAX_SOURCE_CHARS:,}")
    if b"\0" in data:
        raise _unreadable(path, "binary file (contains NUL bytes), not rule text")
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = data[: exc.start].count(b"\n") + 1
        column = exc.start - (data.rfind(b"\n", 0, exc.start) + 1) + 1
        raise RuleBaseError([Diagnostic(path, line, column, line, column + 1, "FR004",
                                        f"not UTF-8 text: byte 0x{data[exc.start]:02x}")]) \
            from None


def _unreadable(path: str, why: str) -> RuleBaseError:
    return RuleBaseError([Diagnostic(path, 1, 1, 1, 1, "FR000", why)])
