"""Engine speed on the paper's reward system, side by side with other tools, in one run.

The system: 4 inputs x 5 Gaussian terms, 34 product rules, weighted average (Table 5).
Compared: fuzzyrules, pyfuzzylite 8.0.6, simpful 2.12 and a hand-written numpy expression
of the same system; then the shape matrix of `shapes` (numpy and numba backends beside
pyfuzzylite, and the reward's hand-written fused numba loop); then import and load + compile
in fresh processes, and how rule bases of 1,000-5,000 rules scale (compile, speed, peak
memory at 1e6 points). Prints a markdown report; run with ``make bench`` or
``python bench/engine.py [--quick]``.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import math
import os
import platform
import statistics
import subprocess
import sys
import time
import tracemalloc
from collections.abc import Callable
from pathlib import Path

import numpy as np
from shapes import matrix, reward_reference, sparse
from timing import median_seconds

import fuzzyrules
from fuzzyrules.engine.backend import AUTO_POINTS, BackendError
from fuzzyrules.formats import fll

ROOT = Path(__file__).resolve().parents[1]
REWARD = ROOT / "robot" / "rulebases" / "reward.rules"
NAMES = ("obstacle", "danger", "free", "target")


def hand_written(rb: fuzzyrules.RuleBase) -> Callable[[np.ndarray], np.ndarray]:
    """The same system as a direct numpy expression: memberships, then one product per rule."""
    centres = np.array([0.0, 0.25, 0.5, 0.75, 1.0])[:, None]
    term_index = {"zero": 0, "small": 1, "medium": 2, "big": 3, "very_big": 4}
    rules = [([term_index[p.term] for p in r.antecedent.operands],  # type: ignore[union-attr]
              r.consequents[0].value.constant) for r in rb.rules]

    def evaluate(x: np.ndarray) -> np.ndarray:  # x: (4, n)
        mu = [np.exp(-np.square(x[i] - centres) / 0.02) for i in range(4)]  # (5, n) each
        num = np.zeros(x.shape[1])
        den = np.zeros(x.shape[1])
        for (a, b, c, d), z in rules:
            w = mu[0][a] * mu[1][b] * mu[2][c] * mu[3][d]
            num += z * w
            den += w
        return num / den

    return evaluate


def fuzzylite_engine(rb: fuzzyrules.RuleBase) -> Callable[[np.ndarray], np.ndarray]:
    import fuzzylite as fl

    engine = fl.FllImporter().from_string(fll.dumps(rb))
    variables = [engine.input_variable(v.name) for v in rb.inputs]
    output = engine.output_variable(rb.outputs[0].name)

    def evaluate(x: np.ndarray) -> np.ndarray:
        for v, values in zip(variables, x, strict=True):
            v.value = values
        engine.process()
        return np.asarray(output.value)

    return evaluate


def simpful_engine(rb: fuzzyrules.RuleBase) -> Callable[[np.ndarray], np.ndarray] | None:
    try:
        import simpful as sf
    except ImportError:
        return None
    system = sf.FuzzySystem(operators=["AND_PRODUCT"], show_banner=False, verbose=False)
    centres = {"zero": 0.0, "small": 0.25, "medium": 0.5, "big": 0.75, "very_big": 1.0}
    for name in NAMES:
        sets = [sf.FuzzySet(function=sf.Gaussian_MF(c, 0.1), term=t) for t, c in centres.items()]
        variable = sf.LinguisticVariable(sets, universe_of_discourse=[0, 1])
        system.add_linguistic_variable(name, variable)
    rules = []
    for k, rule in enumerate(rb.rules):
        system.set_crisp_output_value(f"r{k}", rule.consequents[0].value.constant)
        condition = " AND ".join(f"({p.variable} IS {p.term})"
                                 for p in rule.antecedent.operands)  # type: ignore[union-attr]
        rules.append(f"IF {condition} THEN (reward IS r{k})")
    with contextlib.redirect_stdout(io.StringIO()):  # simpful announces the model type
        system.add_rules(rules)

    def evaluate(x: np.ndarray) -> np.ndarray:
        out = np.empty(x.shape[1])
        for j in range(x.shape[1]):
            for name, value in zip(NAMES, x[:, j], strict=True):
                system.set_variable(name, float(value))
            out[j] = system.Sugeno_inference(["reward"])["reward"]
        return out

    return evaluate


def machine() -> str:
    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return (f"{cpu}, {os.cpu_count()} cores; Python {platform.python_version()}, "
            f"numpy {np.__version__}")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--quick", action="store_true", help="fewer repetitions")
    parser.add_argument("--cpu", action="store_true",
                        help="time CPU (time.process_time), less inflated by a loaded machine "
                             "than wall time; the two-thread columns are then left out")
    parser.add_argument("--matrix-only", action="store_true",
                        help="the reward's table and the shape matrix only")
    args = parser.parse_args()
    clock = time.process_time if args.cpu else time.perf_counter
    scale = 0.2 if args.quick else 1.0
    rep = max(3, int(7 * scale))

    start = time.perf_counter()
    rb = fuzzyrules.load(REWARD)
    engine = rb.compile()
    first_load = time.perf_counter() - start
    load_cpu = median_seconds(lambda: fuzzyrules.load(REWARD).compile(), repeat=rep, number=10,
                              clock=time.process_time)
    load_compile = median_seconds(lambda: fuzzyrules.load(REWARD).compile(), repeat=rep,
                                  number=10)

    rng = np.random.default_rng(0)
    x1 = rng.dirichlet(np.ones(4), size=1).T
    x25 = rng.dirichlet(np.ones(4), size=25).T
    x100k = rng.dirichlet(np.ones(4), size=100_000).T

    def ours(x: np.ndarray) -> np.ndarray:
        return engine.evaluate(**dict(zip(NAMES, x, strict=True)))["reward"]  # type: ignore[no-any-return]

    point = {n: float(x1[i, 0]) for i, n in enumerate(NAMES)}
    tools: dict[str, Callable[[np.ndarray], np.ndarray] | None] = {
        "hand-written numpy": hand_written(rb),
        "pyfuzzylite 8.0.6": fuzzylite_engine(rb),
        "simpful 2.12": simpful_engine(rb),
    }
    reference = ours(x100k[:, :1000])
    for name, fn in tools.items():
        if fn is not None:
            got = fn(x100k[:, :200] if name.startswith("simpful") else x100k[:, :1000])
            np.testing.assert_allclose(got, reference[: got.shape[0]], rtol=1e-9, atol=1e-9,
                                       err_msg=name)

    # scalar calls on a fresh engine, under the `AUTO_POINTS` calls after which auto switches
    calls = min(int(20000 * scale), AUTO_POINTS // (rep + 2))
    rows = [("fuzzyrules",
             median_seconds(lambda: engine.evaluate(**point), repeat=rep, number=calls,
                            clock=clock),
             median_seconds(lambda: ours(x25), repeat=rep, number=int(5000 * scale),
                            clock=clock),
             median_seconds(lambda: ours(x100k), repeat=rep, number=5, clock=clock))]
    busy = rb.compile()
    for _ in range(AUTO_POINTS):
        busy.evaluate(**point)
    switched = median_seconds(lambda: busy.evaluate(**point), repeat=rep, number=calls,
                              clock=clock)
    for name, fn in tools.items():
        if fn is None:
            rows.append((name, float("nan"), float("nan"), float("nan")))
            continue
        slow = name.startswith(("simpful", "pyfuzzylite"))
        big = x100k[:, :2000] if name.startswith("simpful") else x100k
        one = median_seconds(lambda f=fn: f(x1), repeat=rep,
                             number=int((200 if slow else 5000) * scale) or 1, clock=clock)
        many = median_seconds(lambda f=fn: f(x25), repeat=rep,
                              number=int((40 if slow else 2000) * scale) or 1, clock=clock)
        bulk = median_seconds(lambda f=fn, b=big: f(b), repeat=max(3, rep // 2), number=1,
                              clock=clock)
        rows.append((name, one, many, bulk * x100k.shape[1] / big.shape[1]))

    hand = next(r for r in rows if r[0] == "hand-written numpy")
    print(f"Machine: {machine()}\n")
    flags = "".join(f" --{f}" for f, on in (("quick", args.quick), ("cpu", args.cpu),
                                             ("matrix-only", args.matrix_only)) if on)
    print(f"Command: `python bench/engine.py{flags}`" + (" (CPU time)" if args.cpu else "")
          + "\n")
    print("| tool | 1 point: µs/call | 25 points: evaluations/s | 100,000 points: evaluations/s |")
    print("|---|---:|---:|---:|")
    for name, one, many, bulk in rows:
        print(f"| {name} | {one * 1e6:,.1f} | {25 / many:,.0f} | {100_000 / bulk:,.0f} |")
    print(f"\nfuzzyrules on 100,000 points: {hand[3] / rows[0][3]:.2f}x the hand-written numpy "
          "throughput.")
    print(f"load + compile of reward.rules: {load_compile * 1e3:.1f} ms (median; "
          f"{load_cpu * 1e3:.1f} ms of CPU time, which the machine's load inflates less; the "
          f"first call, which also loads or builds the parser, took {first_load * 1e3:.0f} ms).")
    print(f"Scalar calls on the default backend: {rows[0][1] * 1e6:.1f} µs on the Python point "
          f"path of a fresh engine, {switched * 1e6:.1f} µs once it has made {AUTO_POINTS:,} "
          f"and switched ({busy.backend}).")
    shape_matrix(scale, rep, clock)
    if not args.matrix_only:
        fresh_processes(rep)
        scaling()
    return 0


_FRESH = """import time
start = time.perf_counter()
import fuzzyrules
imported, cpu = time.perf_counter(), time.process_time()
fuzzyrules.load({path!r}).compile(backend="numpy")
print(imported - start, time.perf_counter() - imported, time.process_time() - cpu)
"""


def fresh_processes(rep: int) -> None:
    """Import, and the first load + compile of the reward, each in a new process (the parser's
    tables come from the cache folder after the first)."""
    runs = [subprocess.run([sys.executable, "-c", _FRESH.format(path=str(REWARD))], check=True,
                           capture_output=True, text=True).stdout.split()
            for _ in range(rep + 1)][1:]
    imports, loads, cpu = ([float(r[i]) for r in runs] for i in (0, 1, 2))
    print(f"\nFresh processes ({len(runs)}, medians): `import fuzzyrules` "
          f"{statistics.median(imports) * 1e3:.0f} ms; then the first load + compile of "
          f"reward.rules, numpy backend, {statistics.median(loads) * 1e3:.1f} ms "
          f"({statistics.median(cpu) * 1e3:.1f} ms of CPU time).")


def _peak_mb(fn: Callable[[], object]) -> float:
    """Peak memory numpy and Python allocate during ``fn``, in MB (numba's own scratch is not
    traced: the kernels' is stated from their sizes)."""
    tracemalloc.start()
    try:
        fn()
        return tracemalloc.get_traced_memory()[1] / 1e6
    finally:
        tracemalloc.stop()


def scaling() -> None:
    """Sparse rule bases of 1,000-5,000 rules: load, compile, speed at 1e5 points, and peak
    memory at 1e6 points beyond the inputs, per backend."""
    print("\n| sparse rules | load s | compile numpy s | compile numba s | first numba call s "
          "| numpy 1e5 pts/s | numba 1e5 pts/s | numpy peak at 1e6 MB | numba peak at 1e6 MB "
          "| numba kernel scratch MB |")
    print("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    rng = np.random.default_rng(3)
    for rules in (1000, 2000, 5000):
        text = sparse(8, 7, rules, seed=rules)
        start = time.perf_counter()
        rb = fuzzyrules.loads(text)
        loaded = time.perf_counter()
        numpy_engine = rb.compile(backend="numpy")
        compiled = time.perf_counter()
        numba_engine = rb.compile(backend="numba", threads=1)
        ready = time.perf_counter()
        x = {v.name: rng.uniform(0, 1, 1_000_000) for v in rb.inputs}
        small = {k: v[:100_000] for k, v in x.items()}
        numba_engine.evaluate(**{k: v[:10] for k, v in x.items()})
        first = time.perf_counter()
        np.testing.assert_allclose(numba_engine.evaluate(**small)["y"],
                                   numpy_engine.evaluate(**small)["y"], rtol=1e-9, atol=1e-9)
        speed = [median_seconds(lambda e=e, p=small: e.evaluate(**p), repeat=3, number=1)
                 for e in (numpy_engine, numba_engine)]
        # the numpy path takes a minute on 1e6 points of the larger ones: its peak once
        numpy_peak = f"{_peak_mb(lambda e=numpy_engine, p=x: e.evaluate(**p)):,.0f}" \
            if rules == 1000 else "-"
        numba_peak = _peak_mb(lambda e=numba_engine, p=x: e.evaluate(**p))
        tables = numba_engine._accelerator.tables
        assert tables is not None
        scratch = tables.scratch_bytes / 1e6
        print(f"| {rules:,} | {loaded - start:.2f} | {compiled - loaded:.2f} | "
              f"{ready - compiled:.2f} | {first - ready:.2f} | {1e5 / speed[0]:,.0f} | "
              f"{1e5 / speed[1]:,.0f} | {numpy_peak} | {numba_peak:,.0f} | {scratch:.2f} |")
    print("\nPeak memory is what numpy and Python allocate during one call on 1e6 points "
          "(8 inputs: 64 MB of input arrays, copied once into the engine's buffer, and 8 MB "
          "of output); the numba kernel's scratch is per thread and does not grow with the "
          "batch.")


def _shape_row(name: str, rb: fuzzyrules.RuleBase, rng: np.random.Generator, scale: float,
               rep: int, clock: Callable[[], float]) -> float:
    """Print one shape's row; return the numba backend's µs per scalar call. Past
    `backend.NUMBA_RULES` the numba backend runs the table-driven kernel; where numba refuses
    the rule base (a Mamdani output other than a centroid under max) its columns say "-" and
    the ratios are numpy's."""
    try:
        engines = {"numpy": rb.compile(backend="numpy"),
                   "numba": rb.compile(backend="numba", threads=1)}
        two = rb.compile(backend="numba", threads=2)
    except BackendError:
        engines = {"numpy": rb.compile(backend="numpy")}
        two = engines["numpy"]
    names = [v.name for v in rb.inputs]
    lows = np.array([v.universe.low for v in rb.inputs])[:, None]
    highs = np.array([v.universe.high for v in rb.inputs])[:, None]
    x = lows + (highs - lows) * rng.uniform(size=(len(names), 100_000))
    kw = dict(zip(names, x, strict=True))
    point = {n: float(v[0]) for n, v in kw.items()}
    out = rb.outputs[0].name
    if "numba" in engines:
        np.testing.assert_allclose(engines["numba"].evaluate(**kw)[out],
                                   engines["numpy"].evaluate(**kw)[out], rtol=1e-9, atol=1e-9)
    fl = fuzzylite_engine(rb)
    calls = int(2000 * scale) or 1
    row = [median_seconds(lambda e=e: e.evaluate(**point), repeat=rep, number=calls,
                          clock=clock) for e in engines.values()]
    fl_one = median_seconds(lambda: fl(x[:, :1]), repeat=3, number=max(1, calls // 50),
                            clock=clock)
    bulk = [median_seconds(lambda e=e: e.evaluate(**kw), repeat=max(3, rep // 2), number=1,
                           clock=clock) for e in engines.values()]
    threads = clock is time.perf_counter and len(engines) > 1  # CPU time adds up threads
    two_bulk = median_seconds(lambda: two.evaluate(**kw), repeat=max(3, rep // 2),
                              number=1) if threads else math.nan
    fl_bulk = median_seconds(lambda: fl(x[:, :2000]), repeat=3, number=1, clock=clock) * 50
    one, many = row[-1], bulk[-1]
    cells = [f"{row[0] * 1e6:,.1f}", f"{one * 1e6:,.1f}" if len(row) > 1 else "-",
             f"{fl_one * 1e6:,.0f}", f"{1e5 / bulk[0]:,.0f}",
             f"{1e5 / many:,.0f}" if len(bulk) > 1 else "-",
             f"{1e5 / two_bulk:,.0f}" if threads else "-", f"{1e5 / fl_bulk:,.0f}",
             f"{fl_one / one:,.0f}x", f"{fl_bulk / many:,.1f}x",
             f"{fl_bulk / two_bulk:,.1f}x" if threads else "-"]
    print(f"| {name} | {' | '.join(cells)} |")
    return one


def shape_matrix(scale: float, rep: int, clock: Callable[[], float]) -> None:
    """One row per shape: µs per scalar call and points/s at 1e5 for each backend and tool."""
    rng = np.random.default_rng(1)
    print("\n| shape | numpy 1 pt µs | numba 1 pt µs | fuzzylite 1 pt µs | numpy 1e5 pts/s "
          "| numba 1e5 pts/s | numba 2 threads | fuzzylite 1e5 pts/s | vs fuzzylite 1 pt "
          "| vs fuzzylite 1e5 | 2 threads vs fuzzylite 1e5 |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    one_point = {name: _shape_row(name, fuzzyrules.loads(text), rng, scale, rep, clock)
                 for name, text in matrix().items()}
    reference = reward_reference()
    x = np.random.default_rng(0).dirichlet(np.ones(4), size=100_000).T
    ours = fuzzyrules.load(REWARD).compile(backend="numba", threads=1)
    kw = dict(zip(NAMES, x, strict=True))
    np.testing.assert_allclose(reference(x), ours.evaluate(**kw)["reward"], rtol=1e-9, atol=1e-9)
    ref_one = median_seconds(lambda: reference(x[:, :1]), repeat=rep, number=int(2000 * scale),
                             clock=clock)
    ref_bulk = median_seconds(lambda: reference(x), repeat=rep, number=1, clock=clock)
    our_bulk = median_seconds(lambda: ours.evaluate(**kw), repeat=rep, number=1, clock=clock)
    print(f"\nReward, hand-written fused numba loop: {ref_one * 1e6:.2f} µs per call at 1 point, "
          f"{1e5 / ref_bulk:,.0f} points/s at 1e5; the numba backend at 1e5 is "
          f"{ref_bulk / our_bulk:.0%} of it.")
    grid_min = one_point["grid (5 in x 3 terms, 243 rules, triangle, min)"]
    grid_product = one_point["grid product (5 in x 3 terms, 243 rules, triangle)"]
    print(f"min/max against product, 243-rule grid, 1 point: {grid_min / grid_product:.2f}x.")


if __name__ == "__main__":
    sys.exit(main())
