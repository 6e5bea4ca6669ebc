"""The options of the laws, defined once: the choices ``ControllerGains`` validates and
the integer codes the compiled laws compare (a choice's index in its tuple)."""

from __future__ import annotations

__all__ = ["ATTITUDE_MODES", "CAPUTO", "CONTINUOUS", "DISCRETE", "EQUIVALENT_FORMS",
           "HELIX", "HOLD", "HYBRID_SIGNS", "KINDS", "LAWNMOWER", "MUJOCO", "OK", "PD",
           "REFERENCE_KINDS", "RESTORING", "SAT",
           "SINE", "STATE", "STATUS", "SURFACES", "SWITCHING", "TAU", "YAW_MODES", "code"]

SURFACES = ("rl", "caputo")
EQUIVALENT_FORMS = ("discrete", "continuous", "paper")
HYBRID_SIGNS = ("+", "paper")
YAW_MODES = ("free", "hold")
ATTITUDE_MODES = ("pd", "restoring")  # depth, roll and pitch of the 6-DOF vehicle
SWITCHING = ("sign", "sat")
KINDS = ("pd", "sliding")  # the law family of a controller
REFERENCE_KINDS = ("sine", "circle", "helix", "lawnmower")
STATUS = ("ok", "state", "tau", "mujoco")  # how a compiled block ended


def code(choices: tuple[str, ...], name: str) -> int:
    """The integer code of option ``name`` among ``choices``."""
    return choices.index(name)


# Codes the laws compare (compile-time constants for numba).
CAPUTO = code(SURFACES, "caputo")
DISCRETE, CONTINUOUS = code(EQUIVALENT_FORMS, "discrete"), code(EQUIVALENT_FORMS, "continuous")
HOLD = code(YAW_MODES, "hold")
RESTORING = code(ATTITUDE_MODES, "restoring")
SAT = code(SWITCHING, "sat")
PD = code(KINDS, "pd")
SINE = code(REFERENCE_KINDS, "sine")
HELIX, LAWNMOWER = (code(REFERENCE_KINDS, name) for name in ("helix", "lawnmower"))
OK, STATE, TAU, MUJOCO = (code(STATUS, name) for name in STATUS)
