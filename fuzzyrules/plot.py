"""Pictures of a rule base as PNG files: every term set, and each output over two inputs.

What to draw is computed here with numpy alone (`term_plots`, `surface`); matplotlib is
imported only inside `write_plots`, so `fuzzyrules` imports without it (the ``plot`` extra).
Figures are drawn on matplotlib's Agg canvas without pyplot: no window, no global state.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from . import model as m
from .engine.membership import FAMILIES, FloatArray
from .model import InputVariable, Term, Universe
from .rule_base import RuleBase, Variables

__all__ = ["Surface", "TermPlot", "default_inputs", "surface", "term_plots", "write_plots"]

DEFAULT_RESOLUTION = 201
_TOLERANCE = 1e-9  # how far off a simplex a point may lie and still be drawn


@dataclass(frozen=True)
class TermPlot:
    """One term set to draw: a shared ``terms`` set, or the inline terms of an input."""

    stem: str  # the file name without ".png"
    title: str
    universe: Universe
    terms: tuple[Term, ...]
    users: tuple[str, ...]


@dataclass(frozen=True)
class Surface:
    """An output over a grid of two inputs (NaN off the domain, or where no rule fires)."""

    output: str
    inputs: tuple[str, ...]  # one (a curve) or two (x then y)
    axes: tuple[FloatArray, ...]
    values: FloatArray  # shape (len(y), len(x)), or (len(x),) for a curve
    notes: tuple[str, ...]  # what the other inputs are set to, and what grey means


def term_plots(rb: RuleBase) -> list[TermPlot]:
    """Shared sets once each; inline input terms once per input (an input array once)."""
    plots = []
    variables: list[m.InputVariable | m.OutputVariable] = [*rb.inputs, *rb.outputs]
    for s in rb.term_sets:
        users = _names(v for v in variables if v.term_set == s.name)
        plots.append(TermPlot(f"terms-{s.name}", f"term set '{s.name}'", s.universe, s.terms,
                              users))
    seen = set()
    for v in rb.inputs:
        key = v.array or v.name
        if v.term_set is None and key not in seen:
            seen.add(key)
            plots.append(TermPlot(f"input-{key}", f"terms of input '{key}'", v.universe,
                                  v.terms, (key,)))
    return plots


def _names(variables: Iterable[m.InputVariable | m.OutputVariable]) -> tuple[str, ...]:
    """Variable names, an input array's elements as the array's name once."""
    return tuple(dict.fromkeys(getattr(v, "array", None) or v.name for v in variables))


def default_inputs(rb: RuleBase, output: str, fixed: Iterable[str] = ()) -> tuple[str, ...]:
    """The first two inputs not ``fixed`` that the output's rules read (then any others)."""
    read: set[str] = set()
    for rule in rb.rules:
        if any(a.output == output for a in rule.consequents):
            read.update(_variables(rule.antecedent))
    free = [v.name for v in rb.inputs if v.name not in set(fixed)]
    names = [n for n in free if n in read] + [n for n in free if n not in read]
    return tuple(names[:2])


def _variables(a: m.Antecedent) -> set[str]:
    return {p.variable for p in m.propositions(a)}


def surface(rb: RuleBase, output: str, inputs: Sequence[str] | None = None,
            fixed: Mapping[str, float] | None = None,
            resolution: int = DEFAULT_RESOLUTION) -> Surface:
    """``output`` over a grid of ``inputs`` (default `default_inputs`); every other input at
    ``fixed``, else 0, else its universe's low end. In a simplex that sums to one, the first
    member neither plotted nor fixed takes the rest; points off the domain become NaN.
    ``fixed`` names scalar inputs (array elements as ``x[0,1]``)."""
    fixed = dict(fixed or {})
    names = tuple(inputs) if inputs else default_inputs(rb, output, fixed)
    if not names:
        raise ValueError("every input is fixed: leave one or two free to plot over")
    variables = {v.name: v for v in rb.inputs}
    axes = tuple(np.linspace(variables[n].universe.low, variables[n].universe.high, resolution)
                 for n in names)
    grid = np.meshgrid(*axes) if len(axes) == 2 else list(axes)
    shape = grid[0].shape if grid else ()
    columns = {n: g.ravel() for n, g in zip(names, grid, strict=True)}
    count = math.prod(shape)
    rows = np.array([columns[v.name] if v.name in columns
                     else np.full(count, fixed.get(v.name, _resting(v))) for v in rb.inputs])
    rows = rows.reshape(len(rb.inputs), count)
    inside, rest = _simplexes(rb, rows, names, set(fixed))
    if not inside.any():
        raise ValueError(f"no point of the plot of '{output}' lies in the declared domain; "
                         "leave a member of each simplex free to take the rest")
    values = _evaluate(rb, output, rows)
    notes = [_caption(rb, names, fixed, rest)]
    if np.isnan(values[inside]).any():
        notes.append("grey: no rule fires")
    if not inside.all():
        values[~inside] = np.nan
        notes.append("grey: outside the declared domain")
    return Surface(output, names, axes, values.reshape(shape), tuple(n for n in notes if n))


