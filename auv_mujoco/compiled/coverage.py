"""What the compiled loop covers, decided without importing numba."""

from __future__ import annotations

import importlib.util

from auv_mujoco.controllers import FSMCController, HybridController, PDController
from auv_mujoco.controllers.six_dof import SixDof
from auv_mujoco.engines import ENGINES
from auv_mujoco.fractional import FastGL
from auv_mujoco.reference import CircleReference, SineReference

__all__ = ["LAWS", "LOOPS", "REFERENCES", "available", "loop_module", "unsupported_reason"]

# Exact classes (a subclass may change the law, so it takes the pure path).
LAWS = (FSMCController, HybridController, PDController)
REFERENCES = (SineReference, CircleReference)
# Engine name -> the module whose run_loop drives it, for every vehicle (a kernel per
# dynamics family; imported only when used). Only the registered class itself qualifies
# (a subclass may change the plant).
LOOPS = {"analytic": "auv_mujoco.compiled.analytic_loop",
         "mujoco": "auv_mujoco.compiled.mujoco_loop"}


def loop_module(plant_engine) -> str | None:
    """The compiled loop's module for ``plant_engine``, or None if it has none."""
    name = getattr(type(plant_engine), "name", None)
    if name not in LOOPS or ENGINES.get(name) is not type(plant_engine):
        return None
    return LOOPS[name]


def _mujoco_reason(engine) -> str | None:
    """Why the MuJoCo loop cannot step ``engine`` in compiled code (None if it can)."""
    from auv_mujoco.mujoco import library

    if engine.forces.kind != "compiled":
        return f"passive={engine.forces.kind!r}: the compiled loop needs the compiled " \
               "callback (passive='compiled' or 'auto')"
    return library.unavailable_reason()


def available() -> bool:
    """True when numba can be imported."""
    return importlib.util.find_spec("numba") is not None


def unsupported_reason(ctrl, plant_engine, current=None, sensing=None) -> str | None:
    """None if the compiled loop can run ``ctrl`` on ``plant_engine`` (with the
    ``current`` sequence or None: every engine of ours takes one; ``sensing``: the
    run's sensors or None), else why not."""
    if getattr(plant_engine, "thrusters", None) is not None:
        return "thrusters are not compiled yet"
    if sensing is not None:
        return "sensors are not compiled yet"
    if not available():
        return "numba is not installed"
    if isinstance(ctrl, SixDof):
        ctrl = ctrl.planar
    module = loop_module(plant_engine)
    if module is None:
        names = ", ".join(map(repr, LOOPS))
        return f"engine {getattr(plant_engine, 'name', plant_engine)!r} has no compiled " \
               f"kernel (only {names})"
    if getattr(plant_engine, "name", None) == "mujoco" and (
            reason := _mujoco_reason(plant_engine)):
        return reason
    if type(ctrl) not in LAWS:
        names = ", ".join(sorted(cls.name for cls in LAWS))
        return f"the controller must be a registered name with a compiled law ({names})"
    if getattr(ctrl, "gl_operator", FastGL) is not FastGL:
        return f"the controller's GL operator is {ctrl.gl_operator.__name__}, not FastGL"
    if type(ctrl.reference) not in REFERENCES:
        return f"reference {type(ctrl.reference).__name__} has no compiled kernel"
    return None
