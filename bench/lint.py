"""Load, lint and check at scale: generated rule bases of the shapes users ship, each command
timed in its own process, with that process's peak memory.

    python bench/lint.py                  # every shape, a markdown table on stdout
    python bench/lint.py --only grid      # the shapes whose name contains 'grid'
    python bench/lint.py --timeout 120    # a run still going after 120 s is stopped
    python bench/lint.py --commands load  # only the load column
    python bench/lint.py --fresh 7        # import + first load of reward.rules, 7 processes
    python bench/lint.py --fresh 7 --against ../old   # the same, alternating with a checkout

Each row writes its file under --out (kept, so a slow case can be profiled by hand), then runs
``load`` (`fuzzyrules.load` and nothing else), ``fuzzyrules lint`` and ``fuzzyrules check`` as
subprocesses; the figures are wall time, the child's CPU time (user + system, steadier on a
shared machine) and its peak resident memory. The lint column also gives how many
diagnostics it printed, so two versions can be compared shape by shape.

``--fresh N`` instead times what a program pays before its first evaluation: ``import
fuzzyrules``, then the first load + compile of the robot's reward (numpy backend), each in a
new process, N times (medians of CPU time, which other work on a shared machine inflates
less than wall time). ``--against DIR`` runs the same in processes that import fuzzyrules
from the checkout DIR instead, alternating with this one, so both are measured in one run.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
LETTERS = "abcdefghijklmnopqrstuvw"  # one-letter inputs keep a 95-term sum under the size limit


def _triangles(count: int) -> list[str]:
    """``count`` triangles evenly over [0, 1], neighbours crossing at 0.5."""
    step = 1.0 / (count - 1)
    return [f"    t{k} = triangle({(k - 1) * step:.6g}, {k * step:.6g}, {(k + 1) * step:.6g})"
            for k in range(count)]


def distinct(rules: int) -> str:
    """``rules`` distinct rules on one input of 100 terms: ``x is t_i and x is not t_j``."""
    lines = ["input x on [0, 1]:", *_triangles(100), "output y : weighted_average, default 0"]
    for k in range(rules):
        i, j = k % 100, (k // 100 + k % 100 + 1) % 100
        lines.append(f"if x is t{i} and x is not t{j} then y = {k % 11 - 5}")
    return "\n".join(lines) + "\n"


def grid(size: int) -> str:
    """Two inputs of ``size`` terms each and one rule per pair of terms, first order."""
    lines = ["terms level on [0, 1]:", *_triangles(size), "input a, b : level",
             "output y : weighted_average, default 0"]
    for i in range(size):
        for j in range(size):
            lines.append(f"if a is t{i} and b is t{j} then y = {(i * j) % 7 - 3} + "
                         f"{i % 3 - 1} * a + {j % 5 - 2} * b")
    return "\n".join(lines) + "\n"


def many_terms(terms: int) -> str:
    """One input with ``terms`` terms, one rule each."""
    lines = ["input x on [0, 1]:", *_triangles(terms), "output y : weighted_average, default 0"]
    lines += [f"if x is t{k} then y = {k / terms:.6g}" for k in range(terms)]
    return "\n".join(lines) + "\n"


def long_sums(rules: int, length: int) -> str:
    """``rules`` rules on two inputs, each consequent a sum of ``length`` inputs and digits,
    written without spaces as a tuning tool's export would be."""
    side = int(rules ** 0.5) + 1
    names = LETTERS[:4]
    lines = ["terms level on [0, 1]:", *_triangles(side), f"input {', '.join(names)} : level",
             "output y : weighted_sum, default 0"]
    for k in range(rules):
        parts = [names[(k + n) % 4] if n % 2 == 0 else str((k + n) % 10) for n in range(length)]
        lines.append(f"if a is t{k // side} and b is t{k % side} then y={'+'.join(parts)}")
    return "\n".join(lines) + "\n"


def deep_not(rules: int, depth: int) -> str:
    """``rules`` rules whose condition is ``depth`` nested ``not``."""
    lines = ["input x on [0, 1]:", *_triangles(10), "output y : weighted_average, default 0"]
    lines += [f"if {'not ' * depth}x is t{k % 10} then y = {k % 10}" for k in range(rules)]
    return "\n".join(lines) + "\n"


@dataclass(frozen=True)
class Shape:
    name: str
    text: Callable[[], str]
    commands: tuple[str, ...] = ("load", "lint", "check")


SHAPES = (
    *(Shape(f"distinct-{n}", lambda n=n: distinct(n)) for n in (1_000, 2_000, 5_000, 10_000)),
    Shape("grid-100x100", lambda: grid(100)),
    Shape("terms-1000", lambda: many_terms(1_000), ("load", "lint")),
    Shape("sums-8000x95", lambda: long_sums(8_000, 95), ("load",)),
    Shape("not-1000x190", lambda: deep_not(1_000, 190), ("load",)),
)

