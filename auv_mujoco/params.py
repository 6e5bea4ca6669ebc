"""Vehicle parameters: the paper's Table 1, and the out-of-plane terms of the 6-DOF
vehicle (not in the paper: each value's rule is in :data:`OUT_OF_PLANE`)."""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping

import numpy as np

from auv_mujoco.errors import ConfigError
from auv_mujoco.validation import check_finite, check_negative, check_positive

__all__ = ["AUVParams", "OUT_OF_PLANE"]

_HYDRO_FIELDS = ("X_u", "Y_v", "N_r", "X_udot", "Y_vdot", "N_rdot", "X_uu", "Y_vv", "N_rr",
                 "Z_w", "K_p", "M_q", "Z_wdot", "K_pdot", "M_qdot", "Z_ww", "K_pp", "M_qq")

# The 6-DOF vehicle's parameters that Table 1 does not give, each with its value's rule
# (field: unit, rule). The hull is a body of revolution about x (a 1.5 m x 0.5 m
# torpedo): heave behaves like sway and pitch like yaw; roll terms are small.
OUT_OF_PLANE = {
    "inertia_x": ("kg m^2", "roll inertia of a slender hull: I_x = I_z / 10 (assumed)"),
    "inertia_y": ("kg m^2", "body of revolution: I_y = I_z (Table 1)"),
    "Z_w": ("kg/s", "heave like sway: Z_w = Y_v (Table 1)"),
    "K_p": ("kg m^2/s", "small roll damping: K_p = N_r / 10 (assumed)"),
    "M_q": ("kg m^2/s", "pitch like yaw: M_q = N_r (Table 1)"),
    "Z_wdot": ("kg", "heave like sway: Z_wdot = Y_vdot (Table 1)"),
    "K_pdot": ("kg m^2", "roll added inertia of the fins only: K_pdot = I_x / 10 (assumed)"),
    "M_qdot": ("kg m^2", "pitch like yaw: M_qdot = N_rdot (Table 1)"),
    "Z_ww": ("kg/m", "heave like sway: Z_|w|w = Y_|v|v (Table 1)"),
    "K_pp": ("kg m^2", "small roll drag: K_|p|p = N_|r|r / 50 (assumed)"),
    "M_qq": ("kg m^2", "pitch like yaw: M_|q|q = N_|r|r (Table 1)"),
    "buoyancy_ratio": ("-", "neutral buoyancy: B / W = 1 (assumed)"),
    "metacentric_height": ("m", "centre of buoyancy 5 cm above the centre of gravity "
                                "(assumed; a few cm is usual for small AUVs)"),
    "gravity": ("m/s^2", "standard gravity, 9.81"),
}


