"""Compiled closed loop on the MuJoCo engine: measure, control and ``mj_step`` in numba.

One kernel per dynamics family (the vehicle's ``family``): :func:`run_planar_steps`
(joints x, y, yaw) and :func:`run_free_steps` (one free joint), one driver
(:func:`run_loop`, :func:`~.blocks.drive`). One kernel call runs up to one GL block of
``simulate._run_loop`` on :class:`~auv_mujoco.engines.MujocoEngine` without entering
Python: it reads MuJoCo's state through numpy views of ``mjData`` (as
``MujocoEngine.state``: planar, ``eta = qpos``, ``nu = R(psi)^T qvel``; free,
:func:`auv_mujoco.laws.free.observe`), computes tau with the laws of
:mod:`auv_mujoco.laws` (``control.recorded_tau`` / ``recorded_tau_free``), writes
``data.ctrl``, the held disturbance E and current of the passive terms
(``PassiveForces.coefficients``) and MuJoCo's ``wind``, and calls libmujoco's own C
``mj_step(const mjModel*, mjData*)`` through its address (the very function the
bindings' ``mujoco.mj_step`` wraps, so the plant is bit for bit the pure loop's).

Around the whole run the engine's ``session()`` registers the vehicle with the compiled
``mjcb_passive`` of :mod:`~auv_mujoco.mujoco.capi` (released on any exception,
KeyboardInterrupt included); between kernel calls Python commits FastGL's block updates,
as in :mod:`~auv_mujoco.compiled.analytic_loop`.

Safety checks are the engine's own. After every step the kernel stops at the first
non-zero MuJoCo warning counter (``data.warning.number``: MuJoCo ignores a bad ctrl and
resets mjData on a bad qpos/qvel/qacc, with a warning only), and Python re-raises it
through ``MujocoEngine.check_step`` with the step's start time, so the
:class:`~auv_mujoco.DivergenceError` is the pure loop's. The kernel keeps MuJoCo's clock
as MuJoCo does (``time + timestep`` per step, exactly), and every block ends with
``check_step`` and a check that ``data.time`` is that clock (no silent reset).
Failed state/tau checks are re-raised by ``check_state`` / ``check_tau``
(:func:`~.blocks.raise_failed_check`).

Not covered (``coverage.unsupported_reason``): ``passive="python"`` (a Python callback per
RK4 stage is the cost this loop removes). A MuJoCo *error* (not a warning) inside the
kernel's ``mj_step`` would end the process, since no Python frame can catch it there;
this model's ``mj_step`` has none to raise (fixed-size model, no contacts).

The kernel is cached on disk under the laws' key plus this loop's C-API module
(:func:`auv_mujoco.laws.jit.kernel`).
"""

from __future__ import annotations

from collections import namedtuple

import numpy as np

from auv_mujoco.compiled.blocks import LawState, bind, drive, raise_failed_check, records
from auv_mujoco.laws import control, free, options, planar
from auv_mujoco.laws.hydro import DISTURBANCE, FREE_CURRENT, FREE_DISTURBANCE
from auv_mujoco.laws.jit import kernel
from auv_mujoco.mujoco import capi, library
from auv_mujoco.scenario import Scenario

__all__ = ["CLOCK_H", "CLOCK_NOW", "CLOCK_PREV", "FreeIO", "MujocoArrays", "PlanarIO",
           "check_block", "finish_block", "run_free_steps", "run_loop", "run_planar_steps"]

# Where the planar vehicle lives in MuJoCo: the C function, the structs (addresses), and
# the indices of its coordinates, dofs, actuators and held disturbance E.
# ``w``: 1 when the run has a current (held in MuJoCo's wind), ``c`` where it goes in the
# coefficients too (-1: nowhere, as for the fluid model, whose medium carries it).
PlanarIO = namedtuple("PlanarIO",
                      "step model data q_x q_y q_yaw d_x d_y d_yaw a_x a_y a_n e c w")