LOAD = "import sys, fuzzyrules; fuzzyrules.load(sys.argv[1])"


@dataclass(frozen=True)
class Run:
    seconds: float
    cpu: float
    peak_mb: float
    lines: int
    finished: bool

    def cell(self, timeout: float) -> str:
        if not self.finished:
            return f"stopped after {timeout:g} s"
        return f"{self.seconds:.1f} s ({self.cpu:.1f} s CPU), {self.peak_mb:.0f} MB"


def run(command: str, path: Path, timeout: float) -> Run:
    """One command in its own process: wall and CPU time, peak RSS (from wait4), output
    lines. On a shared machine the CPU time is the steadier figure."""
    python = sys.executable
    argv = [python, "-c", LOAD, str(path)] if command == "load" \
        else [python, "-m", "fuzzyrules", command, "--no-source", str(path)]
    with tempfile.TemporaryFile("w+") as out, open(os.devnull, "w") as null:
        start = time.perf_counter()
        child = subprocess.Popen(argv, stdout=out, stderr=null)
        while True:
            pid, status, usage = os.wait4(child.pid, os.WNOHANG)
            seconds = time.perf_counter() - start
            if pid:
                break
            if seconds > timeout:
                child.kill()
                os.wait4(child.pid, 0)
                return Run(timeout, 0.0, 0.0, 0, False)
            time.sleep(0.02)
        child.returncode = os.waitstatus_to_exitcode(status)  # reaped here, not by Popen
        if command == "load" and child.returncode != 0:
            raise RuntimeError(f"{path} did not load")
        out.seek(0)
        lines = sum(1 for _ in out)
    cpu = usage.ru_utime + usage.ru_stime
    return Run(seconds, cpu, usage.ru_maxrss / 1024, lines, True)


REWARD = ROOT / "robot" / "rulebases" / "reward.rules"
FRESH = """import time
cpu = time.process_time()
import fuzzyrules
imported = time.process_time()
fuzzyrules.load({path!r}).compile(backend="numpy")
print(imported - cpu, time.process_time() - imported)
"""


def fresh(runs: int, against: Path | None) -> None:
    """Import and the first load + compile of the reward, each in a new process: medians of
    CPU time, alternating with the checkout ``against`` when given."""
    trees = {"this checkout": ROOT} | ({against.name: against} if against else {})
    times: dict[str, list[tuple[float, float]]] = {name: [] for name in trees}
    for k in range(runs + 1):  # the first round fills the parser's cache folder
        for name, tree in trees.items():
            env = dict(os.environ, PYTHONPATH=str(tree))
            out = subprocess.run([sys.executable, "-c", FRESH.format(path=str(REWARD))],
                                 env=env, cwd=tree, check=True, capture_output=True,
                                 text=True).stdout.split()
            if k:
                times[name].append((float(out[0]), float(out[1])))
    print("| fuzzyrules from | `import fuzzyrules` ms CPU | first load + compile ms CPU |")
    print("|---|---:|---:|")
    for name, rows in times.items():
        imports, loads = (statistics.median(r[i] for r in rows) * 1e3 for i in (0, 1))
        print(f"| {name} | {imports:.0f} | {loads:.1f} |")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", default="", help="run the shapes whose name contains this")
    parser.add_argument("--timeout", type=float, default=300.0, help="seconds per run")
    parser.add_argument("--out", type=Path, default=ROOT / "out" / "bench-lint")
    parser.add_argument("--commands", default="load,lint,check",
                        help="which of load, lint and check to run (comma-separated)")
    parser.add_argument("--fresh", type=int, default=0, metavar="N",
                        help="time import + the reward's first load in N new processes")
    parser.add_argument("--against", type=Path, help="with --fresh: another checkout too")
    args = parser.parse_args()
    if args.fresh:
        fresh(args.fresh, args.against.resolve() if args.against else None)
        return
    args.out.mkdir(parents=True, exist_ok=True)
    print("| rule base | load | lint (diagnostics) | check |")
    print("|---|---:|---:|---:|")
    for shape in SHAPES:
        if args.only not in shape.name:
            continue
        path = args.out / f"{shape.name}.rules"
        path.write_text(shape.text(), encoding="utf-8")
        cells = []
        for command in ("load", "lint", "check"):
            if command not in shape.commands or command not in args.commands.split(","):
                cells.append("-")
                continue
            result = run(command, path, args.timeout)
            cell = result.cell(args.timeout)
            if command == "lint" and result.finished:
                cell += f" ({result.lines})"
            cells.append(cell)
        print(f"| {shape.name} | {' | '.join(cells)} |", flush=True)


if __name__ == "__main__":
    main()
