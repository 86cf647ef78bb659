"""Membership-function families: each a small pure function vectorised over numpy arrays.

A family is declared once, under the word the rule language uses for it, with its parameter
names and a validator. Values follow FuzzyLite's conventions at the edges (a triangle's peak,
infinite shoulders), so rule bases exchanged with it evaluate the same. NaN propagates.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ..limits import MAX_SCALE, MIN_SCALE

__all__ = ["FAMILIES", "Family", "FloatArray", "family"]

FloatArray = npt.NDArray[np.float64]
Validator = Callable[[Sequence[float]], str | None]
Kernel = Callable[..., FloatArray]


@dataclass(frozen=True)
class Family:
    """``name(params)``: ``arity`` is the parameter count, or None for a list of (x, y) points."""

    name: str
    params: tuple[str, ...]
    kernel: Kernel
    validate: Validator
    doc: str
    arity: int | None
    infinite_ok: tuple[int, ...] = ()

    @property
    def batchable(self) -> bool:
        """Whether the kernel broadcasts over parameter columns, so terms share one call."""
        return self.arity is not None

    def membership(self, x: npt.ArrayLike, params: Sequence[float]) -> FloatArray:
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            return self.kernel(np.asarray(x, dtype=np.float64), *params)


def _accept(params: Sequence[float]) -> str | None:
    return None


def family(name: str, params: str, doc: str, *, check: Validator = _accept,
           arity: int | None = -1, infinite_ok: tuple[int, ...] = (),
           scales: tuple[int, ...] = (), compares: bool = False) -> Callable[[Kernel], Family]:
    """Make ``kernel(x, *params)`` the `Family` called ``name``; ``check`` explains invalid
    parameters. `FAMILIES` at the end of this module lists every family.

    Unless the kernel only ``compares`` x with its parameters, every finite parameter must
    lie within +-MAX_SCALE; those at the positions in ``scales`` (a sigma or a width, squared
    or divided by) must also be at least MIN_SCALE, so no difference, square or quotient in a
    kernel overflows into NaN.
    """
    names = tuple(p.strip() for p in params.split(",") if p.strip())

    def make(kernel: Kernel) -> Family:
        validate = _bounded(names, scales, check, limit=math.inf if compares else MAX_SCALE)
        return Family(name, names, kernel, validate, doc, len(names) if arity == -1 else arity,
                      infinite_ok)

    return make


def _bounded(names: tuple[str, ...], scales: tuple[int, ...], check: Validator, *,
             limit: float) -> Validator:
    def bounded(p: Sequence[float]) -> str | None:
        for i, v in enumerate(p):
            what = names[i] if i < len(names) else "a point coordinate"
            if math.isfinite(v) and abs(v) > limit:
                return f"{what} must lie within +-{MAX_SCALE:g}, found {v:g}"
        for i in scales:
            if 0 < p[i] < MIN_SCALE:
                return f"{names[i]} must be at least {MIN_SCALE:g}, found {p[i]:g}"
        return check(p)

    return bounded


def _nan_mask(x: FloatArray) -> FloatArray:
    return np.where(np.isnan(x), np.nan, 1.0)


def _num(v: float) -> str:
    return str(int(v)) if float(v).is_integer() else repr(float(v))


def _ordered(*names: str) -> Validator:
    def check(p: Sequence[float]) -> str | None:
        for i in range(len(p) - 1):
            if p[i] > p[i + 1]:
                return (f"{names[i]} must not exceed {names[i + 1]}: "
                        f"found {_num(p[i])} > {_num(p[i + 1])}")
        if p[0] == p[-1]:
            return f"{names[0]} and {names[-1]} must differ: both are {_num(p[0])}"
        return None

    return check


def _positive(*names: str) -> Validator:
    """Each named parameter (by position in ``params``) must be > 0."""

    def check(p: Sequence[float]) -> str | None:
        for index, name in enumerate(names):
            if name and not p[index] > 0:
                return f"{name} must be positive, found {_num(p[index])}"
        return None

    return check


def _nonzero(index: int, name: str) -> Validator:
    def check(p: Sequence[float]) -> str | None:
        return None if p[index] != 0 else f"{name} must not be zero"

    return check


def _distinct(p: Sequence[float]) -> str | None:
    return None if p[0] != p[1] else f"start and end must differ: both are {_num(p[0])}"


def _points(p: Sequence[float]) -> str | None:
    xs, ys = p[0::2], p[1::2]
    if len(xs) < 2:
        return f"needs at least 2 points, found {len(xs)}"
    for i in range(len(xs) - 1):
        if xs[i] > xs[i + 1]:
            return f"point x values must not decrease: {_num(xs[i])} then {_num(xs[i + 1])}"
    bad = next((y for y in ys if not 0.0 <= y <= 1.0), None)
    if bad is not None:
        return f"point y values must lie in [0, 1], found {_num(bad)}"
    return None


@family("gaussian", "mean, sigma", "exp(-(x - mean)^2 / (2 sigma^2))",
        check=_positive("", "sigma"), scales=(1,))
def gaussian(x: FloatArray, mean: float, sigma: float) -> FloatArray:
    return _nan_mask(x) * np.exp(-np.square(x - mean) / (2.0 * sigma * sigma))


@family("triangle", "a, b, c", "0 outside [a, c], rising to 1 at b",
        check=_ordered("a", "b", "c"), infinite_ok=(0, 2))
def triangle(x: FloatArray, a: float, b: float, c: float) -> FloatArray:
    rising = (x - a) / (b - a)
    falling = (c - x) / (c - b)
    inside = np.where(x < b, rising, falling)
    top = (x == b) | ((a == -math.inf) & (x < b)) | ((c == math.inf) & (x > b))
    return _nan_mask(x) * np.where((x < a) | (x > c), 0.0, np.where(top, 1.0, inside))


@family("trapezoid", "a, b, c, d", "0 outside [a, d], 1 on [b, c], linear between",
        check=_ordered("a", "b", "c", "d"), infinite_ok=(0, 3))
def trapezoid(x: FloatArray, a: float, b: float, c: float, d: float) -> FloatArray:
    rising = (x - a) / (b - a)
    falling = (d - x) / (d - c)
    top = ((b <= x) & (x <= c)) | ((a == -math.inf) & (x < b)) | ((d == math.inf) & (x > c))
    inside = np.where(x < b, rising, falling)
    return _nan_mask(x) * np.where((x < a) | (x > d), 0.0, np.where(top, 1.0, inside))


@family("bell", "center, width, slope", "1 / (1 + |(x - center) / width|^(2 slope))",
        check=_positive("", "width", "slope"), scales=(1,))
def bell(x: FloatArray, center: float, width: float, slope: float) -> FloatArray:
    return _nan_mask(x) / (1.0 + np.power(np.abs((x - center) / width), 2.0 * slope))


@family("sigmoid", "inflection, slope", "1 / (1 + exp(-slope (x - inflection)))",
        check=_nonzero(1, "slope"))
def sigmoid(x: FloatArray, inflection: float, slope: float) -> FloatArray:
    return _nan_mask(x) / (1.0 + np.exp(-slope * (x - inflection)))


@family("ramp", "start, end", "0 at start, 1 at end, linear between (falls if end < start)",
        check=_distinct)
def ramp(x: FloatArray, start: float, end: float) -> FloatArray:
    # (x - start) / (end - start) serves both directions; negating both terms is exact
    # np.minimum/np.maximum: np.clip's wrappers cost more than a small block's ramp
    return np.minimum(np.maximum((x - start) / (end - start), 0.0), 1.0)


@family("power", "n", "x^n on [0, 1] (0 below, 1 above): the paper's eq. 38",
        check=_positive("n"))
def power(x: FloatArray, n: float) -> FloatArray:
    return _nan_mask(x) * np.power(np.minimum(np.maximum(x, 0.0), 1.0), n)


@family("singleton", "value", "1 at value, 0 elsewhere", compares=True)
def singleton(x: FloatArray, value: float) -> FloatArray:
    return _nan_mask(x) * (x == value)


@family("piecewise", "", "linear through (x, y) points, flat beyond the ends",
        check=_points, arity=None)
def piecewise(x: FloatArray, *flat: float) -> FloatArray:
    xs, ys = np.asarray(flat[0::2]), np.asarray(flat[1::2])
    return _nan_mask(x) * np.interp(x, xs, ys)


# --- the rest of FuzzyLite's families: one each, the same values as pyfuzzylite 8 ----------


def _differ(first: str, second: str) -> Validator:
    def check(p: Sequence[float]) -> str | None:
        return None if p[0] != p[1] else f"{first} and {second} must differ: both are " \
                                            f"{_num(p[0])}"

    return check


def _increasing(first: str, second: str) -> Validator:
    def check(p: Sequence[float]) -> str | None:
        return None if p[0] < p[1] else f"{first} must be below {second}: found " \
                                           f"{_num(p[0])} >= {_num(p[1])}"

    return check


def _unit(p: Sequence[float]) -> str | None:
    return None if 0.0 <= p[0] <= 1.0 else f"value must lie in [0, 1], found {_num(p[0])}"


def _slopes(p: Sequence[float]) -> str | None:
    return None if p[1] != 0 and p[2] != 0 else "rising and falling must not be zero"


def _logistic(x: FloatArray, inflection: float, slope: float) -> FloatArray:
    return 1.0 / (1.0 + np.exp(-slope * (x - inflection)))


def _s_curve(x: FloatArray, start: float, end: float) -> FloatArray:
    """0 up to start, two parabolas meeting at the midpoint, 1 from end on (NaN gives 1)."""
    low = 2.0 * np.square((x - start) / (end - start))
    high = 1.0 - 2.0 * np.square((x - end) / (end - start))
    return np.where(x <= start, 0.0,
                    np.where(x <= 0.5 * (start + end), low, np.where(x < end, high, 1.0)))


def _z_curve(x: FloatArray, start: float, end: float) -> FloatArray:
    """1 up to start, two parabolas meeting at the midpoint, 0 from end on (NaN gives 0)."""
    high = 1.0 - 2.0 * np.square((x - start) / (end - start))
    low = 2.0 * np.square((x - end) / (end - start))
    return np.where(x <= start, 1.0,
                    np.where(x < 0.5 * (start + end), high, np.where(x < end, low, 0.0)))


@family("rectangle", "start, end", "1 on [start, end], 0 elsewhere",
        check=_ordered("start", "end"), infinite_ok=(0, 1), compares=True)
def rectangle(x: FloatArray, start: float, end: float) -> FloatArray:
    return _nan_mask(x) * ((start <= x) & (x <= end))


@family("gaussian_product", "mean_a, sigma_a, mean_b, sigma_b",
        "a Gaussian rising to mean_a, 1 between the means, a Gaussian falling after mean_b",
        check=_positive("", "sigma_a", "", "sigma_b"), scales=(1, 3))
def gaussian_product(x: FloatArray, mean_a: float, sigma_a: float, mean_b: float,
                     sigma_b: float) -> FloatArray:
    left = np.where(x < mean_a, gaussian.kernel(x, mean_a, sigma_a), 1.0)
    right = np.where(x > mean_b, gaussian.kernel(x, mean_b, sigma_b), 1.0)
    return _nan_mask(x) * left * right


@family("sigmoid_difference", "left, rising, falling, right",
        "|sigmoid(left, rising) - sigmoid(right, falling)|: a bump between two sigmoids",
        check=_slopes)
def sigmoid_difference(x: FloatArray, left: float, rising: float, falling: float,
                       right: float) -> FloatArray:
    return _nan_mask(x) * np.abs(_logistic(x, left, rising) - _logistic(x, right, falling))


@family("sigmoid_product", "left, rising, falling, right",
        "sigmoid(left, rising) * sigmoid(right, falling)", check=_slopes)
def sigmoid_product(x: FloatArray, left: float, rising: float, falling: float,
                    right: float) -> FloatArray:
    return _nan_mask(x) * _logistic(x, left, rising) * _logistic(x, right, falling)


@family("s_shape", "start, end", "0 before start, a smooth S up to 1 at end",
        check=_increasing("start", "end"))
def s_shape(x: FloatArray, start: float, end: float) -> FloatArray:
    return _nan_mask(x) * _s_curve(x, start, end)


@family("z_shape", "start, end", "1 before start, a smooth Z down to 0 at end",
        check=_increasing("start", "end"))
def z_shape(x: FloatArray, start: float, end: float) -> FloatArray:
    return _nan_mask(x) * _z_curve(x, start, end)


@family("pi_shape", "bottom_left, top_left, top_right, bottom_right",
        "s_shape(bottom_left, top_left) * z_shape(top_right, bottom_right)",
        check=_ordered("bottom_left", "top_left", "top_right", "bottom_right"))
def pi_shape(x: FloatArray, bottom_left: float, top_left: float, top_right: float,
             bottom_right: float) -> FloatArray:
    return _nan_mask(x) * _s_curve(x, bottom_left, top_left) \
        * _z_curve(x, top_right, bottom_right)


@family("cosine", "center, width", "(1 + cos(2 pi (x - center) / width)) / 2 within "
        "width / 2 of center, 0 elsewhere", check=_positive("", "width"), scales=(1,))
def cosine(x: FloatArray, center: float, width: float) -> FloatArray:
    within = np.isfinite(x) & (x >= center - 0.5 * width) & (x <= center + 0.5 * width)
    bump = 0.5 * (1.0 + np.cos(2.0 / width * np.pi * (x - center)))
    return _nan_mask(x) * np.where(within, bump, 0.0)


@family("spike", "center, width", "exp(-|10 (x - center) / width|)",
        check=_positive("", "width"), scales=(1,))
def spike(x: FloatArray, center: float, width: float) -> FloatArray:
    return _nan_mask(x) * np.exp(-np.abs(10.0 / width * (x - center)))


@family("concave", "inflection, end", "(end - inflection) / (2 end - inflection - x) rising "
        "to 1 at end (falling when end < inflection)", check=_differ("inflection", "end"))
def concave(x: FloatArray, inflection: float, end: float) -> FloatArray:
    rising = (inflection <= end) & (x < end)
    falling = (inflection >= end) & (x > end)
    value = np.where(rising, (end - inflection) / (2.0 * end - inflection - x),
                     np.where(falling, (inflection - end) / (inflection - 2.0 * end + x), 1.0))
    return _nan_mask(x) * value


@family("binary", "start, direction", "1 from start on towards direction (e.g. inf), "
        "0 on the other side", check=_differ("start", "direction"), infinite_ok=(1,),
        compares=True)
def binary(x: FloatArray, start: float, direction: float) -> FloatArray:
    on = ((direction > start) & (x >= start)) | ((direction < start) & (x <= start))
    return _nan_mask(x) * np.where(on, 1.0, 0.0)


@family("constant", "value", "value everywhere: a degree that does not depend on x",
        check=_unit, compares=True)
def constant(x: FloatArray, value: float) -> FloatArray:
    return _nan_mask(x) * value


@family("arc", "start, end", "a quarter circle from 0 at start to 1 at end, 1 beyond end",
        check=_differ("start", "end"))
def arc(x: FloatArray, start: float, end: float) -> FloatArray:
    radius = end - start
    center = start + radius  # `end`, as FuzzyLite rounds it
    rising = start < end
    inside = np.where(rising, (start <= x) & (x <= center), (center <= x) & (x <= start))
    beyond = np.where(rising, x > end, x < end)
    curve = np.sqrt(np.maximum(radius * radius - np.square(x - center), 0.0)) / abs(radius)
    return _nan_mask(x) * np.where(inside, curve, np.where(beyond, 1.0, 0.0))


@family("semi_ellipse", "start, end", "the upper half of an ellipse over [start, end]",
        check=_increasing("start", "end"))
def semi_ellipse(x: FloatArray, start: float, end: float) -> FloatArray:
    radius = 0.5 * (end - start)
    curve = np.sqrt(np.maximum(radius * radius - np.square(x - (start + radius)), 0.0)) / radius
    return _nan_mask(x) * np.where((x >= start) & (x <= end), curve, 0.0)


FAMILIES: dict[str, Family] = {f.name: f for f in (
    gaussian,
    triangle,
    trapezoid,
    bell,
    sigmoid,
    ramp,
    power,
    singleton,
    piecewise,
    rectangle,
    gaussian_product,
    sigmoid_difference,
    sigmoid_product,
    s_shape,
    z_shape,
    pi_shape,
    cosine,
    spike,
    concave,
    binary,
    constant,
    arc,
    semi_ellipse,
)}
