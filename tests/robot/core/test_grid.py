"""The view grid, its 5x5 cells and the label -> fraction step (robot/core/grid.py)."""

from __future__ import annotations

import re

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from robot.core.grid import CLASSES, CellBounds, ViewGrid, cell_bounds

OBSTACLE, DANGER, FREE, TARGET = range(4)


def raises(message: str) -> pytest.RaisesExc[ValueError]:
    """Expect a ValueError whose message contains ``message``, literally."""
    return pytest.raises(ValueError, match=re.escape(message))


# ---------------------------------------------------------------- ViewGrid


def test_classes_are_in_the_agreed_order():
    assert CLASSES == ("obstacle", "danger", "free", "target")


def test_planes_are_the_class_slices():
    p = np.zeros((4, 5, 5))
    p[DANGER] = 0.25
    p[FREE] = 0.75
    grid = ViewGrid(p)
    assert grid.probabilities.dtype == np.float64
    np.testing.assert_array_equal(grid.obstacle, np.zeros((5, 5)))
    np.testing.assert_array_equal(grid.danger, np.full((5, 5), 0.25))
    np.testing.assert_array_equal(grid.free, np.full((5, 5), 0.75))
    np.testing.assert_array_equal(grid.target, np.zeros((5, 5)))


def test_grid_is_immutable_and_does_not_alias_its_input():
    p = np.zeros((4, 5, 5))
    p[FREE] = 1.0
    grid = ViewGrid(p)
    p[FREE, 0, 0] = 0.0
    assert grid.free[0, 0] == 1.0
    with raises("read-only"):
        grid.probabilities[0, 0, 0] = 1.0
    with raises("read-only"):
        grid.free[0, 0] = 0.0


@pytest.mark.parametrize("name", CLASSES)
def test_uniform_fills_every_cell_with_one_class(name):
    grid = ViewGrid.uniform(name)
    k = CLASSES.index(name)
    np.testing.assert_array_equal(grid.probabilities[k], np.ones((5, 5)))
    assert grid.probabilities.sum() == 25.0


def test_uniform_rejects_an_unknown_class():
    with raises("unknown class 'wall', expected one of obstacle, danger, free, target"):
        ViewGrid.uniform("wall")


def test_from_planes_defaults_missing_planes_to_zero():
    obstacle = np.zeros((5, 5))
    obstacle[4, 0] = 1.0
    grid = ViewGrid.from_planes(obstacle=obstacle, free=1.0 - obstacle)
    assert grid.obstacle[4, 0] == 1.0
    assert grid.free[4, 0] == 0.0
    assert grid.free[0, 0] == 1.0
    np.testing.assert_array_equal(grid.danger, np.zeros((5, 5)))
    np.testing.assert_array_equal(grid.target, np.zeros((5, 5)))


def test_from_planes_checks_sums_and_shapes():
    with raises("cell (row 0, col 0) sum to 0.5, expected 1"):
        ViewGrid.from_planes(free=0.5)
    with raises("the danger plane must be a scalar or of shape (5, 5), got (3, 3)"):
        ViewGrid.from_planes(danger=np.zeros((3, 3)), free=1.0)


@pytest.mark.parametrize(("probabilities", "message"), [
    (np.full((4, 5), 0.25), "expected probabilities of shape (4, 5, 5) [class, row, col], "
                            "got (4, 5)"),
    (np.where(np.arange(4)[:, None, None] == 0, np.nan, 0.0) + np.zeros((4, 5, 5)),
     "must be finite, found NaN or infinity"),
    (np.stack([np.full((5, 5), -0.5), np.full((5, 5), 1.5), np.zeros((5, 5)),
               np.zeros((5, 5))]), "must be >= 0, found -0.5"),
])
def test_invalid_probabilities_are_refused(probabilities, message):
    with raises(message):
        ViewGrid(probabilities)


def test_sum_tolerance_is_1e_9():
    p = np.zeros((4, 5, 5))
    p[FREE] = 1.0
    p[FREE, 2, 3] = 1.0 + 5e-10
    ViewGrid(p)
    p[FREE, 2, 3] = 1.0 + 2e-9
    with raises("cell (row 2, col 3) sum to 1.000000002"):
        ViewGrid(p)


def test_equality_and_hash_follow_the_values():
    a = ViewGrid.uniform("free")
    b = ViewGrid.from_planes(free=np.ones((5, 5)))
    assert a == b
    assert hash(a) == hash(b)
    assert a != ViewGrid.uniform("danger")
    assert a != "free"


# ---------------------------------------------------------------- cells


def test_cells_at_160x120_are_the_authors_with_every_pixel():
    bounds = cell_bounds(160, 120)
    # NOTES §3 (inclusive): columns 0-31, 32-63, 64-95, 96-127, 128-159;
    # rows 0-22, 23-39, 40-62, 63-92, 93-119
    assert bounds.cols == ((0, 32), (32, 64), (64, 96), (96, 128), (128, 160))
    assert bounds.rows == ((0, 23), (23, 40), (40, 63), (63, 93), (93, 120))
    assert (bounds.width, bounds.height) == (160, 120)


@pytest.mark.parametrize("scale", [2, 4])
def test_cells_scale_exactly_to_qvga_and_vga(scale):
    bounds = cell_bounds(160 * scale, 120 * scale)
    authors = cell_bounds(160, 120)
    assert bounds.cols == tuple((a * scale, b * scale) for a, b in authors.cols)
    assert bounds.rows == tuple((a * scale, b * scale) for a, b in authors.rows)


@given(st.integers(5, 4000), st.integers(5, 4000))
def test_cells_cover_every_pixel_exactly_once(width, height):
    bounds = cell_bounds(width, height)
    for ranges, size in ((bounds.cols, width), (bounds.rows, height)):
        assert len(ranges) == 5
        assert ranges[0][0] == 0
        assert ranges[-1][1] == size
        assert all(a < b for a, b in ranges)
        assert all(ranges[i][1] == ranges[i + 1][0] for i in range(4))


def test_cells_stay_close_to_the_authors_proportions():
    bounds = cell_bounds(1000, 1000)
    assert [b for _, b in bounds.rows] == [192, 333, 525, 775, 1000]
    assert [b for _, b in bounds.cols] == [200, 400, 600, 800, 1000]


@pytest.mark.parametrize(("width", "height"), [(4, 120), (160, 4), (0, 0)])
def test_cells_need_at_least_5x5_pixels(width, height):
    with raises(f"at least 5x5 pixels, got {width}x{height}"):
        cell_bounds(width, height)


def test_cell_bounds_is_a_value():
    assert cell_bounds(160, 120) == CellBounds(
        rows=((0, 23), (23, 40), (40, 63), (63, 93), (93, 120)),
        cols=((0, 32), (32, 64), (64, 96), (96, 128), (128, 160)))
