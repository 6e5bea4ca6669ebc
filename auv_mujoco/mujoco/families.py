"""How each vehicle family sits in MuJoCo: one description per
:attr:`Vehicle.family <auv_mujoco.vehicles.Vehicle.family>` (:data:`FAMILIES`), read by
the MuJoCo engine, the renderer and the suite's physics alike.

A family says how its elements are found in a compiled model (:meth:`Family.resolve`),
how Table 1 (or MuJoCo's fluid) is written in (:meth:`Family.configure`), where the
held disturbance E and the current lie in the applied terms' coefficients
(:meth:`Family.terms`), which qpos entries hold the pose (:meth:`Family.qpos_addresses`,
:meth:`Family.pose_to_qpos`), and how the state is written into and read from qpos and
qvel (:meth:`Family.write_state`, :meth:`Family.state`).

- ``"planar"`` (:class:`PlanarFamily`): slides ``x``, ``y`` and hinge ``yaw`` (earth
  frame; :mod:`.model`, :mod:`.hydrodynamics`): ``qpos = eta``,
  ``qvel = R(psi) nu`` (docs/mujoco.md).
- ``"free"`` (:class:`FreeFamily`): one free joint (:mod:`.free`): qpos the position and
  the unit quaternion of the ZYX Euler angles, ``qvel = (R nu[:3], nu[3:])``; read back
  with the heading made continuous with the one held in the reader's scratch
  (docs/six_dof.md).

Adding a family is one entry of :data:`FAMILIES`.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from auv_mujoco.laws.free import observe, quaternion, rotation, to_earth
from auv_mujoco.laws.hydro import DISTURBANCE, FREE_CURRENT, FREE_DISTURBANCE
from auv_mujoco.laws.planar import kinematics, to_body
from auv_mujoco.mujoco.free import FREE_HYDRODYNAMICS, configure_free, resolve_free_ids
from auv_mujoco.mujoco.hydrodynamics import HYDRODYNAMICS, configure, configure_table1_current
from auv_mujoco.mujoco.model import resolve_ids

__all__ = ["FAMILIES", "Family", "FreeFamily", "PlanarFamily", "Terms"]


@dataclasses.dataclass(frozen=True)
class Terms:
    """Where the held inputs lie in the applied terms' coefficients: ``disturbance``
    the body-frame E (X, Y, N), ``current`` the earth-frame current (None: the
    coefficients hold none); ``passive_current`` whether the planar callback applies
    them in a current (:class:`~auv_mujoco.mujoco.PassiveForces` ``current=``)."""

    disturbance: slice
    current: slice | None = None
    passive_current: bool = False


class Family:
    """How one vehicle family sits in MuJoCo (the interface; see the module)."""

    name: str = ""
    hydrodynamics: tuple[str, ...] = ()  # the modes its configure accepts

    def resolve(self, model, path="model"):
        """The ids of the family's named elements in ``model`` (ConfigError naming
        ``path`` for a missing element or a wrong joint type)."""
        raise NotImplementedError

    def configure(self, mode: str, model, ids, params, thrust_offset=(0.0, 0.0, 0.0), *,
                  current: bool = False) -> np.ndarray:
        """Write hydrodynamics ``mode`` for ``params`` into ``model``, the thrust line
        through ``thrust_offset`` [m] (body frame), laid out for a ``current`` where
        the family needs to; return the applied terms' coefficients."""
        raise NotImplementedError

    def terms(self, mode: str, current: bool = False) -> Terms:
        """Where E and the current lie in what :meth:`configure` returns."""
        raise NotImplementedError

    def qpos_addresses(self, ids) -> list[int]:
        """The qpos entries that hold the pose, in :meth:`pose_to_qpos`'s order."""
        raise NotImplementedError

    def pose_to_qpos(self, vehicle, eta: np.ndarray) -> np.ndarray:
        """``(F, n)``: the values of :meth:`qpos_addresses` for each row of ``eta``
        ``(F, dof)`` of ``vehicle``'s slots."""
        raise NotImplementedError

    def scratch(self) -> np.ndarray:
        """What a reader keeps between :meth:`state` calls (a fresh one: no history)."""
        return np.zeros(12)

    def write_state(self, data, ids, eta, nu, scratch=None) -> None:
        """Pose ``eta`` (earth frame) and body velocity ``nu`` into qpos and qvel;
        ``scratch`` (if given) starts its history there."""
        raise NotImplementedError

    def state(self, data, ids, scratch) -> tuple[np.ndarray, np.ndarray]:
        """``(eta, nu)`` read from qpos and qvel (``scratch``: :meth:`scratch`)."""
        raise NotImplementedError

    def tilt(self, data, ids) -> float:
        """The angle between the body z axis and the vertical [rad], in [0, pi]."""
        raise NotImplementedError


