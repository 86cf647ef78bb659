"""Rule text -> `RuleBase`: parsing then resolving, the one way every caller reads rule text."""

from __future__ import annotations

from typing import TYPE_CHECKING

from . import parse, resolve

if TYPE_CHECKING:
    from ..rule_base import RuleBase

__all__ = ["loads"]


def loads(text: str, *, path: str = "<string>") -> RuleBase:
    """Parse and validate rule text; ``path`` names it in diagnostics."""
    with parse.no_cycle_collection():
        return resolve.build(parse.parse(text, path))
