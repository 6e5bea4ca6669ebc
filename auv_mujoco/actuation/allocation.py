"""Control allocation: the wrench a controller asks for -> the thrusters' forces.

``B f = w`` (``B``: the configuration matrix of the vehicle's degrees of freedom,
:meth:`~auv_mujoco.actuation.ThrusterLayout.matrix`). :class:`Allocator` solves it

1. by the weighted pseudo-inverse ``f = W^-1 B^T (B W^-1 B^T)^-1 w`` (the least
   weighted effort ``f^T W f`` that delivers ``w`` exactly) when that ``f`` is within
   every thruster's limits: a precomputed matrix, applied with the bounds check and the
   delivered wrench in one compiled kernel into buffers held by the allocator;
2. else by bounded least squares in two stages, both with DAQP (``daqp``, a dual
   active-set solver for small dense QPs, its workspace set up once per fault state):

   a. ``min 1/2 ||B f - w||^2`` over ``lower <= f <= upper`` (``H = B^T B`` is singular
      when there are more thrusters than axes: DAQP's proximal-point iterations, run
      to 1e-12 N); the wrench ``d = B f`` it delivers is unique (the projection of
      ``w`` onto the wrenches the thrusters can give), the forces need not be;
   b. ties: ``min 1/2 f^T W f`` over the same bounds with ``B f = d`` (equalities), the
      one least-weighted-effort force vector among the optima, so the forces are a
      continuous function of ``w`` (they do not jump between equal optima from one step
      to the next) and meet the pseudo-inverse where it leaves the limits.

   If DAQP reports a failure or a non-finite result, its workspaces are set up afresh
   (a failed solve's active set never warm-starts the next one) and the stage falls back
   to :func:`scipy.optimize.lsq_linear` (``bvls``) for (a), or keeps (a)'s forces for
   (b) (counted in :attr:`Allocator.fallbacks`). The forces are always finite and
   within the limits. Calling the allocator refuses a wrench beyond :data:`WRENCH_MAX`
   (its square overflows); :meth:`Allocator.solve_into` solves one scaled down to it
   (against thrusters of a few hundred newtons the quadratic term is then far below the
   rounding of the linear one, so the scale does not change the forces).

Faults: ``efficiency`` (k,) in [0, 1] scales each thruster's column (a thruster at
``e`` gives ``e f``): the allocation re-solves over what is left, a thruster at 0 is
given no command. The result :class:`Allocation` holds the commanded forces (what each
thruster is asked for, its own force before its efficiency), the wrench they deliver
and the wrench that could not be delivered (``w - delivered``).
"""

from __future__ import annotations

import dataclasses
import warnings

import daqp
import numpy as np
from scipy.optimize import lsq_linear

from auv_mujoco.errors import ConfigError
from auv_mujoco.laws.jit import kernel

__all__ = ["WRENCH_MAX", "WEIGHT_RATIO", "Allocation", "Allocator"]

WRENCH_MAX = 1e150  # [N or N m]: a wrench's largest component (its square is finite)
WEIGHT_RATIO = 1e4  # the largest effort weight over the smallest (DAQP's stage (b))

_EQUALITY = 5  # DAQP's sense flag of an equality constraint
# (a): H singular, proximal iterations (eps_prox) run until the iterate moves less than
# eta_prox [N]; DAQP's default 1e-6 leaves ~1e-7 N of a feasible wrench undelivered
_STAGE_A = {"eps_prox": 1e-3, "eta_prox": 1e-12, "primal_tol": 1e-10}
# (b): H = W, positive definite
_STAGE_B = {"eps_prox": 0.0, "primal_tol": 1e-10, "eq_reduction": -1}


@dataclasses.dataclass(frozen=True)
class Allocation:
    """One solve: ``forces`` (k,) [N] the commands, within the limits; ``delivered`` the
    wrench ``B (e * forces)``; ``unmet`` ``w - delivered``; ``method`` ``"pinv"`` or
    ``"lsq"`` (the limits bound)."""

    forces: np.ndarray
    delivered: np.ndarray
    unmet: np.ndarray
    method: str


@kernel(__file__)
def _unmet_into(b, w, forces, unmet):
    """``unmet = w - b @ forces``."""
    m, k = b.shape
    for i in range(m):
        s = 0.0
        for j in range(k):
            s += b[i, j] * forces[j]
        unmet[i] = w[i] - s


