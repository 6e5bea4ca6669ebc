"""Compiled closed loops of the 6-DOF vehicle, on the analytic and the MuJoCo engine.

The same structure as :mod:`.loop` and :mod:`.mujoco_loop` (one kernel call per GL
block, FastGL's block updates in Python between calls, failed checks re-raised by
``check_state`` / ``check_tau`` / ``MujocoEngine.check_step`` on the recorded row), with
the 6-DOF laws: :func:`auv_mujoco.laws.vehicle6.observe` reads the state (of the RK4
state vector, or of MuJoCo's free joint), :func:`auv_mujoco.laws.control.recorded_tau6`
gives the planar law plus the depth and attitude regulator, and the plant is
:func:`auv_mujoco.laws.vehicle6.rk4_step` or libmujoco's ``mj_step`` with the held E and
current written where the passive terms read them (``laws/hydro6.py``) and into MuJoCo's
``wind`` (the fluid model's medium velocity).
"""

from __future__ import annotations

from collections import namedtuple

import numpy as np

from auv_mujoco.compiled.loop import LawState, raise_failed_check, run_blocks
from auv_mujoco.compiled.mujoco_loop import CLOCK_H, CLOCK_NOW, CLOCK_PREV, finish_block
from auv_mujoco.laws import control, options, vehicle6
from auv_mujoco.laws.hydro6 import CURRENT_X, E_X
from auv_mujoco.laws.jit import kernel
from auv_mujoco.laws.records import vehicle6 as vehicle6_record
from auv_mujoco.mujoco import capi, library

__all__ = ["run_loop", "run_mujoco_steps6", "run_steps6"]

# Where the 6-DOF vehicle lives in MuJoCo: mj_step, the structs, the free joint's first
# qpos and qvel addresses, the six motors' ids, and the applied terms' E and current.
Mujoco6IO = namedtuple("Mujoco6IO", "step model data q d a0 a1 a2 a3 a4 a5 e c")
Mujoco6Arrays = namedtuple("Mujoco6Arrays", "qpos qvel ctrl coef wind warnings clock")

_call_mj_step = capi.c_call()


@kernel()
def run_steps6(n0, n1, t, E, C, eta, nu, tau, x, s, xp, f, mem, plant, nominal, law, path,
               lim, op, op_paper):
    """Steps n0 .. n1-1 on the analytic 6-DOF vehicle (state ``x``, 13): observe,
    record, check, control, RK4. Returns ``(status, n)`` as ``loop.run_steps``."""
    k = np.empty((4, 12))
    y = np.empty(13)
    n_steps = t.shape[0] - 1
    for n in range(n0, n1):
        vehicle6.observe(x, 0, x, 7, s)
        status, t_x, t_y, t_z, t_k, t_m, t_n = control.recorded_tau6(
            n, t, s, lim, nominal, law, path, mem, op, op_paper, eta, nu, tau, xp)
        if status != options.OK:
            return status, n
        if n < n_steps:
            f[0], f[1], f[2], f[3], f[4], f[5] = vehicle6.thrust_wrench(
                plant, t_x, t_y, t_z, t_k, t_m, t_n)
            f[0] += E[n, 0]
            f[1] += E[n, 1]
            f[5] += E[n, 2]
            vehicle6.rk4_step(plant, x, f, C[n, 0], C[n, 1], law.dt, k, y)
    return options.OK, n1


