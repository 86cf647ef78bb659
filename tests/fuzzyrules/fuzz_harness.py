"""Whole-pipeline fuzzing: mutated rule files of all four formats, from loading to export.

Each input goes load -> compile -> evaluate (universe bounds, midpoints, points outside,
random arrays) -> explain -> fmt twice (``.rules``) -> dump to every format and read back.
A rule file is data, so the only exceptions allowed are the documented ones (RuleBaseError
for a file, InputError for values, ExportError for a format that cannot say a rule base);
anything else, a NaN output that no ``default nan`` asked for, or an export that does not
read back is a failure, kept with the input that caused it.

Deterministic for a given seed and count (a seeded `random.Random`; time only ends a run
early), so the suite runs a small fixed budget and ``make fuzz`` a long one:

    python -m tests.fuzzyrules.fuzz_harness --seconds 1800 --jobs 2 --out out/fuzz
"""

from __future__ import annotations

import argparse
import hashlib
import math
import multiprocessing
import random
import re
import time
import traceback
import warnings
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

import fuzzyrules
from fuzzyrules import InputError, RuleBaseError
from fuzzyrules.formats import FORMATS, ExportError, dumps, reads
from fuzzyrules.language.formatter import format_text

__all__ = ["Failure", "Result", "fuzz", "main", "seeds"]

ROOT = Path(__file__).resolve().parents[2]
EXPECTED = (RuleBaseError, InputError, ExportError)
EXTREMES = ["0", "-0", "1e308", "-1e308", "1e-320", "1e-150", "1e150", "1e309", "nan", "inf",
            "-inf", "9" * 400, "0." + "0" * 300 + "1", "1e-7", "4.9e-324", "2", "0.5", "-1"]
TOKENS = ["(", ")", "[", "]", ",", ":", "=", "not ", " and ", " or ", " is ", " very ", "any",
          "\\\n", "\n", "\r", "\r\n", "#", "-", "^", "*", "/", "+", " with ", "inf", "nan",
          "if ", " then ", "rule r: ", "output q : weighted_sum\n", "input z on [0, 1]\n",
          "Engine:", "InputVariable: v\n", "term: ", "rule: ", "range: ", "FUZZIFY ",
          "END_FUZZIFY\n", "TERM ", ":=", ";", "[Input1]\n", "MF1=", "'gaussmf',[", "NumInputs=",
          "[Rules]\n", "enabled: false\n"]


@dataclass(frozen=True)
class Failure:
    """An input that broke the pipeline: where, what was raised, and the input itself."""

    stage: str
    error: str
    where: str
    extension: str
    text: str

    @property
    def key(self) -> tuple[str, str, str]:
        """Failures with one key are one bug: same stage, place and message but for numbers."""
        return (self.stage, self.where, re.sub(r"\d+", "N", self.error)[:100])


@dataclass
class Result:
    tried: int = 0
    failures: list[Failure] = field(default_factory=list)

    def merge(self, other: Result) -> None:
        self.tried += other.tried
        self.failures.extend(other.failures)


def seeds() -> list[tuple[str, str]]:
    """(text, extension) seeds: the shipped rule bases and the lint cases, each also in every
    foreign format `fuzzyrules.dump` can write it in."""
    files = sorted((ROOT / "rulebases").glob("*.rules"))
    files += sorted((ROOT / "tests" / "fuzzyrules" / "cases").glob("*.rules"))
    out = []
    for path in files:
        text = path.read_text("utf-8")
        out.append((text, ".rules"))
        try:
            rb = fuzzyrules.loads(text)
        except RuleBaseError:
            continue
        for extension in (".fll", ".fcl", ".fis"):
            try:
                out.append((dumps(rb, extension), extension))
            except ExportError:
                continue
    return out


# --- mutations ---------------------------------------------------------------------------

def _span(rng: random.Random, text: str) -> tuple[int, int]:
    i = rng.randrange(len(text) + 1)
    return i, min(len(text), i + rng.randint(1, 40))


