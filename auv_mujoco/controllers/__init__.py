"""Controllers behind one registry: ``"fsmc"``, ``"hybrid"``, ``"pd"`` (the paper's
Sections 3–4, read as in docs/readings.md)."""

from auv_mujoco.controllers import pd, sliding  # noqa: F401  (register the laws)
from auv_mujoco.controllers.base import (
    CONTROLLERS,
    Controller,
    make_controller,
    register_controller,
)
from auv_mujoco.controllers.gains import ControllerGains
from auv_mujoco.controllers.pd import PDController
from auv_mujoco.controllers.sliding import FSMCController, HybridController

__all__ = [
    "CONTROLLERS",
    "Controller",
    "ControllerGains",
    "FSMCController",
    "HybridController",
    "PDController",
    "make_controller",
    "register_controller",
]
