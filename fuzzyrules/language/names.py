"""Names in rule text: a bare identifier, or any other name between backticks.

Foreign files name things `input`, `Food-Quality` or `serviço`; a backquoted name holds any
text but a backtick or a line break, so every such name can be written and read back as it
is. The printer quotes exactly the names that need it: keywords, built-in constants and
non-identifiers.
"""

from __future__ import annotations

import re

from .arithmetic import BUILTINS
from .keywords import RESERVED

__all__ = ["QUOTE", "format_name", "is_bare"]

QUOTE = "`"
_BARE = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
_ELEMENT = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)\[([0-9]+(?:,[0-9]+)*)\]")


def is_bare(name: str) -> bool:
    """Whether ``name`` reads back as itself without quotes."""
    return bool(_BARE.fullmatch(name)) and name not in RESERVED and name not in BUILTINS


def format_name(name: str) -> str:
    """``name`` as rule text: bare when it can be, an input array's element as ``x[1, 2]``,
    else between backticks."""
    if is_bare(name):
        return name
    element = _ELEMENT.fullmatch(name)
    if element and is_bare(element.group(1)):
        return f"{element.group(1)}[{element.group(2).replace(',', ', ')}]"
    return f"{QUOTE}{name}{QUOTE}"
