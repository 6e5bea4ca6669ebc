"""The MuJoCo plant: MJCF loading, Table 1 in MuJoCo, the applied terms.

``model`` loads ``models/*.xml`` and resolves elements by name; ``hydrodynamics``
splits Table 1 into native MuJoCo terms and applied ones (``table1``) or sets
MuJoCo's fluid medium (``fluid``); ``passive`` applies the terms as ``mjcb_passive``
through ``capi`` (all of MuJoCo's process-wide C state, in one module). The studies
that measure and fit this plant live in :mod:`auv_mujoco.studies`; nothing here imports
the simulator.
"""

from auv_mujoco.mujoco.hydrodynamics import (
    FLUID,
    HYDRODYNAMICS,
    FluidHull,
    FluidMedium,
    Table1Split,
    table1_split,
)
from auv_mujoco.mujoco.model import (
    DEFAULT_MODEL,
    MODELS_DIR,
    VEHICLE_MODEL,
    VehicleIds,
    load_model,
    resolve_ids,
)
from auv_mujoco.mujoco.passive import PassiveForces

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
