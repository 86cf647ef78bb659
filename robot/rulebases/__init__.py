"""The rule bases the planners run on: the shipped files beside this module, or edited copies.

Planners name the rule bases they need ("reward", "heading", "linguistic"); a user can point
any name at another file (``robot-nav run ... --rulebase reward=my_reward.rules``) to change
behaviour without touching code. Each planner declares the inputs it supplies and the outputs it
reads (`Interface`); a file that does not match is refused when the planner is built, before an
episode starts, rather than failing mid-episode with a missing key.
"""

from __future__ import annotations

import importlib.resources
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import fuzzyrules
from fuzzyrules.errors import Diagnostic, Span

__all__ = ["NAMES", "RULEBASE_DIR", "Interface", "check_interface", "load_engine",
           "rulebase_path"]

RULEBASE_DIR = Path(str(importlib.resources.files(__name__)))
"""The shipped ``*.rules``: package data, so an installed wheel has them (installed as files)."""
NAMES = ("reward", "heading", "linguistic")

Overrides = Mapping[str, str | os.PathLike[str]]


def rulebase_path(name: str, overrides: Overrides | None = None) -> Path:
    """The file behind rule base ``name``: an override if given, else the shipped one."""
    if overrides and name in overrides:
        return Path(overrides[name])
    if name not in NAMES:
        raise KeyError(f"unknown rule base {name!r}; the planners use {', '.join(NAMES)}")
    return RULEBASE_DIR / f"{name}.rules"


@dataclass(frozen=True)
class Interface:
    """What a planner gives a rule base and reads back: each input with its array shape (``()``
    for a plain input, which the planner may still pass a whole grid to evaluate per cell), and
    the outputs. Extra outputs are allowed: the planner ignores them. An ``optional`` input is
    supplied only to a file that declares it."""

    inputs: Mapping[str, tuple[int, ...]]
    outputs: tuple[str, ...]
    optional: Mapping[str, tuple[int, ...]] = field(default_factory=dict)

    def describe(self) -> str:
        may = f" (and may have {', '.join(_shaped(n, s) for n, s in self.optional.items())})" \
            if self.optional else ""
        return (f"{_plural('input', list(self.inputs))} "
                f"{', '.join(_shaped(n, s) for n, s in self.inputs.items())} and "
                f"{_plural('output', self.outputs)} {', '.join(self.outputs)}{may}")

    def accepts(self) -> Mapping[str, tuple[int, ...]]:
        return {**self.inputs, **self.optional}


def _shaped(name: str, shape: tuple[int, ...]) -> str:
    return f"{name}[{', '.join(map(str, shape))}]" if shape else name


def _plural(word: str, names: Sequence[str]) -> str:
    return word + ("s" if len(names) > 1 else "")


def _quoted(word: str, names: list[str]) -> str:
    return f"{_plural(word, names)} {', '.join(repr(n) for n in names)}"


def check_interface(rule_base: fuzzyrules.RuleBase, name: str, needs: Interface) -> None:
    """Refuse a rule base whose inputs or outputs are not the planner's: one
    `fuzzyrules.RuleBaseError` whose single diagnostic lists every mismatch, coded by the first
    (RN101 a missing name, RN102 an input the planner cannot supply, RN103 a wrong shape)."""
    inputs: dict[str, tuple[tuple[int, ...], Span]] = {
        a.name: (a.shape, a.span) for a in rule_base.arrays}
    inputs.update((v.name, ((), v.span)) for v in rule_base.inputs if v.array is None)
    outputs = {o.name: o.span for o in rule_base.outputs}
    # a missing name is shown at a name the planner does not know (a rename, most likely)
    accepted = needs.accepts()
    unknown = [span for n, (_, span) in inputs.items() if n not in accepted]
    input_at = next(iter(unknown + [span for _, span in inputs.values()]), None)
    output_at = next(iter([s for n, s in outputs.items() if n not in needs.outputs]
                          + list(outputs.values())), None)
    missing = [n for n in needs.inputs if n not in inputs]
    extra = [_shaped(n, shape) for n, (shape, _) in inputs.items() if n not in accepted]
    lacking = [n for n in needs.outputs if n not in outputs]
    problems: list[tuple[Span | None, str, str]] = []
    if missing:
        problems.append((input_at, "RN101", f"missing {_quoted('input', missing)}"))
    if extra:
        problems.append((input_at, "RN102", f"unexpected {_quoted('input', extra)}"))
    problems += [(span, "RN103", f"input {_shaped(n, shape)!r} should be "
                                 f"{_shaped(n, accepted[n])!r}")
                 for n, (shape, span) in inputs.items()
                 if n in accepted and shape != accepted[n]]
    if lacking:
        problems.append((output_at, "RN101", f"missing {_quoted('output', lacking)}"))
    if problems:
        span, code, _ = problems[0]
        message = "; ".join(text for _, _, text in problems)
        raise fuzzyrules.RuleBaseError([_diagnostic(
            rule_base.path, span, code,
            f"{message} (the {name} rule file must have {needs.describe()})")], rule_base.source)


def _diagnostic(path: str, span: Span | None, code: str, message: str) -> Diagnostic:
    """At the declaration concerned, or at the file's start when there is none."""
    if span is None or span.line < 1:
        span = Span.point(path, 1, 1)
    return Diagnostic.at(Span(path, span.line, span.column, span.end_line, span.end_column),
                         code, message)


def load_engine(name: str, overrides: Overrides | None = None,
                needs: Interface | None = None) -> fuzzyrules.Engine:
    """The compiled engine of rule base ``name``, checked against ``needs`` if given (raises
    `fuzzyrules.RuleBaseError`)."""
    rule_base = fuzzyrules.load(rulebase_path(name, overrides))
    if needs is not None:
        check_interface(rule_base, name, needs)
    return rule_base.compile()
