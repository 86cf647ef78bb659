"""The scalar path of Mamdani rule bases: generated antecedents, then each output's grid.

One point's rule degrees come from the statements the Takagi-Sugeno point path is generated
from (`codegen.degrees`); each output then implies, aggregates and defuzzifies on its grid,
sampled once at compile time (`MamdaniOutput.point`), with no buffer, block or per-rule array.
The numbers are the general path's for a batch of one point. As with `compiled.point_function`,
whatever the generated code cannot decide (bad input, no rule fired without a default) goes to
the general path, which raises its own error.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING

from .codegen import Output, Unsupported, degrees, source
from .compiled import PointFn, point_function
from .consequents import Consequents
from .mamdani import MamdaniOutput

if TYPE_CHECKING:
    from ..rule_base import RuleBase

__all__ = ["mamdani_point"]


def mamdani_point(rb: RuleBase, consequents: Consequents, names: tuple[str, ...],
                  repair: Callable[[int, float], float],
                  no_fire: Callable[[int, tuple[float, ...]], None]) -> PointFn | None:
    """The point function of a rule base whose outputs are all Mamdani and not held, or None
    (other rule bases, and norms or families the generated code does not express)."""
    plans = consequents.outputs
    if not plans or any(o.mamdani is None or o.hold for o in plans):
        return None
    try:
        lines, found = degrees(rb)
    except Unsupported:
        return None
    body = [*lines, f"w = ({''.join(f'{w}, ' for w in found)})"]
    body += [f"n{k}, d{k} = output{k}(w)" for k in range(len(plans))]
    outputs = [Output(o.name, o.average, o.default, o.clip) for o in plans]
    code = source(rb, body, outputs)
    finish = {f"output{k}": _finish(o.mamdani) for k, o in enumerate(plans)
              if o.mamdani is not None}
    return point_function(code, names, None, repair, no_fire, finish)


def _finish(output: MamdaniOutput) -> Callable[[Sequence[float]], tuple[float, float]]:
    """(value, 1.0), or (NaN, 0.0) where no rule fired: the (numerator, denominator) pair the
    point function defuzzifies, takes the default for, or reports no rule fired from."""

    def finish(degrees: Sequence[float]) -> tuple[float, float]:
        value = output.point(degrees)
        return (value, 0.0) if math.isnan(value) else (value, 1.0)

    return finish
