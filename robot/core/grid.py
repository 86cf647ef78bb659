"""The 5x5 view grid of class probabilities that every planner consumes, and its cells.

The camera image is cut into 5 rows and 5 columns of cells (paper §3, Table 3); each cell
holds the fraction of its pixels that show each class. Row 0 is the farthest row (the top of
the image), column 0 the image's left; the robot stands below the middle of row 4.
Only numpy is needed here, so planners import this module without OpenCV.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from itertools import pairwise
from typing import NoReturn

import numpy as np
from numpy.typing import ArrayLike

from .arrays import FloatArray

__all__ = ["CLASSES", "SHAPE", "CellBounds", "ViewGrid", "cell_bounds"]

CLASSES = ("obstacle", "danger", "free", "target")
SHAPE = (5, 5)
_TOLERANCE = 1e-9
_AUTHORS_COLS = (0, 32, 64, 96, 128, 160)  # NOTES §3, at 160x120, as half-open pixel ranges
_AUTHORS_ROWS = (0, 23, 40, 63, 93, 120)


@dataclass(frozen=True, eq=False)
class ViewGrid:
    """Class fractions ``probabilities[class, row, col]`` (float64, shape (4, 5, 5), read-only).

    For every cell the four fractions are non-negative and sum to one. ``expansion`` is how
    far the vision grew every obstacle before counting (paper §2.4), as a share of the
    image's width: 0 for a grid drawn from the truth, 10/160 for the packaged vision. Planners
    that turn a fraction into where an obstacle's edge lies on the floor take it off
    (`robot.core.view_geometry.obstacle_edges`). Grids are equal when their fractions are:
    the expansion says how the view was drawn, not what it shows.
    """

    probabilities: FloatArray
    expansion: float = 0.0

    def __post_init__(self) -> None:
        p = np.array(self.probabilities, dtype=np.float64)
        expected = (len(CLASSES), *SHAPE)
        if p.shape != expected:
            raise ValueError(f"ViewGrid: expected probabilities of shape {expected} "
                             f"[class, row, col], got {p.shape}")
        # one pass for a valid grid (NaN fails every comparison); `_refuse` says what is wrong
        if not (p.min() >= 0.0 and np.abs(p.sum(axis=0) - 1.0).max() <= _TOLERANCE
                and 0.0 <= self.expansion <= 1.0):
            _refuse(p, self.expansion)
        p.setflags(write=False)
        object.__setattr__(self, "probabilities", p)
        object.__setattr__(self, "expansion", float(self.expansion))

    @classmethod
    def uniform(cls, cls_name: str) -> ViewGrid:
        """A grid whose every cell is 100% ``cls_name`` (one of CLASSES)."""
        if cls_name not in CLASSES:
            raise ValueError(f"ViewGrid: unknown class {cls_name!r}, expected one of "
                             f"{', '.join(CLASSES)}")
        return cls.from_planes(**{cls_name: 1.0})

    @classmethod
    def from_planes(cls, obstacle: ArrayLike | None = None, danger: ArrayLike | None = None,
                    free: ArrayLike | None = None, target: ArrayLike | None = None,
                    expansion: float = 0.0) -> ViewGrid:
        """Build a grid from (5, 5) planes (or scalars); a missing plane is all zero."""
        planes = (obstacle, danger, free, target)
        p = np.zeros((len(CLASSES), *SHAPE))
        for k, plane in enumerate(planes):
            if plane is not None:
                try:
                    p[k] = np.broadcast_to(np.asarray(plane, dtype=np.float64), SHAPE)
                except ValueError:
                    raise ValueError(f"ViewGrid: the {CLASSES[k]} plane must be a scalar or "
                                     f"of shape {SHAPE}, got {np.shape(plane)}") from None
        return cls(p, expansion)

    @property
    def obstacle(self) -> FloatArray:
        """Obstacle fraction per cell, shape (5, 5)."""
        return np.asarray(self.probabilities[0], dtype=np.float64)

    @property
    def danger(self) -> FloatArray:
        """Danger fraction per cell, shape (5, 5)."""
        return np.asarray(self.probabilities[1], dtype=np.float64)

    @property
    def free(self) -> FloatArray:
        """Free-space fraction per cell, shape (5, 5)."""
        return np.asarray(self.probabilities[2], dtype=np.float64)

    @property
    def target(self) -> FloatArray:
        """Target fraction per cell, shape (5, 5)."""
        return np.asarray(self.probabilities[3], dtype=np.float64)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, ViewGrid):
            return NotImplemented
        return bool(np.array_equal(self.probabilities, other.probabilities))

    def __hash__(self) -> int:
        return hash(self.probabilities.tobytes())


def _refuse(p: FloatArray, expansion: float) -> NoReturn:
    """Raise the error that says why ``p`` and ``expansion`` make no ViewGrid."""
    if not np.isfinite(p).all():
        raise ValueError("ViewGrid: probabilities must be finite, found NaN or infinity")
    if (p < 0).any():
        raise ValueError(f"ViewGrid: probabilities must be >= 0, found {p.min()!r}")
    error = np.abs(p.sum(axis=0) - 1.0)
    if (error > _TOLERANCE).any():
        row, col = np.unravel_index(int(error.argmax()), SHAPE)
        raise ValueError(f"ViewGrid: the class fractions of cell (row {row}, col {col}) "
                         f"sum to {p[:, row, col].sum()!r}, expected 1")
    # the fractions are valid, so the expansion is not
    raise ValueError(f"ViewGrid: expansion must be a share of the image width in "
                     f"[0, 1], found {expansion!r}")


@dataclass(frozen=True)
class CellBounds:
    """Half-open pixel ranges of the 5 cell rows (far to near) and 5 columns (left to right)."""

    rows: tuple[tuple[int, int], ...]
    cols: tuple[tuple[int, int], ...]

    @property
    def width(self) -> int:
        return self.cols[-1][1]

    @property
    def height(self) -> int:
        return self.rows[-1][1]


@functools.lru_cache(maxsize=16)
def cell_bounds(width: int, height: int) -> CellBounds:
    """The authors' 5x5 cells of a 160x120 image (NOTES §3), scaled to ``width`` x ``height``.

    Every pixel belongs to exactly one cell (the authors' loops skipped each range's last one).
    """
    if not (_is_int(width) and _is_int(height)) or width < SHAPE[1] or height < SHAPE[0]:
        raise ValueError(f"cell_bounds: expected an image of at least 5x5 pixels, "
                         f"got {width!r}x{height!r}")
    return CellBounds(rows=_scaled_ranges(_AUTHORS_ROWS, int(height)),
                      cols=_scaled_ranges(_AUTHORS_COLS, int(width)))


def _scaled_ranges(edges: tuple[int, ...], size: int) -> tuple[tuple[int, int], ...]:
    """Scale the edges to ``size`` (rounding half up), keeping every range non-empty."""
    total = edges[-1]
    scaled = [(2 * e * size + total) // (2 * total) for e in edges]
    last = len(scaled) - 1
    for i in range(1, last):
        scaled[i] = min(max(scaled[i], scaled[i - 1] + 1), size - (last - i))
    return tuple(pairwise(scaled))


def _is_int(value: object) -> bool:
    return isinstance(value, int | np.integer) and not isinstance(value, bool)
