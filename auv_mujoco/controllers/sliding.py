"""Fractional sliding mode control (Section 3) and the hybrid law (Section 4).

Tracked coordinates are (x, y), earth frame; ``e = eta_d - eta`` (Eq. 10) and the
surface is ``s = e_dot + alpha D^mu g`` (Eq. 11) with ``g = e`` (RL type, as written)
or ``g = e - e(0) - t e_dot(0)`` (Caputo type). The control is

    tau_xy = diag(m_u, m_v) R2^T (A - a0_xy) + R2^T (K_s sw(s) [+/-] u_h)

where ``eta_ddot = a0 + R M^-1 tau`` is the exact split of Eqs. 5-7 and ``A`` is the
commanded earth-frame acceleration of the chosen equivalent control (docs/readings.md,
Eqs. 12–13). The pieces are the laws of :mod:`auv_mujoco.laws.control`; between them
this class pushes ``g`` through its own fractional operator (``gl_operator``), where the
compiled loop runs :func:`~auv_mujoco.laws.control.sliding_tau` on FastGL's arrays.
"""

from __future__ import annotations

import numpy as np

from auv_mujoco.controllers.base import Controller, register_controller
from auv_mujoco.fractional import FastGL
from auv_mujoco.laws import control as law
from auv_mujoco.laws.records import new_memory, vehicle

__all__ = ["FSMCController", "HybridController"]


def _sign(s: np.ndarray, phi: float) -> np.ndarray:
    """sign(s) elementwise (the law's ``sign``)."""
    return np.array([law.sign(float(z)) for z in s])


def _sat(s: np.ndarray, phi: float) -> np.ndarray:
    """sat(s / phi) = clip(s / phi, -1, 1) elementwise (the law's ``clip``)."""
    return np.array([law.clip(float(z) / phi, 1.0) for z in s])


@register_controller("fsmc")
class FSMCController(Controller):
    """FSMC, ``u = u_eq + K_s sw(s)`` (Eqs. 13, 16, 21), read as in docs/readings.md."""

    kind = "sliding"
    gains_used = (*Controller.gains_used, "alpha", "mu", "K_s", "surface", "equivalent",
                  "switching", "boundary_layer", "memory_window", "observer", "observer_gain")
    uses_model = True  # the equivalent control (Eq. 13) holds the nominal model
    # D^mu operator: exact full memory at near-constant cost per step (the compiled loop
    # uses the same one); fractional.GLStream is the direct O(n)-per-step sum.
    gl_operator = FastGL

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        g = self.gains
        h = self.dt
        opts = dict(dim=2, capacity=self.capacity, window=g.memory_window)
        self._gl = self.gl_operator(g.mu, h, **opts)
        self._gl_paper = (self.gl_operator(g.mu - 1.0, h, **opts) if g.equivalent == "paper"
                          else None)
        self._vehicle = vehicle(self.params)
        self.reset()

    def reset(self) -> None:
        self._gl.reset()
        if self._gl_paper is not None:
            self._gl_paper.reset()
        self._memory = new_memory()  # Caputo offset, previous D^mu (continuous form)
        self.last_surface = np.zeros(2)

    def control(self, t, eta, nu):
        x, rec, mem = self.state(eta, nu), self.law, self._memory
        ref = self.reference_at(t)
        ex, ey, edx, edy, vx, vy, gx, gy = law.tracking(self._gl.n, t, x, rec, mem, ref)
        D = self._gl.push((gx, gy))
        sx, sy = law.surface(rec, edx, edy, float(D[0]), float(D[1]))
        self.last_surface = np.array([sx, sy])
        if self.gains.equivalent == "discrete":
            H = self._gl.pending_sum()
            A = law.a_discrete(t, x, vx, vy, sx, sy, rec, mem, self.reference_at(t + self.dt),
                               float(H[0]), float(H[1]))
        elif self.gains.equivalent == "continuous":
            A = law.a_continuous(rec, mem, ref, float(D[0]), float(D[1]))
        else:
            P = self._gl_paper.push((gx, gy))
            A = law.a_paper(rec, ref, float(P[0]), float(P[1]))
        tau = np.zeros(3)
        tau[:2] = law.sliding_force(x, self._vehicle, rec, ex, ey, edx, edy, sx, sy, *A)
        return tau


@register_controller("hybrid")
class HybridController(FSMCController):
    """Hybrid law ``u = u_FSMC + u_h`` (Eq. 22 with the sign read as in docs/readings.md;
    "paper" gives the printed ``u_FSMC - u_h``)."""

    gains_used = (*FSMCController.gains_used, "K1", "K2", "K3", "hybrid_sign")

    @property
    def hybrid(self) -> float:
        return 1.0 if self.gains.hybrid_sign == "+" else -1.0