def _lines(rng: random.Random, text: str) -> str:
    lines = text.splitlines(keepends=True) or [""]
    a, b = rng.randrange(len(lines)), rng.randrange(len(lines))
    kind = rng.choice(["delete", "duplicate", "swap"])
    if kind == "delete":
        del lines[a]
    elif kind == "duplicate":
        lines.insert(b, lines[a] * rng.choice([1, 2, 50]))
    else:
        lines[a], lines[b] = lines[b], lines[a]
    return "".join(lines)


def _number(rng: random.Random, text: str) -> str:
    numbers = list(re.finditer(r"(?<![\w.])\d+(\.\d*)?([eE][+-]?\d+)?", text))
    if not numbers:
        return text
    n = rng.choice(numbers)
    return text[:n.start()] + rng.choice(EXTREMES) + text[n.end():]


def _nest(rng: random.Random, text: str) -> str:
    i, _ = _span(rng, text)
    depth = rng.choice([3, 63, 65, 199, 201, 1000])
    wrapper = rng.choice([("(" * depth, ")" * depth), ("not " * depth, ""), ("-" * depth, ""),
                          ("1 + " * depth, ""), ("very " * depth, "")])
    return text[:i] + wrapper[0] + text[i:i + 8] + wrapper[1] + text[i + 8:]


def mutate(rng: random.Random, text: str) -> str:
    """``text`` after one to four random edits."""
    for _ in range(rng.randint(1, 4)):
        i, j = _span(rng, text)
        kind = rng.randrange(9)
        if kind == 0:
            text = text[:i] + text[j:]
        elif kind == 1:
            text = text[:j] + text[i:j] + text[j:]
        elif kind == 2:
            text = text[:i] + rng.choice(TOKENS) + text[i:]
        elif kind == 3 and text:
            k = rng.randrange(len(text))
            text = text[:k] + chr(rng.choice([0x20, 0x0D, 0x7F, 0xE9, 0x2028, rng.randrange(
                0x20, 0x7F)])) + text[k + 1:]
        elif kind in (4, 5):
            text = _number(rng, text)
        elif kind == 6:
            text = _lines(rng, text)
        elif kind == 7:
            text = _nest(rng, text)
        else:
            text = text.replace("\n", rng.choice(["\r", "\r\n", "\n\n"]))
    return text


# --- the pipeline ------------------------------------------------------------------------

def _points(engine: fuzzyrules.Engine, rng: random.Random) -> Iterator[dict[str, Any]]:
    inputs = engine.rule_base.inputs
    low = min((v.universe.low for v in inputs), default=0.0)
    high = max((v.universe.high for v in inputs), default=1.0)
    for value in (low, high, 0.5 * (low + high), low - 1.0, high + 1.0, 0.0):
        yield {name: value for name in engine.inputs}
    yield {name: np.array(rng.uniform(low, high)) if not shape else
           np.array([[rng.uniform(low, high) for _ in range(math.prod(shape))]]).reshape(
               (1, *shape)) for name, shape in engine.input_shapes.items()}
    yield {name: np.array([rng.uniform(low - 1, high + 1) for _ in range(3)]).reshape(
        (3,) + (1,) * len(shape)) * np.ones(shape) for name, shape in engine.input_shapes.items()}


def _no_silent_nan(rb: fuzzyrules.RuleBase, outputs: dict[str, Any]) -> None:
    for o in rb.outputs:
        if o.default is not None and math.isnan(o.default):
            continue  # 'default nan' asks for NaN where no rule fires
        if np.isnan(np.asarray(outputs[o.name], dtype=float)).any():
            raise AssertionError(f"output '{o.name}' is NaN with no 'default nan'")


def run_pipeline(text: str, extension: str, rng: random.Random, stage: list[str]) -> None:
    """Every stage on one input, naming each in ``stage`` as it starts; returns normally or
    raises what was not expected (a `RuleBaseError` only while loading ``text``)."""
    stage[:] = ["load"]
    try:
        rb = reads(text, f"fuzz{extension}")
    except RuleBaseError as exc:
        exc.render(text)
        return
    stage[:] = ["compile"]
    engine = rb.compile()
    for point in _points(engine, rng):
        stage[:] = ["evaluate"]
        try:
            _no_silent_nan(rb, engine.evaluate(**point))
            stage[:] = ["explain"]
            engine.explain(**point)
            engine.activations(**point)
        except InputError:
            continue
    if extension == ".rules":
        stage[:] = ["fmt"]
        once = format_text(text)
        if format_text(once) != once:
            raise AssertionError("fmt is not idempotent")
    for target in FORMATS:
        stage[:] = [f"dump{target}"]
        try:
            exported = dumps(rb, target)
        except ExportError:
            continue
        try:
            reads(exported, f"export{target}")
        except RuleBaseError as exc:
            raise AssertionError(f"the {target} export does not read back: {exc}") from None


