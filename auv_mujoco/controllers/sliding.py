"""Fractional sliding mode control (Section 3) and the hybrid law (Section 4).

Tracked coordinates are (x, y), earth frame; ``e = eta_d - eta`` (Eq. 10) and the
surface is ``s = e_dot + alpha D^mu g`` (Eq. 11) with ``g = e`` (RL type, as written)
or ``g = e - e(0) - t e_dot(0)`` (Caputo type). The control is

    tau_xy = diag(m_u, m_v) R2^T (A - a0_xy) + R2^T (K_s sw(s) [+/-] u_h)

where ``eta_ddot = a0 + R M^-1 tau`` is the exact split of Eqs. 5-7 and ``A`` is the
commanded earth-frame acceleration of the chosen equivalent control (docs/readings.md, Eqs. 12–13).
"""

from __future__ import annotations

import numpy as np

from auv_mujoco.controllers.base import Controller, register_controller
from auv_mujoco.dynamics import earth_acceleration_split
from auv_mujoco.fractional import FastGL

__all__ = ["FSMCController", "HybridController"]


def _sign(s: np.ndarray, phi: float) -> np.ndarray:
    return np.sign(s)


def _sat(s: np.ndarray, phi: float) -> np.ndarray:
    return np.clip(s / phi, -1.0, 1.0)


_SWITCHING = {"sign": _sign, "sat": _sat}


@register_controller("fsmc")
class FSMCController(Controller):
    """FSMC, ``u = u_eq + K_s sw(s)`` (Eqs. 13, 16, 21), read as in docs/readings.md."""

    hybrid = 0.0  # weight of u_h: 0 for FSMC, +1 / -1 for the hybrid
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
        self._equivalent = {"discrete": self._a_discrete, "continuous": self._a_continuous,
                            "paper": self._a_paper}[g.equivalent]
        self._switch = _SWITCHING[g.switching]
        self._m_xy = np.array([self.params.m_u, self.params.m_v])
        self._K_s = np.asarray(g.K_s)
        self._h_mu = h ** (-g.mu)
        self.reset()

    def reset(self) -> None:
        self._gl.reset()
        if self._gl_paper is not None:
            self._gl_paper.reset()
        self._offset0 = None  # Caputo: (e(0), e_dot(0))
        self._D_prev = np.zeros(2)
        self.last_surface = np.zeros(2)

    def _offset(self, t: float) -> np.ndarray:
        if self._offset0 is None:
            return np.zeros(2)
        e0, e_dot0 = self._offset0
        return e0 + t * e_dot0

    def control(self, t, eta, nu):
        psi = eta[2]
        eta_d, eta_d_dot, eta_d_ddot = self.reference(t)
        a0, _ = earth_acceleration_split(self.params, eta, nu)
        c, s_ = np.cos(psi), np.sin(psi)
        v_xy = np.array([c * nu[0] - s_ * nu[1], s_ * nu[0] + c * nu[1]])
        e = eta_d[:2] - eta[:2]
        e_dot = eta_d_dot[:2] - v_xy
        if self.gains.surface == "caputo" and self._gl.n == 0:
            self._offset0 = (e.copy(), e_dot.copy())
        D = self._gl.push(e - self._offset(t))
        s = e_dot + self.gains.alpha * D
        self.last_surface = s
        A = self._equivalent(t, eta, v_xy, e - self._offset(t), s, D, eta_d_ddot[:2])
        f_earth = self._K_s * self._switch(s, self.gains.boundary_layer)
        if self.hybrid:
            f_earth = f_earth + self.hybrid * self.hybrid_force(e, e_dot)
        tau = np.zeros(3)
        tau[:2] = self._m_xy * self.to_body(psi, A - a0[:2]) + self.to_body(psi, f_earth)
        return tau

    # Equivalent controls: each returns the commanded earth-frame acceleration A.
    def _a_discrete(self, t, eta, v_xy, g, s, D, a_d):
        """Choose A so that the one-step prediction gives s_{n+1} = s_n (Eqs. 12–13, read
        as in docs/readings.md)."""
        h, alpha = self.dt, self.gains.alpha
        p_d, v_d, _ = self.reference(t + h)
        H = self._gl.pending_sum()
        g_free = p_d[:2] - self._offset(t + h) - eta[:2] - h * v_xy  # g_{n+1} at A = 0
        rhs = v_d[:2] - v_xy + alpha * self._h_mu * (g_free + H) - s
        return rhs / (h + alpha * self._h_mu * h * h)

    def _a_continuous(self, t, eta, v_xy, g, s, D, a_d):
        """Textbook s_dot = 0: A = eta_d_ddot + alpha D^(mu+1) e (unstable for mu > 1)."""
        D_next = (D - self._D_prev) / self.dt  # backward difference = order mu + 1
        self._D_prev = D
        return a_d + self.gains.alpha * D_next

    def _a_paper(self, t, eta, v_xy, g, s, D, a_d):
        """Eq. 13 exactly as printed: A = eta_d_ddot + alpha mu D^(mu-1) e."""
        return a_d + self.gains.alpha * self.gains.mu * self._gl_paper.push(g)


@register_controller("hybrid")
class HybridController(FSMCController):
    """Hybrid law ``u = u_FSMC + u_h`` (Eq. 22 with the sign read as in docs/readings.md;
    "paper" gives the printed ``u_FSMC - u_h``)."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.hybrid = 1.0 if self.gains.hybrid_sign == "+" else -1.0
