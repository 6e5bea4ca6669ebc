"""The MuJoCo plant: MJCF loading, Table 1 in MuJoCo, the applied terms.

``model`` loads ``models/*.xml`` and resolves elements by name; ``hydrodynamics``
splits Table 1 into native MuJoCo terms and applied ones (``table1``) or sets
MuJoCo's fluid medium (``fluid``); ``passive`` applies the terms as ``mjcb_passive``
through ``capi`` (all of MuJoCo's process-wide C state, in one module). The studies
that measure and fit this plant live in :mod:`auv_mujoco.studies`; nothing here imports
the simulator.
"""

import importlib

# Each public name and its module, imported on first use (PEP 562): the renderer needs
# the model loader only, and the hydrodynamics bring in the compiled laws (numba).
_HOMES = {
    **dict.fromkeys(("FLUID", "HYDRODYNAMICS", "FluidHull", "FluidMedium", "Table1Split",
                     "table1_split"), "auv_mujoco.mujoco.hydrodynamics"),
    **dict.fromkeys(("DEFAULT_MODEL", "MODELS_DIR", "VEHICLE_MODEL", "VehicleIds",
                     "load_model", "resolve_ids"), "auv_mujoco.mujoco.model"),
    "PassiveForces": "auv_mujoco.mujoco.passive",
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
    "DEFAULT_MODEL",
    "FLUID",
    "FluidHull",
    "FluidMedium",
    "HYDRODYNAMICS",
    "MODELS_DIR",
    "PassiveForces",
    "Table1Split",
    "VEHICLE_MODEL",
    "VehicleIds",
    "load_model",
    "resolve_ids",
    "table1_split",
]
