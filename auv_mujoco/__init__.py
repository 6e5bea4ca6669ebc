"""auv_mujoco: the planar AUV fractional sliding-mode / hybrid control study.

Analytic 3-DOF model (paper Eqs. 1-9, Table 1), Grünwald–Letnikov operator, FSMC,
hybrid and PD controllers, one closed loop over interchangeable engines; the vehicle is
a value (``Scenario.vehicle``: ``"planar"``, ``"free"`` or one of :func:`register_vehicle`).
"""

from auv_mujoco.controllers import CONTROLLERS, ControllerGains
from auv_mujoco.engines import ENGINES
from auv_mujoco.errors import AUVError, ConfigError, DivergenceError, RenderError
from auv_mujoco.params import AUVParams
from auv_mujoco.result import Result
from auv_mujoco.runconfig import RunConfig
from auv_mujoco.scenario import Scenario
from auv_mujoco.simulate import simulate
from auv_mujoco.vehicles import VEHICLES, Vehicle, register_vehicle

__all__ = [
    "AUVError",
    "AUVParams",
    "CONTROLLERS",
    "ConfigError",
    "ControllerGains",
    "DivergenceError",
    "ENGINES",
    "RenderError",
    "Result",
    "RunConfig",
    "Scenario",
    "VEHICLES",
    "Vehicle",
    "register_vehicle",
    "simulate",
]
