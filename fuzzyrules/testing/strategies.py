"""Hypothesis strategies for the points of a rule base's declared domain.

Each input outside a simplex is an edge value (`edges.edge_values`) or any float of its
universe; each simplex group is a vertex, its centre, an edge value with the rest on one
other part, or parts drawn one after the other from what is left. Hypothesis shrinks towards
the first choices: the lower bound, then the last part of a simplex taking everything, so a
counterexample reads ``obstacle=0, danger=0, free=0.07, target=0.93``.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import Any

import numpy as np
from hypothesis import strategies as st

from ..analysis.claims import inputs_of
from ..analysis.coverage import simplex_groups
from ..engine.engine import Engine
from ..engine.membership import FloatArray
from ..rule_base import RuleBase
from .edges import edge_values

__all__ = ["edge_points", "point_arrays", "points", "vectors"]

Draw = Callable[[st.SearchStrategy[Any]], Any]


def points(rule_base: RuleBase | Engine) -> st.SearchStrategy[dict[str, Any]]:
    """Points of the domain as `Engine.evaluate` keywords: a float per input, an array of its
    shape per input array."""
    rb = _rule_base(rule_base)
    return vectors(rb).map(lambda v: _keywords(rb, v))


def edge_points(rule_base: RuleBase | Engine) -> st.SearchStrategy[dict[str, Any]]:
    """Like `points`, with every input at an edge value and every simplex at a vertex, its
    centre or an edge value of one member."""
    rb = _rule_base(rule_base)
    return vectors(rb, edges_only=True).map(lambda v: _keywords(rb, v))


def point_arrays(rule_base: RuleBase | Engine, *, min_size: int = 1, max_size: int = 50
                 ) -> st.SearchStrategy[dict[str, Any]]:
    """Several points at once, as `Engine.evaluate` takes them: an array of shape (n,) per
    input, (n, *shape) per input array."""
    rb = _rule_base(rule_base)
    return st.lists(vectors(rb), min_size=min_size, max_size=max_size).map(
        lambda vs: inputs_of(rb, np.array(vs).T.reshape(len(rb.inputs), len(vs))))


def vectors(rb: RuleBase, *, edges_only: bool = False) -> st.SearchStrategy[FloatArray]:
    """Points as one value per scalar input, in the order of ``rb.inputs``."""
    parts = [*_simplex_parts(rb, edges_only), *_free_parts(rb, edges_only)]

    @st.composite
    def vector(draw: Draw) -> FloatArray:
        v = np.zeros(len(rb.inputs))
        for rows, strategy in parts:
            v[rows] = draw(strategy)
        return v

    return vector()


def _rule_base(x: RuleBase | Engine) -> RuleBase:
    return x.rule_base if isinstance(x, Engine) else x


def _keywords(rb: RuleBase, v: FloatArray) -> dict[str, Any]:
    """One point's keywords: floats, not arrays of one element."""
    found = inputs_of(rb, v.reshape(-1, 1))
    return {k: (float(a[0]) if a.ndim == 1 else a[0]) for k, a in found.items()}


Part = tuple[list[int], st.SearchStrategy[list[float]]]


def _free_parts(rb: RuleBase, edges_only: bool) -> list[Part]:
    claimed = {r for rows, _ in simplex_groups(rb) for r in rows}
    parts: list[Part] = []
    for i, v in enumerate(rb.inputs):
        if i in claimed:
            continue
        edges = st.sampled_from(edge_values(v))
        value = edges if edges_only else edges | st.floats(v.universe.low, v.universe.high)
        parts.append(([i], value.map(lambda x: [x])))
    return parts


def _simplex_parts(rb: RuleBase, edges_only: bool) -> list[Part]:
    parts: list[Part] = []
    for rows, partial in simplex_groups(rb):
        k = len(rows) + int(partial)  # a partial simplex has a slack part that no input takes
        corners = [[float(i == j) for j in range(k)] for i in range(k)] + [[1.0 / k] * k]
        for i, row in enumerate(rows):
            for x in edge_values(rb.inputs[row]):
                if 0 < x < 1:
                    corners.append([x if j == i else (1 - x if j == (i + 1) % k else 0.0)
                                    for j in range(k)])
        edges = st.sampled_from(corners)
        value = edges if edges_only else edges | _shares(k)
        parts.append((rows, value.map(functools.partial(_members, len(rows)))))
    return parts


def _members(n: int, shares: list[float]) -> list[float]:
    """A simplex's shares without its slack: the values of its ``n`` members."""
    return shares[:n]


def _shares(k: int) -> st.SearchStrategy[list[float]]:
    """``k`` non-negative parts summing to one, each drawn from what the ones before left."""
    @st.composite
    def shares(draw: Draw) -> list[float]:
        left, found = 1.0, []
        for _ in range(k - 1):
            x = draw(st.floats(0.0, left))
            found.append(x)
            left = max(left - x, 0.0)
        return [*found, left]

    return shares()
