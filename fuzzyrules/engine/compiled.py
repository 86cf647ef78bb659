"""Turn generated source into callables: plain Python always, numba when it is installed.

The point function serves scalar calls: the generated body inline in plain Python on the numpy
backend, a call of numba's ``core`` on the numba one; the numba module adds the batch kernel.
Numba's ``cache=True`` needs a real file, so the numba module is written to the cache directory
(``$FUZZYRULES_CACHE``, else ``$XDG_CACHE_HOME/fuzzyrules``, else ``~/.cache/fuzzyrules``)
under the hash of its source: each rule base is JIT-compiled once per machine, and later
processes load the machine code from numba's cache beside the file.
"""

from __future__ import annotations

import builtins
import functools
import hashlib
import importlib.metadata
import importlib.util
import itertools
import keyword
import math
import os
import re
import sys
import tempfile
import threading
from collections import Counter
from collections.abc import Callable, Mapping, Sequence
from importlib import resources
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np

from ..cache import cache_dir
from .codegen import Source, finish_lines
from .scalar_forms import literal
from .tables import Tables

__all__ = [
    "ActivationsFn",
    "PointFn",
    "ValuesFn",
    "activations_function",
    "keywords",
    "numba_available",
    "numba_key",
    "numba_module",
    "numba_version",
    "point_function",
    "table_module",
    "table_point_function",
    "values_function",
]

PointFn = Callable[[Mapping[str, Any]], "dict[str, float] | None"]
ValuesFn = Callable[[list[float]], "dict[str, float] | None"]
ActivationsFn = Callable[[list[float]], "list[float] | None"]
_SCALARS = (float, int, np.floating, np.integer)

# error_model="numpy": a division by zero gives inf or NaN as in numpy, never an exception
_NUMBA_HEADER = """from math import exp, sqrt, pow
from numba import njit
INF = float("inf")
NAN = float("nan")
core_jit = njit(cache=True, nogil=True, error_model="numpy")
kernel_jit = njit(cache=True, nogil=True, error_model="numpy")"""

# appended to `table_kernel`'s text: each function jitted (callees first, looked up as globals)
_TABLE_FOOTER = """from numba import njit
_jit = njit(cache=True, nogil=True, error_model="numpy")
membership = _jit(membership)
hedge = _jit(hedge)
norm = _jit(norm)
kernel = _jit(kernel)
"""

_modules: dict[str, ModuleType] = {}
_lock = threading.Lock()


def numba_available() -> bool:
    return importlib.util.find_spec("numba") is not None


def numba_version() -> str:
    """The installed numba's version, read without importing numba."""
    return importlib.metadata.version("numba")


def numba_module(source: Source, definitions: str = "") -> ModuleType:
    """The numba-compiled ``core`` and ``kernel`` of ``source``, from the disk cache if there;
    ``definitions``: module text the body reads (a Mamdani output's arrays and loops)."""
    return _numba(source.module(f"{_NUMBA_HEADER}\n{definitions}" if definitions
                                else _NUMBA_HEADER))


def table_module() -> ModuleType:
    """`table_kernel` compiled by numba: one module for every rule base, cached on disk."""
    text = resources.files(__package__).joinpath("table_kernel.py").read_text("utf-8")
    return _numba(f"{text}\n\n{_TABLE_FOOTER}")


def numba_key(text: str) -> str:
    """The cache name of a numba module: a hash of its whole text and of numba's version, so
    a change of generated code, header or numba compiles again rather than loading stale code."""
    return hashlib.sha256(f"{text}\0{numba_version()}".encode()).hexdigest()[:24]


def _numba(text: str) -> ModuleType:
    key = numba_key(text)
    with _lock:
        if key not in _modules:
            _modules[key] = _import(_write(text, key), key)
        return _modules[key]


def _write(text: str, key: str) -> Path:
    """The module file, written atomically into the cache, or, if the cache is read-only,
    into a private temporary directory of this process (mode 0700, never a shared, guessable
    name: numba loads what it finds beside the module)."""
    for folder in (cache_dir(), None):
        folder = folder or _private_folder()
        path = folder / f"rules_{key}.py"
        try:
            if path.exists() and path.read_text() == text:
                return path
            folder.mkdir(parents=True, exist_ok=True)
            fd, temporary = tempfile.mkstemp(dir=folder, suffix=".tmp")
            try:
                with os.fdopen(fd, "w") as f:
                    f.write(text)
                os.replace(temporary, path)
            finally:
                if os.path.exists(temporary):
                    os.unlink(temporary)
            return path
        except OSError:
            continue
    raise OSError("no writable directory for the compiled rule base; set FUZZYRULES_CACHE")