def _resting(v: InputVariable) -> float:
    """Where an input not plotted sits: 0, or its universe's low end when 0 is outside."""
    return 0.0 if 0.0 in v.universe else v.universe.low


def _simplexes(rb: RuleBase, rows: FloatArray, plotted: tuple[str, ...], fixed: set[str]
               ) -> tuple[np.ndarray[Any, np.dtype[np.bool_]], dict[str, list[str]]]:
    """Fill in ``rows`` each simplex member that takes the rest; which points lie in the
    domain, and each taker with the plotted or fixed members it complements."""
    index = {v.name: i for i, v in enumerate(rb.inputs)}
    arrays = {a.name: a for a in rb.arrays}
    inside = np.ones(rows.shape[1], dtype=bool)
    rest: dict[str, list[str]] = {}
    for simplex in rb.domain:
        for group in _groups(simplex.members, arrays):
            taker = None if simplex.partial else next(
                (n for n in group if n not in plotted and n not in fixed), None)
            if taker is None and not simplex.partial and set(group) & set(plotted):
                raise ValueError(f"simplex({', '.join(group)}) sums to one: leave one of its "
                                 "members neither plotted nor fixed, to take the rest")
            others = [index[n] for n in group if n != taker]
            total = rows[others].sum(axis=0)
            if taker is not None:
                rows[index[taker]] = 1.0 - total
                rest[taker] = [n for n in group if n in plotted or n in fixed]
                total = np.ones_like(total)
            inside &= (total <= 1 + _TOLERANCE) & (rows[[index[n] for n in group]].min(axis=0)
                                                   >= -_TOLERANCE)
            if not simplex.partial:
                inside &= np.abs(total - 1) <= _TOLERANCE
    return inside, rest


def _groups(members: tuple[str, ...], arrays: Mapping[str, Any]) -> list[list[str]]:
    """A simplex's groups of inputs: its members, or element by element for input arrays."""
    if members[0] not in arrays:
        return [list(members)]
    shape = arrays[members[0]].shape
    return [[arrays[m].element(i) for m in members]
            for i in itertools.product(*(range(d) for d in shape))]


def _evaluate(rb: RuleBase, output: str, rows: FloatArray) -> FloatArray:
    """The output at each column of ``rows``; NaN where no rule fires and there is no default."""
    outputs = Variables(dataclasses.replace(o, default=math.nan) if o.default is None else o
                        for o in rb.outputs)
    engine = dataclasses.replace(rb, outputs=outputs).compile()
    index = {v.name: i for i, v in enumerate(rb.inputs)}
    arrays = {a.name: a for a in rb.arrays}
    kwargs: dict[str, Any] = {}
    for name, shape in engine.input_shapes.items():
        if not shape:
            kwargs[name] = rows[index[name]]
            continue
        elements = [index[arrays[name].element(i)]
                    for i in itertools.product(*(range(d) for d in shape))]
        kwargs[name] = rows[elements].T.reshape(rows.shape[1], *shape)
    return np.array(engine.evaluate(**kwargs)[output], dtype=float)


def _caption(rb: RuleBase, names: tuple[str, ...], fixed: Mapping[str, float],
             rest: Mapping[str, list[str]]) -> str:
    """What the inputs not plotted are set to, in a few words."""
    takers = [f"{n} = 1 - {' - '.join(group)}" for n, group in rest.items()
              if set(group) & set(names)]
    shown = _fixed_text(rb, names, fixed)
    parts = takers[:3] + shown[:6] + (["..."] if len(shown) > 6 else [])
    if len(rest) > len(takers):
        parts.append("in other simplex groups the first free member takes the rest")
    others = [v for v in rb.inputs if v.name not in names and v.name not in fixed
              and v.name not in rest]
    if others:
        low = any(0.0 not in v.universe for v in others)
        parts.append("other inputs at 0" + (" or their universe's low end" if low else ""))
    return "; ".join(parts)


def _fixed_text(rb: RuleBase, names: tuple[str, ...], fixed: Mapping[str, float]
                ) -> list[str]:
    """``x = 1`` per fixed input; an array whose other elements all share a value once."""
    parts: dict[str, str] = {}
    for v in rb.inputs:
        if v.name not in fixed:
            continue
        elements = [e.name for e in rb.inputs if v.array and e.array == v.array
                    and e.name not in names]
        if v.array and all(fixed.get(e) == fixed[v.name] for e in elements):
            parts.setdefault(v.array, f"{v.array} = {fixed[v.name]:g}")
        else:
            parts[v.name] = f"{v.name} = {fixed[v.name]:g}"
    return list(parts.values())


# --- drawing -----------------------------------------------------------------------------


