"""Defuzzifiers of Mamdani outputs: from fuzzy sets sampled on a grid to one value each.

Every function takes the grid ``x`` (resolution,) and memberships ``mu`` (points, resolution)
and returns (points,), NaN where a set is 0 everywhere (no rule fired). Two grids, two tools'
definitions, so files from either agree with it:

- FuzzyLite's (``resolution N``): the midpoints of N equal divisions of the universe, the
  centroid and bisector as midpoint-rule integrals, the bisector the mean of the points where
  the cumulative area is closest to half, the maxima among points of positive membership.
- MATLAB's (``points N``): N points from end to end (``linspace``), the bisector the first
  point where the cumulative area reaches half, the smallest and largest of maximum the
  maximising points of smallest and largest absolute value (``defuzz.m``).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import numpy.typing as npt

from .membership import FloatArray

Mask = npt.NDArray[np.bool_]

__all__ = ["DEFUZZIFIERS", "grid", "point_defuzzifier"]

Defuzzify = Callable[[FloatArray, FloatArray], FloatArray]
PointDefuzzify = Callable[[FloatArray, FloatArray], float]


def grid(low: float, high: float, resolution: int, points: bool) -> FloatArray:
    """The points a Mamdani output is sampled at (the module docstring says which)."""
    if points:
        return np.linspace(low, high, resolution)
    return low + (np.arange(resolution) + 0.5) * ((high - low) / resolution)


def _divided(num: FloatArray, den: FloatArray, ok: Mask) -> FloatArray:
    """num / den where ``ok``, NaN elsewhere: no division there, so no warning to silence
    (``np.errstate`` costs more than the arithmetic on one point's set)."""
    return np.divide(num, den, out=np.full(np.broadcast_shapes(num.shape, den.shape), np.nan),
                     where=ok)


def _centroid(x: FloatArray, mu: FloatArray) -> FloatArray:
    area = mu.sum(axis=1)
    return _divided(mu @ x, area, area > 0.0)


def _bisector_fuzzylite(x: FloatArray, mu: FloatArray) -> FloatArray:
    cumulative = np.cumsum(mu, axis=1)
    total = cumulative[:, -1:]
    distance = np.abs(_divided(cumulative, total, total > 0.0) - 0.5)  # NaN rows: none closest
    closest = distance == distance.min(axis=1, keepdims=True)
    return _masked_mean(x, closest, total[:, 0] > 0.0)


def _bisector_matlab(x: FloatArray, mu: FloatArray) -> FloatArray:
    cumulative = np.cumsum(mu, axis=1)
    total = cumulative[:, -1]
    first = np.argmax(cumulative >= total[:, None] / 2.0, axis=1)
    return np.where(total > 0.0, x[first], np.nan)


def _maxima(mu: FloatArray) -> tuple[Mask, Mask]:
    """Where each set takes its largest value, and whether it has a positive one."""
    top = mu.max(axis=1, keepdims=True)
    return (mu == top) & (mu > 0.0), top[:, 0] > 0.0


def _masked_mean(x: FloatArray, mask: Mask, fired: Mask) -> FloatArray:
    count = mask.sum(axis=1)
    return _divided(mask @ x, count, fired & (count > 0))


def _mean_of_maximum(x: FloatArray, mu: FloatArray) -> FloatArray:
    mask, fired = _maxima(mu)
    return _masked_mean(x, mask, fired)


def _pick(x: FloatArray, mask: Mask, fired: Mask, key: FloatArray,
          smallest: bool) -> FloatArray:
    """Per row, the x of the masked point of smallest (or largest) ``key``."""
    fill = np.inf if smallest else -np.inf
    keyed = np.where(mask, key[None, :], fill)
    index = keyed.argmin(axis=1) if smallest else keyed.argmax(axis=1)
    return np.where(fired, x[index], np.nan)


def _extreme(smallest: bool, absolute: bool) -> Defuzzify:
    def defuzzify(x: FloatArray, mu: FloatArray) -> FloatArray:
        mask, fired = _maxima(mu)
        return _pick(x, mask, fired, np.abs(x) if absolute else x, smallest)

    return defuzzify


# (name, MATLAB's grid) -> defuzzifier
DEFUZZIFIERS: dict[tuple[str, bool], Defuzzify] = {
    ("centroid", False): _centroid,
    ("centroid", True): _centroid,
    ("bisector", False): _bisector_fuzzylite,
    ("bisector", True): _bisector_matlab,
    ("mean_of_maximum", False): _mean_of_maximum,
    ("mean_of_maximum", True): _mean_of_maximum,
    ("smallest_of_maximum", False): _extreme(smallest=True, absolute=False),
    ("smallest_of_maximum", True): _extreme(smallest=True, absolute=True),
    ("largest_of_maximum", False): _extreme(smallest=False, absolute=False),
    ("largest_of_maximum", True): _extreme(smallest=False, absolute=True),
}


def _centroid_point(x: FloatArray, mu: FloatArray) -> float:
    """`_centroid` of one set (resolution,): the same sum and product, as floats."""
    area = float(mu.sum())
    return float((mu[None, :] @ x)[0]) / area if area > 0.0 else math.nan


def point_defuzzifier(name: str, points: bool) -> PointDefuzzify:
    """The defuzzifier of one set (resolution,) to a float: the centroid without a batch's
    arrays and masks, the others as a batch of one."""
    if name == "centroid":
        return _centroid_point
    batch = DEFUZZIFIERS[(name, points)]
    return lambda x, mu: float(batch(x, mu[None, :])[0])
