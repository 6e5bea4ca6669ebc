"""The 6-DOF MuJoCo engine: ``models/scene6.xml``'s free vehicle behind the engine
interface (``simulate(..., engine="mujoco", dof=6)``).

The controller acts only through the six motors (``data.ctrl`` = tau = (X, Y, Z, K, M,
N), body frame); E (X, Y, N) and the current enter the applied terms of
:mod:`auv_mujoco.laws.hydro6`, held over the step. ``state()`` reads MuJoCo's own
state: ``eta = (qpos[:3], ZYX Euler angles of the quaternion)`` with a continuous
heading, ``nu = (R^T qvel[:3], qvel[3:])`` (docs/six_dof.md). Options as for the planar
engine (``hydrodynamics`` "table1" or "fluid", ``model_path`` default
``models/scene6.xml``, ``integrator``, ``passive``, ``fluid_hull``).
"""

from __future__ import annotations

import numpy as np

from auv_mujoco.engines.base import register_engine6
from auv_mujoco.engines.mujoco_engine import MujocoEngine
from auv_mujoco.laws.hydro6 import CURRENT6, DISTURBANCE6
from auv_mujoco.laws.vehicle6 import observe, quaternion, rotation, to_earth
from auv_mujoco.mujoco.vehicle6 import DEFAULT_MODEL6, HYDRODYNAMICS6, configure6, resolve_ids6

__all__ = ["MujocoEngine6"]


@register_engine6("mujoco")
class MujocoEngine6(MujocoEngine):
    """The AUV free in six degrees of freedom in MuJoCo."""

    dof = 6
    default_model = DEFAULT_MODEL6
    hydrodynamics_modes = HYDRODYNAMICS6

    def __init__(self, params, dt, *, thrust_offset=(0.0, 0.0, 0.0), current=False,
                 **options):
        self.thrust_offset = tuple(float(r) for r in thrust_offset)
        super().__init__(params, dt, current=current, **options)

    def _configure(self, params) -> np.ndarray:
        self.ids = resolve_ids6(self.model, self.model_path)
        return configure6(self.hydrodynamics, self.model, self.ids, params,
                          self.thrust_offset)

    def _views(self) -> None:
        coef = self.forces.coefficients
        self._disturbance = coef[DISTURBANCE6]  # views
        self._current = coef[CURRENT6]
        acts = self.ids.actuators
        self._ctrl = self.data.ctrl[:6] if acts == tuple(range(6)) else None
        a, d = self.ids.qpos, self.ids.dof
        self._qpos, self._qvel = self.data.qpos[a: a + 7], self.data.qvel[d: d + 6]
        self._s = np.zeros(12)  # (eta, nu); _s[5] the previous heading

    def reset(self, eta0, nu0) -> None:
        """Start from ``eta0 = (x, y, z, phi, theta, psi)`` and body ``nu0`` (6 each)."""
        import mujoco

        if self.ids.home_key >= 0:
            mujoco.mj_resetDataKeyframe(self.model, self.data, self.ids.home_key)
        else:
            mujoco.mj_resetData(self.model, self.data)
        eta0 = [float(x) for x in eta0]
        nu0 = [float(x) for x in nu0]
        q = quaternion(eta0[3], eta0[4], eta0[5])
        self._qpos[:3] = eta0[:3]
        self._qpos[3:] = q
        self._qvel[:3] = to_earth(rotation(*q), *nu0[:3])
        self._qvel[3:] = nu0[3:]
        self._s[5] = eta0[5]
        self.apply(np.zeros(6), (0.0, 0.0, 0.0), (0.0, 0.0))
        self.forward()
        self._t_prev = self.data.time

    def state(self) -> tuple[np.ndarray, np.ndarray]:
        """``(eta, nu)``: position and Euler angles (continuous psi), body velocity."""
        observe(self.data.qpos, self.ids.qpos, self.data.qvel, self.ids.dof, self._s)
        return self._s[:6].copy(), self._s[6:].copy()

    def set_current(self, current) -> None:
        """Hold the earth-frame current (c_x, c_y) [m/s]: the applied terms' input and
        MuJoCo's ``wind`` (the fluid model's medium velocity; no effect in table1 mode,
        whose medium has no density)."""
        self._current[:] = current
        self.model.opt.wind[:2] = current

    def metadata(self) -> dict:
        return {**super().metadata(), "dof": 6, "thrust_offset": list(self.thrust_offset)}
