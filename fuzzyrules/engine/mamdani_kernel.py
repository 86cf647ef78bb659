"""The batch kernel of Mamdani rule bases: the scalar path's closed forms, compiled by numba.

A centroid of terms implied by ``min`` or ``product`` and aggregated by ``max`` is the same
arithmetic per point as the generated scalar path (`mamdani_point.centroid_lines`): the rules'
degrees, each term's largest strength, the closed-form area and moment of each term where it
alone is positive (a binary search under ``min``), and one loop over the grid points where
terms overlap. Here the constants those statements read are written into the numba module as
arrays (`definitions`, hashed with the rest of its text, so the disk cache never serves
another grid's code), and the overlap becomes a compiled loop. Every other defuzzifier,
aggregation or implication stays on numpy: `mamdani_source` raises `Unsupported` naming it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from .codegen import Output, Source, Unsupported, degrees, source
from .consequents import Consequents
from .mamdani import Overlap
from .mamdani_point import centroid_lines
from .membership import FloatArray

if TYPE_CHECKING:
    from .. import model as m
    from ..rule_base import RuleBase

__all__ = ["MAMDANI_RULES", "mamdani_source"]

MAMDANI_RULES = 300  # most rules of a generated Mamdani kernel (`backend.NUMBA_RULES`)

# what the generated body calls besides its arrays: ``bisect.bisect_left`` on a sorted array;
# the overlap loops may sum in any order (1e-12 of the range, as the scalar path's sums do)
_HEADER = """import numpy as np
overlap_jit = njit(cache=True, nogil=True, error_model="numpy", fastmath={"reassoc"})


@core_jit
def bisect(values, g):
    return np.searchsorted(values, g)


def _array(text, *shape):
    return np.frombuffer(bytes.fromhex(text), dtype=np.float64).reshape(shape)
"""

# the implied degree of strength {g} on a term's degree {t}, as the numpy norm computes it
_IMPLIED = {"min": "{g} if {g} < {t} else {t}", "product": "{g} * {t}"}


def mamdani_source(rb: RuleBase, consequents: Consequents) -> tuple[Source, str]:
    """The generated source of a rule base whose outputs are all Mamdani centroids under
    ``max`` with ``min`` or ``product`` implication, and the module definitions its body
    reads (`compiled.numba_module`); raises `Unsupported` naming anything else."""
    plans = consequents.outputs
    others = [o.name for o in plans if o.mamdani is None]
    if others:
        raise Unsupported(f"Mamdani outputs beside weighted outputs ({', '.join(others)})")
    held = [o.name for o in plans if o.hold]
    if held:
        raise Unsupported(f"held Mamdani outputs ({', '.join(held)})")
    if len(rb.rules) > MAMDANI_RULES:
        raise Unsupported(f"a Mamdani rule base of more than {MAMDANI_RULES} rules")
    body, found, compiled = degrees(rb)
    calls: dict[str, Any] = {}
    for k, o in enumerate(plans):
        assert o.mamdani is not None
        variable = rb.output(o.name)
        if not o.mamdani.conclusions:  # no rule concludes it: it never fires
            body += [f"n{k} = 0.0", f"d{k} = 0.0"]
            continue
        lines = centroid_lines(k, o.mamdani, found, calls)
        if lines is None:
            raise Unsupported(_why(o.name, variable))
        body += lines
    outputs = [Output(o.name, True, o.default, o.clip) for o in plans]  # value = n / d
    return source(rb, body, outputs, None, compiled), definitions(calls)


def _why(name: str, variable: m.OutputVariable) -> str:
    """What the kernel does not compile about a Mamdani output without closed forms."""
    form = (variable.defuzzifier, variable.implication, variable.aggregate)
    if form[0] == "centroid" and form[1] in _IMPLIED and form[2] == "max":
        return f"a Mamdani output ({name}) with a term that is not finite on its grid"
    return (f"a Mamdani output ({name}) other than a centroid of min or product implication "
            f"under max aggregation (here {form[0]} of {form[1]} under {form[2]})")


def definitions(calls: dict[str, Any]) -> str:
    """Module text defining what `centroid_lines` put into ``calls``: its lists as arrays,
    its overlaps as compiled loops."""
    lines = [_HEADER]
    for name, value in calls.items():
        if isinstance(value, Overlap):
            lines += _overlap_lines(name, value)
        else:
            lines.append(f"{name} = {_array(np.asarray(value, dtype=np.float64))}")
    return "\n".join(lines) + "\n"


def _array(values: FloatArray) -> str:
    """An array as exact source text: its bytes in hex, read back by the module's ``_array``."""
    shape = "".join(f", {n}" for n in values.shape)
    return f'_array("{np.ascontiguousarray(values).tobytes().hex()}"{shape})'


def _overlap_lines(name: str, overlap: Overlap) -> list[str]:
    """``name(g0, g1, ...) -> (area, moment)`` over the overlap's grid points: per point the
    largest implied degree (at least 0.0, as numpy's ``initial``), then both sums."""
    terms = len(overlap.table)
    gs = [f"g{t}" for t in range(terms)]
    lines = [f"{name}_table = {_array(overlap.table)}", f"{name}_x = {_array(overlap.x)}",
             "", "", "@overlap_jit", f"def {name}({', '.join(gs)}):", "    area = 0.0",
             "    moment = 0.0", f"    for i in range({overlap.x.size}):", "        mu = 0.0"]
    form = _IMPLIED[overlap.implication]
    for t, g in enumerate(gs):
        lines += [f"        t = {name}_table[{t}, i]",
                  f"        v = {form.format(g=g, t='t')}", "        mu = v if v > mu else mu"]
    lines += ["        area += mu", f"        moment += mu * {name}_x[i]",
              "    return area, moment", ""]
    return lines
