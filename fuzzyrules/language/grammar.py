"""The parser of `grammar.lark`, built once: the grammar is the one definition of the syntax."""

from __future__ import annotations

import functools
from importlib import resources

from lark import Lark

__all__ = ["parser"]


@functools.cache
def parser() -> Lark:
    """The LALR parser (contextual lexer, positions on every node) of the rule language."""
    grammar = resources.files(__package__).joinpath("grammar.lark").read_text("utf-8")
    return Lark(grammar, parser="lalr", lexer="contextual", propagate_positions=True,
                maybe_placeholders=True)
