"""What the exporters share: the error for what a format cannot say, and the names to write."""

from __future__ import annotations

import math
from collections.abc import Iterable

from .. import model as m
from ..errors import ExportError
from ..rule_base import RuleBase
from .names import Names

__all__ = ["ExportError", "consequent_values", "foreign_names", "output_range"]


def foreign_names(names: Iterable[str], reserved: frozenset[str], *,
                  fold_case: bool = False) -> dict[str, str]:
    """Each of our names -> a name valid in the target format (``value[2,1]`` ->
    ``value_2_1``), one-to-one; ``reserved`` are the target's own words."""
    names = list(names)
    space = Names(reserved, fold_case=fold_case)
    mapped: dict[str, str] = {}
    for name in names:
        key = space.key(name)
        if "[" not in name and key not in reserved and key not in space.used:
            mapped[name] = name
            space.used.add(key)
    for name in names:
        if name not in mapped:
            mapped[name] = space.add(name)
    return mapped


def consequent_values(rb: RuleBase, output: str) -> list[float]:
    """The constants of an output's consequents and terms, for a range that holds them."""
    values = [t.params[0] for t in rb.output(output).terms]
    for rule in rb.rules:
        for a in rule.consequents:
            if a.output == output and a.value is not None and a.value.is_constant:
                values.append(a.value.constant)
    return [v for v in values if math.isfinite(v)]


def output_range(rb: RuleBase, output: m.OutputVariable) -> tuple[float, float]:
    """The output's universe, or the smallest range holding its constant consequents."""
    if output.universe is not None:
        return output.universe.low, output.universe.high
    values = consequent_values(rb, output.name) or [0.0]
    low, high = min(values), max(values)
    return (low - 1.0, high + 1.0) if low == high else (low, high)
