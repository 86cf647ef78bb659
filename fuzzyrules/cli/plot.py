"""``fuzzyrules plot``: PNGs of a rule file's term sets and of each output's surface.

Needs matplotlib (the ``plot`` extra); without it the command says so and exits 2.
"""

from __future__ import annotations

import argparse
import importlib.util
import math

from ..language.arithmetic import did_you_mean
from ..loading import load
from ..plot import DEFAULT_RESOLUTION, write_plots
from ..rule_base import RuleBase
from .common import EXIT_OK, FileError, UsageError

__all__ = ["register"]


def register(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    pl = commands.add_parser(
        "plot", help="draw term sets and output surfaces as PNG files",
        description="Write one PNG per term set (terms-SET.png, input-NAME.png) and one per "
                    "output (surface-OUTPUT.png): the output over two inputs, the others at 0 "
                    "(or their universe's low end, or --fix); in a simplex that sums to one, a "
                    "member neither plotted nor fixed takes the rest.")
    pl.add_argument("path", metavar="PATH", help="rule file")
    pl.add_argument("--out", metavar="DIR", required=True, help="folder to write into")
    pl.add_argument("--inputs", metavar="NAME", nargs=2,
                    help="the two inputs of the surfaces (an array element as 'x[0,1]'); by "
                         "default the first two that each output's rules read")
    pl.add_argument("--fix", metavar="NAME=VALUE", action="append", default=[],
                    help="hold an input (every element of an input array) at VALUE")
    pl.add_argument("--resolution", metavar="N", type=int, default=DEFAULT_RESOLUTION,
                    help=f"grid points along each axis of a surface (default "
                         f"{DEFAULT_RESOLUTION})")
    pl.set_defaults(handler=_plot)


def _plot(args: argparse.Namespace) -> int:
    if importlib.util.find_spec("matplotlib") is None:
        raise UsageError("plotting needs matplotlib: pip install 'fuzzyrules[plot]'")
    if not 2 <= args.resolution <= 2000:
        raise UsageError(f"--resolution must lie in [2, 2000], found {args.resolution}")
    rb = load(args.path)
    inputs = [_input(rb, n, "--inputs") for n in args.inputs] if args.inputs else None
    if inputs and inputs[0] == inputs[1]:
        raise UsageError(f"--inputs: give two different inputs, found '{inputs[0]}' twice")
    fixed = _fixed(rb, args.fix, inputs or [])
    try:
        written = write_plots(rb, args.out, inputs=inputs, fixed=fixed,
                              resolution=args.resolution)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    except OSError as exc:
        raise FileError(args.out, f"cannot write into it: {exc.strerror}") from None
    for path in written:
        print(f"wrote {path}", file=args.stderr)
    return EXIT_OK


def _input(rb: RuleBase, name: str, flag: str) -> str:
    """A scalar input's name as the model spells it (``x[0, 1]`` -> ``x[0,1]``)."""
    name = name.replace(" ", "")
    if any(v.name == name for v in rb.inputs):
        return name
    array = next((a for a in rb.arrays if a.name == name), None)
    if array is not None:
        raise UsageError(f"{flag}: input array '{name}' needs an index here, e.g. "
                         f"'{array.element(tuple(0 for _ in array.shape))}'")
    names = [v.name for v in rb.inputs if v.array is None] + [a.name for a in rb.arrays]
    raise UsageError(f"{flag}: unknown input '{name}'{did_you_mean(name, names)}")


def _fixed(rb: RuleBase, pairs: list[str], plotted: list[str]) -> dict[str, float]:
    """``--fix`` values by scalar input; an array's name sets each element neither set itself
    nor plotted."""
    whole: dict[str, float] = {}
    single: dict[str, float] = {}
    for pair in pairs:
        name, sep, text = pair.partition("=")
        name = name.strip().replace(" ", "")
        try:
            value = float(text)
        except ValueError:
            value = math.nan
        if not sep or not name or not math.isfinite(value):
            raise UsageError(f"--fix: expected NAME=VALUE with a finite number, found '{pair}'")
        if any(a.name == name for a in rb.arrays):
            whole[name] = value
        else:
            name = _input(rb, name, "--fix")
            if name in plotted:
                raise UsageError(f"'{name}' is both plotted (--inputs) and fixed (--fix)")
            single[name] = value
    fixed = {v.name: whole[v.array] for v in rb.inputs
             if v.array in whole and v.name not in plotted}
    fixed.update(single)
    for name, value in fixed.items():
        u = rb.input(name).universe
        if value not in u:
            raise UsageError(f"--fix: {name} = {value:g} lies outside its universe "
                             f"[{u.low:g}, {u.high:g}]")
    return fixed
