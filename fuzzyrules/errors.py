"""Diagnostics and the exceptions that carry them, rendered like a compiler's messages."""

from __future__ import annotations

import enum
import re
from collections.abc import Iterable
from dataclasses import dataclass, field

__all__ = [
    "Diagnostic",
    "FuzzyRulesError",
    "InputError",
    "RuleBaseError",
    "Severity",
    "Span",
    "render",
]


@dataclass(frozen=True, order=True)
class Span:
    """A 1-based source range; ``end_column`` is exclusive."""

    path: str
    line: int
    column: int
    end_line: int
    end_column: int

    @staticmethod
    def point(path: str, line: int, column: int) -> Span:
        return Span(path, line, column, line, column + 1)

    def __str__(self) -> str:
        return f"{self.path}:{self.line}:{self.column}"


class Severity(enum.Enum):
    ERROR = "error"
    WARNING = "warning"
    INFO = "info"


@dataclass(frozen=True)
class Diagnostic:
    """One finding about a rule file: where, which code, and what is wrong."""

    path: str
    line: int
    column: int
    end_line: int
    end_column: int
    code: str
    message: str
    severity: Severity = Severity.ERROR
    hint: str | None = field(default=None)

    @staticmethod
    def at(span: Span, code: str, message: str, *, severity: Severity = Severity.ERROR,
           hint: str | None = None) -> Diagnostic:
        return Diagnostic(span.path, span.line, span.column, span.end_line, span.end_column,
                          code, message, severity, hint)

    @property
    def span(self) -> Span:
        return Span(self.path, self.line, self.column, self.end_line, self.end_column)

    def __str__(self) -> str:
        return f"{self.path}:{self.line}:{self.column}: {self.code} {self.message}"

    def sort_key(self) -> tuple[str, int, int, str]:
        return (self.path, self.line, self.column, self.code)


def render(diagnostic: Diagnostic, source: str | None, *, context: bool = True) -> str:
    """``path:line:col: CODE message``, then the source line and a ``^~~~`` underline."""
    text = str(diagnostic)
    if diagnostic.hint:
        text += f"\n  hint: {diagnostic.hint}"
    if not context or source is None:
        return text
    lines = re.split(r"\r\n|\r|\n", source)  # the parser's line ends
    if not 1 <= diagnostic.line <= len(lines):
        return text
    line = lines[diagnostic.line - 1]
    start = max(diagnostic.column - 1, 0)
    if diagnostic.end_line == diagnostic.line:
        width = max(diagnostic.end_column - diagnostic.column, 1)
    else:
        width = max(len(line) - start, 1)
    # Keep tabs as tabs so the caret lines up whatever the terminal's tab width.
    pad = "".join(ch if ch == "\t" else " " for ch in line[:start])
    gutter = f"{diagnostic.line:>5} | "
    underline = "^" + "~" * (width - 1)
    return f"{text}\n{gutter}{line}\n{' ' * (len(gutter) - 2)}| {pad}{underline}"


class FuzzyRulesError(Exception):
    """Base of every error this library raises on purpose."""


class RuleBaseError(FuzzyRulesError, ValueError):
    """A rule file (or rule text) that cannot be loaded; the first diagnostic is the primary."""

    def __init__(self, diagnostics: Iterable[Diagnostic], source: str | None = None) -> None:
        self.diagnostics: tuple[Diagnostic, ...] = tuple(diagnostics)
        if not self.diagnostics:
            raise ValueError("a RuleBaseError needs at least one diagnostic")
        self.source = source
        super().__init__(str(self.diagnostics[0]))

    @property
    def primary(self) -> Diagnostic:
        return self.diagnostics[0]

    @property
    def path(self) -> str:
        return self.primary.path

    @property
    def line(self) -> int:
        return self.primary.line

    @property
    def column(self) -> int:
        return self.primary.column

    @property
    def code(self) -> str:
        return self.primary.code

    @property
    def message(self) -> str:
        return self.primary.message

    def render(self, source: str | None = None, *, context: bool = True) -> str:
        """Every diagnostic with its source line and caret."""
        src = source if source is not None else self.source
        return "\n".join(render(d, src, context=context) for d in self.diagnostics)

    def __str__(self) -> str:
        return "\n".join(str(d) for d in self.diagnostics)

    def __reduce__(self) -> tuple[type[RuleBaseError], tuple[tuple[Diagnostic, ...], str | None]]:
        # pickle (e.g. a worker process's error) rebuilds from the diagnostics, not the text
        return type(self), (self.diagnostics, self.source)


class InputError(FuzzyRulesError, ValueError):
    """A fault in the values given to an engine at call time (names, NaN, shapes, no rule fired)."""

    def __init__(self, code: str, message: str) -> None:
        self.code = code
        self.message = message
        super().__init__(f"{code} {message}")

    def __reduce__(self) -> tuple[type[InputError], tuple[str, str]]:
        # pickle (e.g. a worker process's error) calls __init__ with these, not with str(self)
        return type(self), (self.code, self.message)
