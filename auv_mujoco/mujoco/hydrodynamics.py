"""How the planar vehicle's hydrodynamics reach MuJoCo: the ``table1`` split and the
``fluid`` medium (the free vehicle's: :mod:`.free`).

Frames: ``nu = (u, v, r)`` body frame, ``qvel = (x_dot, y_dot, r)`` earth frame,
``nu_xy = R2(psi)^T qvel_xy`` (Eq. 1). MuJoCo integrates

    m_ref qacc_xy = qfrc_actuator_xy + qfrc_passive_xy,    m_r qacc_yaw = ...

with an *isotropic* translational inertia ``m_ref = m + armature`` (body mass is one
scalar). Table 1's ``M = diag(m_u, m_v, m_r)`` (Eq. 2) is reproduced exactly by
scaling every body-frame force along axis i by ``s_i = m_ref / m_i`` (the sway motor's
gear and the applied terms), since ``m_ref R2 diag(s) F = m_ref R2 M2^-1 F``; the
rotating-frame term ``m_ref r (-v, u)`` of ``d/dt (R2 nu_xy)`` is applied too. See
``models/README.md`` for the full derivation and which terms are native.

The applied terms, evaluated at every RK4 stage by the passive callback, are

    F_X = k_xvr v r - lin_x u - quad_x |u| u + s_u E_X
    F_Y = k_yur u r - lin_y v - quad_y |v| v + s_v E_Y         (body frame, [N, N, N m])
    F_N = k_uv u v + E_N

held in a coefficient vector laid out as :data:`COEF_NAMES`; the law is
:func:`auv_mujoco.laws.hydro.applied_force`, which the compiled passive callback of
:mod:`capi` calls too.
"""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np

from auv_mujoco.laws.hydro import (
    COEF_NAMES,
    DISTURBANCE,
    FREE_EXTRA_NAMES,
    applied_force,
    applied_force_current,
)
from auv_mujoco.laws.records import free_vehicle
from auv_mujoco.mujoco.model import VehicleIds
from auv_mujoco.params import AUVParams
from auv_mujoco.validation import check_vector

__all__ = [
    "COEF_NAMES",
    "DISTURBANCE",
    "FLUID",
    "HYDRODYNAMICS",
    "FluidHull",
    "FluidMedium",
    "Table1Split",
    "applied_force",
    "applied_force_current",
    "configure",
    "configure_table1_current",
    "table1_split",
]

@dataclasses.dataclass(frozen=True)
class FluidMedium:
    """MuJoCo's medium for ``hydrodynamics="fluid"``: sea water at ~20 C.

    ``density`` [kg/m^3], ``viscosity`` [Pa s] (``mjOption.density``/``viscosity``).
    """

    density: float = 1000.0
    viscosity: float = 0.0009


FLUID = FluidMedium()


@dataclasses.dataclass(frozen=True)
class FluidHull:
    """The hull MuJoCo's ellipsoid fluid model sees (geom ``hull``).

    ``semi_axes`` (a, b, c) [m] along body x, y, z: a 1.5 m x 0.5 m torpedo by
    default; ``fluidcoef`` MuJoCo's (blunt drag, slender drag, angular drag, Kutta
    lift, Magnus lift) coefficients [-], MuJoCo's defaults.
    """

    semi_axes: tuple[float, float, float] = (0.75, 0.25, 0.25)
    fluidcoef: tuple[float, float, float, float, float] = (0.5, 0.25, 1.5, 1.0, 1.0)

    def __post_init__(self):
        set_ = object.__setattr__
        set_(self, "semi_axes", check_vector("FluidHull.semi_axes", tuple(self.semi_axes), 3,
                                             positive=True, allow_zero=False))
        set_(self, "fluidcoef", check_vector("FluidHull.fluidcoef", tuple(self.fluidcoef), 5,
                                             positive=True))


@dataclasses.dataclass(frozen=True)
class Table1Split:
    """Table 1 as MuJoCo carries it in ``table1`` mode.

    Native: ``armature_xy`` [kg] on both slides (isotropic added mass), giving
    ``m_ref = mass + armature_xy`` [kg]; ``armature_yaw = -N_rdot`` [kg m^2];
    ``damping_xy`` [kg/s] (isotropic share of the scaled linear damping);
    ``damping_yaw = (-N_r, -N_|r|r)`` (joint damping, linear and ``r|r|``);
    ``gear = (s_u, s_v)`` of the surge and sway motors. Applied: ``coefficients``.
    """

    m_ref: float
    armature_xy: float
    armature_yaw: float
    damping_xy: float
    damping_yaw: tuple[float, float]
    gear: tuple[float, float]
    coefficients: np.ndarray