def _where(exc: BaseException) -> str:
    frames = traceback.extract_tb(exc.__traceback__)
    ours = [f for f in frames if "fuzzyrules" in f.filename and "fuzz_harness" not in f.filename]
    frame = (ours or frames or [None])[-1]
    return f"{Path(frame.filename).name}:{frame.lineno}" if frame else "?"


def fuzz(count: int, seed: int = 0, seconds: float | None = None,
         slow: float | None = None) -> Result:
    """Up to ``count`` mutated inputs from ``seed`` (fewer if ``seconds`` run out first);
    with ``slow``, an input that takes longer than that many seconds is a failure too."""
    rng = random.Random(seed)
    pool = seeds()
    result = Result()
    deadline = None if seconds is None else time.monotonic() + seconds
    while result.tried < count and (deadline is None or time.monotonic() < deadline):
        text, extension = rng.choice(pool)
        text = mutate(rng, text)
        result.tried += 1
        stage = ["load"]
        start = time.monotonic()
        try:
            run_pipeline(text, extension, random.Random(rng.random()), stage)
        except Exception as exc:
            result.failures.append(Failure(stage[0], f"{type(exc).__name__}: {exc}"[:500],
                                           _where(exc), extension, text))
            continue
        took = time.monotonic() - start
        if slow is not None and took > slow:
            result.failures.append(Failure("slow", f"Slow: {took:.1f} s", stage[0],
                                           extension, text))
    return result


# --- the long run ------------------------------------------------------------------------

def _worker(args: tuple[int, float, float]) -> Result:
    seed, seconds, slow = args
    warnings.simplefilter("ignore", RuntimeWarning)  # numpy's notes on NaN the engine refuses
    return fuzz(10**12, seed, seconds, slow)


def _save(failures: list[Failure], out: Path) -> int:
    """Write each distinct failure's input and report into ``out``; their number."""
    out.mkdir(parents=True, exist_ok=True)
    distinct: dict[tuple[str, str, str], Failure] = {}
    for f in sorted(failures, key=lambda f: len(f.text)):  # the shortest input of each kind
        distinct.setdefault(f.key, f)
    for f in distinct.values():
        name = hashlib.sha1(f.text.encode("utf-8", "surrogatepass")).hexdigest()[:12]
        (out / f"{name}{f.extension}").write_text(f.text, encoding="utf-8", newline="")
        (out / f"{name}.txt").write_text(f"{f.stage} at {f.where}\n{f.error}\n",
                                         encoding="utf-8")
    return len(distinct)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=60.0)
    parser.add_argument("--jobs", type=int, default=2, help="processes, one seed each")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--slow", type=float, default=2.0, help="seconds that make an input "
                        "a failure")
    parser.add_argument("--out", default="out/fuzz", help="folder for the crashing inputs")
    args = parser.parse_args(argv)
    start = time.monotonic()
    jobs = [(args.seed + k, args.seconds, args.slow) for k in range(args.jobs)]
    with multiprocessing.Pool(args.jobs) as pool:
        results = pool.map(_worker, jobs)
    total = Result()
    for r in results:
        total.merge(r)
    distinct = _save(total.failures, Path(args.out)) if total.failures else 0
    for f in {f.key: f for f in total.failures}.values():
        print(f"{f.stage} at {f.where}: {f.error[:160]}")
    print(f"fuzz: {total.tried} inputs tried in {time.monotonic() - start:.0f} s by "
          f"{args.jobs} processes, {len(total.failures)} failures ({distinct} distinct)"
          + (f", inputs in {args.out}" if distinct else ""))
    return 1 if total.failures else 0


if __name__ == "__main__":
    raise SystemExit(main())
