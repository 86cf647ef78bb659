"""Writes the reference dataset of each Takagi-Sugeno and Mamdani MATLAB/Octave original in
the conformance set (``conformance/original``): Octave's evalfis at 512 seeded random points of
the inputs' ranges, as ``<system>.fld`` beside the file (a header of names, then inputs and
outputs). Needs Octave and its fuzzy-logic-toolkit (``make foreign-tools``):

    python -m tests.fuzzyrules.foreign.octave_references

For a Sugeno original AggMethod is set to 'sum' for the computation (MATLAB sums a Sugeno
output's rules whatever its AggMethod; Octave would aggregate equal consequent values by it).
A Mamdani original is Octave's aggregated set on 101 points (MATLAB's grid), defuzzified as
MATLAB's defuzz.m does (``evalfis_batch.m`` says where Octave's own defuzzifiers differ).
Octave is handed three changes of form that old MATLAB files need there: a ``Version=2.0``
line where there is none (Octave's readfis requires one), parameter lists without the zeros
that pad them beyond the MF's arity (as MATLAB reads them), and a trapmf shoulder at or
beyond its range's end (``[a a c d]`` with a at or below the range) given a slope outside the
range, which Octave's trapmf requires and which is the same function on the range. Files
Octave still cannot read get no reference.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

import numpy as np

import fuzzyrules
from fuzzyrules import RuleBaseError
from fuzzyrules.formats.fis_arithmetic import evaluate
from tests.fuzzyrules.foreign_tools import missing_octave, octave_evalfis

ORIGINALS = Path(__file__).resolve().parents[1] / "conformance" / "original"
ROWS = 512


ARITY = {"trimf": 3, "trapmf": 4, "gaussmf": 2, "gauss2mf": 4, "gbellmf": 3, "sigmf": 2,
         "dsigmf": 4, "psigmf": 4, "pimf": 4, "smf": 2, "zmf": 2}


def _unpadded(found: re.Match[str]) -> str:
    values = found.group(2).split()
    arity = ARITY.get(found.group(1), len(values))
    while len(values) > arity and float(values[-1]) == 0:
        values.pop()
    return f"'{found.group(1)}',[{' '.join(values)}]"


def _open_shoulders(text: str) -> str:
    """Each trapmf shoulder ``[a a c d]`` or ``[a b d d]`` at or beyond its variable's range
    given a slope outside the range instead: Octave's trapmf requires a < b and c < d, MATLAB's
    does not, and on the range the two are the same function."""
    low = high = 0.0
    lines = []
    for line in text.splitlines():
        bounds = re.match(r"\s*Range\s*=\s*\[\s*(\S+)\s+(\S+)\s*\]", line)
        if bounds:
            low, high = evaluate(bounds.group(1)), evaluate(bounds.group(2))  # -pi/4
        found = re.search(r"'trapmf'\s*,\s*\[([^\]]*)\]", line)
        if found and len(found.group(1).split()) == 4:
            a, b, c, d = (float(v) for v in found.group(1).split())
            width = high - low
            a = b - width if a == b <= low else a
            d = c + width if c == d >= high else d
            line = line[:found.start()] + f"'trapmf',[{a!r} {b!r} {c!r} {d!r}]" + \
                line[found.end():]
        lines.append(line)
    return "\n".join(lines) + "\n"


def octave_readable(text: str) -> str:
    """``text`` with the Version line Octave's readfis requires, without zero padding and
    with trapmf shoulders Octave accepts."""
    text = _open_shoulders(re.sub(r"'(\w+)'\s*,\s*\[([^\]]*)\]", _unpadded, text))
    if re.search(r"(?m)^\s*Version\s*=", text):
        return text
    return re.sub(r"(?m)^(\s*Type\s*=.*)$", r"\1\nVersion=2.0", text, count=1)


def points(rb: fuzzyrules.RuleBase, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.column_stack([rng.uniform(v.universe.low, v.universe.high, ROWS)
                            for v in rb.inputs])


def main() -> int:
    reason = missing_octave()
    if reason:
        print(reason, file=sys.stderr)
        return 1
    write_references(ORIGINALS / "takagi-sugeno", matlab_sum=True)
    write_references(ORIGINALS / "mamdani", matlab_sum=False)
    return 0


def write_references(directory: Path, matlab_sum: bool) -> None:
    """A .fld beside each .fis under ``directory`` that loads here and Octave can read."""
    jobs, targets = [], []
    for seed, path in enumerate(sorted(directory.rglob("*.fis"))):
        try:
            rb = fuzzyrules.load(path)
        except RuleBaseError as exc:
            print(f"skipped {path.name}: {str(exc).splitlines()[0]}")
            continue
        rows = points(rb, seed)
        jobs.append((octave_readable(path.read_text(encoding="utf-8")), rows))
        targets.append((path, rb, rows))
    for (path, rb, rows), outputs in zip(targets, octave_evalfis(jobs, matlab_sum=matlab_sum),
                                         strict=True):
        if isinstance(outputs, str):
            print(f"Octave cannot read {path.name}: {outputs}")
            continue
        names = [v.name for v in (*rb.inputs, *rb.outputs)]
        lines = [" ".join(names)] + [" ".join(f"{v:.17g}" for v in row)
                                     for row in np.column_stack([rows, outputs])]
        path.with_suffix(".fld").write_text("\n".join(lines) + "\n", encoding="utf-8")
        print(f"wrote {path.with_suffix('.fld').name}: {len(rows)} rows")


if __name__ == "__main__":
    raise SystemExit(main())
