"""The AUV suite's physics, one class for every vehicle: :class:`Physics` built from a
:class:`~auv_mujoco.vehicles.Vehicle` value (the paper's planar vehicle, or the one
free in six degrees of freedom).

The vehicle selects the model (``models/`` + :attr:`Vehicle.scene
<auv_mujoco.vehicles.Vehicle.scene>`), how its MuJoCo engine writes Table 1 in
(:data:`PLANTS`, per vehicle: the elements' ids, the ``table1`` configuration, where
the held disturbance lies), how the state sits in qpos and qvel
(:attr:`Vehicle.family <auv_mujoco.vehicles.Vehicle.family>`: :data:`JOINT_STATES`) and
the observation's bounded pose (:func:`pose_layout`). The applied terms go in through
the same passive callback as the engine's, installed only while this physics steps or
forwards, so a task and ``simulate(..., engine="mujoco")`` integrate one vehicle
(docs/mujoco.md, docs/six_dof.md).

Frames and units (MuJoCo's, z up): ``eta`` earth frame [m, rad] and ``nu`` body frame
[m/s, rad/s], each of the vehicle's own slots (planar: ``(x, y, psi)``, ``(u, v, r)``;
free: ``(x, y, z, phi, theta, psi)`` with ZYX Euler angles, ``(u, v, w, p, q, r)``).
"""

from __future__ import annotations

import dataclasses
import math

import mujoco as mj
import numpy as np

from auv_mujoco.dynamics import R_matrix
from auv_mujoco.laws.free import observe, quaternion, rotation, to_earth
from auv_mujoco.laws.hydro import FREE_DISTURBANCE
from auv_mujoco.mujoco import MODELS_DIR, load_model, resolve_ids
from auv_mujoco.mujoco.free import configure_free, resolve_free_ids
from auv_mujoco.mujoco.hydrodynamics import DISTURBANCE, configure
from auv_mujoco.params import AUVParams
from auv_mujoco.suite.actions import limit_actuators, thrust_limits
from auv_mujoco.suite.common import PassivePhysics, Table1Terms
from auv_mujoco.vehicles import FREE, PLANAR, Vehicle, vehicle_of

__all__ = ["JOINT_STATES", "PLANTS", "THRUST_OFFSET", "Physics", "Plant", "get_model",
           "pose_layout"]

THRUST_OFFSET = (0.0, 0.0, 0.0)  # [m] the free vehicle's thrust line: the centre of gravity


@dataclasses.dataclass(frozen=True)
class Plant:
    """How a vehicle's MuJoCo engine builds it: ``resolve(model, path)`` its elements'
    ids, ``configure(model, ids, params)`` writes Table 1 in (the ``table1``
    hydrodynamics) and returns the applied terms' coefficients, in which
    ``disturbance`` is the held Eq. 33 disturbance (X, Y, N)."""

    resolve: object
    configure: object
    disturbance: slice


# Vehicle name -> its plant, as its MuJoCo engine builds it.
PLANTS = {
    PLANAR.name: Plant(resolve=resolve_ids,
                       configure=lambda model, ids, params: configure("table1", model, ids,
                                                                      params),
                       disturbance=DISTURBANCE),
    FREE.name: Plant(resolve=resolve_free_ids,
                     configure=lambda model, ids, params: configure_free(
                         "table1", model, ids, params, THRUST_OFFSET),
                     disturbance=FREE_DISTURBANCE),
}


def get_model(params: AUVParams | None = None, limits=None,
              vehicle: Vehicle | str = PLANAR) -> tuple[mj.MjModel, Table1Terms]:
    """Compile ``vehicle``'s scene with Table 1 written in as its MuJoCo engine does;
    the motors' ctrlrange set to +-``limits`` (default: the vehicle's
    :data:`~.actions.LIMITS`)."""
    vehicle = vehicle_of(vehicle)
    plant = PLANTS[vehicle.name]
    path = MODELS_DIR / vehicle.scene
    model = load_model(path)
    ids = plant.resolve(model, path)
    coefficients = plant.configure(model, ids, AUVParams() if params is None else params)
    limit_actuators(model, ids.actuators, thrust_limits(limits, vehicle))
    return model, Table1Terms(ids=ids, coefficients=coefficients, vehicle=vehicle)


class _Axes:
    """One slide or hinge joint per slot (the planar vehicle's x, y, yaw): qpos is eta,
    qvel the earth-frame rates ``R(psi) nu``."""

    def __init__(self, ids):
        self._qpos, self._dof = list(ids.qpos), list(ids.dof)

    def pose(self, data) -> np.ndarray:
        return data.qpos[self._qpos]

    def heading(self, data) -> float:
        return float(data.qpos[self._qpos[2]])

    def body_velocity(self, data) -> np.ndarray:
        return R_matrix(self.heading(data)).T @ data.qvel[self._dof]

    def set_state(self, data, eta, nu) -> None:
        data.qpos[self._qpos] = eta
        data.qvel[self._dof] = R_matrix(eta[2]) @ np.asarray(nu, dtype=float)

    def tilt(self, data) -> float:
        return 0.0  # the body z axis stays vertical


