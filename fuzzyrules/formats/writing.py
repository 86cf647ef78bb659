"""What the exporters share: the error for what a format cannot say, and the names to write."""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable

from .. import model as m
from ..engine.operators import HEDGES
from ..errors import ExportError
from ..rule_base import RuleBase
from .names import ELEMENT, Names

__all__ = ["ExportError", "consequent_values", "foreign_names", "output_range",
           "refuse_power_hedges", "widened"]


def foreign_names(names: Iterable[str], problem: Callable[[str], str | None], target: str
                  ) -> dict[str, str]:
    """Each of our names -> the name written in ``target``: itself, or for an input array's
    element ``value[2,1]`` a free ``value_2_1`` (no target has arrays). `ExportError` names
    a name ``problem`` objects to (it says why the target cannot hold it, or None)."""
    names = list(names)
    space = Names(names)
    mapped: dict[str, str] = {}
    for name in names:
        element = ELEMENT.fullmatch(name)
        written = space.add(f"{element.group(1)}_{element.group(2).replace(',', '_')}") \
            if element else name
        why = problem(written)
        if why is not None:
            raise ExportError(f"{target} cannot hold the name '{name}': {why}")
        mapped[name] = written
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


SAME_ON_BOTH_GRIDS = ("centroid", "mean_of_maximum")  # defined alike by FuzzyLite and MATLAB


def widened(o: m.OutputVariable) -> tuple[float, float]:
    """The range whose ``resolution`` midpoints of equal divisions (FuzzyLite's grid) are the
    ``resolution`` points from end to end of ``o``'s universe (MATLAB's): half a step wider
    at each end. `ExportError` where the two tools' defuzzifiers differ on those points."""
    assert o.universe is not None and o.resolution is not None
    if o.defuzzifier not in SAME_ON_BOTH_GRIDS or o.clip or o.resolution < 2:
        raise ExportError(f"output '{o.name}': FuzzyLite samples midpoints of divisions, and "
                          f"{o.defuzzifier} on MATLAB's {o.resolution} points"
                          f"{' with its range clipped' if o.clip else ''} has no equivalent "
                          "there")
    half = 0.5 * (o.universe.high - o.universe.low) / (o.resolution - 1)
    return o.universe.low - half, o.universe.high + half


def refuse_power_hedges(rule: m.Rule, target: str) -> None:
    """`ExportError` naming a power hedge of ``rule`` (``power(3)``): FuzzyLite's hedges, in
    FLL and in FCL, are its words, none of which is a cube or another power."""
    hedges = [h for p in m.propositions(rule.antecedent) for h in p.hedges] + \
        [h for a in rule.consequents for h in a.hedges]
    power = next((h for h in hedges if h not in HEDGES), None)
    if power is not None:
        raise ExportError(f"{rule.label}: {target} has no power hedge '{power}' "
                          "(FuzzyLite's hedges are not, very, somewhat, extremely, seldom, "
                          "any); write it to .rules or .fis")
