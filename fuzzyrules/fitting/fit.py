"""`fit`: a TS rule base's consequents (and, with the hybrid rule, its premises) from data.

The result is a rule file: the base's text with the fitted numbers in place, rounded to the
fewest significant digits (from 6) with which the file as written reproduces the fitted
errors to 0.1%, and a ``# fit:`` header with the data, the method and the errors of the file
as written, computed by the engine on that text.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
import numpy.typing as npt

from .. import model as m
from ..engine.engine import Engine
from ..errors import RuleBaseError, Span
from ..language.text import loads
from ..rule_base import RuleBase
from .anfis import Epoch, Problem, hybrid
from .data import Dataset, FloatArray, as_dataset
from .errors import DataError, FitError
from .least_squares import normalised, regressors, solve_global, solve_local
from .premises import Premises
from .writing import Edit, apply, rule_assignment, source_of, with_header

__all__ = ["METHODS", "FitResult", "fit"]

Method = Literal["lsq", "local", "hybrid"]
METHODS: dict[str, str] = {
    "lsq": "global least squares of the consequents",
    "local": "per-rule weighted least squares of the consequents",
    "hybrid": "hybrid rule (ANFIS), premises by gradient descent, consequents by least "
              "squares",
}
DataLike = Dataset | Mapping[str, npt.ArrayLike]
_TOLERANCE = 1e-3  # the file's errors agree with the fit's to this relative precision


@dataclass(frozen=True)
class FitResult:
    """The fitted rule base, its file text, and how well it fits: each output's RMSE on
    the training rows and the validation rows (None without validation), of the file as
    written. ``history`` is the hybrid rule's epochs; ``kept`` the epoch whose parameters the
    file holds."""

    rule_base: RuleBase
    text: str
    method: str
    train_rmse: dict[str, float]
    validation_rmse: dict[str, float] | None
    rows: tuple[int, int]  # training, validation
    history: tuple[Epoch, ...] = ()
    kept: int | None = None
    digits: int = field(default=6)


@dataclass(frozen=True)
class _Output:
    name: str
    rules: tuple[int, ...]
    average: bool
    first_order: bool


def fit(rule_base: RuleBase, data: DataLike, *, method: Method = "lsq",
        outputs: Sequence[str] | None = None, order: int | None = None, ridge: float = 0.0,
        validation: float | DataLike | None = None, epochs: int = 100, step: float = 0.01,
        patience: int | None = None, progress: Callable[[Epoch], None] | None = None,
        origin: Sequence[str] = ()) -> FitResult:
    """Fit ``rule_base`` to ``data`` (a `Dataset`, as `read_csv` gives, or a mapping of
    column names to arrays), one column per input and per fitted output.

    ``method`` "lsq" solves every consequent at once, "local" each rule's alone, "hybrid"
    also tunes the premises for ``epochs`` epochs (`anfis.hybrid`). ``order`` 0 or 1 fixes the
    consequents' order (default: first order where any rule of the output has an input in its
    consequent). ``validation`` is a fraction of the rows (the last ones, so a time series
    is not shuffled) or separate data. ``origin`` adds lines to the file's header.
    """
    if method not in METHODS:
        raise ValueError(f"method must be one of {', '.join(METHODS)}, not {method!r}")
    if ridge < 0 or not math.isfinite(ridge):
        raise ValueError(f"ridge must be a finite number >= 0, not {ridge}")
    if method == "hybrid" and (epochs < 1 or (patience is not None and patience < 1)):
        raise ValueError(f"epochs and patience must be at least 1, not {epochs} and {patience}")
    text, base = source_of(rule_base)
    dataset = as_dataset(data)
    train, check = _split(dataset, validation)
    held_out = len(dataset) - len(train)
    plans = [_plan(base, name, order) for name in (outputs or base.outputs.keys())]
    if method == "hybrid" and len(plans) != 1:
        raise FitError(base.path, "the hybrid rule tunes the premises for one output at a "
                       "time (as MATLAB's anfis); name one of "
                       f"{', '.join(p.name for p in plans)} (--output NAME, outputs=[NAME])")
    inputs = [v.name for v in base.inputs]
    columns = train.checked([*inputs, *(p.name for p in plans)])
    checks = {n: check.column(n) for n in [*inputs, *(p.name for p in plans)]} \
        if check is not None else None
    edits: list[Edit] = []
    history: tuple[Epoch, ...] = ()
    kept = None
    fitted: dict[str, tuple[float, float | None]] = {}
    if method == "hybrid":
        plan = plans[0]
        premises = Premises(base, plan.rules)
        _enough_rows(train, base, plan, ridge, held_out)
        x = premises.columns(columns)
        problem = Problem(x, columns[plan.name],
                          premises.columns(checks) if checks is not None else None,
                          checks[plan.name] if checks is not None else None,
                          plan.average, plan.first_order, ridge)
        trained = hybrid(premises, problem, epochs, step, patience, progress)
        history, kept = trained.history, trained.kept
        best = history[kept - 1]
        fitted[plan.name] = (best.train_rmse, best.validation_rmse)
        edits += [_term_edit(base, slot.span, slot.params) for slot in premises.slots]
        edits += _consequent_edits(base, plan, inputs, trained.consequents)
    else:
        strengths = base.compile(backend="numpy").activations(**{n: columns[n] for n in inputs})
        for plan in plans:
            _enough_rows(train, base, plan, ridge, held_out)
            phi = normalised(strengths[list(plan.rules)], plan.average)
            xa = regressors(np.array([columns[n] for n in inputs]), plan.first_order)
            solve = solve_global if method == "lsq" else solve_local
            consequents = solve(phi, xa, columns[plan.name], ridge)
            residual = (phi * (consequents @ xa.T)).sum(axis=0) - columns[plan.name]
            fitted[plan.name] = (_rmse(residual), None)
            edits += _consequent_edits(base, plan, inputs, consequents)
    return _written(text, base, edits, method, dataset, train, check, columns, checks,
                    fitted, origin, history, kept)


def _written(text: str, base: RuleBase, edits: list[Edit], method: str, dataset: Dataset,
             train: Dataset, check: Dataset | None, columns: dict[str, FloatArray],
             checks: dict[str, FloatArray] | None,
             fitted: dict[str, tuple[float, float | None]], origin: Sequence[str],
             history: tuple[Epoch, ...], kept: int | None) -> FitResult:
    """The fitted file at the fewest digits (6 to 17) that reproduce the fitted errors."""
    inputs = [v.name for v in base.inputs]
    for digits in range(6, 18):
        body = apply(text, edits, digits)
        try:
            result = loads(body, path=base.path)
        except RuleBaseError:  # rounding merged two corners of a triangle: more digits
            continue
        engine = result.compile(backend="numpy")
        train_rmse = _errors(engine, columns, inputs, fitted)
        validation_rmse = _errors(engine, checks, inputs, fitted) if checks is not None \
            else None
        if _reproduces(train_rmse, validation_rmse, fitted) or digits == 17:
            break
    rows = f"{len(train)} training rows" + (f", {len(check)} validation rows"
                                            if check is not None else "")
    header = [*origin, f"data: {dataset.path}, {rows}", f"method: {METHODS[method]}"]
    if history:
        header.append(f"{len(history)} epochs, the parameters of epoch {kept} kept"
                      + (" (least validation error)" if check is not None else ""))
    for name, rmse in train_rmse.items():
        line = f"RMSE {name}: training {rmse:.4g}"
        if validation_rmse is not None:
            line += f", validation {validation_rmse[name]:.4g}"
        header.append(line + f" (numbers to {digits} significant digits)")
    final = with_header(body, header)
    return FitResult(loads(final, path=base.path), final, method, train_rmse, validation_rmse,
                     (len(train), len(check) if check is not None else 0), history, kept,
                     digits)


def _errors(engine: Engine, data: Mapping[str, FloatArray], inputs: list[str],
            fitted: Mapping[str, object]) -> dict[str, float]:
    values = engine.evaluate(**{n: data[n] for n in inputs})
    return {name: _rmse(np.asarray(values[name]) - data[name]) for name in fitted}


def _reproduces(train: dict[str, float], validation: dict[str, float] | None,
                fitted: dict[str, tuple[float, float | None]]) -> bool:
    for name, (t, v) in fitted.items():
        if not _close(train[name], t):
            return False
        if validation is not None and v is not None and not _close(validation[name], v):
            return False
    return True


def _close(written: float, fitted: float) -> bool:
    return abs(written - fitted) <= _TOLERANCE * fitted + 1e-13


def _rmse(error: FloatArray) -> float:
    return float(np.sqrt(np.mean(error * error)))


def _split(data: Dataset, validation: float | DataLike | None
           ) -> tuple[Dataset, Dataset | None]:
    if validation is None:
        return data, None
    if isinstance(validation, int | float):
        if not 0.0 < validation < 1.0:
            raise ValueError(f"a validation fraction lies in (0, 1), not {validation}")
        cut = len(data) - max(1, round(len(data) * validation))
        if cut < 1:
            raise DataError(data.path, f"a validation fraction of {validation:g} leaves none "
                            f"of the {len(data)} rows to train on")
        return data.rows(slice(0, cut)), data.rows(slice(cut, None))
    return data, as_dataset(validation, "<validation>")


def _plan(base: RuleBase, name: str, order: int | None) -> _Output:
    """Which rules assign output ``name``, and their consequents' order; `FitError` at the
    first consequent fitting cannot write."""
    if base.outputs.get(name) is None:
        raise FitError(base.path, f"no output '{name}' (the outputs are "
                       f"{', '.join(base.outputs.keys())})")
    output = base.outputs[name]
    if output.aggregate is not None or output.hold:
        raise FitError(str(output.span), f"output '{name}' aggregates or holds its values; "
                       "only plain weighted_average and weighted_sum outputs are fitted")
    rules, first, cells = [], False, False
    for r, rule in enumerate(base.rules):
        a = rule_assignment(rule, name)
        if a is None:
            continue
        if a.value is None or a.term is not None or a.hedges:
            raise FitError(str(a.span), f"{rule.label}: the consequent of '{name}' is not a "
                           "plain constant or linear expression, so it cannot be fitted")
        first = first or not a.value.is_constant or _names_input(a.expr, base)
        if rule.span == a.span:  # a table cell, which holds a number
            cells = True
            if order == 1:
                raise FitError(str(a.span), f"{rule.label} is a table cell, which holds a "
                               "number: fit it with order 0")
        rules.append(r)
    if not rules:
        raise FitError(base.path, f"no rule assigns output '{name}'")
    first_order = not cells and (first if order is None else order == 1)
    return _Output(name, tuple(rules), output.defuzzifier == "weighted_average", first_order)


def _names_input(e: m.Expr | None, base: RuleBase) -> bool:
    """Whether expression ``e`` names an input (``0 * a`` does, though its value is 0)."""
    if isinstance(e, m.Name):
        return base.inputs.get(e.name) is not None
    if isinstance(e, m.Unary | m.Unit):
        return _names_input(e.operand, base)
    if isinstance(e, m.Binary):
        return _names_input(e.left, base) or _names_input(e.right, base)
    if isinstance(e, m.Call):
        return any(_names_input(a, base) for a in e.args)
    return False


def _enough_rows(train: Dataset, base: RuleBase, plan: _Output, ridge: float,
                 held_out: int) -> None:
    """`DataError` when least squares without a ridge has fewer rows than unknowns;
    ``held_out`` rows of the same data went to validation, so keeping fewer is a way out."""
    unknowns = len(plan.rules) * ((len(base.inputs) + 1) if plan.first_order else 1)
    if ridge == 0.0 and len(train) < unknowns:
        fewer = f", or hold out fewer than {held_out} for validation" if held_out else ""
        raise DataError(train.path, f"{len(train)} training rows cannot determine the "
                        f"{unknowns} consequent parameters of '{plan.name}': give more "
                        f"rows, or a ridge{fewer}")


def _term_edit(base: RuleBase, span: Span, params: FloatArray) -> Edit:
    term = next(t for t in _terms(base) if t.span == span)
    return Edit(term.span, tuple(map(float, params)), "term", term.name, term.family)


def _terms(base: RuleBase) -> list[m.Term]:
    return [*(t for s in base.term_sets for t in s.terms),
            *(t for v in base.inputs for t in v.terms)]


def _consequent_edits(base: RuleBase, plan: _Output, inputs: list[str],
                      consequents: FloatArray) -> list[Edit]:
    edits = []
    for r, values in zip(plan.rules, consequents, strict=True):
        rule = base.rules[r]
        a = rule_assignment(rule, plan.name)
        assert a is not None
        if rule.span == a.span:  # a table cell: a number
            edits.append(Edit(a.span, (float(values[0]),), "cell"))
        else:
            edits.append(Edit(a.span, tuple(map(float, values)), "consequent", plan.name,
                              inputs=tuple(inputs) if plan.first_order else ()))
    return edits
