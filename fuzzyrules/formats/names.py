"""Names across formats: foreign names made valid in the rule language, and ours made valid
in the foreign format, each mapping one-to-one within its namespace.

The rule language allows ``[A-Za-z_][A-Za-z0-9_]*`` minus its keywords and built-in constants.
A foreign name is kept when it is valid; otherwise accents are dropped (``é`` -> ``e``), every
run of other characters becomes ``_`` (``obstacle[2,3]`` -> ``obstacle_2_3``), a leading digit
gets a ``_`` in front, a reserved word gets one behind (``input`` -> ``input_``), and a name
already taken gets ``_2``, ``_3``, ... (docs/interop.md).
"""

from __future__ import annotations

import re
import unicodedata
from collections.abc import Iterable

from ..language.arithmetic import BUILTINS
from ..language.keywords import RESERVED
from ..model import ANY

__all__ = ["OUR_RESERVED", "Names", "identifier"]

OUR_RESERVED = frozenset(RESERVED | set(BUILTINS) | {ANY})
_VALID = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


def identifier(text: str, reserved: frozenset[str] = OUR_RESERVED, *,
               fold_case: bool = False) -> str:
    """``text`` as a valid name that is not one of ``reserved`` (compared case-insensitively
    when ``fold_case``)."""
    ascii_text = unicodedata.normalize("NFKD", text).encode("ascii", "ignore").decode()
    name = re.sub(r"[^A-Za-z0-9_]+", "_", ascii_text.strip()).strip("_") \
        if not _VALID.fullmatch(ascii_text) else ascii_text
    if not name:
        name = "_"
    if name[0].isdigit():
        name = "_" + name
    if (name.lower() if fold_case else name) in reserved:
        name += "_"
    return name


class Names:
    """One namespace: each foreign name gets one name of ours, and no two share it."""

    def __init__(self, reserved: frozenset[str] = OUR_RESERVED, *, fold_case: bool = False,
                 taken: Iterable[str] = ()) -> None:
        self.reserved = reserved
        self.fold_case = fold_case
        self.mapped: dict[str, str] = {}
        self.used = {self.key(n) for n in taken}

    def key(self, name: str) -> str:
        return name.lower() if self.fold_case else name

    def add(self, foreign: str) -> str:
        """The name for ``foreign``, made up on first sight."""
        if foreign in self.mapped:
            return self.mapped[foreign]
        base = identifier(foreign, self.reserved, fold_case=self.fold_case)
        name, k = base, 1
        while self.key(name) in self.used:
            k += 1
            name = f"{base}_{k}"
        self.mapped[foreign] = name
        self.used.add(self.key(name))
        return name

    def get(self, foreign: str) -> str | None:
        return self.mapped.get(foreign)
