"""Engine interface and registry: one closed loop, interchangeable plants."""

from __future__ import annotations

import contextlib

import numpy as np

from auv_mujoco.errors import ConfigError
from auv_mujoco.params import AUVParams
from auv_mujoco.registry import Registry

__all__ = ["ENGINES", "ENGINES6", "Engine", "make_engine", "register_engine",
           "register_engine6"]


class Engine:
    """A plant advanced by fixed steps with ``tau`` and ``E`` held over each step.

    Subclasses write ``reset`` and ``step``; ``state()`` returns ``(eta, nu)``,
    earth-frame pose and body-frame velocity, each shape (``dof``,): (x, y, psi) and
    (u, v, r) for the planar vehicle, (x, y, z, phi, theta, psi) and (u, v, w, p, q, r)
    for the 6-DOF one. ``step`` takes tau of shape (dof,), the disturbance E (X, Y, N)
    and the earth-frame current (c_x, c_y) [m/s] or None.
    """

    name = "engine"
    dof = 3
    options: tuple[str, ...] = ()  # keyword options the engine accepts

    def __init__(self, params: AUVParams, dt: float, **options):
        unknown = set(options) - set(self.options)
        if unknown:
            key = sorted(unknown)[0]
            allowed = ", ".join(self.options) or "none"
            raise ConfigError(key, options[key], f"an option of engine {self.name!r} ({allowed})")
        self.params = params
        self.dt = dt

    def reset(self, eta0: np.ndarray, nu0: np.ndarray) -> None:
        raise NotImplementedError

    def state(self) -> tuple[np.ndarray, np.ndarray]:
        raise NotImplementedError

    def session(self):
        """Context around a whole run: engines holding process-wide resources (MuJoCo's
        callbacks) take them once here instead of at every step."""
        return contextlib.nullcontext(self)

    def step(self, tau: np.ndarray, disturbance: np.ndarray, current=None) -> None:
        """Advance one step of ``dt`` with body-frame ``tau``, ``E`` and the current held."""
        raise NotImplementedError

    def metadata(self) -> dict:
        return {"engine": self.name}


ENGINES = Registry("engine")
register_engine = ENGINES.register  # class decorator: @register_engine("name")
ENGINES6 = Registry("6-DOF engine")  # the same names, for the vehicle free in 6 DOF
register_engine6 = ENGINES6.register


def make_engine(name: str, params: AUVParams, dt: float, *, dof: int = 3,
                thrust_offset=(0.0, 0.0, 0.0), current: bool = False,
                **options) -> Engine:
    """Build the registered engine ``name`` for the plant ``params`` and step ``dt``:
    the planar vehicle (``dof=3``) or the 6-DOF one (``dof=6``, thrust line through
    ``thrust_offset`` [m]). ``current``: whether the run has an ocean current."""
    if dof == 6:
        return ENGINES6.lookup(name)(params, dt, thrust_offset=thrust_offset,
                                     current=current, **options)
    engine = ENGINES.lookup(name)
    if current:
        options["current"] = True
    return engine(params, dt, **options)