# Where the free vehicle lives: mj_step, the structs, the free joint's first qpos and
# qvel addresses, the six motors' ids, and the applied terms' E and current.
FreeIO = namedtuple("FreeIO", "step model data q d a0 a1 a2 a3 a4 a5 e c")
# Views of mjData, MuJoCo's wind (the fluid model's medium velocity) and the loop's clock
# [s]: time before the latest step, time now, step.
MujocoArrays = namedtuple("MujocoArrays", "qpos qvel ctrl coef wind warnings clock")
CLOCK_PREV, CLOCK_NOW, CLOCK_H = range(3)

_call_mj_step = capi.c_call()  # ((void (*)(mjModel*, mjData*)) io.step)(model, data)


@kernel(capi.__file__)
def run_planar_steps(n0, n1, t, E, C, eta, nu, tau, x, mem, nominal, law, path, lim, op,
                     op_paper, io, mj):
    """Steps n0 .. n1-1 on the planar joints: read, record, check, control, ``mj_step``.

    Returns ``(status, n)``: ``options.OK`` and n1, or the failed check
    (``options.STATE`` / ``TAU``, or ``MUJOCO`` after step n).
    """
    n_steps = t.shape[0] - 1
    qpos, qvel, clock = mj.qpos, mj.qvel, mj.clock
    for n in range(n0, n1):
        psi = qpos[io.q_yaw]  # eta = qpos, nu = R2(psi)^T qvel (MujocoEngine.state)
        x[0], x[1], x[2] = qpos[io.q_x], qpos[io.q_y], psi
        x[3], x[4] = planar.to_body(psi, qvel[io.d_x], qvel[io.d_y])
        x[5] = qvel[io.d_yaw]
        status, t_x, t_y, t_n = control.recorded_tau(n, t, x, lim, nominal, law, path, mem,
                                                     op, op_paper, eta, nu, tau)
        if status != options.OK:
            return status, n
        if n < n_steps:
            mj.ctrl[io.a_x], mj.ctrl[io.a_y], mj.ctrl[io.a_n] = t_x, t_y, t_n
            mj.coef[io.e], mj.coef[io.e + 1], mj.coef[io.e + 2] = E[n, 0], E[n, 1], E[n, 2]
            if io.w != 0:  # a current: MuJoCo's wind, and the applied terms' input
                mj.wind[0], mj.wind[1] = C[n, 0], C[n, 1]
                if io.c >= 0:
                    mj.coef[io.c], mj.coef[io.c + 1] = C[n, 0], C[n, 1]
            clock[CLOCK_PREV] = clock[CLOCK_NOW]
            _call_mj_step(io.step, io.model, io.data)
            clock[CLOCK_NOW] = clock[CLOCK_PREV] + clock[CLOCK_H]
            for i in range(mj.warnings.shape[0]):  # any MuJoCo warning counter set
                if mj.warnings[i] != 0:
                    return options.MUJOCO, n
    return options.OK, n1


