"""Diagnostics and the exceptions that carry them, rendered like a compiler's messages."""

from __future__ import annotations

import enum
import errno
import re
from collections.abc import Iterable
from dataclasses import dataclass, field

__all__ = [
    "Diagnostic",
    "ExportError",
    "FuzzyRulesError",
    "InputError",
    "RuleBaseError",
    "RuleFileNotFoundError",
    "Severity",
    "Span",
    "render",
]


@dataclass(frozen=True, order=True, slots=True)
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
    line, start, width = _window(line, start, width)
    # Keep tabs as tabs so the caret lines up whatever the terminal's tab width.
    pad = "".join(ch if ch == "\t" else " " for ch in line[:start])
    gutter = f"{diagnostic.line:>5} | "
    underline = "^" + "~" * (width - 1)
    return f"{text}\n{gutter}{line}\n{' ' * (len(gutter) - 2)}| {pad}{underline}"


WINDOW = 80  # characters shown either side of the column on a longer line


def _window(line: str, start: int, width: int) -> tuple[str, int, int]:
    """At most `WINDOW` characters either side of ``start``, elided with ``...``: a generated
    or minified file's one long line would otherwise flood the terminal."""
    if len(line) <= 2 * WINDOW + width:
        return line, start, width
    low, high = max(start - WINDOW, 0), min(start + width + WINDOW, len(line))
    head, tail = ("..." if low else ""), ("..." if high < len(line) else "")
    width = min(width, high - start)
    return head + line[low:high] + tail, start - low + len(head), width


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


class RuleFileNotFoundError(RuleBaseError, FileNotFoundError):
    """A rule file that does not exist (FR000): ``except FileNotFoundError`` catches it as
    Python's own open() would raise, ``except RuleBaseError`` as every other unreadable file."""

    def __init__(self, diagnostics: Iterable[Diagnostic], source: str | None = None) -> None:
        super().__init__(diagnostics, source)
        self.errno, self.strerror, self.filename = errno.ENOENT, "no such file", self.path


class ExportError(FuzzyRulesError, ValueError):
    """A rule base that the target format cannot express: a bad value for that format, as a
    `RuleBaseError` is for this library."""


class InputError(FuzzyRulesError, ValueError):
    """A fault in the values given to an engine at call time (names, NaN, shapes, no rule fired)."""

    def __init__(self, code: str, message: str) -> None:
        self.code = code
        self.message = message
        super().__init__(f"{code} {message}")

    def __reduce__(self) -> tuple[type[InputError], tuple[str, str]]:
        # pickle (e.g. a worker process's error) calls __init__ with these, not with str(self)
        return type(self), (self.code, self.message)
