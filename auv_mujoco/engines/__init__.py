"""Plants behind one interface: ``"analytic"`` (RK4 of Eqs. 1-2) and ``"mujoco"`` (MJCF).

The MuJoCo engine's module (and MuJoCo itself) is imported on first use: by
``make_engine("mujoco", ...)``, ``ENGINES["mujoco"]`` or ``engines.MujocoEngine``.
"""

from auv_mujoco.engines.analytic import AnalyticEngine, AnalyticEngine6, rk4_step
from auv_mujoco.engines.base import (
    ENGINES,
    ENGINES6,
    Engine,
    make_engine,
    register_engine,
    register_engine6,
)

__all__ = ["ENGINES", "ENGINES6", "AnalyticEngine", "AnalyticEngine6", "Engine",
           "MujocoEngine", "make_engine", "register_engine", "register_engine6", "rk4_step"]

ENGINES.defer("mujoco", "auv_mujoco.engines.mujoco_engine:MujocoEngine")
ENGINES6.defer("mujoco", "auv_mujoco.engines.mujoco6_engine:MujocoEngine6")


def __getattr__(name):
    if name == "MujocoEngine":
        return ENGINES["mujoco"]
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
