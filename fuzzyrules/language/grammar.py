"""The parser of `grammar.lark`, built once: the grammar is the one definition of the syntax."""

from __future__ import annotations

import functools
from importlib import resources

from lark import Lark, Token

__all__ = ["parser", "quoted"]


@functools.cache
def parser() -> Lark:
    """The LALR parser (contextual lexer, positions on every node) of the rule language."""
    grammar = resources.files(__package__).joinpath("grammar.lark").read_text("utf-8")
    return Lark(grammar, parser="lalr", lexer="contextual", propagate_positions=True,
                maybe_placeholders=True, lexer_callbacks={"NAME": _unquote})


def _unquote(token: Token) -> Token:
    """A backquoted name as its text; its span still covers the backticks, which is how
    `quoted` tells it from a bare one."""
    if token.value.startswith("`"):
        return token.update(value=token.value[1:-1])
    return token


def quoted(token: Token) -> bool:
    """Whether a NAME token was written between backticks."""
    return token.end_pos is not None and token.start_pos is not None and \
        token.end_pos - token.start_pos > len(token.value)
