"""The AUV suite's physics, one class for every vehicle: :class:`Physics` built from a
:class:`~auv_mujoco.vehicles.Vehicle` value (the paper's planar vehicle, or the one
free in six degrees of freedom).

The vehicle selects the model (``models/`` + :attr:`Vehicle.scene
<auv_mujoco.vehicles.Vehicle.scene>`), and its :attr:`Vehicle.family
<auv_mujoco.vehicles.Vehicle.family>` how it sits in MuJoCo, as its MuJoCo engine
builds, writes and reads it (:data:`~auv_mujoco.mujoco.families.FAMILIES`: the
elements' ids, the ``table1`` configuration, where the held disturbance lies, how the
state sits in qpos and qvel); the observation's bounded pose is :func:`pose_layout`.
The applied terms go in through the same passive callback as the engine's, installed
only while this physics steps or forwards, so a task and
``simulate(..., engine="mujoco")`` integrate one vehicle (docs/mujoco.md,
docs/six_dof.md).

Frames and units (MuJoCo's, z up): ``eta`` earth frame [m, rad] and ``nu`` body frame
[m/s, rad/s], each of the vehicle's own slots (planar: ``(x, y, psi)``, ``(u, v, r)``;
free: ``(x, y, z, phi, theta, psi)`` with ZYX Euler angles, ``(u, v, w, p, q, r)``).
"""

from __future__ import annotations

import math

import mujoco as mj
import numpy as np

from auv_mujoco.mujoco import MODELS_DIR, load_model
from auv_mujoco.mujoco.families import FAMILIES
from auv_mujoco.params import AUVParams
from auv_mujoco.suite.actions import limit_actuators, thrust_limits
from auv_mujoco.suite.common import PassivePhysics, Table1Terms
from auv_mujoco.vehicles import PLANAR, Vehicle, vehicle_of

__all__ = ["THRUST_OFFSET", "Physics", "get_model", "pose_layout"]

THRUST_OFFSET = (0.0, 0.0, 0.0)  # [m] the free vehicle's thrust line: the centre of gravity


def get_model(params: AUVParams | None = None, limits=None,
              vehicle: Vehicle | str = PLANAR) -> tuple[mj.MjModel, Table1Terms]:
    """Compile ``vehicle``'s scene with Table 1 written in as its MuJoCo engine does;
    the motors' ctrlrange set to +-``limits`` (default: the vehicle's
    :data:`~.actions.LIMITS`)."""
    vehicle = vehicle_of(vehicle)
    family = FAMILIES[vehicle.family]
    path = MODELS_DIR / vehicle.scene
    model = load_model(path)
    ids = family.resolve(model, path)
    coefficients = family.configure("table1", model, ids,
                                    AUVParams() if params is None else params, THRUST_OFFSET)
    limit_actuators(model, ids.actuators, thrust_limits(limits, vehicle))
    return model, Table1Terms(ids=ids, coefficients=coefficients, vehicle=vehicle)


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
        self._family = FAMILIES[terms.vehicle.family]
        self._ids = terms.ids
        self.disturbance_slice = self._family.terms("table1").disturbance
        self._layout = pose_layout(terms.vehicle)

    def _read(self) -> tuple[np.ndarray, np.ndarray]:
        """(eta, nu) as the vehicle's engine reads them, with no heading history (the
        free vehicle's psi in [-pi, pi))."""
        return self._family.state(self.data, self._ids, self._family.scratch())

    def pose(self) -> np.ndarray:
        """eta, earth frame [m, rad], of the vehicle's slots."""
        return self._read()[0]

    def heading(self) -> float:
        """psi [rad]."""
        return float(self.pose()[self.vehicle.slots.index(5)])

    def body_velocity(self) -> np.ndarray:
        """nu, body frame [m/s, rad/s], of the vehicle's slots."""
        return self._read()[1]

    def state(self) -> np.ndarray:
        """(eta, nu), as the vehicle's engine reads them."""
        return np.concatenate(self._read())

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
        return self._family.tilt(self.data, self._ids)

    def set_state(self, eta, nu) -> None:
        """Pose ``eta`` (earth frame) and body velocity ``nu``, of the vehicle's slots,
        as its engine's ``reset`` writes them."""
        self._family.write_state(self.data, self._ids, eta, nu)
