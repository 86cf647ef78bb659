"""What the importers share: tokens with positions, one cursor over them, one list of
diagnostics per foreign file, and the same input bounds as the rule parser.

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

__all__ = ["MAX_NESTING", "Cursor", "Failed", "Reader", "Token", "words"]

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


class Cursor:
    """A position in a token list, read by the importers' recursive-descent parsers.

    Formats differ only in what running out of tokens says: ``end`` is the token blamed (its
    text, when it has one, is what was found), ``code`` and ``ending`` the code and words of
    the message; ``fold_case`` compares keywords without case (FCL).
    """

    def __init__(self, reader: Reader, tokens: list[Token], end: Token, *, code: str = "FR003",
                 ending: str = "the end of the file", fold_case: bool = False) -> None:
        self.reader, self.tokens, self.i = reader, tokens, 0
        self.end, self.code, self.ending, self.fold_case = end, code, ending, fold_case

    def _key(self, text: str) -> str:
        return text.lower() if self.fold_case else text

    def word(self, k: int = 0) -> str:
        """The text of the token ``k`` ahead (lower case when folding), "" past the end."""
        at = self.i + k
        return self._key(self.tokens[at].text) if at < len(self.tokens) else ""

    def at_end(self) -> bool:
        return self.i >= len(self.tokens)

    def here(self) -> Token:
        """The next token, or the last one at the end: where a node being read starts."""
        return self.tokens[min(self.i, len(self.tokens) - 1)]

    def last(self) -> Token:
        """The token taken last."""
        return self.tokens[self.i - 1]

    def take(self, what: str) -> Token:
        """The next token; ``what`` names what was expected, should there be none."""
        if self.at_end():
            found = f"'{self.end.text}'" if self.end.text else self.ending
            raise self.reader.fail(self.end, self.code, f"expected {what}, found {found}")
        self.i += 1
        return self.tokens[self.i - 1]

    def expect(self, word: str, what: str | None = None) -> Token:
        """The next token, which must be ``word``."""
        what = what or repr(word.upper() if self.fold_case else word)
        token = self.take(what)
        if self._key(token.text) != word:
            raise self.reader.fail(token, "FR001", f"expected {what}, found '{token.text}'")
        return token

    def optional(self, word: str) -> bool:
        """Whether the next token is ``word``, taking it if so."""
        if self.word() == word:
            self.i += 1
            return True
        return False

    def name(self, what: str) -> Token:
        """The next token, which must start like a name (a letter or ``_``)."""
        token = self.take(what)
        if not (token.text[0].isalpha() or token.text[0] == "_"):
            raise self.reader.fail(token, "FR001", f"expected {what}, found '{token.text}'")
        return token