@kernel(capi.__file__)
def run_free_steps(n0, n1, t, E, C, eta, nu, tau, s, xp, mem, nominal, law, path, lim,
                   op, op_paper, io, mj):
    """Steps n0 .. n1-1 on the free joint: observe, record, check, control,
    ``mj_step``. Returns ``(status, n)`` as :func:`run_planar_steps`."""
    n_steps = t.shape[0] - 1
    clock, ctrl, coef = mj.clock, mj.ctrl, mj.coef
    for n in range(n0, n1):
        free.observe(mj.qpos, io.q, mj.qvel, io.d, s)
        status, t_x, t_y, t_z, t_k, t_m, t_n = control.recorded_tau_free(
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


def finish_block(engine, clock, status, bad: int, scenario, rows, stepped: bool) -> None:
    """After a kernel call that ended with ``status`` at step ``bad``: the engine's own
    error for a MuJoCo warning, the pure loop's for a failed check (on the recorded
    ``rows`` = (t, eta, nu, tau)), then :func:`check_block`."""
    if status == options.MUJOCO:
        engine.check_step(float(clock[CLOCK_PREV]))
        raise RuntimeError(f"compiled loop flagged MuJoCo at step {bad} but "
                           "the engine's check passed")
    if status != options.OK:
        raise_failed_check(status, bad, scenario, *rows, engine.vehicle)
    check_block(engine, clock, stepped)


def check_block(engine, clock, stepped: bool) -> None:
    """The engine's post-step check for a block's last step, and MuJoCo's clock intact."""
    if not stepped:
        return
    engine.check_step(float(clock[CLOCK_PREV]))
    if engine.data.time != clock[CLOCK_NOW]:
        raise RuntimeError(f"MuJoCo's time {engine.data.time!r} is not the compiled loop's "
                           f"{float(clock[CLOCK_NOW])!r}: mjData was reset without a warning")


def run_loop(ctrl, plant_engine, scenario: Scenario, E: np.ndarray, ready=None,
             current=None):
    """``simulate._run_loop`` for a compiled law on the MuJoCo engine (``current``: the
    held earth-frame current, (n_steps, 2), or None): the kernel of the vehicle's
    family, driven block by block."""
    n_steps = scenario.n_steps
    t = np.arange(n_steps + 1) * scenario.dt
    eta, nu, tau = records(n_steps, len(plant_engine.vehicle.slots))
    law = LawState(ctrl, scenario, n_steps + 1)
    E = np.ascontiguousarray(E, dtype=float)
    eta0, nu0 = scenario.state0()
    plant_engine.reset(np.asarray(eta0), np.asarray(nu0))
    data, model = plant_engine.data, plant_engine.model
    clock = np.array([data.time, data.time, model.opt.timestep])
    mj = MujocoArrays(data.qpos, data.qvel, data.ctrl, plant_engine.forces.coefficients,
                      model.opt.wind, data.warning.number, clock)
    step = FAMILIES[plant_engine.vehicle.family](plant_engine, n_steps, eta0, current,
                                                 (t, E), (eta, nu, tau), law, mj)
    rows = (t, eta, nu, tau)

    def run_block(n, stop):
        status, bad = step(n, stop)
        finish_block(plant_engine, clock, status, bad, scenario, rows,
                     min(stop, n_steps) > n)

    drive(n_steps, law, run_block, ready, plant_engine.session())
    return t, eta, nu, tau


def _planar(engine, n_steps, eta0, current, inputs, rows, law, mj):
    """The planar kernel's call ``step(n0, n1)``, bound to ``engine`` (its addresses
    and scratch), the run's ``inputs`` (t, E), recorded ``rows`` (eta, nu, tau), law
    and MuJoCo arrays."""
    ids = engine.ids
    in_current = engine.forces.vehicle == capi.PLANAR_CURRENT
    io = PlanarIO(library.mj_step_address(), capi.address(engine.model),
                  capi.address(engine.data), *map(int, ids.qpos), *map(int, ids.dof),
                  *map(int, ids.actuators),
                  FREE_DISTURBANCE.start if in_current else DISTURBANCE.start,
                  FREE_CURRENT.start if in_current else -1, int(current is not None))
    C = (np.zeros((1, 2)) if current is None else np.ascontiguousarray(current, dtype=float))
    t, E = inputs
    return bind(run_planar_steps, t, E, C, *rows, np.empty(6), *law.laws(), io, mj)


def _free(engine, n_steps, eta0, current, inputs, rows, law, mj):
    """The free kernel's call ``step(n0, n1)``, bound as :func:`_planar`'s."""
    ids = engine.ids
    io = FreeIO(library.mj_step_address(), capi.address(engine.model),
                capi.address(engine.data), ids.qpos, ids.dof, *map(int, ids.actuators),
                FREE_DISTURBANCE.start, FREE_CURRENT.start)
    C = (np.zeros((max(n_steps, 1), 2)) if current is None
         else np.ascontiguousarray(current, dtype=float))
    s, xp = np.zeros(12), np.empty(6)
    s[5] = eta0[5]  # the initial heading
    t, E = inputs
    return bind(run_free_steps, t, E, C, *rows, s, xp, *law.laws(), io, mj)


FAMILIES = {"planar": _planar, "free": _free}  # the kernel of each dynamics family