class _Free:
    """One free joint: the position and the unit quaternion in qpos (7), the earth-frame
    velocity and the body angular velocity in qvel (6), read as the 6-DOF engine reads
    them (psi in [-pi, pi))."""

    def __init__(self, ids):
        self._iq, self._iv = ids.qpos, ids.dof
        self._q = slice(ids.qpos, ids.qpos + 7)
        self._v = slice(ids.dof, ids.dof + 6)

    def state(self, data) -> np.ndarray:
        s = np.zeros(12)
        observe(data.qpos, self._iq, data.qvel, self._iv, s)
        return s

    def pose(self, data) -> np.ndarray:
        return self.state(data)[:6]

    def heading(self, data) -> float:
        return float(self.pose(data)[5])

    def body_velocity(self, data) -> np.ndarray:
        return self.state(data)[6:]

    def set_state(self, data, eta, nu) -> None:
        eta = [float(x) for x in eta]
        nu = [float(x) for x in nu]
        q = quaternion(eta[3], eta[4], eta[5])
        data.qpos[self._q] = (*eta[:3], *q)
        data.qvel[self._v] = (*to_earth(rotation(*q), *nu[:3]), *nu[3:])

    def tilt(self, data) -> float:
        _, qx, qy, _ = data.qpos[self._iq + 3: self._iq + 7]
        return math.acos(min(1.0, max(-1.0, 1.0 - 2.0 * (qx * qx + qy * qy))))


# Vehicle.family -> how the state sits in qpos and qvel.
JOINT_STATES = {"planar": _Axes, "free": _Free}
_ANGLES = (3, 4, 5)  # slots of phi, theta, psi: observed as their sine and cosine


def pose_layout(vehicle: Vehicle) -> tuple[tuple[int, str], ...]:
    """The bounded pose of ``vehicle`` (the observation's ``pose``), entry by entry:
    ``(index into eta, "value" | "sin" | "cos")``. First the planar tasks' pose
    (x, y, sin psi, cos psi), then each out-of-plane coordinate the vehicle moves, an
    angle as its sine and cosine (free: z, sin phi, cos phi, sin theta, cos theta)."""
    x, y, psi = vehicle.planar_slots
    rest = [i for i in range(vehicle.dof) if i not in (x, y, psi)]
    out = []
    for i in (x, y, psi, *rest):
        out += [(i, "sin"), (i, "cos")] if vehicle.slots[i] in _ANGLES else [(i, "value")]
    return tuple(out)


_BOUND = {"value": lambda x: x, "sin": math.sin, "cos": math.cos}


class Physics(PassivePhysics):
    """An AUV suite vehicle: dm_control physics whose steps and forwards carry the
    table1 terms (:class:`~auv_mujoco.suite.common.PassivePhysics`), of the vehicle
    ``self.vehicle``. Build it with :meth:`from_table1`."""

    vehicle: Vehicle = PLANAR

    @classmethod
    def from_table1(cls, params: AUVParams | None = None, limits=None,
                    vehicle: Vehicle | str = PLANAR) -> Physics:
        return cls.from_terms(*get_model(params, limits, vehicle))

    def _bind(self, terms: Table1Terms) -> None:
        self.vehicle = terms.vehicle
        self.disturbance_slice = PLANTS[terms.vehicle.name].disturbance
        self._joint = JOINT_STATES[terms.vehicle.family](terms.ids)
        self._layout = pose_layout(terms.vehicle)

    def pose(self) -> np.ndarray:
        """eta, earth frame [m, rad], of the vehicle's slots."""
        return self._joint.pose(self.data)

    def heading(self) -> float:
        """psi [rad]."""
        return self._joint.heading(self.data)

    def body_velocity(self) -> np.ndarray:
        """nu, body frame [m/s, rad/s], of the vehicle's slots."""
        return self._joint.body_velocity(self.data)

    def state(self) -> np.ndarray:
        """(eta, nu), as the vehicle's engine reads them."""
        return np.concatenate([self.pose(), self.body_velocity()])

    def bounded_pose(self) -> np.ndarray:
        """The pose with angles as sines and cosines (:func:`pose_layout`): planar
        (x, y, sin psi, cos psi); free (the same, then z, sin phi, cos phi, sin theta,
        cos theta)."""
        eta = self.pose()
        return np.array([_BOUND[kind](eta[i]) for i, kind in self._layout])

    def pose_units(self) -> tuple[int, ...]:
        """The entries of :meth:`bounded_pose` bounded by [-1, 1] (the sines, cosines)."""
        return tuple(k for k, (_, kind) in enumerate(self._layout) if kind != "value")

    def depth(self) -> float:
        """z [m], earth frame, up (0 for a vehicle that stays in the plane)."""
        slots = self.vehicle.slots
        return float(self.pose()[slots.index(2)]) if 2 in slots else 0.0

    def tilt(self) -> float:
        """The angle between the body z axis and the vertical [rad], in [0, pi]."""
        return self._joint.tilt(self.data)

    def set_state(self, eta, nu) -> None:
        """Pose ``eta`` (earth frame) and body velocity ``nu``, of the vehicle's slots,
        as its engine's ``reset`` writes them."""
        self._joint.set_state(self.data, eta, nu)
