"""Which backend evaluates an engine's points, and splitting large batches across threads.

``numpy`` is always there; ``numba`` compiles the generated kernel; ``auto`` starts on numpy
(plus the generated Python point path) and switches to numba, when it is installed, once the
engine has evaluated `AUTO_POINTS` points in batches or `AUTO_POINTS` scalar calls: a
short-lived engine never pays the JIT, a busy one pays it once per machine (the cache is on
disk), and then its scalar calls run numba's ``core`` too. A rule base the generated code
cannot express stays on numpy under ``auto`` and is refused under ``numba``; so is numba that
is installed but fails to import (``auto`` warns once and stays on numpy).

Up to `NUMBA_RULES` rules numba compiles the generated straight-line kernel, the fastest per
point; past it, the one table-driven kernel of `table_kernel`, whose compile does not depend on
the rule base at all.
"""

from __future__ import annotations

import functools
import os
import threading
import types
import warnings
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from typing import TYPE_CHECKING, Any, Literal

import numpy as np

from .codegen import Source, Unsupported, generate
from .compiled import (
    ActivationsFn,
    PointFn,
    ValuesFn,
    activations_function,
    keywords,
    numba_available,
    numba_module,
    point_function,
    table_module,
    table_point_function,
    values_function,
)
from .consequents import Consequents
from .mamdani_kernel import mamdani_source
from .mamdani_point import mamdani_point
from .membership import FloatArray
from .tables import Tables, build_tables

if TYPE_CHECKING:
    from ..rule_base import RuleBase

__all__ = ["AUTO_POINTS", "BACKENDS", "NUMBA_RULES", "THREAD_POINTS", "Accelerator", "BackendError"]

Backend = Literal["auto", "numpy", "numba"]
BACKENDS = ("auto", "numpy", "numba")
AUTO_POINTS = 100_000  # batch points after which `auto` compiles with numba
NUMBA_RULES = 300  # most rules of a generated kernel: on 1,000 rules of straight-line code
# numba's SSA pass recurses past Python's limit after minutes; larger rule bases use the tables
THREAD_POINTS = 16_384  # fewest points per thread: a slice takes at least ~1 ms on the fastest
# shape (16M points/s), against some 20-50 µs to hand it to a thread

_pool: ThreadPoolExecutor | None = None
_pool_lock = threading.Lock()


class BackendError(ValueError):
    """An unknown backend, or ``numba`` asked for where it cannot be used."""


def _threads() -> ThreadPoolExecutor:
    global _pool
    with _pool_lock:
        if _pool is None:
            _pool = ThreadPoolExecutor(max_workers=os.cpu_count() or 1,
                                       thread_name_prefix="fuzzyrules")
        return _pool