def table1_split(params: AUVParams) -> Table1Split:
    """Split Table 1 into native MuJoCo fields and applied body-frame terms."""
    m_u, m_v = params.m_u, params.m_v
    m_ref = min(m_u, m_v)
    s_u, s_v = m_ref / m_u, m_ref / m_v
    d_lin, d_quad = params.linear_damping, params.quadratic_damping
    b = min(s_u * d_lin[0], s_v * d_lin[1])
    coef = np.array([
        s_u * m_v - m_ref,   # k_xvr: scaled Coriolis m_v v r minus frame term m_ref r v
        m_ref - s_v * m_u,   # k_yur: scaled -m_u u r plus frame term m_ref r u
        m_u - m_v,           # k_uv: Munk moment (m_u - m_v) u v
        s_u * d_lin[0] - b, s_v * d_lin[1] - b,
        s_u * d_quad[0], s_v * d_quad[1],
        s_u, s_v, 0.0, 0.0, 0.0,
    ])
    return Table1Split(m_ref=m_ref, armature_xy=m_ref - params.mass,
                       armature_yaw=-params.N_rdot, damping_xy=b,
                       damping_yaw=(-params.N_r, -params.N_rr), gear=(s_u, s_v),
                       coefficients=coef)


def _set_vehicle(model: mujoco.MjModel, ids: VehicleIds, params: AUVParams, *,
                 armature, damping, dampingpoly_yaw: float, gear, medium: FluidMedium):
    model.body_mass[ids.body] = params.mass
    model.body_inertia[ids.body, 2] = params.inertia_z
    for k, dof in enumerate(ids.dof):
        model.dof_armature[dof] = armature[k]
        model.dof_damping[dof] = damping[k]
        model.dof_dampingpoly[dof] = (dampingpoly_yaw if k == 2 else 0.0, 0.0)
    a_surge, a_sway, a_yaw = ids.actuators
    model.actuator_gear[a_surge] = (gear[0], 0, 0, 0, 0, 0)
    model.actuator_gear[a_sway] = (0, gear[1], 0, 0, 0, 0)
    model.actuator_gear[a_yaw] = (0, 0, 0, 0, 0, 1)
    model.opt.density = medium.density
    model.opt.viscosity = medium.viscosity
    model.opt.gravity[:] = 0.0


def configure_table1(model, ids, params: AUVParams) -> np.ndarray:
    """Write the native part of Table 1 into ``model``; return the applied terms."""
    split = table1_split(params)
    a, b = split.armature_xy, split.damping_xy
    _set_vehicle(model, ids, params, armature=(a, a, split.armature_yaw),
                 damping=(b, b, split.damping_yaw[0]), dampingpoly_yaw=split.damping_yaw[1],
                 gear=split.gear, medium=FluidMedium(0.0, 0.0))
    return split.coefficients.copy()


def configure_fluid(model, ids, params: AUVParams) -> np.ndarray:
    """Rigid body (m, I_z) in MuJoCo's fluid; only E is applied (no Table 1 terms)."""
    _set_vehicle(model, ids, params, armature=(0.0, 0.0, 0.0), damping=(0.0, 0.0, 0.0),
                 dampingpoly_yaw=0.0, gear=(1.0, 1.0), medium=FLUID)
    coef = np.zeros(len(COEF_NAMES))
    coef[COEF_NAMES.index("s_u")] = coef[COEF_NAMES.index("s_v")] = 1.0
    return coef


def configure_table1_current(model, ids, params: AUVParams) -> np.ndarray:
    """``table1`` in a current: the inertia native as in :func:`configure_table1`, no
    native damping (it would act on the absolute velocity); every hydrodynamic term is
    applied by :func:`applied_force_current` with the relative velocity. Returns its
    coefficients (laid out as ``FREE_COEF_NAMES``; the current is held in them)."""
    split = table1_split(params)
    a = split.armature_xy
    _set_vehicle(model, ids, params, armature=(a, a, split.armature_yaw),
                 damping=(0.0, 0.0, 0.0), dampingpoly_yaw=0.0, gear=split.gear,
                 medium=FluidMedium(0.0, 0.0))
    extra = {"m_ref": split.m_ref, "s_u": split.gear[0], "s_v": split.gear[1], "s_w": 1.0,
             "table1": 1.0}
    return np.concatenate([free_vehicle(params),
                           [extra.get(n, 0.0) for n in FREE_EXTRA_NAMES]])


HYDRODYNAMICS = {"table1": configure_table1, "fluid": configure_fluid}


def configure(mode: str, model, ids: VehicleIds, params: AUVParams) -> np.ndarray:
    """Apply hydrodynamics ``mode`` (a key of :data:`HYDRODYNAMICS`) to ``model``."""
    return HYDRODYNAMICS[mode](model, ids, params)