@kernel(capi.__file__)
def run_mujoco_steps6(n0, n1, t, E, C, eta, nu, tau, s, xp, mem, nominal, law, path, lim,
                      op, op_paper, io, mj):
    """Steps n0 .. n1-1 on the MuJoCo 6-DOF vehicle: observe, record, check, control,
    ``mj_step``. Returns ``(status, n)`` as ``mujoco_loop.run_mujoco_steps``."""
    n_steps = t.shape[0] - 1
    clock, ctrl, coef = mj.clock, mj.ctrl, mj.coef
    for n in range(n0, n1):
        vehicle6.observe(mj.qpos, io.q, mj.qvel, io.d, s)
        status, t_x, t_y, t_z, t_k, t_m, t_n = control.recorded_tau6(
            n, t, s, lim, nominal, law, path, mem, op, op_paper, eta, nu, tau, xp)
        if status != options.OK:
            return status, n
        if n < n_steps:
            ctrl[io.a0], ctrl[io.a1], ctrl[io.a2] = t_x, t_y, t_z
            ctrl[io.a3], ctrl[io.a4], ctrl[io.a5] = t_k, t_m, t_n
            coef[io.e], coef[io.e + 1], coef[io.e + 2] = E[n, 0], E[n, 1], E[n, 2]
            coef[io.c], coef[io.c + 1] = C[n, 0], C[n, 1]
            mj.wind[0], mj.wind[1] = C[n, 0], C[n, 1]
            clock[CLOCK_PREV] = clock[CLOCK_NOW]
            _call_mj_step(io.step, io.model, io.data)
            clock[CLOCK_NOW] = clock[CLOCK_PREV] + clock[CLOCK_H]
            for i in range(mj.warnings.shape[0]):
                if mj.warnings[i] != 0:
                    return options.MUJOCO, n
    return options.OK, n1


def run_loop(ctrl, plant_engine, scenario, E, ready=None, current=None):
    """``simulate._run_loop`` for a compiled law on a 6-DOF engine."""
    n_steps = scenario.n_steps
    t = np.arange(n_steps + 1) * scenario.dt
    eta, nu, tau = (np.empty((n_steps + 1, 6)) for _ in range(3))
    st = LawState(ctrl, scenario, n_steps + 1)
    E = np.ascontiguousarray(E, dtype=float)
    C = (np.zeros((max(n_steps, 1), 2)) if current is None
         else np.ascontiguousarray(current, dtype=float))
    eta0, nu0 = scenario.state0()
    s, xp = np.zeros(12), np.empty(6)
    s[5] = eta0[5]
    laws = (st.memory, st.nominal, st.law, st.path, st.limits, *st.operators)
    if plant_engine.name == "analytic":
        run_block, session = _analytic(plant_engine, eta0, nu0, t, E, C, eta, nu, tau, s, xp,
                                       laws, scenario)
    else:
        run_block, session = _mujoco(plant_engine, eta0, nu0, t, E, C, eta, nu, tau, s, xp,
                                     laws, scenario)
    with session:
        run_block(0, 0)  # compile (or load from the cache) before the clock starts
        if ready is not None:
            ready()
        run_blocks(n_steps, st.block, st.gls, run_block)
    return t, eta, nu, tau


def _analytic(engine, eta0, nu0, t, E, C, eta, nu, tau, s, xp, laws, scenario):
    engine.reset(eta0, nu0)
    x, f = engine._x, np.empty(6)
    plant = vehicle6_record(engine.params, engine.thrust_offset)

    def run_block(n, stop):
        status, bad = run_steps6(n, stop, t, E, C, eta, nu, tau, x, s, xp, f, laws[0], plant,
                                 *laws[1:])
        if status != options.OK:
            raise_failed_check(status, bad, scenario, t, eta, nu, tau)

    return run_block, engine.session()


def _mujoco(engine, eta0, nu0, t, E, C, eta, nu, tau, s, xp, laws, scenario):
    engine.reset(eta0, nu0)
    data, model, ids = engine.data, engine.model, engine.ids
    clock = np.array([data.time, data.time, model.opt.timestep])
    mj = Mujoco6Arrays(data.qpos, data.qvel, data.ctrl, engine.forces.coefficients,
                       model.opt.wind, data.warning.number, clock)
    io = Mujoco6IO(library.mj_step_address(), capi.address(model), capi.address(data),
                   ids.qpos, ids.dof, *map(int, ids.actuators), E_X, CURRENT_X)

    def run_block(n, stop):
        status, bad = run_mujoco_steps6(n, stop, t, E, C, eta, nu, tau, s, xp, *laws, io, mj)
        finish_block(engine, clock, status, bad, scenario, (t, eta, nu, tau),
                     min(stop, scenario.n_steps) > n)

    return run_block, engine.session()
