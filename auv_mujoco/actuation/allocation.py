"""Control allocation: the wrench a controller asks for -> the thrusters' forces.

``B f = w`` (``B``: the configuration matrix of the vehicle's degrees of freedom,
:meth:`~auv_mujoco.actuation.ThrusterLayout.matrix`). :class:`Allocator` solves it

1. by the weighted pseudo-inverse ``f = W^-1 B^T (B W^-1 B^T)^-1 w`` (the least
   weighted effort ``f^T W f`` that delivers ``w`` exactly) when that ``f`` is within
   every thruster's limits;
2. else by bounded least squares, ``min ||B f - w||`` over ``lower <= f <= upper``,
   with :func:`scipy.optimize.lsq_linear` (a maintained, tested solver with the KKT
   guarantees we need; writing our own active-set method would be code to get wrong).

Faults: ``efficiency`` (k,) in [0, 1] scales each thruster's column (a thruster at
``e`` gives ``e f``): the allocation re-solves over what is left, a thruster at 0 is
given no command. The result :class:`Allocation` holds the commanded forces (what each
thruster is asked for, its own force before its efficiency), the wrench they deliver
and the wrench that could not be delivered (``w - delivered``).
"""

from __future__ import annotations

import dataclasses

import numpy as np
from scipy.optimize import lsq_linear

from auv_mujoco.errors import ConfigError

__all__ = ["Allocation", "Allocator"]


@dataclasses.dataclass(frozen=True)
class Allocation:
    """One solve: ``forces`` (k,) [N] the commands, within the limits; ``delivered`` the
    wrench ``B (e * forces)``; ``unmet`` ``w - delivered``; ``method`` ``"pinv"`` or
    ``"lsq"`` (the limits bound)."""

    forces: np.ndarray
    delivered: np.ndarray
    unmet: np.ndarray
    method: str


class Allocator:
    """Allocation for one layout and vehicle (module docstring): ``matrix`` (m, k),
    ``lower``/``upper`` (k,) the force limits [N], ``weights`` (k,) > 0 the effort
    weights of the pseudo-inverse (default: all 1)."""

    def __init__(self, matrix, lower, upper, weights=None):
        self.matrix = np.array(matrix, dtype=float)
        m, k = self.matrix.shape
        self.lower = np.array(lower, dtype=float).reshape(k)
        self.upper = np.array(upper, dtype=float).reshape(k)
        if np.any(self.lower > 0) or np.any(self.upper < 0):
            raise ConfigError("allocation bounds", (self.lower, self.upper),
                              "lower <= 0 <= upper for every thruster")
        w = np.ones(k) if weights is None else np.array(weights, dtype=float).reshape(k)
        if not np.all(np.isfinite(w)) or np.any(w <= 0):
            raise ConfigError("allocation weights", weights, "k finite weights > 0")
        self.weights = w
        self._efficiency = None
        self.set_efficiency(np.ones(k))

    @classmethod
    def for_layout(cls, layout, slots, weights=None) -> Allocator:
        lower, upper = layout.bounds()
        return cls(layout.matrix(slots), lower, upper, weights)

    def set_efficiency(self, efficiency) -> None:
        """Re-plan for thrusters giving ``efficiency`` (k,) in [0, 1] of their force."""
        e = np.array(efficiency, dtype=float).reshape(self.matrix.shape[1])
        if np.array_equal(e, self._efficiency):
            return
        self._efficiency = e
        self._live = np.flatnonzero(e > 0.0)
        b = self.matrix[:, self._live] * e[self._live]
        self._b = b
        self._lo, self._hi = self.lower[self._live], self.upper[self._live]
        winv = 1.0 / self.weights[self._live]
        gram = (b * winv) @ b.T
        if np.linalg.matrix_rank(gram) < b.shape[0]:
            self._pinv = None  # the faults took an axis away: least squares only
        else:
            self._pinv = (winv[:, None] * b.T) @ np.linalg.inv(gram)

    def __call__(self, wrench) -> Allocation:
        w = np.asarray(wrench, dtype=float)
        f_live = None
        method = "pinv"
        if self._pinv is not None:
            f_live = self._pinv @ w
            if np.any(f_live < self._lo) or np.any(f_live > self._hi):
                f_live = None
        if f_live is None:
            method = "lsq"
            f_live = self._bounded(w)
        forces = np.zeros(self.matrix.shape[1])
        forces[self._live] = f_live
        delivered = self._b @ f_live
        return Allocation(forces, delivered, w - delivered, method)

    def _bounded(self, w: np.ndarray) -> np.ndarray:
        if self._b.shape[1] == 0:
            return np.zeros(0)
        sol = lsq_linear(self._b, w, bounds=(self._lo, self._hi), method="bvls",
                         tol=1e-12)
        return np.clip(sol.x, self._lo, self._hi)
