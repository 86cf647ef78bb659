"""The scalar path of Mamdani rule bases: generated antecedents, then each output's grid.

One point's rule degrees come from the statements the Takagi-Sugeno point path is generated
from (`codegen.degrees`); each output then implies, aggregates and defuzzifies on its grid,
sampled once at compile time (`MamdaniOutput.point`), with no buffer, block or per-rule array.
The numbers are the general path's for a batch of one point. As with `compiled.point_function`,
whatever the generated code cannot decide (bad input, no rule fired without a default) goes to
the general path, which raises its own error.

The common output, a centroid of terms implied by ``min`` or ``product`` and aggregated by
``max``, is generated in full (`centroid_lines`) from the batch's own closed forms
(`mamdani.Closed`): where a single term is positive on the grid, its implied set's area and
moment are closed forms of the term's strength, and only the grid points where terms overlap
are sampled per call. The value agrees with the batch's to rounding (1e-12 of the range).
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any

from .codegen import Output, Unsupported, degrees, source
from .compiled import PointFn, point_function
from .consequents import Consequents
from .mamdani import MamdaniOutput
from .scalar_forms import hedge_form, literal

if TYPE_CHECKING:
    from ..rule_base import RuleBase

__all__ = ["centroid_lines", "mamdani_point"]


def mamdani_point(rb: RuleBase, consequents: Consequents, names: tuple[str, ...],
                  repair: Callable[[int, float], float],
                  no_fire: Callable[[int, tuple[float, ...]], None]) -> PointFn | None:
    """The point function of a rule base whose outputs are all Mamdani and not held, or None
    (other rule bases, and norms or families the generated code does not express)."""
    plans = consequents.outputs
    if not plans or any(o.mamdani is None or o.hold for o in plans):
        return None
    try:
        body, found, _ = degrees(rb)
    except Unsupported:
        return None
    calls: dict[str, Any] = {"bisect": bisect.bisect_left}
    for k, o in enumerate(plans):
        assert o.mamdani is not None
        lines = centroid_lines(k, o.mamdani, found, calls)
        if lines is None:  # the general point of the output's grid, from a tuple of degrees
            body += [f"n{k}, d{k} = output{k}(({''.join(f'{w}, ' for w in found)}))"]
            calls[f"output{k}"] = _finish(o.mamdani)
        else:
            body += lines
    outputs = [Output(o.name, True, o.default, o.clip) for o in plans]  # value = n / d
    return point_function(source(rb, body, outputs), names, None, repair, no_fire, calls)


def _finish(output: MamdaniOutput) -> Callable[[Sequence[float]], tuple[float, float]]:
    """(value, 1.0), or (NaN, 0.0) where no rule fired: the (numerator, denominator) pair the
    point function defuzzifies, takes the default for, or reports no rule fired from."""

    def finish(degrees: Sequence[float]) -> tuple[float, float]:
        value = output.point(degrees)
        return (value, 0.0) if math.isnan(value) else (value, 1.0)

    return finish


def centroid_lines(k: int, output: MamdaniOutput, found: list[str],
                   calls: dict[str, Any]) -> list[str] | None:
    """Statements setting n{k}, d{k} to output ``k``'s moment and area at one point, from the
    rules' degrees ``found``, adding the constants they read to ``calls``; None where the
    output has no closed forms (`MamdaniOutput.closed`)."""
    closed = output.closed
    if closed is None:
        return None
    lines, strength = _strengths(k, output, found)
    areas, moments = [], []
    for t, solo in closed.solos:
        g, name = strength[t], f"{k}_{t}"
        if closed.implication == "product":
            areas.append(f"{g} * {literal(solo.area)}")
            moments.append(f"{g} * {literal(solo.moment)}")
            continue
        calls.update({f"V{name}": solo.values.tolist(), f"B{name}": solo.below.tolist(),
                      f"M{name}": solo.below_moment.tolist(), f"X{name}": solo.above_x.tolist()})
        lines.append(f"j{name} = bisect(V{name}, {g})")
        areas.append(f"(B{name}[j{name}] + {g} * ({solo.values.size} - j{name}))")
        moments.append(f"(M{name}[j{name}] + {g} * X{name}[j{name}])")
    if closed.overlap is not None:
        calls[f"overlap{k}"] = closed.overlap
        # not a{k}: the batch kernel's input arrays are a0..
        lines.append(f"area{k}, moment{k} = overlap{k}("
                     f"{''.join(f'{strength[t]}, ' for t in closed.shared)})")
        areas.append(f"area{k}")
        moments.append(f"moment{k}")
    lines += [f"n{k} = {' + '.join(moments) or '0.0'}", f"d{k} = {' + '.join(areas) or '0.0'}"]
    return lines


def _strengths(k: int, output: MamdaniOutput, found: list[str]
               ) -> tuple[list[str], dict[int, str]]:
    """Statements merging the conclusions' weighted, hedged strengths into each term's
    largest (the batch's order), and the local of each concluded term."""
    lines: list[str] = []
    merged: dict[int, str] = {}
    for i, c in enumerate(output.conclusions):
        w = found[c.rule]
        if c.weight != 1.0:  # w * 1.0 is w
            lines.append(f"c{k}_{i} = {w} * {literal(c.weight)}")
            w = f"c{k}_{i}"
        for j, hedge in enumerate(reversed(c.hedges)):
            lines.append(f"c{k}_{i}_{j} = {hedge_form(hedge).format(m=w)}")
            w = f"c{k}_{i}_{j}"
        before = merged.get(c.term, "0.0")
        lines.append(f"g{k}_{i} = ({w} if {w} > {before} else {before})")
        merged[c.term] = f"g{k}_{i}"
    return lines, merged
