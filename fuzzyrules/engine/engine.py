"""Compile a `RuleBase` into array code; evaluate it on scalars or numpy arrays.

Points are processed in cache-sized blocks with no Python loop per point. Rule strengths come
from one of two layers (see `strengths`): a product of Gaussians is the exponential of a
quadratic form, so such a layer is one matrix product and one ``exp``; anything else is
evaluated rule by rule. `consequents` turns strengths into outputs, mostly in one more
matrix product.

`backend.Accelerator` adds generated code (see `codegen`): a Python point path for scalar
calls and, with numba, a fused batch kernel. Both give the numpy path's numbers; whenever the
generated code cannot decide a point (bad input, no rule fired), the numpy path runs instead
and raises its own error.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, NoReturn, TypeVar, overload

import numpy as np
import numpy.typing as npt

from ..errors import InputError
from ..language.arithmetic import did_you_mean
from ..model import Proposition
from .backend import Accelerator
from .consequents import Consequents, OutputPlan
from .explanation import Explanation, RuleActivation, proposition_degrees
from .membership import FloatArray
from .strengths import GeneralLayer, Layer, choose_layer

if TYPE_CHECKING:
    from ..rule_base import RuleBase

__all__ = ["Engine", "Explanation", "RuleActivation"]

BLOCK = 2048  # points per block: keeps the (rules, points) strengths in cache
_SCALAR_TYPES = (float, int, np.floating, np.integer)
_T = TypeVar("_T")


@dataclass(frozen=True)
class _Argument:
    """One keyword of `Engine.evaluate`: a plain input, or an input array's block of rows."""

    name: str
    start: int
    shape: tuple[int, ...]

    @property
    def size(self) -> int:
        return math.prod(self.shape)


