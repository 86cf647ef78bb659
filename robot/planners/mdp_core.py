"""The Markov decision process over the 25 cells of the view (paper sec. 3.3, Algorithm 1).

States are the cells; 9 actions (stay and the 8 directions); each action reaches its intended
cell, its two 45-degree neighbours and its two 90-degree neighbours with probability 0.2 each
(Fig. 10, the authors' values); a move off the grid stays on its border.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..core.arrays import FloatArray, IndexArray
from ..core.grid import SHAPE

__all__ = ["ACTIONS", "TRANSITIONS", "ValueIteration", "policy_evaluation", "transition_matrices"]

# (d_row, d_col); row - 1 is forward, away from the robot. Index 0 stays.
ACTIONS = ((0, 0), (-1, 0), (-1, 1), (0, 1), (1, 1), (1, 0), (1, -1), (0, -1), (-1, -1))
_COMPASS = ACTIONS[1:]  # clockwise from forward, 45 degrees apart


def transition_matrices(shape: tuple[int, int] = SHAPE, p_intended: float = 0.2,
                        p_45: float = 0.2, p_90: float = 0.2) -> FloatArray:
    """T[a, s, s']: (actions, cells, cells), each row summing to one."""
    rows, cols = shape
    n = rows * cols
    t = np.zeros((len(ACTIONS), n, n))
    for s in range(n):
        r, c = divmod(s, cols)
        t[0, s, s] = 1.0
        for a, direction in enumerate(_COMPASS, start=1):
            k = _COMPASS.index(direction)
            outcomes = [(direction, p_intended), (_COMPASS[(k + 1) % 8], p_45),
                        (_COMPASS[(k - 1) % 8], p_45), (_COMPASS[(k + 2) % 8], p_90),
                        (_COMPASS[(k - 2) % 8], p_90)]
            for (dr, dc), p in outcomes:
                rr, cc = min(max(r + dr, 0), rows - 1), min(max(c + dc, 0), cols - 1)
                t[a, s, rr * cols + cc] += p
    t /= t.sum(axis=2, keepdims=True)
    t.setflags(write=False)
    return t


TRANSITIONS = transition_matrices()


@dataclass(frozen=True)
class ValueIteration:
    """Algorithm 1: synchronous Bellman backups from V = 0.

    Stops after ``sweeps`` backups, or earlier once no value changes by more than ``tolerance``
    (the authors ran a fixed 20 sweeps, so ``tolerance`` 0 is their setting). Each backup is
    capped at ``cap`` (the authors' 1.0) when it is not None.
    """

    gamma: float = 0.999
    sweeps: int = 20
    tolerance: float = 0.0
    cap: float | None = 1.0
    # gamma folded into the (actions x cells, cells) matrix of TRANSITIONS: a sweep is one
    # product
    _stacked: FloatArray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "_stacked", self._fold(TRANSITIONS))

    def _fold(self, transitions: FloatArray) -> FloatArray:
        actions, n, _ = transitions.shape
        return transitions.reshape(actions * n, n) * self.gamma

    def run(self, reward: FloatArray, transitions: FloatArray = TRANSITIONS) -> FloatArray:
        """The value of every cell, shaped like ``reward``."""
        r = np.asarray(reward, dtype=float).reshape(-1)
        actions, n, _ = transitions.shape
        stacked = self._stacked if transitions is TRANSITIONS else self._fold(transitions)
        q = np.empty(actions * n)
        v = np.zeros_like(r)
        backup = np.empty_like(r)
        by_action = q.reshape(actions, n)
        # an array cap: np.minimum takes a scalar at twice the cost of 25 numbers
        cap = None if self.cap is None else np.full(n, self.cap)
        for _ in range(self.sweeps):
            np.dot(stacked, v, out=q)  # matmul's numbers (the same BLAS call), less wrapper
            np.maximum.reduce(by_action, axis=0, out=backup)  # np.max without its wrapper
            np.add(backup, r, out=backup)
            if cap is not None:
                np.minimum(backup, cap, out=backup)
            if self.tolerance > 0 and float(np.abs(backup - v).max()) <= self.tolerance:
                v = backup
                break
            v, backup = backup, v
        return v.reshape(reward.shape)

    def policy(self, values: FloatArray, transitions: FloatArray = TRANSITIONS) -> IndexArray:
        """The greedy action of every cell (eq. 34)."""
        # typed: numpy 1.26's stubs give Any
        best: IndexArray = (transitions @ values.reshape(-1)).argmax(axis=0)
        return best.reshape(values.shape)


def policy_evaluation(reward: FloatArray, policy: IndexArray, gamma: float,
                      transitions: FloatArray = TRANSITIONS) -> FloatArray:
    """V of a fixed policy by a direct linear solve of the Bellman equation (eq. 32)."""
    r = reward.reshape(-1)
    p = transitions[policy.reshape(-1), np.arange(r.size)]
    return np.linalg.solve(np.eye(r.size) - gamma * p, r).reshape(reward.shape)
