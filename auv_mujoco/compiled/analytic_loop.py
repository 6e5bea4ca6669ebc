"""Compiled closed loop on the analytic engine: one kernel per plant law, one driver.

The engine's plant (:class:`~auv_mujoco.engines.analytic.AnalyticEngine`'s ``plant``)
names its law, and that picks the kernel: :func:`run_planar_steps` (Eq. 2, the planar
vehicle in still water; :func:`auv_mujoco.laws.control.recorded_tau` on the state
``x``) or :func:`run_free_steps` (the free law in Fossen's 6-vectors:
:func:`auv_mujoco.laws.free.observe` reads the 13 free-joint coordinates,
:func:`auv_mujoco.laws.control.recorded_tau_free` gives the planar law plus the depth
and attitude regulator). A vehicle carried by the free law records its own slots of the
6-vectors (the planar vehicle in a current: x, y, psi). The driver is
:func:`~.blocks.drive` (one kernel call per GL block).
"""

from __future__ import annotations

import numpy as np

from auv_mujoco.compiled.blocks import LawState, bind, drive, raise_failed_check, records
from auv_mujoco.laws import control, free, options, planar
from auv_mujoco.laws.jit import kernel
from auv_mujoco.scenario import Scenario

__all__ = ["run_free_steps", "run_loop", "run_planar_steps"]


@kernel()
def run_planar_steps(n0, n1, t, E, eta, nu, tau, x, mem, plant, nominal, law, path, lim, op,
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
            planar.rk4_step(plant, x, t_x + E[n, 0], t_y + E[n, 1], t_n + E[n, 2], law.dt,
                            k, y)
    return options.OK, n1


@kernel()
def run_free_steps(n0, n1, t, E, C, eta, nu, tau, x, s, xp, f, mem, plant, nominal, law,
                   path, lim, op, op_paper):
    """Steps n0 .. n1-1 on the free law (state ``x``, 13): observe, record, check,
    control, RK4. Returns ``(status, n)`` as :func:`run_planar_steps`."""
    k = np.empty((4, 12))
    y = np.empty(13)
    n_steps = t.shape[0] - 1
    for n in range(n0, n1):
        free.observe(x, 0, x, 7, s)
        status, t_x, t_y, t_z, t_k, t_m, t_n = control.recorded_tau_free(
            n, t, s, lim, nominal, law, path, mem, op, op_paper, eta, nu, tau, xp)
        if status != options.OK:
            return status, n
        if n < n_steps:
            f[0], f[1], f[2], f[3], f[4], f[5] = free.thrust_wrench(
                plant, t_x, t_y, t_z, t_k, t_m, t_n)
            f[0] += E[n, 0]
            f[1] += E[n, 1]
            f[5] += E[n, 2]
            free.rk4_step(plant, x, f, C[n, 0], C[n, 1], law.dt, k, y)
    return options.OK, n1


def run_loop(ctrl, plant_engine, scenario: Scenario, E: np.ndarray, ready=None,
             current=None):
    """``simulate._run_loop`` for a compiled law on the analytic engine (``current``:
    the held earth-frame current, (n_steps, 2), or None); ``ready()`` once the kernel
    is compiled (a call over no step), before the first step."""
    law = LawState(ctrl, scenario, scenario.n_steps + 1)
    E = np.ascontiguousarray(E, dtype=float)
    if plant_engine.plant.law == "planar":
        return _planar(plant_engine, scenario, E, law, ready)
    return _free(plant_engine, scenario, E, law, ready, current)


def _planar(engine, scenario, E, law, ready):
    n_steps = scenario.n_steps
    t = np.arange(n_steps + 1) * scenario.dt
    eta, nu, tau = records(n_steps, len(engine.vehicle.slots))
    plant = engine.plant.record
    x = np.concatenate([np.asarray(scenario.eta0, float), np.asarray(scenario.nu0, float)])
    memory, *laws = law.laws()

    steps = bind(run_planar_steps, t, E, eta, nu, tau, x, memory, plant, *laws)

    def run_block(n, stop):
        status, bad = steps(n, stop)
        if status != options.OK:
            raise_failed_check(status, bad, scenario, t, eta, nu, tau, engine.vehicle)

    drive(n_steps, law, run_block, ready)
    return t, eta, nu, tau


def _free(engine, scenario, E, law, ready, current):
    n_steps = scenario.n_steps
    t = np.arange(n_steps + 1) * scenario.dt
    eta, nu, tau = records(n_steps, 6)  # Fossen's 6-vectors; the vehicle's slots returned
    slots = list(engine.vehicle.slots)
    C = (np.zeros((max(n_steps, 1), 2)) if current is None
         else np.ascontiguousarray(current, dtype=float))
    eta0, nu0 = scenario.state0()
    engine.reset(eta0, nu0)
    s, xp, f = np.zeros(12), np.empty(6), np.empty(6)
    s[5] = engine.plant.s[5]  # the initial heading
    x, plant = engine.plant.x, engine.plant.record
    memory, *laws = law.laws()

    steps = bind(run_free_steps, t, E, C, eta, nu, tau, x, s, xp, f, memory, plant, *laws)

    def run_block(n, stop):
        status, bad = steps(n, stop)
        if status != options.OK:
            raise_failed_check(status, bad, scenario, t, eta[:, slots], nu[:, slots],
                               tau[:, slots], engine.vehicle)

    drive(n_steps, law, run_block, ready, engine.session())
    return t, eta[:, slots], nu[:, slots], tau[:, slots]