class Engine:
    """A compiled rule base. Immutable and free of evaluation state, so threads may share it."""

    def __init__(self, rule_base: RuleBase, backend: str = "auto",
                 threads: int | None = None) -> None:
        """``backend``: "auto", "numpy" or "numba" (`backend` module); ``threads``: most
        threads a numba batch is split across (default: every core; batches under
        `backend.THREAD_POINTS` points per thread stay on one)."""
        self.rule_base = rule_base
        self._scalars = tuple(v.name for v in rule_base.inputs)
        self._arguments = _arguments(rule_base)
        self._inputs = tuple(a.name for a in self._arguments)
        self.input_shapes: dict[str, tuple[int, ...]] = {a.name: a.shape for a in self._arguments}
        self._outputs = tuple(v.name for v in rule_base.outputs)
        self._index = {a.name: a for a in self._arguments}
        self._plain = all(not a.shape for a in self._arguments)
        self._low = np.array([v.universe.low if v.outside != "allow" else -np.inf
                              for v in rule_base.inputs])
        self._high = np.array([v.universe.high if v.outside != "allow" else np.inf
                               for v in rule_base.inputs])
        self._low_column = self._low[:, None]
        self._high_column = self._high[:, None]
        self._low_list: list[float] = self._low.tolist()
        self._high_list: list[float] = self._high.tolist()
        self._strict = frozenset(i for i, v in enumerate(rule_base.inputs)
                                 if v.outside == "error")
        self._layer: Layer = choose_layer(rule_base)
        self._consequents = Consequents(rule_base)
        self._general = GeneralLayer(rule_base)
        self._weights = np.array([r.weight for r in rule_base.rules])
        self._simple = self._plain and self._consequents.simple
        self._requested_backend, self._threads = backend, threads
        self._accelerator = Accelerator(rule_base, self._consequents, backend, threads,
                                        self._plain, self._repair, self._no_fire)

    @property
    def inputs(self) -> tuple[str, ...]:
        """The keywords `evaluate` takes: plain inputs, and input arrays by their name."""
        return self._inputs

    @property
    def outputs(self) -> tuple[str, ...]:
        """The keys of what `evaluate` returns."""
        return self._outputs

    @property
    def layer(self) -> str:
        """Which strength layer was compiled: ``"gaussian-product"`` or ``"general"``."""
        return self._layer.name

    def __reduce__(self) -> tuple[Any, ...]:
        # pickle and deepcopy rebuild from the rule base and the backend asked for: the
        # compiled layers hold kernels and closures, and compiling again gives the same engine
        return type(self), (self.rule_base, self._requested_backend, self._threads)

    @property
    def backend(self) -> str:
        """What evaluates batches now: ``"numba"`` or ``"numpy"``."""
        return self._accelerator.name

    def __repr__(self) -> str:
        name = self.rule_base.name or self.rule_base.path
        return (f"<Engine {name}: {len(self._inputs)} inputs, {len(self._outputs)} "
                f"outputs, {len(self.rule_base.rules)} rules, {self.layer} layer, "
                f"{self.backend} backend>")

    # --- evaluation --------------------------------------------------------------------

    @overload
    def evaluate(self, **inputs: float) -> dict[str, float]: ...

    @overload
    def evaluate(self, **inputs: npt.ArrayLike) -> dict[str, float | FloatArray]: ...

    def evaluate(self, **inputs: npt.ArrayLike
                 ) -> dict[str, float] | dict[str, float | FloatArray]:
        """Outputs by name: floats for scalar inputs, else arrays of the broadcast shape."""
        point = self._accelerator.point
        if point is not None:
            found = point(inputs)
            if found is not None:
                if self._accelerator.unattached:  # later calls bind their keywords directly
                    self._accelerator.attach(self, Engine.evaluate)
                return found
        values = self._ordered(inputs)
        if self._simple and all(isinstance(v, _SCALAR_TYPES) for v in values):
            return self._evaluate_point([float(v) for v in values])
        found = self._one_point(self._accelerator.values, values)  # arrays at their shapes
        if found is not None:
            return found
        buffer, shape = self._matrix(values)
        n = buffer.shape[1]
        compiled = self._accelerator.run(buffer)
        if compiled is not None:
            return _by_name(self._outputs, compiled, shape)
        carry: dict[str, float] = {}
        if n <= BLOCK:
            results = self._block(buffer, 0, shape, carry)
        else:
            results = [np.empty(n) for _ in self._outputs]
            for start in range(0, n, BLOCK):
                part = self._block(buffer[:, start:start + BLOCK], start, shape, carry)
                for out, values_ in zip(results, part, strict=True):
                    out[start:start + BLOCK] = values_
        return _by_name(self._outputs, results, shape)

    def _ordered(self, inputs: Mapping[str, Any]) -> list[Any]:
        index = self._index
        if len(inputs) != len(index) or any(k not in index for k in inputs):
            unknown = [k for k in inputs if k not in index]
            if unknown:
                raise InputError("FR502", f"unknown input '{unknown[0]}'"
                                 f"{did_you_mean(unknown[0], index)}; the inputs are "
                                 f"{_names(self._inputs)}")
            missing = [k for k in self._inputs if k not in inputs]
            raise InputError("FR501", f"missing input{'s' if len(missing) > 1 else ''} "
                             f"{_names(missing)}")
        return [inputs[name] for name in self._inputs]

    def _one_point(self, by_point: Callable[[list[float]], _T | None] | None,
                   values: list[Any]) -> _T | None:
        """``by_point`` of ``values`` taken as one point (`_point_of`), or None: no such
        function, a batch, or a point it cannot decide."""
        if by_point is None:
            return None
        flat = self._point_of(values)
        return None if flat is None else by_point(flat)

    def _point_of(self, values: list[Any]) -> list[float] | None:
        """One point's scalar inputs as floats, an input array's cells row by row, when every
        array is a float array of its declared shape and every other input a number; else
        None (a batch)."""
        flat: list[float] = []
        for arg, v in zip(self._arguments, values, strict=True):
            if not arg.shape:
                if not isinstance(v, _SCALAR_TYPES):
                    return None
                flat.append(float(v))
            elif type(v) is np.ndarray and v.shape == arg.shape and v.dtype.kind == "f":
                flat += v.ravel().tolist()
            else:
                return None
        return flat

    def _evaluate_point(self, x: list[float]) -> dict[str, Any]:
        low, high = self._low_list, self._high_list
        for i, v in enumerate(x):
            if not low[i] <= v <= high[i]:  # also catches NaN
                x[i] = self._repair(i, v)
        columns = (self._consequents.matrix @ self._layer.point(x)).tolist()
        return {o.name: self._point_output(o, columns, x) for o in self._consequents.outputs}

    def _no_fire(self, k: int, x: tuple[float, ...]) -> None:
        self._consequents.no_fire(self._outputs[k], np.array(x))

    def _repair(self, i: int, v: float) -> float:
        if not math.isfinite(v):
            raise InputError("FR503", f"input '{self._scalars[i]}' is {_show(v)}; "
                             "inputs must be finite numbers")
        if i in self._strict:
            self._outside(i, v, None)
        return self._low_list[i] if v < self._low_list[i] else self._high_list[i]

    def _point_output(self, o: OutputPlan, columns: list[float], x: list[float]) -> float:
        num = columns[o.const]
        for column, i in o.coefs:
            num += columns[column] * x[i]
        den = columns[o.den]
        if den != 0.0:
            value = num / den if o.average else num
        elif o.default is None:
            self._consequents.no_fire(o.name, np.array(x))
        else:
            value = o.default
        if o.clip is not None:
            value = min(max(value, o.clip[0]), o.clip[1])
        return value

    def _matrix(self, values: list[Any]) -> tuple[FloatArray, tuple[int, ...]]:
        """A buffer whose first rows hold the inputs (one column per point), and the batch
        shape: an input array's own shape trails its value's shape."""
        if self._plain:
            plain = self._plain_matrix(values)
            if plain is not None:
                return plain
        arrays, batches = [], []
        for arg, v in zip(self._arguments, values, strict=True):
            a = np.asarray(v)
            if a.dtype.kind not in "iuf":
                raise InputError("FR506", f"input '{arg.name}' must be real numbers, found "
                                 f"dtype {a.dtype}")
            k = len(arg.shape)
            if k and a.ndim and a.shape[max(a.ndim - k, 0):] != arg.shape:
                raise InputError("FR504", f"input '{arg.name}' must have shape "
                                 f"(..., {', '.join(map(str, arg.shape))}) or be a number, "
                                 f"found shape {a.shape}")
            arrays.append(a)
            batches.append(a.shape[:a.ndim - k] if a.ndim else ())
        shape = batches[0] if batches else ()
        try:
            if any(b != shape for b in batches):
                shape = np.broadcast_shapes(*batches)
        except ValueError:
            shapes = ", ".join(f"{a.name} {b}" for a, b in zip(self._arguments, batches,
                                                                strict=True))
            raise InputError("FR504", f"input shapes do not broadcast: {shapes}") from None
        n = math.prod(shape)
        buffer = np.empty((len(self._scalars) + self._layer.extra, n))
        for arg, a in zip(self._arguments, arrays, strict=True):
            if not arg.shape:
                buffer[arg.start] = (a if a.shape == shape else np.broadcast_to(a, shape)
                                     ).reshape(n)
            elif a.ndim == 0:
                buffer[arg.start:arg.start + arg.size] = a
            else:  # broadcast only where the batch needs it: the wrapper costs ~10 µs
                whole = shape + arg.shape
                full = (a if a.shape == whole else np.broadcast_to(a, whole)).reshape(n, arg.size)
                buffer[arg.start:arg.start + arg.size] = full.T
        return buffer, shape

    def _plain_matrix(self, values: list[Any]) -> tuple[FloatArray, tuple[int, ...]] | None:
        """The common case quickly: plain inputs, all real arrays of one shape; else None."""
        arrays = [np.asarray(v) for v in values]
        shape = arrays[0].shape if arrays else ()  # no inputs: one point, a scalar result
        if any(a.shape != shape or a.dtype.kind not in "iuf" for a in arrays):
            return None
        n = math.prod(shape)
        buffer = np.empty((len(arrays) + self._layer.extra, n))
        for i, a in enumerate(arrays):
            buffer[i] = a.reshape(n)
        return buffer, shape

    def _check(self, x: FloatArray, offset: int, shape: tuple[int, ...]) -> None:
        """Refuse non-finite inputs, apply each input's out-of-universe policy, in place."""
        if not math.isfinite(x.sum()):
            finite = np.isfinite(x)
            if not finite.all():
                col, point = np.argwhere(~finite)[0]
                raise InputError("FR503", f"input '{self._scalars[col]}' is "
                                 f"{_show(x[col, point])} at index "
                                 f"{_at(offset + point, shape)}; inputs must be finite numbers")
        for i in self._strict:
            bad = (x[i] < self._low[i]) | (x[i] > self._high[i])
            if bad.any():
                point = int(np.argmax(bad))
                self._outside(i, x[i, point], _at(offset + point, shape))
        # ufuncs rather than np.clip, whose wrappers cost more than a small block's clipping
        np.maximum(x, self._low_column, out=x)
        np.minimum(x, self._high_column, out=x)

    def _outside(self, i: int, value: float, where: str | None) -> NoReturn:
        u = self.rule_base.inputs[i].universe
        at = f" at index {where}" if where is not None else ""
        raise InputError("FR505", f"input '{self._scalars[i]}' = {value:g}{at} is outside "
                         f"its universe [{u.low:g}, {u.high:g}] (declared 'outside error')")

    def _block(self, buffer: FloatArray, offset: int, shape: tuple[int, ...],
               carry: dict[str, float]) -> list[FloatArray]:
        x = buffer[:len(self._scalars)]
        self._check(x, offset, shape)
        return self._consequents.outputs_of(self._layer.strengths(buffer), x, carry)

    def activations(self, **inputs: Any) -> Any:
        """Every rule's activation (weight x degree), vectorised: shape (rules, *batch).

        What `explain` reports for people, as one array for programs.
        """
        values = self._ordered(inputs)
        found = self._one_point(self._accelerator.activations, values)
        if found is not None:  # one point: no arrays until the last
            return np.array(found)
        buffer, shape = self._matrix(values)
        block = buffer[:len(self._scalars)]
        self._check(block, 0, shape)
        degrees = self._general.degrees(block) * self._weights[:, None]
        return degrees.reshape((len(self.rule_base.rules), *shape))

    # --- explanation -------------------------------------------------------------------

    def explain(self, **inputs: Any) -> Explanation:
        """Each rule's activation (weight x degree) and consequent values, with its position."""
        outputs = self.evaluate(**inputs)
        buffer, shape = self._matrix(self._ordered(inputs))
        block = buffer[:len(self._scalars)]
        self._check(block, 0, shape)
        degrees = self._general.degrees(block)
        final = {k: np.broadcast_to(np.asarray(v, dtype=float), shape).reshape(-1)
                 for k, v in outputs.items()}
        activations = []
        for r, rule in enumerate(self.rule_base.rules):
            values = self._consequents.values(rule, block, final, self.rule_base, degrees)
            consequents = {k: _shaped(z, shape) for k, z in values.items()}
            activations.append(RuleActivation(rule, _shaped(degrees[r] * rule.weight, shape),
                                              consequents, proposition_degrees(
                                                  self.rule_base, rule, block, shape,
                                                  self._reader(r, degrees))))
        named = {name: _shaped(block[i], shape) for i, name in enumerate(self._scalars)}
        return Explanation(named, outputs, tuple(activations))

    def _reader(self, rule: int, degrees: FloatArray) -> Callable[[Proposition], FloatArray]:
        """How rule ``rule``'s conditions on outputs read the rules before it."""
        return lambda p: self._general.read(rule, p, degrees)


def _by_name(names: tuple[str, ...], results: list[FloatArray], shape: tuple[int, ...]
             ) -> dict[str, float | FloatArray]:
    if not shape:
        return {name: float(results[j][0]) for j, name in enumerate(names)}
    return {name: results[j].reshape(shape) for j, name in enumerate(names)}


def _names(names: Any) -> str:
    return ", ".join(f"'{n}'" for n in names)


def _show(v: float) -> str:
    return "NaN" if math.isnan(v) else ("inf" if v > 0 else "-inf")


def _at(point: int, shape: tuple[int, ...]) -> str:
    return str(tuple(int(i) for i in np.unravel_index(point, shape))) if shape else "()"


def _shaped(values: FloatArray, shape: tuple[int, ...]) -> Any:
    return float(values[0]) if not shape else values.reshape(shape)


def _arguments(rb: RuleBase) -> tuple[_Argument, ...]:
    arrays = {a.name: a.shape for a in rb.arrays}
    arguments: list[_Argument] = []
    for i, v in enumerate(rb.inputs):
        if v.array is None:
            arguments.append(_Argument(v.name, i, ()))
        elif not arguments or arguments[-1].name != v.array:
            arguments.append(_Argument(v.array, i, arrays[v.array]))
    return tuple(arguments)
