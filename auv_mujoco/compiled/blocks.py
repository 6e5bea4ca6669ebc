"""The compiled loops' shared driver: the law's records, the GL blocks, the checks.

Each engine's loop module (:mod:`.analytic_loop`, :mod:`.mujoco_loop`) holds one numba
kernel per dynamics family and calls :func:`drive`: the kernel runs up to one GL block
(``FastGL.block`` steps) at a time with the laws of :mod:`auv_mujoco.laws` inlined;
between calls numpy does the block's FFT updates (:meth:`FastGL.commit`). Failed checks
are re-raised by the pure loop's own ``check_state`` / ``check_tau`` on the recorded
row (:func:`raise_failed_check`), so messages are identical.
"""

from __future__ import annotations

import gc

import numpy as np

from auv_mujoco.checks import check_state, check_tau
from auv_mujoco.fractional.fast import FastGL
from auv_mujoco.laws import options
from auv_mujoco.laws.records import gl_arrays, limits, new_memory
from auv_mujoco.laws.records import vehicle as vehicle_record
from auv_mujoco.scenario import Scenario

__all__ = ["LawState", "bind", "drive", "raise_failed_check", "records", "run_blocks"]


class LawState:
    """What the kernels need of one run's law: records, memory and GL operators."""

    def __init__(self, ctrl, scenario: Scenario, total: int):
        self.gls = _operators(ctrl, total)
        arrays = [gl_arrays(gl) for gl in self.gls]
        dummy = gl_arrays(FastGL(1.0, 1.0, dim=2, capacity=1))
        self.nominal, self.law = vehicle_record(ctrl.params), ctrl.law
        self.path, self.limits = ctrl.reference.path, limits(scenario)
        self.memory = new_memory()
        self.operators = tuple((arrays + [dummy, dummy])[:2])
        self.block = self.gls[0].block if self.gls else total

    def laws(self) -> tuple:
        """The kernels' law arguments, in their order: memory, nominal model, law,
        path, limits and the two GL operators."""
        return (self.memory, self.nominal, self.law, self.path, self.limits, *self.operators)


def _operators(ctrl, total: int) -> list[FastGL]:
    """The law's fractional operators: D^mu e, and D^(mu-1) e for the paper's Eq. 13."""
    if ctrl.kind != "sliding":
        return []
    g = ctrl.gains
    orders = [g.mu] + ([g.mu - 1.0] if g.equivalent == "paper" else [])
    return [FastGL(mu, ctrl.dt, dim=2, capacity=total, window=g.memory_window)
            for mu in orders]


def records(n_steps: int, width: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The recorded eta, nu and tau rows of a run (``width`` values each)."""
    return tuple(np.empty((n_steps + 1, width)) for _ in range(3))


def bind(kernel, *args):
    """``call(n0, n1)`` = ``kernel(n0, n1, *args)``, dispatched once.

    A run calls its kernel once per GL block with the same ``args`` (records, arrays):
    numba would type them again at every call (tens of microseconds for the named
    records). The first call goes through numba's dispatcher (which compiles or loads
    the kernel for exactly these types); later calls go straight to the compiled
    overload of those types (``Dispatcher.get_overload``). Without numba, or if the
    overload cannot be found, every call goes through ``kernel`` itself.
    """
    entry = []

    def call(n0, n1):
        if entry:
            return entry[0](n0, n1, *args)
        result = kernel(n0, n1, *args)
        entry.append(_overload(kernel, (n0, n1, *args)) or kernel)
        return result

    return call


def _overload(kernel, values):
    """The compiled entry point of ``kernel`` for the types of ``values``, or None."""
    typeof = getattr(kernel, "typeof_pyval", None)
    overload = getattr(kernel, "get_overload", None)
    if typeof is None or overload is None:  # plain Python (no numba, NUMBA_DISABLE_JIT)
        return None
    try:
        return overload(tuple(typeof(v) for v in values))
    except (KeyError, TypeError, ValueError):
        return None


def raise_failed_check(status, n, scenario, t, eta, nu, tau, vehicle):
    """Re-raise a kernel's failed check with the pure loop's own check on row n (the
    rows in ``vehicle``'s own state)."""
    if status == options.STATE:
        check_state(scenario, n, t[n], eta[n], nu[n], vehicle)
    else:
        check_tau(n, t[n], tau[n], vehicle)
    raise RuntimeError(f"compiled loop flagged step {n} but the pure check passed")


def drive(n_steps: int, law: LawState, run_block, ready=None, session=None) -> None:
    """A compiled run: ``run_block(0, 0)`` (compile, or load from numba's cache),
    ``ready()``, then every GL block (:func:`run_blocks`), inside ``session``."""
    if session is None:
        _drive(n_steps, law, run_block, ready)
        return
    with session:
        _drive(n_steps, law, run_block, ready)


def _drive(n_steps, law, run_block, ready):
    run_block(0, 0)  # compile (or load from the cache) before the clock starts
    if ready is not None:
        ready()
    run_blocks(n_steps, law.block, law.gls, run_block)


def run_blocks(n_steps: int, block: int, gls: list[FastGL], run_block) -> None:
    """Call ``run_block(n, stop)`` for each GL block of samples ``0..n_steps``, letting
    the operators commit their FFT block updates in between (garbage collector paused:
    the updates allocate many short-lived arrays and no cycles)."""
    collecting = gc.isenabled()
    gc.disable()
    try:
        n = 0
        while n <= n_steps:
            stop = min(n_steps + 1, (n // block + 1) * block)
            run_block(n, stop)
            for gl in gls:
                gl.commit(stop)
            n = stop
    finally:
        if collecting:
            gc.enable()
