"""Property-based tests of a rule base, for its users: hypothesis strategies for its inputs.

    from hypothesis import given
    from fuzzyrules.testing import points

    engine = fuzzyrules.load("brakes.rules").compile()

    @given(points(engine))
    def test_brakes_never_push(p):
        assert engine.evaluate(**p)["force"] <= 0

`points` draws from the declared domain (the universes, and `domain simplex(...)`),
`point_arrays` several points at once, `edge_points` only universe bounds, term peaks and
crossovers and simplex vertices. hypothesis is an optional dependency: install the
``testing`` extra (``pip install fuzzyrules[testing]``); only this package imports it. The
pytest plugin (``pytest --fuzzyrules``) that turns rule files into tests is in
`fuzzyrules.pytest_plugin`; docs/testing.md has a worked example.
"""

from __future__ import annotations

from .strategies import edge_points, point_arrays, points

__all__ = ["edge_points", "point_arrays", "points"]