@kernel(__file__)
def _pinv_into(pinv, b, lo, hi, w, forces, unmet):
    """``forces = pinv @ w``; if within ``[lo, hi]``: ``unmet = w - b @ forces`` and
    True, else False (``forces`` then holds the out-of-bounds pseudo-inverse)."""
    k, m = pinv.shape
    inside = True
    for j in range(k):
        s = 0.0
        for i in range(m):
            s += pinv[j, i] * w[i]
        forces[j] = s
        if s < lo[j] or s > hi[j]:
            inside = False
    if inside:
        _unmet_into(b, w, forces, unmet)
    return inside


class Allocator:
    """Allocation for one layout and vehicle (module docstring): ``matrix`` (m, k),
    ``lower``/``upper`` (k,) the force limits [N], ``weights`` (k,) > 0 the effort
    weights (default: all 1).

    :meth:`solve_into` writes a solve into caller-held buffers (the closed loop);
    calling the allocator returns a fresh :class:`Allocation`."""

    def __init__(self, matrix, lower, upper, weights=None):
        try:
            self.matrix = np.array(matrix, dtype=float)
        except (TypeError, ValueError):
            self.matrix = None
        if (self.matrix is None or self.matrix.ndim != 2 or 0 in self.matrix.shape
                or not np.all(np.isfinite(self.matrix))):
            raise ConfigError("allocation matrix", matrix, "a finite (m, k) configuration "
                              "matrix, m and k >= 1")
        m, k = self.matrix.shape
        self.lower = _vector("allocation lower", lower, k, "finite lower force limits <= 0")
        self.upper = _vector("allocation upper", upper, k, "finite upper force limits >= 0")
        if np.any(self.lower > 0) or np.any(self.upper < 0):
            raise ConfigError("allocation bounds", (self.lower, self.upper),
                              "lower <= 0 <= upper for every thruster")
        expected = f"finite weights > 0, the largest at most {WEIGHT_RATIO:g} times the smallest"
        w = np.ones(k) if weights is None else _vector("allocation weights", weights, k,
                                                        expected)
        if np.any(w <= 0) or w.max() > WEIGHT_RATIO * w.min():
            raise ConfigError("allocation weights", weights, f"{k} {expected}")
        self.weights = w
        self._wn = w / w.max()  # the same optima (the objective scaled), DAQP's scale
        self.fallbacks = 0
        self._w = np.zeros(m)
        self._efficiency = None
        self.set_efficiency(np.ones(k))

    @classmethod
    def for_layout(cls, layout, slots, weights=None) -> Allocator:
        lower, upper = layout.bounds()
        return cls(layout.matrix(slots), lower, upper, weights)

    def set_efficiency(self, efficiency) -> None:
        """Re-plan for thrusters giving ``efficiency`` (k,) in [0, 1] of their force."""
        k = self.matrix.shape[1]
        e = _vector("efficiency", efficiency, k, "shares of each thruster's force in [0, 1]")
        if np.any(e < 0) or np.any(e > 1):
            raise ConfigError("efficiency", efficiency,
                              f"{k} shares of each thruster's force in [0, 1]")
        if self._efficiency is not None and np.array_equal(e, self._efficiency):
            return
        self._efficiency = e
        m, k = self.matrix.shape
        live = np.flatnonzero(e > 0.0)
        self._live = live
        self._b_full = self.matrix * e  # a dead thruster's column is 0
        b = self._b_full[:, live]
        self._b = b
        self._lo, self._hi = self.lower[live], self.upper[live]
        winv = 1.0 / self._wn[live]
        gram = (b * winv) @ b.T
        self._pinv = np.zeros((k, m))
        self._feasible = bool(np.linalg.matrix_rank(gram) == m)
        if self._feasible:
            self._pinv[live] = (winv[:, None] * b.T) @ np.linalg.inv(gram)
        # else the faults took an axis away: bounded least squares only
        self._setup_qp()

    def _setup_qp(self) -> None:
        """DAQP's two workspaces for the live thrusters (module docstring, 2a and 2b).
        DAQP keeps pointers to the arrays it is given: they live on the allocator and
        are updated in place."""
        b, n = self._b, len(self._live)
        self._qp1 = self._qp2 = None
        if n == 0:
            return
        # (b) needs independent equality rows: B's row space (a fault may remove a rank)
        u, s, _ = np.linalg.svd(b, full_matrices=False)
        rank = int(np.sum(s > s[0] * 1e-12)) if s.size and s[0] > 0 else 0
        self._rows = np.ascontiguousarray(u[:, :rank].T)
        self._h1 = np.ascontiguousarray(b.T @ b)
        self._f1 = np.zeros(n)
        self._a1 = np.zeros((0, n))
        self._hi1, self._lo1 = self._hi.copy(), self._lo.copy()
        self._sense1 = np.zeros(n, dtype=np.int32)
        self._qp1 = daqp.Model()
        self._qp1.settings = _STAGE_A
        self._qp1.setup(self._h1, self._f1, self._a1, self._hi1, self._lo1, self._sense1)
        self._h2 = np.ascontiguousarray(np.diag(self._wn[self._live]))
        self._f2 = np.zeros(n)
        self._a2 = np.ascontiguousarray(self._rows @ b)
        self._hi2 = np.concatenate([self._hi, np.zeros(rank)])
        self._lo2 = np.concatenate([self._lo, np.zeros(rank)])
        self._sense2 = np.concatenate([np.zeros(n, np.int32),
                                       np.full(rank, _EQUALITY, np.int32)])
        self._qp2 = daqp.Model()
        self._qp2.settings = _STAGE_B
        self._qp2.setup(self._h2, self._f2, self._a2, self._hi2, self._lo2, self._sense2)

    def __call__(self, wrench) -> Allocation:
        m, k = self.matrix.shape
        forces, unmet = np.zeros(k), np.zeros(m)
        w = _vector("wrench", wrench, m, f"finite values of magnitude <= {WRENCH_MAX:g}, "
                    "one per degree of freedom")
        if np.any(np.abs(w) > WRENCH_MAX):
            raise ConfigError("wrench", wrench, f"{m} finite values of magnitude <= "
                              f"{WRENCH_MAX:g} (a larger one's square overflows)")
        pinv = self.solve_into(w, forces, unmet)
        return Allocation(forces, w - unmet, unmet, "pinv" if pinv else "lsq")

    def solve_into(self, wrench: np.ndarray, forces: np.ndarray, unmet: np.ndarray) -> bool:
        """Allocate ``wrench`` (m,) float: the commands into ``forces`` (k,), the wrench
        not delivered into ``unmet`` (m,); True when the pseudo-inverse delivered it
        (step 1), False when the limits bound (step 2). ``wrench`` must be finite (the
        closed loop's ``check_tau`` has checked it; calling the allocator checks it).
        Past ~1e5 N DAQP sometimes reports a failure: the bvls fallback then solves it.
        Past :data:`WRENCH_MAX` the bounded solve takes the wrench scaled down to it (the
        module docstring); ``unmet`` is the wrench as given less the one delivered."""
        if self._feasible and _pinv_into(self._pinv, self._b_full, self.lower, self.upper,
                                         wrench, forces, unmet):
            return True
        forces[:] = 0.0
        forces[self._live] = self._bounded(wrench)
        _unmet_into(self._b_full, wrench, forces, unmet)
        return False

    def _bounded(self, w: np.ndarray) -> np.ndarray:
        if self._qp1 is None:
            return np.zeros(0)
        b, lo, hi = self._b, self._lo, self._hi
        big = float(np.max(np.abs(w)))
        if big > WRENCH_MAX:  # the same solution (module docstring), no overflow
            w = w * (WRENCH_MAX / big)
        np.dot(b.T, w, out=self._f1)
        np.negative(self._f1, out=self._f1)
        self._qp1.update(f=self._f1)  # warm: the last solve's active set
        f, _, flag, _ = self._qp1.solve()
        if flag < 1 or not np.all(np.isfinite(f)):
            self._failed()
            with warnings.catch_warnings(), np.errstate(all="ignore"):
                warnings.simplefilter("ignore", RuntimeWarning)
                f = lsq_linear(b, w, bounds=(lo, hi), method="bvls", tol=1e-12).x
            if not np.all(np.isfinite(f)):
                f = np.zeros(len(lo))  # not seen: the forces stay finite regardless
        f = np.clip(f, lo, hi)
        if self._rows.shape[0] == 0:
            return f
        d = self._rows @ (b @ f)
        self._hi2[len(f):] = d
        self._lo2[len(f):] = d
        self._qp2.update(bupper=self._hi2, blower=self._lo2)
        g, _, flag, _ = self._qp2.solve()
        if flag < 1 or not np.all(np.isfinite(g)):
            self._failed()
            return f
        return np.clip(g, lo, hi)

    def _failed(self) -> None:
        """A DAQP failure: counted, and both workspaces set up afresh (no warm start
        from a failed solve)."""
        self.fallbacks += 1
        self._setup_qp()


def _vector(field: str, value, n: int, expected: str) -> np.ndarray:
    """``value`` as a finite float vector of ``n`` values, else one ConfigError."""
    try:
        v = np.array(value, dtype=float)
    except (TypeError, ValueError):
        v = None
    if v is None or v.shape != (n,) or not np.all(np.isfinite(v)):
        raise ConfigError(field, value, f"{n} {expected}")
    return v
