"""Searching a rule base's claims with hypothesis: the shrunk counterexample, or None.

`hypothesis.find` draws points from `strategies.vectors` until a claim fails there, then
shrinks the point; the judgement is `analysis.claims`, the one `fuzzyrules check` uses, so
the counterexample reads as check would print it. None means hypothesis found nothing, not
that the claim holds: the plugin then also runs the sampled check.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TypeVar

import numpy as np
from hypothesis import find, settings
from hypothesis import strategies as st
from hypothesis.errors import NoSuchExample

from .. import model as m
from ..analysis.claims import (
    Counterexample,
    coverage_counterexample,
    input_range,
    monotone_counterexample,
    nan_engine,
    pointwise_counterexample,
)
from ..engine.membership import FloatArray
from ..rule_base import RuleBase
from .strategies import vectors

__all__ = ["search_coverage", "search_monotone", "search_pointwise"]

_X = TypeVar("_X")


def _find(strategy: st.SearchStrategy[_X], judge: Callable[[_X], Counterexample | None],
          options: settings, key: str) -> Counterexample | None:
    try:
        found = find(strategy, lambda x: judge(x) is not None, settings=options,
                     database_key=key.encode())
    except NoSuchExample:
        return None
    return judge(found)


def _column(v: FloatArray) -> FloatArray:
    return v.reshape(-1, 1)


def search_pointwise(rb: RuleBase, claim: m.Expectation, fixed: Callable[[m.Expr], float],
                     options: settings, key: str) -> Counterexample | None:
    """A point where a comparison naming a bare output fails."""
    engine = nan_engine(rb)
    return _find(vectors(rb),
                 lambda v: pointwise_counterexample(rb, engine, claim, _column(v), fixed),
                 options, key)


def search_monotone(rb: RuleBase, claim: m.Monotonic, options: settings, key: str
                    ) -> Counterexample | None:
    """Two values of the input, at one point of the rest, where the output moves the wrong
    way."""
    engine = nan_engine(rb)
    low, high = input_range(rb, claim.input)
    value = st.floats(low, high)

    def judge(drawn: tuple[FloatArray, float, float]) -> Counterexample | None:
        v, a, b = drawn
        return monotone_counterexample(rb, engine, claim, _column(v), np.array([min(a, b)]),
                                       np.array([max(a, b)]))

    return _find(st.tuples(vectors(rb), value, value), judge, options, key)


def search_coverage(rb: RuleBase, outputs: tuple[str, ...], threshold: float, strict: bool,
                    options: settings, key: str) -> Counterexample | None:
    """A point where the strongest rule for one of ``outputs`` fires below ``threshold``."""
    return _find(vectors(rb),
                 lambda v: coverage_counterexample(rb, _column(v), outputs, threshold, strict),
                 options, key)