class PlanarFamily(Family):
    """Slides ``x``, ``y`` and hinge ``yaw``: coefficients laid out as ``COEF_NAMES``
    (``FREE_COEF_NAMES`` in a current, ``table1`` mode)."""

    name = "planar"
    hydrodynamics = tuple(HYDRODYNAMICS)

    def resolve(self, model, path="model"):
        return resolve_ids(model, path)

    def configure(self, mode, model, ids, params, thrust_offset=(0.0, 0.0, 0.0), *,
                  current=False):
        if self.terms(mode, current).passive_current:
            return configure_table1_current(model, ids, params)
        return configure(mode, model, ids, params)

    def terms(self, mode, current=False):
        if current and mode == "table1":
            return Terms(FREE_DISTURBANCE, FREE_CURRENT, passive_current=True)
        return Terms(DISTURBANCE)

    def qpos_addresses(self, ids):
        return list(ids.qpos)

    def pose_to_qpos(self, vehicle, eta):
        return eta

    def scratch(self):
        return np.zeros(0)  # nothing held between reads

    def write_state(self, data, ids, eta, nu, scratch=None):
        eta = np.asarray(eta, dtype=float)
        nu = np.asarray(nu, dtype=float)
        w = kinematics(float(eta[2]), float(nu[0]), float(nu[1]), float(nu[2]))
        for k in range(3):
            data.qpos[ids.qpos[k]] = eta[k]
            data.qvel[ids.dof[k]] = w[k]

    def state(self, data, ids, scratch):
        q, w = data.qpos, data.qvel
        ix, iy, iyaw = ids.qpos
        dx, dy, dyaw = ids.dof
        psi = q.item(iyaw)
        u, v = to_body(psi, w.item(dx), w.item(dy))
        return np.array((q.item(ix), q.item(iy), psi)), np.array((u, v, w.item(dyaw)))

    def tilt(self, data, ids):
        return 0.0  # the body z axis stays vertical


def _pose_qpos(eta, quat) -> tuple[float, ...]:
    """The free joint's 7 qpos values of ``eta`` (x, y, z, phi, theta, psi)."""
    return (*eta[:3], *quat(eta[3], eta[4], eta[5]))


class FreeFamily(Family):
    """One free joint: coefficients laid out as ``FREE_COEF_NAMES`` (they always hold
    the current)."""

    name = "free"
    hydrodynamics = FREE_HYDRODYNAMICS

    def resolve(self, model, path="model"):
        return resolve_free_ids(model, path)

    def configure(self, mode, model, ids, params, thrust_offset=(0.0, 0.0, 0.0), *,
                  current=False):
        return configure_free(mode, model, ids, params, thrust_offset)

    def terms(self, mode, current=False):
        return Terms(FREE_DISTURBANCE, FREE_CURRENT)

    def qpos_addresses(self, ids):
        return list(range(ids.qpos, ids.qpos + 7))

    def pose_to_qpos(self, vehicle, eta):
        quat = getattr(quaternion, "py_func", quaternion)  # plain Python: no compiling
        rows = np.asarray(eta)[:, [vehicle.slots.index(s) for s in range(6)]]
        return np.array([_pose_qpos(row, quat) for row in rows], dtype=float).reshape(-1, 7)

    def write_state(self, data, ids, eta, nu, scratch=None):
        eta = [float(x) for x in eta]
        nu = [float(x) for x in nu]
        qpos = _pose_qpos(eta, quaternion)
        data.qpos[ids.qpos: ids.qpos + 7] = qpos
        data.qvel[ids.dof: ids.dof + 6] = (*to_earth(rotation(*qpos[3:]), *nu[:3]), *nu[3:])
        if scratch is not None:
            scratch[5] = eta[5]  # the heading a continuous read starts from

    def state(self, data, ids, scratch):
        observe(data.qpos, ids.qpos, data.qvel, ids.dof, scratch)
        return scratch[:6].copy(), scratch[6:].copy()

    def tilt(self, data, ids):
        _, qx, qy, _ = data.qpos[ids.qpos + 3: ids.qpos + 7]
        return math.acos(min(1.0, max(-1.0, 1.0 - 2.0 * (qx * qx + qy * qy))))


# Vehicle.family -> how it sits in MuJoCo.
FAMILIES: dict[str, Family] = {f.name: f for f in (PlanarFamily(), FreeFamily())}
