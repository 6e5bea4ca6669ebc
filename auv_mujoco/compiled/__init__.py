"""Compiled (numba) closed loop: the analytic and MuJoCo engines with fsmc / hybrid / pd.

:func:`auv_mujoco.simulate` takes this path automatically (``compiled=None``) when numba
is importable, the controller is one of these registered laws and the engine is
``"analytic"`` (:mod:`.analytic_loop`) or ``"mujoco"`` (:mod:`.mujoco_loop`), for any
vehicle (each module has one kernel per dynamics family, one shared driver:
:mod:`.blocks`); ``compiled=False``
forces the pure-numpy reference loop and ``compiled=True`` makes an unsupported case a
:class:`~auv_mujoco.ConfigError`. Both paths give the same trajectory up to rounding
(tests/test_compiled.py, tests/test_compiled_mujoco.py) and the same
:class:`~auv_mujoco.DivergenceError`. The fractional operator here is
:class:`~auv_mujoco.fractional.FastGL` (exact full memory, near-constant cost per step).

The kernels inline the laws of :mod:`auv_mujoco.laws` (the functions the pure loop
calls) and are cached on disk by numba under a key covering every law file; the first
run in a fresh checkout compiles them once (seconds).
"""

import importlib

from auv_mujoco.compiled.coverage import available, loop_module, unsupported_reason

__all__ = ["available", "run_compiled", "unsupported_reason"]


def run_compiled(ctrl, plant_engine, scenario, E, ready=None, current=None):
    """The closed loop of ``simulate._run_loop`` in compiled code: ``(t, eta, nu, tau)``.
    ``ready()`` is called once the kernel is compiled or loaded from numba's cache, just
    before the first step (so a run's timing leaves the warm-up out)."""
    loop = importlib.import_module(loop_module(plant_engine))  # imports numba when used
    if current is None:
        return loop.run_loop(ctrl, plant_engine, scenario, E, ready)
    return loop.run_loop(ctrl, plant_engine, scenario, E, ready, current)
