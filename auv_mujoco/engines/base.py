"""Engine interface and registry: one closed loop, interchangeable plants."""

from __future__ import annotations

import contextlib

import numpy as np

from auv_mujoco.errors import ConfigError
from auv_mujoco.params import AUVParams
from auv_mujoco.registry import Registry

__all__ = ["ENGINES", "Engine", "make_engine", "register_engine"]


class Engine:
    """A plant advanced by fixed steps with ``tau`` and ``E`` held over each step.

    Subclasses write ``reset`` and ``step``; ``state()`` returns ``(eta, nu)``,
    earth-frame pose and body-frame velocity, each shape (3,).
    """

    name = "engine"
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

    def step(self, tau: np.ndarray, disturbance: np.ndarray) -> None:
        """Advance one step of ``dt`` with body-frame ``tau`` and ``E`` held."""
        raise NotImplementedError

    def metadata(self) -> dict:
        return {"engine": self.name}


ENGINES = Registry("engine")
register_engine = ENGINES.register  # class decorator: @register_engine("name")


def make_engine(name: str, params: AUVParams, dt: float, **options) -> Engine:
    """Build the registered engine ``name`` for the plant ``params`` and step ``dt``."""
    return ENGINES.lookup(name)(params, dt, **options)
