"""The authors' plain MDP step (paper sec. 3.3): to the best of the three near cells in front.

Centre: 0.1 m straight on. A side cell: 0.05 m sideways and forward, turning 11.25 degrees;
the outer cell beyond it, if better still: 0.1 m sideways, 0.05 m forward, 22.5 degrees. The
rectifier never reverses the lateral direction on two consecutive steps (the authors' flags,
with their asymmetry fixed).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..core.arrays import FloatArray
from ..core.motion import STEP, Move

__all__ = ["NearCells"]


@dataclass
class NearCells:
    """One episode's stepping; its state is the side of the last side-step."""

    rectifier: bool = True
    step: float = STEP
    last_side: int = field(default=0, init=False)

    def move(self, values: FloatArray) -> Move:
        near = values[4]
        best = int(np.argmax(near[1:4])) + 1  # the three cells in front (authors' choice)
        side = {1: 1, 2: 0, 3: -1}[best]  # +1 left, -1 right
        if self.rectifier and side and side == -self.last_side:
            self.last_side = 0
            return Move(self.step, 0.0, 0.0)
        if side:
            self.last_side = side
        if side == 0:
            return Move(self.step, 0.0, 0.0)
        outer = near[0] if side > 0 else near[4]
        wide = outer > near[best]
        lateral = self.step if wide else self.step / 2
        turn = math.pi / 8 if wide else math.pi / 16
        return Move(self.step / 2, side * lateral, side * turn)
