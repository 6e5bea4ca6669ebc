"""The free vehicle in MuJoCo (one free joint; ``models/auv6.xml``, the MJCF of
:data:`~auv_mujoco.vehicles.FREE`): its elements and how its hydrodynamics reach
MuJoCo (docs/six_dof.md). The planar vehicle's counterparts are :mod:`.model`
(``resolve_ids``) and :mod:`.hydrodynamics` (``configure``).

Frames: the free joint's ``qvel`` is (earth-frame velocity of the centre of gravity,
body-frame angular velocity); ``nu = (R^T qvel[:3], qvel[3:])``. MuJoCo's inertia is
the body's ``m`` and ``I`` plus armature: an isotropic ``m_ref - m`` on the three
translations (they are earth axes) and the rotational added inertia ``-K_pdot``,
``-M_qdot``, ``-N_rdot`` on the rotations (body axes). In ``table1`` mode the
remaining anisotropic added mass is carried by scaling every body-frame force along
axis i by ``s_i = m_ref / m_i`` (the motors' gears and the applied terms of
:func:`auv_mujoco.laws.hydro.applied_force_free`). A motor force acts on the thrust
line through site ``thruster``; since MuJoCo's moment of the scaled force ``s_i F``
is ``s_i r x F``, the motor's torque gear adds ``(1 - s_i) r x e_i`` so the moment
stays ``r x F``. In ``fluid`` mode MuJoCo's fluid model on geom ``hull`` gives the hydrodynamics.
"""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np

from auv_mujoco.laws.hydro import FREE_COEF_NAMES, FREE_EXTRA_NAMES
from auv_mujoco.laws.records import free_vehicle
from auv_mujoco.mujoco.hydrodynamics import FLUID, FluidMedium
from auv_mujoco.mujoco.model import BODY_NAME, HULL_NAME, THRUSTER_SITE, object_id
from auv_mujoco.params import AUVParams
from auv_mujoco.vehicles import FREE

__all__ = ["FREE_HYDRODYNAMICS", "FreeIds", "configure_free", "resolve_free_ids",
           "table1_scales"]

FREE_JOINT = "free"
BUOYANCY_SITE = "buoyancy"
FREE_HYDRODYNAMICS = ("table1", "fluid")


@dataclasses.dataclass(frozen=True)
class FreeIds:
    """Indices of the free vehicle's elements: ``qpos``/``dof`` are the free joint's
    first addresses in qpos (7 values) and qvel (6); ``actuators`` the six motors."""

    body: int
    hull: int
    thruster: int
    buoyancy: int
    joint: int
    qpos: int
    dof: int
    actuators: tuple[int, ...]
    home_key: int


def resolve_free_ids(model: mujoco.MjModel, path="model") -> FreeIds:
    """Resolve the free vehicle's elements by name (its motors:
    ``FREE.actuators``) and check the joint is free."""
    from auv_mujoco.errors import ConfigError

    path = str(path)
    obj = mujoco.mjtObj
    joint = object_id(model, obj.mjOBJ_JOINT, FREE_JOINT, path)
    if model.jnt_type[joint] != mujoco.mjtJoint.mjJNT_FREE:
        raise ConfigError("model_path", path, f"joint {FREE_JOINT!r} of type FREE")
    return FreeIds(
        body=object_id(model, obj.mjOBJ_BODY, BODY_NAME, path),
        hull=object_id(model, obj.mjOBJ_GEOM, HULL_NAME, path),
        thruster=object_id(model, obj.mjOBJ_SITE, THRUSTER_SITE, path),
        buoyancy=object_id(model, obj.mjOBJ_SITE, BUOYANCY_SITE, path),
        joint=joint, qpos=int(model.jnt_qposadr[joint]), dof=int(model.jnt_dofadr[joint]),
        actuators=tuple(object_id(model, obj.mjOBJ_ACTUATOR, n, path)
                        for n in FREE.actuators),
        home_key=int(mujoco.mj_name2id(model, obj.mjOBJ_KEY, "home")))


def table1_scales(params: AUVParams) -> tuple[float, tuple[float, float, float]]:
    """``m_ref = min(m_u, m_v, m_w)`` [kg] and the force scales ``s_i = m_ref / m_i``."""
    masses = (params.mass - params.X_udot, params.mass - params.Y_vdot,
              params.mass - params.Z_wdot)
    m_ref = min(masses)
    return m_ref, tuple(m_ref / m for m in masses)


def _set(model, ids: FreeIds, params: AUVParams, thrust_offset, *, m_ref, scales,
         rotational_armature, medium: FluidMedium) -> None:
    model.body_mass[ids.body] = params.mass
    model.body_inertia[ids.body] = (params.inertia_x, params.inertia_y, params.inertia_z)
    model.body_ipos[ids.body] = 0.0
    d = ids.dof
    model.dof_armature[d: d + 3] = m_ref - params.mass
    model.dof_armature[d + 3: d + 6] = rotational_armature
    model.dof_damping[d: d + 6] = 0.0
    r = np.asarray(thrust_offset, dtype=float)
    model.site_pos[ids.thruster] = r
    model.site_pos[ids.buoyancy] = (0.0, 0.0, params.metacentric_height)
    for i, a in enumerate(ids.actuators):
        gear = np.zeros(6)
        if i < 3:
            axis = np.eye(3)[i]
            gear[i] = scales[i]
            gear[3:] = (1.0 - scales[i]) * np.cross(r, axis)
        else:
            gear[i] = 1.0
        model.actuator_gear[a] = gear
    model.opt.gravity[:] = (0.0, 0.0, -params.gravity)
    model.opt.density = medium.density
    model.opt.viscosity = medium.viscosity
    model.opt.wind[:] = 0.0


def configure_free(mode: str, model, ids: FreeIds, params: AUVParams,
                   thrust_offset) -> np.ndarray:
    """Write the free vehicle into ``model`` for hydrodynamics ``mode`` (one of
    :data:`FREE_HYDRODYNAMICS`), its thrust line through ``thrust_offset`` [m] (body
    frame, from the centre of gravity); return the applied terms' coefficients
    (:data:`~auv_mujoco.laws.hydro.FREE_COEF_NAMES`)."""
    if mode == "table1":
        m_ref, scales = table1_scales(params)
        _set(model, ids, params, thrust_offset, m_ref=m_ref, scales=scales,
             rotational_armature=(-params.K_pdot, -params.M_qdot, -params.N_rdot),
             medium=FluidMedium(0.0, 0.0))
    else:
        m_ref, scales = params.mass, (1.0, 1.0, 1.0)
        _set(model, ids, params, thrust_offset, m_ref=m_ref, scales=scales,
             rotational_armature=(0.0, 0.0, 0.0), medium=FLUID)
    extra = {"m_ref": m_ref, "s_u": scales[0], "s_v": scales[1], "s_w": scales[2],
             "table1": float(mode == "table1")}
    coef = np.concatenate([free_vehicle(params, thrust_offset),
                           [float(extra.get(name, 0.0)) for name in FREE_EXTRA_NAMES]])
    assert coef.shape == (len(FREE_COEF_NAMES),)
    return coef
