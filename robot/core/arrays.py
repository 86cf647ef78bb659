"""The numpy array types the robot's annotations name, defined once.

A bare ``np.ndarray`` says nothing of its elements; these say the dtype (shapes stay in the
docstrings: numpy's stubs do not check them).
"""

from __future__ import annotations

from typing import TypeAlias

import numpy as np
from numpy.typing import NDArray

__all__ = ["BoolArray", "ByteArray", "FloatArray", "IndexArray"]

FloatArray: TypeAlias = NDArray[np.float64]
"""Metres, radians, rewards, values and class fractions."""
ByteArray: TypeAlias = NDArray[np.uint8]
"""Images: RGB and YUYV frames, pixel labels, lookup tables."""
BoolArray: TypeAlias = NDArray[np.bool_]
"""Masks: blocked and danger cells, what a view or a shape covers."""
IndexArray: TypeAlias = NDArray[np.intp]
"""Indices, as argmax gives them: a policy's action per cell."""
