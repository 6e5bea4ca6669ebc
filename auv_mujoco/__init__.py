"""auv_mujoco: the planar AUV fractional sliding-mode / hybrid control study.

Analytic 3-DOF model (paper Eqs. 1-9, Table 1), Grünwald–Letnikov operator, FSMC,
hybrid and PD controllers, one closed loop over interchangeable engines; the vehicle is
a value (``Scenario.vehicle``: ``"planar"``, ``"free"`` or one of :func:`register_vehicle`).
"""

import importlib

# Each public name and the module it lives in, imported on first use (PEP 562): a
# render worker imports this package for its renderer only, and the simulator's modules
# would bring in numba and scipy (about a CPU-second in each such process).
_HOMES = {
    "AUVError": "auv_mujoco.errors", "ConfigError": "auv_mujoco.errors",
    "DivergenceError": "auv_mujoco.errors", "RenderError": "auv_mujoco.errors",
    "AUVParams": "auv_mujoco.params", "CONTROLLERS": "auv_mujoco.controllers",
    "ControllerGains": "auv_mujoco.controllers", "ENGINES": "auv_mujoco.engines",
    "Result": "auv_mujoco.result", "RunConfig": "auv_mujoco.runconfig",
    "Scenario": "auv_mujoco.scenario", "simulate": "auv_mujoco.simulate",
    "VEHICLES": "auv_mujoco.vehicles", "Vehicle": "auv_mujoco.vehicles",
    "register_vehicle": "auv_mujoco.vehicles",
}


def __getattr__(name: str):
    home = _HOMES.get(name)
    if home is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(home), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted({*globals(), *__all__})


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
