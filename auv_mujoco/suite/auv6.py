"""The AUV free in six degrees of freedom as a suite task: ``Physics6`` and ``DepthTrack``
(registered as ``depth_track`` in :mod:`auv_mujoco.suite.auv`).

The model is ``models/scene6.xml`` with the 6-DOF MuJoCo engine's ``table1``
hydrodynamics, gravity and buoyancy, written in by
:func:`~auv_mujoco.mujoco.vehicle6.configure6` (thrust line through the centre of
gravity) and applied by the same passive callback, installed only while this physics
steps or forwards, so the task and ``simulate(..., dof=6, engine="mujoco")`` integrate
one vehicle (docs/six_dof.md).

Frames and units (MuJoCo's, z up): ``eta = (x, y, z, phi, theta, psi)``, earth-frame
position [m] and ZYX Euler angles [rad]; ``nu = (u, v, w, p, q, r)`` body frame [m/s,
rad/s]. An action ``a`` in [-1, 1]^6 commands the body-frame
``tau = a * limits`` (X, Y, Z [N], K, M, N [N m]; default ``THRUST_LIMITS6``), held over
the control step.
"""

from __future__ import annotations

import math

import mujoco as mj
import numpy as np

from auv_mujoco.laws.hydro6 import DISTURBANCE6
from auv_mujoco.laws.vehicle6 import observe, quaternion, rotation, to_earth
from auv_mujoco.mujoco import load_model
from auv_mujoco.mujoco.vehicle6 import DEFAULT_MODEL6, configure6, resolve_ids6
from auv_mujoco.params import AUVParams
from auv_mujoco.suite.actions import THRUST_LIMITS6, ThrustLimits6, limit_actuators
from auv_mujoco.suite.common import REWARD, AUVTask, PassivePhysics, Table1Terms
from auv_mujoco.validation import check_positive

__all__ = ["THRUST_OFFSET", "TIME_LIMIT6", "DepthTrack", "Physics6", "get_model6"]

THRUST_OFFSET = (0.0, 0.0, 0.0)  # [m] the thrust line's point: the centre of gravity
TIME_LIMIT6 = 100.0  # [s] the paper's run


def get_model6(params: AUVParams | None = None,
               limits: ThrustLimits6 = THRUST_LIMITS6) -> tuple[mj.MjModel, Table1Terms]:
    """Compile ``models/scene6.xml`` with Table 1 written in as the 6-DOF MuJoCo engine
    does (``configure6("table1", ...)``); the motors' ctrlrange set to +-``limits``."""
    model = load_model(DEFAULT_MODEL6)
    ids = resolve_ids6(model, DEFAULT_MODEL6)
    coefficients = configure6("table1", model, ids, AUVParams() if params is None else params,
                              THRUST_OFFSET)
    limit_actuators(model, ids.actuators, limits)
    return model, Table1Terms(ids=ids, coefficients=coefficients)


class Physics6(PassivePhysics):
    """The 6-DOF AUV on its free joint "free": dm_control physics whose steps and
    forwards carry the table1 terms. Build it with :meth:`from_table1`."""

    disturbance_slice = DISTURBANCE6

    @classmethod
    def from_table1(cls, params: AUVParams | None = None,
                    limits: ThrustLimits6 = THRUST_LIMITS6) -> Physics6:
        return cls.from_terms(*get_model6(params, limits))

    def _bind(self, ids) -> None:
        self._iq, self._iv = ids.qpos, ids.dof
        self._q = slice(ids.qpos, ids.qpos + 7)
        self._v = slice(ids.dof, ids.dof + 6)

    def state(self) -> np.ndarray:
        """(eta, nu) (12) as the 6-DOF engine reads them, psi in [-pi, pi)."""
        s = np.zeros(12)
        observe(self.data.qpos, self._iq, self.data.qvel, self._iv, s)
        return s

    def pose(self) -> np.ndarray:
        """eta = (x, y, z, phi, theta, psi), earth frame [m, rad]."""
        return self.state()[:6]

    def body_velocity(self) -> np.ndarray:
        """nu = (u, v, w, p, q, r), body frame [m/s, rad/s]."""
        return self.state()[6:]

    def bounded_pose(self) -> np.ndarray:
        """(x, y, sin psi, cos psi, z, sin phi, cos phi, sin theta, cos theta): the
        planar tasks' pose, then the out-of-plane part."""
        x, y, z, phi, theta, psi = self.pose()
        return np.array([x, y, math.sin(psi), math.cos(psi), z, math.sin(phi),
                         math.cos(phi), math.sin(theta), math.cos(theta)])

    def depth(self) -> float:
        """z [m], earth frame, up."""
        return float(self.data.qpos[self._iq + 2])

    def tilt(self) -> float:
        """The angle between the body z axis and the vertical [rad], in [0, pi]."""
        _, qx, qy, _ = self.data.qpos[self._iq + 3: self._iq + 7]
        return math.acos(min(1.0, max(-1.0, 1.0 - 2.0 * (qx * qx + qy * qy))))

    def set_state(self, eta, nu) -> None:
        """Pose ``eta`` (6, earth frame) and body velocity ``nu`` (6), as the engine's
        ``reset`` writes them."""
        eta = [float(x) for x in eta]
        nu = [float(x) for x in nu]
        q = quaternion(eta[3], eta[4], eta[5])
        self.data.qpos[self._q] = (*eta[:3], *q)
        self.data.qvel[self._v] = (*to_earth(rotation(*q), *nu[:3]), *nu[3:])


class DepthTrack(AUVTask):
    """Follow ``reference`` on (x, y) while holding z = 0 and level attitude. The start
    is on the path at t = 0, at rest, with psi uniform in [-pi, pi), z uniform in
    +-``depth_offset`` [m] and phi, theta uniform in +-``tilt_offset`` [rad]."""

    limits_type = ThrustLimits6

    def __init__(self, reference, random=None, limits=None, depth_offset=0.5,
                 tilt_offset=0.1):
        self.reference = reference
        self.depth_offset = check_positive("depth_offset", depth_offset, allow_zero=True)
        self.tilt_offset = check_positive("tilt_offset", tilt_offset, allow_zero=True)
        super().__init__(random=random, limits=limits)

    def initialize_episode(self, physics):
        x0, y0, _ = self.reference(0.0)[0]
        rng = self.random
        psi = rng.uniform(-math.pi, math.pi)
        z = rng.uniform(-self.depth_offset, self.depth_offset)
        phi, theta = rng.uniform(-self.tilt_offset, self.tilt_offset, 2)
        self.start(physics, np.array([x0, y0, z, phi, theta, psi]))

    def get_observation(self, physics):
        """pose (x, y, sin psi, cos psi, z, sin phi, cos phi, sin theta, cos theta),
        velocity nu (6), reference
        (x_d, y_d) and its derivative, tracking error e_xy (earth frame), depth (z)."""
        obs = self.tracking_observation(physics)
        obs["depth"] = np.array([physics.depth()])
        return obs

    def get_reward(self, physics):
        """Position reward times (1 + depth reward) / 2 times (1 + tilt reward) / 2."""
        position = REWARD.position(float(np.hypot(*self.error(physics))))
        depth = REWARD.depth(physics.depth())
        tilt = REWARD.tilt(physics.tilt())
        return position * (1.0 + depth) / 2.0 * (1.0 + tilt) / 2.0
