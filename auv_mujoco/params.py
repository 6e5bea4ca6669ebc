"""Vehicle parameters: the paper's Table 1."""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping

import numpy as np

from auv_mujoco.errors import ConfigError
from auv_mujoco.validation import check_finite, check_negative, check_positive

__all__ = ["AUVParams"]

_HYDRO_FIELDS = ("X_u", "Y_v", "N_r", "X_udot", "Y_vdot", "N_rdot", "X_uu", "Y_vv", "N_rr")


@dataclasses.dataclass(frozen=True)
class AUVParams:
    """Planar AUV parameters, Table 1 of the paper (all in SI units).

    Rigid body: ``mass`` [kg], ``inertia_z`` [kg m^2] about the body z axis.
    Linear damping ``X_u`` [kg/s], ``Y_v`` [kg/s], ``N_r`` [kg m^2/s]; added mass
    ``X_udot``, ``Y_vdot`` [kg], ``N_rdot`` [kg m^2]; quadratic damping ``X_uu``,
    ``Y_vv`` [kg/m], ``N_rr`` [kg m^2] (the paper's X_|u|u, Y_|v|v, N_|r|r).
    Hydrodynamic derivatives follow the SNAME sign convention and are <= 0.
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

    def __post_init__(self):
        set_ = object.__setattr__
        set_(self, "mass", check_positive("AUVParams.mass", self.mass))
        set_(self, "inertia_z", check_positive("AUVParams.inertia_z", self.inertia_z))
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