@functools.cache
def _private_folder() -> Path:
    return Path(tempfile.mkdtemp(prefix="fuzzyrules-"))


def _import(path: Path, key: str) -> ModuleType:
    name = f"fuzzyrules_rules_{key}"
    spec = importlib.util.spec_from_file_location(name, path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module  # numba's cache finds the module's globals by its name
    spec.loader.exec_module(module)
    return module


def _as_float(v: object) -> float | None:
    """A number or a 0-d real array as a float (one point either way), else None."""
    if isinstance(v, _SCALARS):
        return float(v)
    if isinstance(v, np.ndarray) and v.ndim == 0 and v.dtype.kind in "iuf":
        return float(v)
    return None


_LOCAL = re.compile(r"\b[mthsu]\d+\b")  # the generated locals (`codegen`), not n0, d0, x0
_DEPTH = 16  # most locals nested into one expression: Python's parser allows 200 parentheses


def inlined(body: Sequence[str]) -> list[str]:
    """``body`` with each local used exactly once written into its use, in parentheses: the
    same operations in the same order, so the same number, without a store and a load."""
    uses = Counter(name for line in body for name in _LOCAL.findall(line.split(" = ", 1)[1]))
    pending: dict[str, tuple[str, int]] = {}  # local -> (its expression, its nesting)
    lines = []
    for line in body:
        target, expr = line.split(" = ", 1)
        depth = 0

        def use(found: re.Match[str]) -> str:
            nonlocal depth
            if found[0] not in pending:
                return found[0]
            text, nested = pending.pop(found[0])
            depth = max(depth, nested + 1)
            return f"({text})"

        expr = _LOCAL.sub(use, expr)
        if uses[target] == 1 and _LOCAL.fullmatch(target) and depth < _DEPTH:
            pending[target] = (expr, depth)
        else:
            lines.append(f"{target} = {expr}")
    return lines


# what every generated point function's body may call
_GLOBALS: dict[str, Any] = {"as_float": _as_float, "exp": math.exp, "sqrt": math.sqrt,
                            "pow": math.pow, "NAN": math.nan, "INF": math.inf}


def point_function(source: Source, names: tuple[str, ...], core: Callable[..., Any] | None,
                   repair: Callable[[int, float], float],
                   no_fire: Callable[[int, tuple[float, ...]], None],
                   calls: Mapping[str, Any] | None = None,
                   after: tuple[int, Callable[[], None]] | None = None) -> PointFn:
    """``point(inputs) -> outputs | None``: one point from keyword values, or None when the
    values are not all plain numbers or the arithmetic raised, so the caller takes the array
    path (which raises the proper error, or gives numpy's inf and NaN). With ``core`` None the
    source's body is written inline (plain Python: no call, no tuple of results); ``calls``
    are globals the body calls (a Mamdani output's finish); ``after`` = (n, fn) calls fn once,
    at the n-th point decided (`auto`'s switch to numba). Where the input names can be
    parameters, the body is the `keywords` twin's, which ``point`` calls with the values."""
    xs = [f"x{i}" for i in range(len(names))]
    lines = ["def point(kw):", f"    if len(kw) != {len(names)}:", "        return None"]
    if names:
        lines += ["    try:", *(f"        {x} = kw[{n!r}]" for x, n in zip(xs, names, strict=True)),
                  "    except KeyError:", "        return None"]
    text, result = _twin(source, names, core, after)
    namespace: dict[str, Any] = {**(calls or {}), **_GLOBALS, "core": core, "repair": repair,
                                 "no_fire": no_fire, "decided": itertools.count(1),
                                 "after": after[1] if after else None, "MISSING": _MISSING,
                                 "given": _given(names), "slow": None,
                                 "POINT": _MISSING}  # any private object marks point's calls
    if _plain_names(names, text, namespace):
        passed = ", ".join(f"{n}={n}" for n in names)
        text = _INPUT.sub(lambda found: names[int(found[1])], text).replace("_PASSED_", passed)
        exec(compile(f"{text}\n{result}", "<fuzzyrules point>", "exec"), namespace)
        lines += _converted(xs, "None")
        values = "".join(f"{n}={x}, " for n, x in zip(names, xs, strict=True))
        lines.append(f"    return by_keywords({values}_from_point_=POINT)")
    else:
        lines += _point_lines(source, core, "None", after, convert=True)
    exec(compile("\n".join(lines), "<fuzzyrules point>", "exec"), namespace)
    point: PointFn = namespace["point"]
    return point


def values_function(source: Source, core: Callable[..., Any] | None,
                    repair: Callable[[int, float], float],
                    no_fire: Callable[[int, tuple[float, ...]], None],
                    after: tuple[int, Callable[[], None]] | None = None) -> ValuesFn:
    """``values(xs) -> outputs | None``: `point_function` for one point given as the list of
    the rule base's scalar inputs in order, an input array's cells row by row: how an engine
    whose inputs include arrays takes a point (each array at its declared shape)."""
    xs = "".join(f"x{i}, " for i in range(source.inputs))
    lines = ["def values(xs):", f"    ({xs}) = xs",
             *_point_lines(source, core, "None", after, convert=True)]
    namespace = {**_GLOBALS, "core": core, "repair": repair, "no_fire": no_fire,
                 "decided": itertools.count(1), "after": after[1] if after else None}
    exec(compile("\n".join(lines), "<fuzzyrules values>", "exec"), namespace)
    values: ValuesFn = namespace["values"]
    return values


def _twin(source: Source, names: tuple[str, ...], core: Callable[..., Any] | None,
          after: tuple[int, Callable[[], None]] | None) -> tuple[str, str]:
    """The text of `keywords`' twin but its last line, and that line (it quotes the outputs'
    names). Input i is the parameter x{i} until `point_function` names it, and ``_PASSED_``
    stands for its fallback's keywords; an input is repaired in place, so a later fallback
    passes the clipped value, which the method clips to itself. Called by ``point``
    (``_from_point_=POINT``), the twin returns None where it cannot decide."""
    xs = [f"x{i}" for i in range(len(names))]
    missing = " or ".join(f"{x} is MISSING" for x in xs) or "False"
    fallback = f"(None if _from_point_ is POINT else slow(**given({', '.join(xs)})) " \
               f"if {missing} else slow(_PASSED_))"
    *lines, result = _point_lines(source, core, fallback, after, convert=False)
    head = [f"def by_keywords(*_args, {''.join(f'{x}=MISSING, ' for x in xs)}"
            "_from_point_=None, **_rest):",
            "    if _args or _rest or _from_point_ is not None and _from_point_ is not POINT:",
            "        if _from_point_ is not None:",  # the caller's own keyword of that name
            "            _rest['_from_point_'] = _from_point_",
            f"        return slow(*_args, **given({', '.join(xs)}), **_rest)"]
    return "\n".join([*head, *lines]), result


def _converted(xs: list[str], fail: str) -> list[str]:
    """Statements making the inputs x0.. floats (`_as_float`), ``return fail`` at the first
    that is not a number."""
    lines = [f"    if {' or '.join(f'type({x}) is not float' for x in xs)}:"] if xs else []
    for x in xs:  # an array (a batch) returns at the first input, with no more conversions
        lines += [f"        {x} = as_float({x})", f"        if {x} is None:",
                  f"            return {fail}"]
    return lines


def _point_lines(source: Source, core: Callable[..., Any] | None, fail: str,
                 after: tuple[int, Callable[[], None]] | None, convert: bool) -> list[str]:
    """A point function's statements once its inputs x0.. are read: their type and range
    checks, the body (inline, or a call of ``core``), each output's finish and the result;
    ``return fail`` where the point is not decided here, which without ``convert`` is also
    where an input is not a float (an int, a numpy scalar)."""
    xs = [f"x{i}" for i in range(source.inputs)]
    tup = "".join(f"{x}, " for x in xs)
    lines = []
    if convert:
        lines += _converted(xs, fail)
    elif xs:  # anything but floats (arrays, other numbers) goes by the method that converts
        lines += [f"    if {' or '.join(f'type({x}) is not float' for x in xs)}:",
                  f"        return {fail}"]
    lines += _bounded(source)
    nd = "".join(f"n{k}, d{k}, " for k in range(len(source.outputs)))
    evaluate = [f"({nd}) = core({tup})"] if core is not None else inlined(source.body)
    evaluate = evaluate or ["pass"]  # no rules and no outputs: nothing to compute
    lines += ["    try:", *(f"        {s}" for s in evaluate),
              "    except (ArithmeticError, ValueError):", f"        return {fail}"]
    for k, out in enumerate(source.outputs):
        lines += [f"    {s}" for s in finish_lines(k, out, f"v{k}", f"no_fire({k}, ({tup}))")]
    if after is not None:
        lines += [f"    if next(decided) == {after[0]}:", "        after()"]
    items = ", ".join(f"{o.name!r}: v{k}" for k, o in enumerate(source.outputs))
    return [*lines, f"    return {{{items}}}"]


def _bounded(source: Source) -> list[str]:
    """Statements repairing each input x0.. outside its universe (`Engine._repair`)."""
    lines = []
    for i in range(source.inputs):
        low, high = literal(source.low[i]), literal(source.high[i])
        lines += [f"    if not ({low} <= x{i} <= {high}):", f"        x{i} = repair({i}, x{i})"]
    return lines


def activations_function(source: Source, weights: Sequence[float],
                         repair: Callable[[int, float], float]) -> ActivationsFn:
    """``activations(xs) -> [weight x degree per rule] | None``: one point's rule activations
    as `values_function` takes the point, or None where the arithmetic raised (the array
    path gives numpy's inf and NaN)."""
    xs = "".join(f"x{i}, " for i in range(source.inputs))
    terms = ", ".join(s if w == 1.0 else f"{literal(w)} * {s}"  # x * 1.0 is x
                      for s, w in zip(source.strengths, weights, strict=True))
    lines = ["def activations(xs):", f"    ({xs}) = xs", *_converted(
        [f"x{i}" for i in range(source.inputs)], "None"), *_bounded(source),
        "    try:", *(f"        {s}" for s in source.body),
        "    except (ArithmeticError, ValueError):", "        return None",
        f"    return [{terms}]"]
    namespace = {**_GLOBALS, "repair": repair}
    exec(compile("\n".join(lines), "<fuzzyrules activations>", "exec"), namespace)
    activations: ActivationsFn = namespace["activations"]
    return activations


class _Missing:
    """The default of a keyword not given (`keywords`)."""

    def __repr__(self) -> str:
        return "<required>"


_MISSING = _Missing()
_IDENTIFIER = re.compile(r"\b[A-Za-z_]\w*\b")
_INPUT = re.compile(r"\bx(\d+)\b")


def _given(names: tuple[str, ...]) -> Callable[..., dict[str, Any]]:
    """The keywords a call passed, by name, from its parameters' values."""

    def given(*values: Any) -> dict[str, Any]:
        return {n: v for n, v in zip(names, values, strict=True) if v is not _MISSING}

    return given


def _plain_names(names: tuple[str, ...], text: str, namespace: Mapping[str, Any]) -> bool:
    """Whether every input name can be a parameter of ``text`` in place of x0..: an
    identifier that is no keyword, builtin, global or other name of the generated code."""
    inputs = {f"x{i}" for i in range(len(names))}
    taken = (set(_IDENTIFIER.findall(text)) - inputs) | set(namespace) | set(dir(builtins))
    return len(set(names)) == len(names) and all(
        n.isidentifier() and not keyword.iskeyword(n) and n not in taken for n in names)


def keywords(point: PointFn, slow: Callable[..., Any]) -> Callable[..., Any] | None:
    """The twin of ``point`` that takes the inputs as keyword parameters: Python binds them
    with no dictionary built, checked or looked up, which is most of a scalar call's cost.
    Anything it cannot decide (another keyword, a positional argument, a value that is not a
    float, a point for the array path) goes to ``slow(**the same keywords)``. None
    where an input's name cannot be a parameter (a Python keyword, a builtin's name)."""
    namespace = point.__globals__
    found: Callable[..., Any] | None = namespace.get("by_keywords")
    if found is not None:
        namespace["slow"] = slow
    return found


def table_point_function(tables: Tables, names: tuple[str, ...], kernel: Callable[..., int]
                         ) -> PointFn:
    """``point(inputs)`` as one column through the table kernel: past a few hundred rules it
    beats the generated Python by far. None, as from `point_function`, where the values are not
    all plain numbers or the kernel cannot decide the point."""
    arrays, outputs, count = tables.arrays, tuple(o.name for o in tables.outputs), len(names)

    def point(kw: Mapping[str, Any]) -> dict[str, float] | None:
        if len(kw) != count:
            return None
        try:
            values = [_as_float(kw[n]) for n in names]
        except KeyError:
            return None
        if None in values:
            return None
        column = np.array(values, dtype=np.float64).reshape(count, 1)
        out = np.empty((len(outputs), 1))
        if kernel(column, out, *arrays, 0, 1):
            return None
        return dict(zip(outputs, out[:, 0].tolist(), strict=True))

    return point
