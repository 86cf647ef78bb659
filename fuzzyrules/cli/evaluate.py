"""``fuzzyrules eval``: evaluate a rule file at one point or at every row of a CSV file."""

from __future__ import annotations

import argparse
import csv
import io
import json
import math
import sys
from collections.abc import Sequence
from typing import Any, TextIO

import numpy as np

from ..engine.engine import Engine, Explanation
from ..errors import InputError
from ..loading import TooLarge, read_bounded
from .common import EXIT_OK, UsageError
from .inputs import gather
from .sources import load_source

__all__ = ["register"]

# A CSV file is read whole, as rows of Python strings some ten times its size: past this,
# that is gigabytes. Split a larger file.
MAX_CSV_BYTES = 100_000_000


def register(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    ev = commands.add_parser(
        "eval", help="evaluate a rule file at one point or at every row of a CSV file",
        description="Evaluate PATH at the inputs given as name=value pairs, or at every row "
                    "of a CSV file (pairs then fix inputs the file lacks).")
    ev.add_argument("path", metavar="PATH", help="rule file, or '-' for stdin (rule text)")
    ev.add_argument("assignments", metavar="NAME=VALUE", nargs="*",
                    help="input values; an array's elements as 'cell[0,1]=1', all of them "
                         "as 'cell[*]=0'")
    ev.add_argument("--explain", action="store_true",
                    help="show each rule's activation and where the rule is")
    ev.add_argument("--format", choices=("text", "json"), default="text",
                    help="json: one document; with --csv, one JSON line per row")
    ev.add_argument("--csv", metavar="FILE",
                    help="CSV with a header of input names, array elements as 'cell[0,1]' "
                         "('-' reads stdin); writes the rows to stdout with the outputs "
                         "appended")
    ev.set_defaults(handler=_eval)


# --- eval --------------------------------------------------------------------------------


def _assignments(pairs: Sequence[str]) -> dict[str, float]:
    """The NAME=VALUE pairs; a name given twice is a usage error, not a silent last wins."""
    values: dict[str, float] = {}
    for pair in pairs:
        name, sep, text = pair.partition("=")
        name = name.strip()
        if not sep or not name:
            raise UsageError(f"expected NAME=VALUE, found '{pair}'")
        if name in values:
            raise UsageError(f"input '{name}' is given more than once")
        try:
            values[name] = float(text)
        except ValueError:
            raise InputError("FR507", f"input '{name}': '{text}' is not a number") from None
    return values


def _eval(args: argparse.Namespace) -> int:
    fixed = _assignments(args.assignments)
    if args.csv == "-" and args.path == "-":
        raise UsageError("the rule file and the CSV cannot both be stdin ('-')")
    engine = load_source(args.path).compile()
    if args.csv is not None:
        return _eval_csv(engine, fixed, args)
    inputs = gather(engine, fixed)
    outputs = engine.evaluate(**inputs)
    explanation = engine.explain(**inputs) if args.explain else None
    out: TextIO = args.stdout
    if args.format == "json":
        document: dict[str, Any] = {"inputs": fixed, "outputs": outputs}
        if explanation is not None:
            document["rules"] = _explanation_json(explanation)
        json.dump(document, out, indent=2, default=_json_number)
        out.write("\n")
        return EXIT_OK
    if explanation is not None:
        print(explanation, file=out)
        return EXIT_OK
    for name, value in outputs.items():
        print(f"{name} = {value:.10g}", file=out)
    return EXIT_OK


def _json_number(value: Any) -> Any:
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    raise TypeError(f"cannot serialise {type(value).__name__}")


def _explanation_json(explanation: Explanation) -> list[dict[str, Any]]:
    return [
        {"id": a.rule.id, "path": a.span.path, "line": a.span.line, "column": a.span.column,
         "strength": a.strength, "consequents": a.consequents}
        for a in explanation.rules
    ]


def _eval_csv(engine: Engine, fixed: dict[str, float], args: argparse.Namespace) -> int:
    rows = _rows(_stdin_text() if args.csv == "-" else _read_csv_text(args.csv), args.csv)
    if not rows:
        raise InputError("FR508", f"{args.csv}: empty CSV file; expected a header of inputs")
    header = [h.strip() for h in rows[0]]
    split = next((h for h in header if h.count("[") != h.count("]")), None)
    if split is not None:
        raise InputError("FR508", f"{args.csv}:1: column '{split}' is half an array element: "
                         "quote a name with commas, \"cell[0,1]\"")
    columns: dict[str, Any] = dict(fixed)
    for j, name in enumerate(header):
        if name not in fixed and _is_input(engine, name):
            columns[name] = np.array([_cell(r, j, name, n, args.csv)
                                      for n, r in enumerate(rows[1:], start=2)])
    batch = (len(rows) - 1,)
    inputs = gather(engine, columns, batch)
    missing = [n for n in engine.inputs if n not in inputs]
    if missing:
        raise InputError("FR501", f"{args.csv}: no column or NAME=VALUE for input"
                         f"{'s' if len(missing) > 1 else ''} {', '.join(map(repr, missing))}")
    plain = {n: np.broadcast_to(v, batch) for n, v in inputs.items()
             if not engine.input_shapes.get(n)}
    outputs = engine.evaluate(**{**inputs, **plain})
    if args.format == "json":
        for k, row in enumerate(rows[1:]):
            json.dump({"row": dict(zip(rows[0], row, strict=False)),
                       "outputs": {o: float(outputs[o][k]) for o in engine.outputs}},
                      args.stdout, allow_nan=True)
            args.stdout.write("\n")
        return EXIT_OK
    writer = csv.writer(args.stdout, lineterminator="\n")
    writer.writerow([*rows[0], *engine.outputs])
    for k, row in enumerate(rows[1:]):
        writer.writerow([*row, *(f"{outputs[o][k]:.17g}" for o in engine.outputs)])
    return EXIT_OK


def _is_input(engine: Engine, column: str) -> bool:
    """Whether a CSV column names an input or an element of an input array (``cell[0,1]``)."""
    return column in engine.input_shapes or column.partition("[")[0] in engine.input_shapes


def _rows(text: str, path: str) -> list[list[str]]:
    """The CSV rows; malformed CSV (a bare CR in an unquoted field, a NUL, a field over the
    csv module's limit) is an `InputError` naming the file and line."""
    reader = csv.reader(io.StringIO(text))
    try:
        return list(reader)
    except csv.Error as exc:
        why = str(exc).split(" - ")[0]  # drop the csv module's advice to the programmer
        raise InputError("FR508", f"{path}:{reader.line_num}: not valid CSV: {why}") from None


def _stdin_text() -> str:
    text = sys.stdin.read(MAX_CSV_BYTES + 1)
    if len(text) > MAX_CSV_BYTES:
        raise InputError("FR508", f"CSV on stdin is too large: the limit is "
                         f"{MAX_CSV_BYTES:,} characters")
    return text


def _read_csv_text(path: str) -> str:
    try:
        return read_bounded(path, MAX_CSV_BYTES).decode("utf-8-sig")
    except TooLarge as exc:
        raise InputError("FR508", f"CSV file {path} is too large: {exc}") from None
    except OSError as exc:
        raise InputError("FR508", f"cannot read CSV file {path}: {exc.strerror or exc}") \
            from None
    except UnicodeDecodeError:
        raise InputError("FR508", f"CSV file {path} is not UTF-8 text") from None


def _cell(row: list[str], j: int, name: str, line: int, path: str) -> float:
    try:
        value = float(row[j])
    except (IndexError, ValueError):
        shown = repr(row[j]) if j < len(row) else "nothing"
        raise InputError("FR507", f"{path}:{line}: input '{name}': expected a number, "
                         f"found {shown}") from None
    if not math.isfinite(value):
        raise InputError("FR503", f"{path}:{line}: input '{name}' is {row[j].strip()}; "
                         "inputs must be finite numbers")
    return value
