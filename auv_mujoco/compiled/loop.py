"""Driver of the compiled closed loop on the analytic engine: build the laws' records,
run the kernel block by block, update GL blocks in between.

The kernel :func:`run_steps` runs up to one GL block (``FastGL.block`` steps) at a time
with the laws of :mod:`auv_mujoco.laws` inlined; between calls numpy does the block's
FFT updates (:meth:`FastGL.commit`). Failed checks are re-raised by the pure loop's own
``check_state`` / ``check_tau`` on the recorded row, so messages are identical.
"""

from __future__ import annotations

import dataclasses
import gc

import numpy as np

from auv_mujoco.checks import check_state, check_tau
from auv_mujoco.fractional.fast import FastGL
from auv_mujoco.laws import control, options, vehicle
from auv_mujoco.laws.jit import kernel
from auv_mujoco.laws.records import gl_arrays, limits, new_memory
from auv_mujoco.laws.records import vehicle as vehicle_record
from auv_mujoco.scenario import Scenario
from auv_mujoco.vehicles import PLANAR

__all__ = ["LawState", "raise_failed_check", "run_blocks", "run_loop", "run_steps"]


@kernel()
def run_steps(n0, n1, t, E, eta, nu, tau, x, mem, plant, nominal, law, path, lim, op,
              op_paper):
    """Steps n0 .. n1-1 of the closed loop: record, check, control, RK4 (in place).

    Returns ``(status, n)``: ``options.OK`` and n1, or the failing check and its step
    (the offending state or tau is recorded in row n for the caller's error).
    """
    k = np.empty((4, 6))
    y = np.empty(6)
    n_steps = t.shape[0] - 1
    for n in range(n0, n1):
        status, t_x, t_y, t_n = control.recorded_tau(n, t, x, lim, nominal, law, path, mem,
                                                     op, op_paper, eta, nu, tau)
        if status != options.OK:
            return status, n
        if n < n_steps:
            vehicle.rk4_step(plant, x, t_x + E[n, 0], t_y + E[n, 1], t_n + E[n, 2], law.dt,
                             k, y)
    return options.OK, n1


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


def _operators(ctrl, total: int) -> list[FastGL]:
    """The law's fractional operators: D^mu e, and D^(mu-1) e for the paper's Eq. 13."""
    if ctrl.kind != "sliding":
        return []
    g = ctrl.gains
    orders = [g.mu] + ([g.mu - 1.0] if g.equivalent == "paper" else [])
    return [FastGL(mu, ctrl.dt, dim=2, capacity=total, window=g.memory_window)
            for mu in orders]


def raise_failed_check(status, n, scenario, t, eta, nu, tau):
    """Re-raise a kernel's failed check with the pure loop's own check on row n."""
    if status == options.STATE:
        check_state(scenario, n, t[n], eta[n], nu[n])
    else:
        check_tau(n, t[n], tau[n])
    raise RuntimeError(f"compiled loop flagged step {n} but the pure check passed")


def run_loop(ctrl, plant_engine, scenario: Scenario, E: np.ndarray, ready=None,
             current=None):
    """``simulate._run_loop`` for a compiled law on the analytic engine; ``ready()`` once
    the kernel is compiled (a call over no step), before the first step. In a
    ``current`` the plant is the 6-DOF model held in the plane (``AnalyticEngine``):
    the 6-DOF kernel runs it and the planar columns are returned."""
    if current is not None:
        return _planar_in_a_current(ctrl, plant_engine, scenario, E, ready, current)
    n_steps = scenario.n_steps
    t = np.arange(n_steps + 1) * scenario.dt
    eta, nu, tau = (np.empty((n_steps + 1, 3)) for _ in range(3))
    s = LawState(ctrl, scenario, n_steps + 1)
    plant = vehicle_record(plant_engine.params)
    x = np.concatenate([np.asarray(scenario.eta0, float), np.asarray(scenario.nu0, float)])
    E = np.ascontiguousarray(E, dtype=float)

    def run_block(n, stop):
        status, bad = run_steps(n, stop, t, E, eta, nu, tau, x, s.memory, plant, s.nominal,
                                s.law, s.path, s.limits, *s.operators)
        if status != options.OK:
            raise_failed_check(status, bad, scenario, t, eta, nu, tau)

    run_block(0, 0)  # compile (or load from the cache) before the clock starts
    if ready is not None:
        ready()
    run_blocks(n_steps, s.block, s.gls, run_block)
    return t, eta, nu, tau


def _planar_in_a_current(ctrl, plant_engine, scenario, E, ready, current):
    from auv_mujoco.compiled import loop6  # it builds on this module

    free = dataclasses.replace(scenario, vehicle="free")
    t, eta, nu, tau = loop6.run_loop(ctrl, plant_engine.free_plant, free, E, ready, current)
    planar = list(PLANAR.slots)  # (x, y, psi), (u, v, r), (X, Y, N)
    return t, eta[:, planar], nu[:, planar], tau[:, planar]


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