@dataclasses.dataclass(frozen=True)
class AUVParams:
    """Planar AUV parameters, Table 1 of the paper (all in SI units).

    Rigid body: ``mass`` [kg], ``inertia_z`` [kg m^2] about the body z axis.
    Linear damping ``X_u`` [kg/s], ``Y_v`` [kg/s], ``N_r`` [kg m^2/s]; added mass
    ``X_udot``, ``Y_vdot`` [kg], ``N_rdot`` [kg m^2]; quadratic damping ``X_uu``,
    ``Y_vv`` [kg/m], ``N_rr`` [kg m^2] (the paper's X_|u|u, Y_|v|v, N_|r|r).
    Hydrodynamic derivatives follow the SNAME sign convention and are <= 0.

    The 6-DOF vehicle adds the out-of-plane terms, defaults by the rules of
    :data:`OUT_OF_PLANE`: ``inertia_x``, ``inertia_y`` [kg m^2]; heave, roll and pitch
    damping ``Z_w``, ``K_p``, ``M_q``, added mass ``Z_wdot``, ``K_pdot``, ``M_qdot`` and
    quadratic damping ``Z_ww``, ``K_pp``, ``M_qq``; ``buoyancy_ratio`` B/W [-] (weight
    W = mass * gravity), ``metacentric_height`` BG [m] (the centre of buoyancy above
    the centre of gravity, which is the body origin), ``gravity`` [m/s^2]. The 3-DOF
    model ignores them.
    """

    mass: float = 185.0
    inertia_z: float = 50.0
    X_u: float = -70.0
    Y_v: float = -100.0
    N_r: float = -50.0
    X_udot: float = -30.0
    Y_vdot: float = -80.0
    N_rdot: float = -30.0
    X_uu: float = -100.0
    Y_vv: float = -200.0
    N_rr: float = -100.0
    inertia_x: float = 5.0
    inertia_y: float = 50.0
    Z_w: float = -100.0
    K_p: float = -5.0
    M_q: float = -50.0
    Z_wdot: float = -80.0
    K_pdot: float = -0.5
    M_qdot: float = -30.0
    Z_ww: float = -200.0
    K_pp: float = -2.0
    M_qq: float = -100.0
    buoyancy_ratio: float = 1.0
    metacentric_height: float = 0.05
    gravity: float = 9.81

    def __post_init__(self):
        set_ = object.__setattr__
        for name in ("mass", "inertia_z", "inertia_x", "inertia_y", "gravity"):
            set_(self, name, check_positive(f"AUVParams.{name}", getattr(self, name)))
        set_(self, "buoyancy_ratio",
             check_positive("AUVParams.buoyancy_ratio", self.buoyancy_ratio, allow_zero=True))
        set_(self, "metacentric_height",
             check_finite("AUVParams.metacentric_height", self.metacentric_height))
        for name in _HYDRO_FIELDS:
            set_(self, name, check_negative(f"AUVParams.{name}", getattr(self, name)))

    # Eq. 4-ish: rigid-body plus added mass, body frame.
    @property
    def m_u(self) -> float:
        """Surge mass m - X_udot [kg]."""
        return self.mass - self.X_udot

    @property
    def m_v(self) -> float:
        """Sway mass m - Y_vdot [kg]."""
        return self.mass - self.Y_vdot

    @property
    def m_r(self) -> float:
        """Yaw inertia I_z - N_rdot [kg m^2]."""
        return self.inertia_z - self.N_rdot

    @property
    def M(self) -> np.ndarray:
        """Inertia matrix diag(m_u, m_v, m_r) (Eq. 2)."""
        return np.diag([self.m_u, self.m_v, self.m_r])

    @property
    def linear_damping(self) -> np.ndarray:
        """(-X_u, -Y_v, -N_r), >= 0."""
        return -np.array([self.X_u, self.Y_v, self.N_r])

    @property
    def quadratic_damping(self) -> np.ndarray:
        """(-X_|u|u, -Y_|v|v, -N_|r|r), >= 0."""
        return -np.array([self.X_uu, self.Y_vv, self.N_rr])

    def perturbed(self, relative: Mapping[str, float]) -> AUVParams:
        """Parameters with ``field *= (1 + relative[field])`` (Eq. 8 uncertainty).

        ``relative`` maps field names to relative changes, e.g. ``{"mass": 0.2}`` for
        a plant 20 % heavier than the nominal model (or is ``(name, change)`` pairs);
        each change must be > -1.
        """
        names = {f.name for f in dataclasses.fields(self)}
        if isinstance(relative, Mapping):
            items = list(relative.items())
        elif isinstance(relative, (list, tuple)) and all(
                isinstance(pair, (list, tuple)) and len(pair) == 2 for pair in relative):
            items = [tuple(pair) for pair in relative]
        else:
            raise ConfigError("perturbation", relative,
                              "a mapping {parameter: relative change}")
        changes = {}
        for name, rel in items:
            if not isinstance(name, str) or name not in names:
                raise ConfigError(f"perturbation.{name}", rel,
                                  "a field of AUVParams: " + ", ".join(sorted(names)))
            rel = check_finite(f"perturbation.{name}", rel)
            if rel <= -1.0:
                raise ConfigError(f"perturbation.{name}", rel, "a relative change > -1")
            changes[name] = getattr(self, name) * (1.0 + rel)
        return dataclasses.replace(self, **changes)

    def as_dict(self) -> dict[str, float]:
        return dataclasses.asdict(self)

    @classmethod
    def field_names(cls) -> tuple[str, ...]:
        return tuple(f.name for f in dataclasses.fields(cls))
