"""FLL text -> sections: ``key: value`` lines (``#`` starts a comment) under ``Engine``,
``InputVariable``, ``OutputVariable`` and ``RuleBlock``, each key checked against its section."""

from __future__ import annotations

from dataclasses import dataclass, field

from ..language.arithmetic import did_you_mean
from .reading import Reader, Token

__all__ = ["Entry", "Section", "fuzzylite_identifier", "sections"]

KEYS = {
    "Engine": ("description",),
    "InputVariable": ("description", "enabled", "range", "lock-range", "term"),
    "OutputVariable": ("description", "enabled", "range", "lock-range", "aggregation",
                       "accumulation", "defuzzifier", "default", "lock-previous", "lock-valid",
                       "term"),
    "RuleBlock": ("description", "enabled", "conjunction", "disjunction", "implication",
                  "activation", "rule"),
}

@dataclass(frozen=True)
class Entry:
    key: Token
    value: Token


@dataclass
class Section:
    head: Token
    name: Token
    entries: list[Entry] = field(default_factory=list)

    def get(self, key: str) -> Entry | None:
        """The last ``key`` line, as FuzzyLite keeps the last."""
        return next((e for e in reversed(self.entries) if e.key.text == key), None)

    def all(self, key: str) -> list[Entry]:
        return [e for e in self.entries if e.key.text == key]


def fuzzylite_identifier(name: str) -> str:
    """The name FuzzyLite itself gives a variable or term: letters, digits and ``_``."""
    name = "".join(c for c in name if c.isalnum() or c == "_") or "_"
    return f"_{name}" if name[0].isdigit() else name


def sections(reader: Reader) -> list[Section]:
    sections: list[Section] = []
    for lineno, raw in reader.lines():
        line = raw.split("#", 1)[0].rstrip()
        if not line.strip():
            continue
        start = len(line) - len(line.lstrip())
        key_text, colon, rest = line[start:].partition(":")
        if not colon:
            reader.fail(Token(line[start:], lineno, start + 1), "FR001",
                        f"expected 'key: value', found '{line.strip()}'")
            continue
        key = Token(key_text.rstrip(), lineno, start + 1)
        offset = start + len(key_text) + 1 + len(rest) - len(rest.lstrip())
        value = Token(rest.strip(), lineno, offset + 1)
        if key.text in KEYS:
            sections.append(Section(key, value))
        elif not sections:
            reader.fail(key, "FR001", f"expected Engine, InputVariable, OutputVariable or "
                        f"RuleBlock, found '{key.text}'")
        elif key.text not in KEYS[sections[-1].head.text]:
            kind = sections[-1].head.text
            reader.fail(key, "FR001", f"unknown key '{key.text}' in {kind}"
                        f"{did_you_mean(key.text, KEYS[kind])}")
        else:
            sections[-1].entries.append(Entry(key, value))
    return sections