class Accelerator:
    """The generated callables of one engine; the switch to numba is its only state."""

    def __init__(self, rb: RuleBase, consequents: Consequents, backend: str,
                 threads: int | None, plain: bool, repair: Callable[[int, float], float],
                 no_fire: Callable[[int, tuple[float, ...]], None]) -> None:
        if backend not in BACKENDS:
            raise BackendError(f"unknown backend {backend!r}; choose one of "
                               f"{', '.join(map(repr, BACKENDS))}")
        if threads is not None and threads < 1:
            raise BackendError(f"threads must be at least 1, found {threads}")
        self.threads = threads or os.cpu_count() or 1
        self._names = tuple(v.name for v in rb.inputs) if plain else None
        self._repair, self._no_fire = repair, no_fire
        self._weights = [rule.weight for rule in rb.rules]
        self._seen = 0
        self._lock = threading.Lock()
        self.kernel: Callable[..., int] | None = None
        self.source: Source | None = None
        self.tables: Tables | None = None
        self._definitions = ""  # what a Mamdani kernel's body reads (`mamdani_kernel`)
        try:
            self.source = generate(rb, consequents)
        except Unsupported as e:
            refusal = e
            if backend != "numpy" and any(o.mamdani for o in consequents.outputs):
                try:
                    self.source, self._definitions = mamdani_source(rb, consequents)
                except Unsupported as why:
                    refusal = why
            if self.source is None and backend == "numba":
                raise BackendError(f"backend 'numba' cannot compile this rule base: it uses "
                                   f"{refusal}, which only the numpy backend evaluates"
                                   ) from None
        self._auto = backend == "auto" and self.source is not None
        if self.source is not None and not self._definitions and len(rb.rules) > NUMBA_RULES:
            self.tables = build_tables(rb, consequents, self.source)
        if backend == "numba" and not numba_available():
            raise BackendError("backend 'numba' needs numba: pip install 'fuzzyrules[fast]'")
        self.point: PointFn | None = None
        # an engine with input arrays takes one point as a list of floats (`values_function`)
        self.values: ValuesFn | None = None
        self._attached: tuple[Any, Callable[..., Any]] | None = None
        self.unattached = True  # `attach` has not been called yet
        # with auto, the AUTO_POINTS-th scalar call switches (a Mamdani one: the next batch)
        if self.source is not None and not self._definitions:
            switch = self._switch_points if self._auto and numba_available() else None
            self.point = self._point(None, (AUTO_POINTS, switch) if switch else None)
            self.values = self._values(None, (AUTO_POINTS, switch) if switch else None)
        elif self._names is not None:
            self.point = mamdani_point(rb, consequents, self._names, repair, no_fire)
        if backend == "numba":
            try:
                self._load()
            except ImportError as e:
                raise BackendError(f"backend 'numba' needs numba, which failed to import: "
                                   f"{e}") from None

    @property
    def name(self) -> str:
        return "numba" if self.kernel is not None else "numpy"

    def _point(self, core: Callable[..., Any] | None,
               after: tuple[int, Callable[[], None]] | None = None) -> PointFn | None:
        if self.source is None or self._names is None or (self._definitions and core is None):
            return None  # a Mamdani body inline needs `mamdani_point`'s calls
        return point_function(self.source, self._names, core, self._repair, self._no_fire,
                              after=after)

    @functools.cached_property
    def activations(self) -> ActivationsFn | None:
        """One point's rule activations without arrays (`compiled.activations_function`),
        generated on first use: compiling the body once more would slow every compile()."""
        if self.source is None or not self.source.strengths:
            return None
        return activations_function(self.source, self._weights, self._repair)

    def _values(self, core: Callable[..., Any] | None,
                after: tuple[int, Callable[[], None]] | None = None) -> ValuesFn | None:
        plain = self._names is not None  # plain inputs take `point`
        if self.source is None or plain or (self._definitions and core is None):
            return None
        return values_function(self.source, core, self._repair, self._no_fire, after=after)

    def _load(self) -> None:
        assert self.source is not None
        if self.tables is not None:
            self.kernel = table_module().kernel
            if self._names is not None:
                self.point = table_point_function(self.tables, self._names, self.kernel)
            self.values = None  # past a few hundred rules, one column through the kernel
            self._install()
            return
        module = numba_module(self.source, self._definitions)
        self.point = self._point(module.core) or self.point
        self.values = self._values(module.core) or self.values
        self.kernel = module.kernel
        self._install()

    def attach(self, engine: Any, method: Callable[..., Any]) -> None:
        """Make the keyword twin of `point` (`compiled.keywords`) ``engine``'s own
        ``evaluate``, in front of ``method``, its class's: a scalar call then costs no
        dictionary. Only once, and not where a subclass defines its own evaluate."""
        self.unattached = False
        if self._attached is None and type(engine).evaluate is method:
            self._attached = (engine, method)
            self._install()

    def _install(self) -> None:
        """(Re)place the attached engine's keyword twin after `point` changed (numba's
        core); the table kernel's point has none, so the class's method serves again."""
        if self._attached is None:
            return
        engine, method = self._attached
        twin = None if self.point is None else keywords(self.point,
                                                          types.MethodType(method, engine))
        if twin is None:
            vars(engine).pop("evaluate", None)
        else:
            for name in ("__module__", "__name__", "__qualname__", "__doc__"):  # for help()
                setattr(twin, name, getattr(method, name))
            vars(engine)["evaluate"] = twin

    def _kernel(self, n: int) -> Callable[..., int] | None:
        if self.kernel is None and self._auto:
            with self._lock:
                self._seen += n
                if self._seen >= AUTO_POINTS and self.kernel is None:
                    self._auto = numba_available()
                    if self._auto:
                        self._switch()
        return self.kernel

    def _switch_points(self) -> None:
        """``auto`` after `AUTO_POINTS` scalar calls, as after as many points in batches."""
        with self._lock:
            if self.kernel is None and self._auto:
                self._switch()

    def _switch(self) -> None:
        """Compile with numba for ``auto``; if numba is there but fails to import, say so
        once and stay on numpy."""
        try:
            self._load()
        except ImportError as e:
            self._auto = False
            warnings.warn(f"numba failed to import ({e}); fuzzyrules evaluates with numpy",
                          RuntimeWarning, stacklevel=5)

    def run(self, rows: FloatArray) -> list[FloatArray] | None:
        """Every output over the points of ``rows`` (inputs, points), or None when the kernel
        is not (yet) in use or some point needs the numpy path's error."""
        n = rows.shape[1]
        kernel = self._kernel(n)
        if kernel is None:
            return None
        assert self.source is not None
        if self.tables is not None:
            out = np.empty((len(self.tables.outputs), n))
            tables = self.tables

            def part(start: int, stop: int) -> int:
                return tables.run(kernel, rows, out, start, stop)

            return None if self._split(n, part) else list(out)
        outs = [np.empty(n) for _ in self.source.outputs]
        arrays = [*rows[:self.source.inputs], *outs]
        return None if self._split(n, lambda start, stop: kernel(*arrays, start, stop)) \
            else outs

    def _split(self, n: int, part: Callable[[int, int], int]) -> int:
        """``part`` over points 0..n, in one slice per thread when the batch is large; the
        count of points it could not decide."""
        parts = min(self.threads, n // THREAD_POINTS)
        if parts < 2:
            return part(0, n)
        edges = [n * p // parts for p in range(parts + 1)]
        others = [_threads().submit(part, edges[p], edges[p + 1]) for p in range(1, parts)]
        return part(edges[0], edges[1]) + sum(f.result() for f in others)  # this thread too