def write_plots(rb: RuleBase, out_dir: str | Path, *, inputs: Sequence[str] | None = None,
                fixed: Mapping[str, float] | None = None,
                resolution: int = DEFAULT_RESOLUTION) -> list[Path]:
    """Write ``terms-*.png``/``input-*.png`` for the term sets and ``surface-OUTPUT.png`` for
    each output into ``out_dir``; the paths written. Needs matplotlib."""
    from matplotlib.figure import Figure  # the plot extra, imported only when drawing

    surfaces = [surface(rb, o.name, inputs, fixed, resolution) for o in rb.outputs] \
        if rb.inputs else []  # all computed before anything is written
    folder = Path(out_dir)
    folder.mkdir(parents=True, exist_ok=True)
    name = rb.name or Path(rb.path).stem
    written = []
    for plot in term_plots(rb):
        figure = Figure(figsize=(8, 4.2), layout="constrained")
        _draw_terms(figure, plot, name)
        written.append(_save(figure, folder / f"{plot.stem}.png"))
    for s in surfaces:
        figure = Figure(figsize=(7.5, 6), layout="constrained")
        _draw_surface(figure, s, name)
        written.append(_save(figure, folder / f"surface-{s.output}.png"))
    return written


def _save(figure: Any, path: Path) -> Path:
    figure.savefig(path, dpi=110)
    return path


def _draw_terms(figure: Any, plot: TermPlot, system: str) -> None:
    ax = figure.add_subplot()
    low, high = plot.universe.low, plot.universe.high
    params = [p for term in plot.terms for p in term.params if low <= p <= high]
    xs = np.unique(np.concatenate([np.linspace(low, high, 1001), params]))
    for k, term in enumerate(plot.terms):
        label, color = f"{term.name} = {term.family}({_params(term)})", f"C{k % 10}"
        if term.family == "singleton":
            ax.vlines(term.params[0], 0, 1, linewidth=2.5, color=color, label=label)
            ax.plot(term.params[0], 1, "o", color=color)
        else:
            ax.plot(xs, FAMILIES[term.family].membership(xs, term.params), linewidth=2,
                    color=color, label=label)
    spikes = any(term.family == "singleton" for term in plot.terms)
    margin = 0.02 * (high - low) if spikes else 0.0  # a spike on an end of the universe shows
    ax.set_xlim(low - margin, high + margin)
    ax.set_ylim(-0.02, 1.05)
    ax.set_xlabel(", ".join(plot.users) if len(plot.users) <= 6 else
                  f"{', '.join(plot.users[:5])}, ...")
    ax.set_ylabel("membership degree")
    ax.set_title(f"{system}: {plot.title} on [{low:g}, {high:g}]")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1), frameon=False)


def _params(term: Term) -> str:
    return ", ".join(f"{p:.4g}" for p in term.params)


def _draw_surface(figure: Any, s: Surface, system: str) -> None:
    ax = figure.add_subplot()
    if len(s.inputs) == 1:
        ax.plot(s.axes[0], s.values, linewidth=2)
        ax.set_xlabel(s.inputs[0])
        ax.set_ylabel(s.output)
        ax.grid(alpha=0.3)
    else:
        _draw_map(figure, ax, s)
    title = f"{s.output} over {' and '.join(s.inputs)}"
    if system != s.output:
        title = f"{system}: {title}"
    ax.set_title("\n".join([title, *s.notes]), fontsize=10)


def _draw_map(figure: Any, ax: Any, s: Surface) -> None:
    """A heatmap with labelled contours: red-white-blue around 0 when the output changes sign
    (each side with its own levels, so a small positive range still reads), else viridis."""
    from matplotlib import colormaps
    from matplotlib.colors import Normalize, TwoSlopeNorm
    from matplotlib.ticker import MaxNLocator

    def nice(a: float, b: float, n: int) -> list[float]:
        return [float(v) for v in MaxNLocator(n).tick_values(a, b) if a < v < b]

    finite = s.values[np.isfinite(s.values)]
    low, high = (float(finite.min()), float(finite.max())) if finite.size else (0.0, 0.0)
    diverging = low < 0 < high
    if diverging:
        norm: Normalize = TwoSlopeNorm(0.0, low, high)
        levels = [*nice(low, 0, 4), 0.0, *nice(0, high, 4)]
    else:
        norm = Normalize(low, high) if high > low else Normalize(low - 1, high + 1)
        levels = nice(low, high, 8)
    cmap = colormaps["RdBu" if diverging else "viridis"].with_extremes(bad=(0, 0, 0, 0))
    ax.set_facecolor("0.88")  # what is NaN shows through: off the domain, or no rule fired
    x, y = s.axes
    image = ax.pcolormesh(x, y, s.values, cmap=cmap, norm=norm, shading="auto")
    if levels:
        lines = ax.contour(x, y, s.values, levels=levels, colors="k", linewidths=0.6,
                           linestyles="solid")
        ax.clabel(lines, fontsize=7, fmt="%.4g")
    ticks = [low, *levels, high] if diverging else None
    figure.colorbar(image, ax=ax, label=s.output, ticks=ticks, format="%.4g")
    ax.set_xlabel(s.inputs[0])
    ax.set_ylabel(s.inputs[1])
