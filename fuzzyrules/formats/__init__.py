"""Interchange formats, chosen by file extension: the rule language itself (``.rules``),
FuzzyLite (``.fll``), IEC 61131-7 FCL (``.fcl``) and MATLAB's text ``.fis``.

Each format is a `Format` with ``loads(text, path=...)`` and ``dumps(rule_base)``; what each
one maps and refuses is in docs/interop.md.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from ..errors import RuleBaseError
from ..language.printer import dumps as rules_text
from ..language.text import loads as rules_loads
from ..rule_base import RuleBase
from . import fcl, fis, fll
from .writing import ExportError

__all__ = ["FORMATS", "ExportError", "Format", "dump", "dumps", "format_for", "reads"]


@dataclass(frozen=True)
class Format:
    name: str
    extension: str
    loads: Callable[..., RuleBase]
    dumps: Callable[[RuleBase], str]


def _rules_dumps(rb: RuleBase) -> str:
    """Canonical rule text that reads back as ``rb``; `ExportError` if none does."""
    for rule in rb.rules:
        for a in rule.consequents:
            if a.hedges and a.term is None:
                raise ExportError(f"{rule.label}: the rule language has hedges only on "
                                  f"output terms, not on '{a.output} = ...'")
    text = rules_text(rb)
    try:
        again = rules_loads(text, path="<export>")
    except RuleBaseError as exc:
        raise ExportError(f"the rule language cannot express this rule base: {exc}") from None
    if rules_text(again) != text:  # (models with a NaN default never compare equal)
        raise ExportError("the rule language cannot express this rule base exactly")
    return text


FORMATS: dict[str, Format] = {f.extension: f for f in (
    Format("fuzzyrules rule language", ".rules", rules_loads, _rules_dumps),
    Format("FuzzyLite Language", ".fll", fll.loads, fll.dumps),
    Format("IEC 61131-7 Fuzzy Control Language", ".fcl", fcl.loads, fcl.dumps),
    Format("MATLAB Fuzzy Logic Toolbox", ".fis", fis.loads, fis.dumps),
)}


def format_for(path: str | os.PathLike[str]) -> Format | None:
    """The format of a file by its extension (in any case), or None for an unknown one."""
    return FORMATS.get(Path(path).suffix.lower())


def reads(text: str, path: str) -> RuleBase:
    """A rule base from text in the format of ``path``; unknown extensions are rule text."""
    return (format_for(path) or FORMATS[".rules"]).loads(text, path=path)


def dumps(rb: RuleBase, extension: str) -> str:
    """``rb`` as text of the format with this extension (``".fcl"``, ...)."""
    found = FORMATS.get(extension.lower())
    if found is None:
        raise ExportError(f"unknown format '{extension}': expected "
                          f"{', '.join(FORMATS)}")
    return found.dumps(rb)


def dump(rb: RuleBase, path: str | os.PathLike[str]) -> None:
    """Write ``rb`` to ``path`` in the format its extension names."""
    text = dumps(rb, Path(path).suffix)
    Path(path).write_text(text, encoding="utf-8")
