"""`RuleBase`, the aggregate of a whole rule file, with its two conveniences.

It sits above the engine and the printer so that ``rule_base.compile()`` and
``str(rule_base)`` can use them without a cycle: `model` holds the node types everything else
imports, and nothing below this module imports it at run time.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TypeVar

from . import model as m
from .engine.engine import Engine
from .language.printer import dumps

__all__ = ["RuleBase"]


@dataclass(frozen=True)
class RuleBase:
    """A whole rule file, resolved and validated. Build it with `fuzzyrules.load`/`loads`."""

    name: str | None
    inputs: tuple[m.InputVariable, ...]
    outputs: tuple[m.OutputVariable, ...]
    rules: tuple[m.Rule, ...]
    conjunction: str = "min"
    disjunction: str = "max"
    constants: tuple[m.Constant, ...] = ()
    term_sets: tuple[m.TermSet, ...] = ()
    arrays: tuple[m.InputArray, ...] = ()
    domain: tuple[m.Simplex, ...] = ()
    expectations: tuple[m.Expectation, ...] = ()
    blocks: tuple[m.RuleBlock, ...] = ()
    path: str = field(default="<string>", compare=False)
    source: str | None = field(default=None, compare=False, repr=False)

    def input(self, name: str) -> m.InputVariable:
        return _find(self.inputs, name, "input")

    def output(self, name: str) -> m.OutputVariable:
        return _find(self.outputs, name, "output")

    def constant(self, name: str) -> m.Constant:
        return _find(self.constants, name, "constant")

    def operators(self, rule: m.Rule) -> tuple[str, str]:
        """The conjunction and disjunction ``rule`` is evaluated with."""
        for block in self.blocks:
            if block.name == rule.block:
                return block.conjunction, block.disjunction
        return self.conjunction, self.disjunction

    def compile(self, backend: str = "auto", threads: int | None = None) -> Engine:
        """A thread-safe `Engine` evaluating this rule base on numbers and numpy arrays;
        ``backend`` "auto", "numpy" or "numba", ``threads`` as `Engine` takes them."""
        return Engine(self, backend, threads)

    def __str__(self) -> str:
        """The rule base as canonical rule text (`language.printer.dumps`)."""
        return dumps(self)


_Named = TypeVar("_Named", m.InputVariable, m.OutputVariable, m.Constant)


def _find(items: tuple[_Named, ...], name: str, kind: str) -> _Named:
    for item in items:
        if item.name == name:
            return item
    raise KeyError(f"no {kind} named {name!r}")
