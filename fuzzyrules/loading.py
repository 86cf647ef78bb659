"""Reading rule bases from files and text."""

from __future__ import annotations

import os
import stat
from importlib.resources.abc import Traversable
from pathlib import Path
from typing import IO

from .errors import Diagnostic, RuleBaseError, RuleFileNotFoundError
from .language.text import loads
from .limits import MAX_SOURCE_CHARS
from .rule_base import RuleBase

__all__ = ["FOREIGN_EXTENSIONS", "Source", "TooLarge", "dump", "load", "loads", "read_bounded",
           "read_text"]

FOREIGN_EXTENSIONS = (".fll", ".fcl", ".fis")
"""The extensions `formats` reads other than rule text: only these import the readers, so
loading a ``.rules`` file does not pay for importing them."""

Source = str | os.PathLike[str] | IO[str] | IO[bytes] | Traversable
"""What `load` reads: a path, an open file (text or binary), or an `importlib.resources`
file, so package data loads without a temporary copy."""


def load(source: Source) -> RuleBase:
    """Load a rule file, in the format its extension names (``.rules``, ``.fll``, ``.fcl``,
    ``.fis``; any other is rule text); `RuleBaseError` with the file's position on any
    problem, `RuleFileNotFoundError` (a `FileNotFoundError` too) for a missing file. An open
    file is named by its ``name`` (``<stdin>`` for standard input), else ``<stream>``."""
    if isinstance(source, str | os.PathLike):
        name = os.fspath(source)
        return _reads(read_text(name), name)
    if isinstance(source, Traversable):
        name = str(source)
        try:
            data = source.read_bytes()
        except FileNotFoundError:
            raise _missing(name) from None
        except OSError as exc:
            raise _unreadable(name, exc.strerror or str(exc)) from None
        return _reads(_bounded(data, name), name)
    given = getattr(source, "name", None)
    name = given if isinstance(given, str) else "<stream>"
    content = source.read(MAX_SOURCE_CHARS + 1)  # the parser refuses more text (FR005)
    text = content if isinstance(content, str) else _bounded(content, name)
    return _reads(text, name)


def _reads(text: str, name: str) -> RuleBase:
    """What `formats.reads` gives, with the readers of other formats imported only for them."""
    if Path(name).suffix.lower() in FOREIGN_EXTENSIONS:
        from . import formats

        return formats.reads(text, name)
    return loads(text, path=name)


def dump(rule_base: RuleBase, path: str | os.PathLike[str]) -> None:
    """Write a rule base to ``path`` in the format its extension names; `ExportError` (a
    `FuzzyRulesError`) when that format cannot express it."""
    from . import formats

    formats.dump(rule_base, path)


def read_text(path: str) -> str:
    """A rule file's text, or a `RuleBaseError` (FR000) saying why it cannot be read."""
    try:
        data = read_bounded(path, MAX_SOURCE_CHARS)
    except FileNotFoundError:
        raise _missing(path) from None
    except IsADirectoryError:
        raise _unreadable(path, "is a directory, not a rule file") from None
    except TooLarge as exc:
        raise _unreadable(path, f"file too large: {exc}") from None
    except OSError as exc:
        raise _unreadable(path, exc.strerror or str(exc)) from None
    return decode(data, path)


def _bounded(data: bytes, path: str) -> str:
    if len(data) > MAX_SOURCE_CHARS:
        raise _unreadable(path, f"file too large: more than {MAX_SOURCE_CHARS:,} bytes, the "
                                f"limit is {MAX_SOURCE_CHARS:,}")
    return decode(data, path)


def decode(data: bytes, path: str) -> str:
    """A rule file's bytes as text (a UTF-8 BOM dropped), or a `RuleBaseError` naming the
    first byte that is not UTF-8 (FR004) or saying it is binary (FR000)."""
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


class TooLarge(OSError):
    """A file over the size a reader accepts; the message gives its size and the limit."""


def read_bounded(path: str, limit: int) -> bytes:
    """At most ``limit`` bytes of a regular file, else an `OSError` (`TooLarge` when the file
    is larger). The file is opened without blocking and checked before any read, so a FIFO
    cannot hang and /dev/zero cannot exhaust memory; one byte more than the limit is read in
    case the file grew since the check."""
    fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_BINARY", 0))
    try:
        info = os.fstat(fd)
        if stat.S_ISDIR(info.st_mode):
            raise IsADirectoryError(path)
        if not stat.S_ISREG(info.st_mode):
            raise OSError("not a regular file (a device, FIFO or socket)")
        if info.st_size > limit:
            raise TooLarge(f"{info.st_size:,} bytes, the limit is {limit:,}")
        with os.fdopen(fd, "rb", closefd=False) as f:
            data = f.read(limit + 1)
    finally:
        os.close(fd)
    if len(data) > limit:
        raise TooLarge(f"more than {limit:,} bytes, the limit is {limit:,}")
    return data


def _unreadable(path: str, why: str) -> RuleBaseError:
    return RuleBaseError([Diagnostic(path, 1, 1, 1, 1, "FR000", why)])


def _missing(path: str) -> RuleFileNotFoundError:
    return RuleFileNotFoundError([Diagnostic(path, 1, 1, 1, 1, "FR000", "no such file")])
