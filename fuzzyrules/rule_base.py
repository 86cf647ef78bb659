"""`RuleBase`, the aggregate of a whole rule file, with its two conveniences.

It sits above the engine and the printer so that ``rule_base.compile()`` and
``str(rule_base)`` can use them without a cycle: `model` holds the node types everything else
imports, and nothing below this module imports it at run time.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, SupportsIndex, TypeVar, overload

from . import model as m
from .engine.engine import Engine
from .language.printer import dumps, format_rule

__all__ = ["RuleBase", "Variables"]

# `model` may import nothing above it, so the printer lends a rule its text here.
m.Rule.__str__ = format_rule  # type: ignore[assignment,method-assign]

_V = TypeVar("_V", bound=m.InputVariable | m.OutputVariable)


class Variables(tuple[_V, ...]):
    """A rule base's inputs or outputs: a tuple in declaration order, as iteration, ``len`` and
    ``[0]`` always gave, that is also a read-only mapping by name: ``rb.inputs["service"]``,
    ``"service" in rb.inputs``, ``keys()``, ``get()``."""

    __slots__ = ()

    @overload
    def __getitem__(self, key: SupportsIndex) -> _V: ...

    @overload
    def __getitem__(self, key: slice) -> tuple[_V, ...]: ...

    @overload
    def __getitem__(self, key: str) -> _V: ...

    def __getitem__(self, key: SupportsIndex | slice | str) -> _V | tuple[_V, ...]:
        if isinstance(key, str):
            found = self.get(key)
            if found is None:
                raise KeyError(key)
            return found
        return super().__getitem__(key)

    def __contains__(self, key: object) -> bool:
        if isinstance(key, str):
            return self.get(key) is not None
        return super().__contains__(key)

    def get(self, name: str, default: _V | None = None) -> _V | None:
        return next((v for v in self if v.name == name), default)

    def keys(self) -> tuple[str, ...]:
        return tuple(v.name for v in self)


@dataclass(frozen=True)
class RuleBase:
    """A whole rule file, resolved and validated. Build it with `fuzzyrules.load`/`loads`,
    or from `model` nodes (docs/library.md)."""

    name: str | None
    inputs: Variables[m.InputVariable]
    outputs: Variables[m.OutputVariable]
    rules: tuple[m.Rule, ...]
    conjunction: str = "min"
    disjunction: str = "max"
    constants: tuple[m.Constant, ...] = ()
    term_sets: tuple[m.TermSet, ...] = ()
    arrays: tuple[m.InputArray, ...] = ()
    domain: tuple[m.Simplex, ...] = ()
    expectations: tuple[m.Claim, ...] = ()
    blocks: tuple[m.RuleBlock, ...] = ()
    path: str = field(default="<string>", compare=False)
    source: str | None = field(default=None, compare=False, repr=False)

    if TYPE_CHECKING:  # the generated __init__, taking any iterables of variables
        def __init__(self, name: str | None, inputs: Iterable[m.InputVariable],
                     outputs: Iterable[m.OutputVariable], rules: tuple[m.Rule, ...],
                     conjunction: str = "min", disjunction: str = "max",
                     constants: tuple[m.Constant, ...] = (), term_sets: tuple[m.TermSet, ...] = (),
                     arrays: tuple[m.InputArray, ...] = (), domain: tuple[m.Simplex, ...] = (),
                     expectations: tuple[m.Claim, ...] = (), blocks: tuple[m.RuleBlock, ...] = (),
                     path: str = "<string>", source: str | None = None) -> None: ...

    def __post_init__(self) -> None:
        object.__setattr__(self, "inputs", Variables(self.inputs))
        object.__setattr__(self, "outputs", Variables(self.outputs))

    def __repr__(self) -> str:
        """Short: the whole model would be pages of nested nodes (``str()`` is the text)."""
        name = repr(self.name) if self.name else self.path
        return (f"<RuleBase {name}: {_count(len(self.inputs), 'input')}, "
                f"{_count(len(self.outputs), 'output')}, {_count(len(self.rules), 'rule')}>")

    def input(self, name: str) -> m.InputVariable:
        return _find(self.inputs, name, "input")

    def output(self, name: str) -> m.OutputVariable:
        return _find(self.outputs, name, "output")

    def constant(self, name: str) -> m.Constant:
        return _find(self.constants, name, "constant")

    @property
    def chained(self) -> bool:
        """Whether a rule tests an output: FuzzyLite's chained rules, whose condition on an
        output term reads the conclusions on it of the rules before (docs/dsl.md)."""
        return any(self.is_output(p.variable) for r in self.rules
                   for p in m.propositions(r.antecedent))

    def is_output(self, name: str) -> bool:
        return self.outputs.get(name) is not None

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


def _count(n: int, noun: str) -> str:
    return f"{n} {noun}{'' if n == 1 else 's'}"
