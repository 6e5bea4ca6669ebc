"""Plants behind one interface, for any vehicle: ``"analytic"`` (RK4 of the vehicle's
plant law) and ``"mujoco"`` (its MJCF model). ``make_engine(name, params, dt,
vehicle=...)`` builds one; the vehicle's dynamics family picks the law.

The MuJoCo engine's module (and MuJoCo itself) is imported on first use: by
``make_engine("mujoco", ...)``, ``ENGINES["mujoco"]`` or ``engines.MujocoEngine``.
"""

from auv_mujoco.engines.analytic import AnalyticEngine, rk4_step
from auv_mujoco.engines.base import ENGINES, Engine, make_engine, register_engine

__all__ = ["ENGINES", "AnalyticEngine", "Engine", "MujocoEngine", "make_engine",
           "register_engine", "rk4_step"]

ENGINES.defer("mujoco", "auv_mujoco.engines.mujoco_engine:MujocoEngine")


def __getattr__(name):
    if name == "MujocoEngine":
        return ENGINES["mujoco"]
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
