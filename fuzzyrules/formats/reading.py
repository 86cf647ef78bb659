"""What the importers share: tokens with positions, one list of diagnostics per foreign file,
and the same input bounds as the rule parser.

Importers never execute text: they split it into `Token`s and build model nodes by hand.
"""

from __future__ import annotations

import contextlib
import re
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import TypeVar

from ..errors import Diagnostic, RuleBaseError, Span
from ..limits import MAX_NESTING, MAX_SOURCE_CHARS, number_problem

__all__ = ["MAX_NESTING", "Failed", "Reader", "Token", "words"]

T = TypeVar("T")


@dataclass(frozen=True)
class Token:
    """A piece of source text and where it starts (1-based line and column)."""

    text: str
    line: int
    column: int

    @property
    def end(self) -> int:
        return self.column + max(len(self.text), 1)

    def lower(self) -> str:
        return self.text.lower()


class Failed(Exception):
    """Raised after a diagnostic was recorded, to skip the broken item."""


def words(text: str, line: int, column: int, pattern: str = r"\S+") -> list[Token]:
    """The tokens of ``text`` (which starts at ``line:column``) that match ``pattern``."""
    return [Token(m.group(), line, column + m.start()) for m in re.finditer(pattern, text)]


class Reader:
    """The text of one foreign file and the diagnostics found in it."""

    def __init__(self, text: str, path: str) -> None:
        self.text = text
        self.path = path
        self.diagnostics: list[Diagnostic] = []
        if len(text) > MAX_SOURCE_CHARS:
            self.fail(Token("", 1, 1), "FR005", f"file too large: {len(text):,} characters, "
                      f"the limit is {MAX_SOURCE_CHARS:,}")
            self.check()

    def lines(self) -> Iterator[tuple[int, str]]:
        """Numbered lines, without their line breaks."""
        yield from enumerate(self.text.splitlines(), start=1)

    def span(self, first: Token, last: Token | None = None) -> Span:
        last = last or first
        return Span(self.path, first.line, first.column, last.line, last.end)

    def fail(self, where: Token | Span, code: str, message: str) -> Failed:
        span = where if isinstance(where, Span) else self.span(where)
        self.diagnostics.append(Diagnostic.at(span, code, message))
        return Failed()

    def attempt(self, fn: Callable[..., T], *args: object) -> T | None:
        """``fn(*args)``, or None when it failed (its diagnostic is kept)."""
        with contextlib.suppress(Failed):
            return fn(*args)
        return None

    def check(self) -> None:
        """Raise every diagnostic found so far as one `RuleBaseError`."""
        if self.diagnostics:
            raise self.error()

    def error(self) -> RuleBaseError:
        """Every diagnostic found, in source order, as one `RuleBaseError`."""
        return RuleBaseError(sorted(self.diagnostics, key=Diagnostic.sort_key), self.text)

    def number(self, token: Token, what: str = "a number") -> float:
        """The value of a numeric token (``nan`` and ``inf`` included, as FuzzyLite reads them).

        A literal that overflows to infinity (``1e999``) or is longer than a number needs is
        refused as in rule files; only a spelled-out ``inf`` is infinite.
        """
        text = token.text
        try:
            value = float(text)
        except ValueError:
            raise self.fail(token, "FR001", f"expected {what}, found '{text[:40]}'") from None
        if "n" not in text.lower():  # not nan, inf or infinity: a literal with digits
            problem = number_problem(text.lstrip("+-"))
            if problem is not None:
                raise self.fail(token, *problem)
        return value

    def end_of_file(self) -> Token:
        lines = self.text.splitlines() or [""]
        return Token("", len(lines), len(lines[-1]) + 1)
