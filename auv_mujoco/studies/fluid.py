"""Measuring MuJoCo's fluid model against Table 1: apparent mass and damping curves.

MuJoCo's ellipsoid fluid model (``fluidshape="ellipsoid"``) gives per-geom forces from
the geom's local velocity: viscous (Stokes) drag, blunt/slender quadratic drag, angular
drag, Kutta and Magnus lift, and the *velocity* part of added mass (``rho V_m v x w``
terms, i.e. Munk moments); the *acceleration* part of added mass, ``-rho V_m v_dot``, is
omitted (it would change the mass matrix), so the vehicle's apparent mass in the fluid
mode is the rigid mass. Everything here is measured from MuJoCo itself.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from auv_mujoco.engines.mujoco_engine import MujocoEngine
from auv_mujoco.params import AUVParams

__all__ = [
    "AXES",
    "apparent_inertia",
    "decelerating_force",
    "drag_residual",
    "fluid_drag",
    "rms",
    "table1_drag",
]

AXES = ("surge", "sway", "yaw")


def _response(engine: MujocoEngine, nu0, tau) -> np.ndarray:
    """Body-frame acceleration nu_dot at psi = 0, velocity ``nu0``, thrust ``tau``, E = 0.

    At psi = 0 the body and earth frames coincide; with one velocity component the
    rotating-frame term of ``d/dt R nu`` vanishes, so nu_dot = qacc.
    """
    engine.reset(np.zeros(3), np.asarray(nu0, dtype=float))
    engine.apply(tau, np.zeros(3))
    engine.forward()
    return np.array([engine.data.qacc[d] for d in engine.ids.dof])


def apparent_inertia(engine: MujocoEngine, axis: int, force: float = 100.0) -> float:
    """Apparent mass [kg] (or yaw inertia [kg m^2]) seen by a force step from rest.

    ``force`` [N or N m] on ``axis`` (0 surge, 1 sway, 2 yaw) from rest: the
    acceleration MuJoCo computes at t = 0+ gives ``m_app = force / nu_dot``.
    """
    tau = np.zeros(3)
    tau[axis] = force
    return force / _response(engine, np.zeros(3), tau)[axis]


def decelerating_force(engine: MujocoEngine, axis: int, speed: float,
                       inertia: float) -> float:
    """Hydrodynamic force [N or N m] opposing pure motion at ``speed`` on ``axis`` with no
    thrust, measured as ``-inertia * nu_dot`` (``inertia`` from :func:`apparent_inertia`)."""
    nu0 = np.zeros(3)
    nu0[axis] = speed
    return -inertia * float(_response(engine, nu0, np.zeros(3))[axis])


def table1_drag(params: AUVParams, axis: int, speed: float) -> float:
    """Table 1 damping force [N or N m] opposing pure motion at ``speed`` on ``axis``:
    ``d_lin s + d_quad s |s|`` (the diagonal of D(nu) nu, Eq. 2)."""
    lin, quad = params.linear_damping[axis], params.quadratic_damping[axis]
    return float(lin * speed + quad * speed * abs(speed))


def fluid_drag(model: mujoco.MjModel, data: mujoco.MjData, dof: tuple[int, int, int],
               axis: int, speeds) -> np.ndarray:
    """MuJoCo's fluid force [N or N m] opposing pure motion on ``axis`` at each speed.

    The vehicle is placed at psi = 0 (body frame = earth frame) with only that velocity
    component, ``mj_forward`` runs, and ``-qfrc_fluid`` along the axis is returned.
    """
    out = np.empty(len(speeds))
    for k, s in enumerate(speeds):
        mujoco.mj_resetData(model, data)
        data.qvel[dof[axis]] = s
        mujoco.mj_forward(model, data)
        out[k] = -data.qfrc_fluid[dof[axis]]
    return out


def drag_residual(model, data, dof, params: AUVParams, speeds) -> np.ndarray:
    """Fluid minus Table 1 drag on each axis over ``speeds``, each axis divided by its
    Table 1 value at the top speed (dimensionless; shape ``(3 * len(speeds),)``)."""
    parts = []
    for axis in range(3):
        target = np.array([table1_drag(params, axis, s) for s in speeds])
        scale = abs(table1_drag(params, axis, max(speeds, key=abs))) or 1.0
        parts.append((fluid_drag(model, data, dof, axis, speeds) - target) / scale)
    return np.concatenate(parts)


def rms(x: np.ndarray) -> float:
    """Root mean square of an array."""
    return math.sqrt(float(np.mean(np.square(x))))
