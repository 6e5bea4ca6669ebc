"""Controllers behind one registry: ``"fsmc"``, ``"hybrid"``, ``"pd"`` (the paper's
Sections 3–4, read as in docs/readings.md) and ``"pid"`` (a PID baseline with
feed-forward for the free vehicle on a reference in depth)."""

from auv_mujoco.controllers import pd, pid, sliding  # noqa: F401  (register the laws)
from auv_mujoco.controllers.base import (
    CONTROLLERS,
    Controller,
    make_controller,
    register_controller,
)
from auv_mujoco.controllers.gains import ControllerGains
from auv_mujoco.controllers.pd import PDController
from auv_mujoco.controllers.pid import PIDController
from auv_mujoco.controllers.sliding import FSMCController, HybridController

__all__ = [
    "CONTROLLERS",
    "Controller",
    "ControllerGains",
    "FSMCController",
    "HybridController",
    "PDController",
    "PIDController",
    "make_controller",
    "register_controller",
]
