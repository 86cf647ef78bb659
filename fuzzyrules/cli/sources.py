"""Where the subcommands read a rule file from: a path, or ``-`` for standard input, which
diagnostics then name ``<stdin>`` and which is read as the rule language (it has no
extension to name another format)."""

from __future__ import annotations

import sys

from .. import formats
from ..limits import MAX_SOURCE_CHARS
from ..loading import read_text
from ..rule_base import RuleBase

__all__ = ["STDIN", "load_source", "read_source"]

STDIN = "<stdin>"


def read_source(path: str) -> tuple[str, str]:
    """The name diagnostics give the file, and its text; `RuleBaseError` if it cannot be read."""
    if path == "-":
        return STDIN, sys.stdin.read(MAX_SOURCE_CHARS + 1)  # the parser refuses more (FR005)
    return path, read_text(path)


def load_source(path: str) -> RuleBase:
    """The rule base of a path or of ``-``, in the format the path's extension names."""
    name, text = read_source(path)
    return formats.reads(text, name)
