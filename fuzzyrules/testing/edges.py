"""The values of an input where rule bases go wrong most often: the ends of its universe, the
peaks of its terms (both ends of a plateau), their feet, and where two terms cross."""

from __future__ import annotations

import numpy as np

from .. import model as m
from ..engine.membership import FAMILIES, FloatArray

__all__ = ["edge_values"]

_GRID = 1001


def edge_values(v: m.InputVariable) -> tuple[float, ...]:
    """The input's edge values within its universe, ascending, the lower bound first."""
    low, high = v.universe.low, v.universe.high
    params = [p for t in v.terms for p in t.params if low <= p <= high]
    xs = np.unique(np.concatenate([np.linspace(low, high, _GRID), params]))
    found = [low, high, *params]
    for d in _degrees(v, xs):
        top = np.flatnonzero(d >= d.max())
        found += [float(xs[top[0]]), float(xs[top[-1]])] if d.max() > 0 else []
    # crossings on a grid of midpoints, so that one at a round value falls between two points
    mids = low + (np.arange(_GRID - 1) + 0.5) * (high - low) / (_GRID - 1)
    degrees = _degrees(v, mids)
    for i in range(len(degrees)):
        for j in range(i + 1, len(degrees)):
            found += _crossings(mids, degrees[i], degrees[j])
    return tuple(sorted({min(max(x, low), high) for x in found}))


def _degrees(v: m.InputVariable, xs: FloatArray) -> FloatArray:
    """(terms, points) membership degrees, NaN as 0."""
    return np.nan_to_num(np.array([FAMILIES[t.family].membership(xs, t.params)
                                   for t in v.terms]).reshape(len(v.terms), -1), nan=0.0)


def _crossings(xs: FloatArray, a: FloatArray, b: FloatArray) -> list[float]:
    """Where ``a - b`` changes sign while either is above 0, by linear interpolation."""
    d = a - b
    k = np.flatnonzero((d[:-1] * d[1:] < 0) & (np.maximum(a, b)[:-1] > 0))
    return [float(xs[i] - d[i] * (xs[i + 1] - xs[i]) / (d[i + 1] - d[i])) for i in k]
