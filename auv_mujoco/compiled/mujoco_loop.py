"""Compiled closed loop on the MuJoCo engine: measure, control and ``mj_step`` in numba.

One kernel call runs up to one GL block of ``simulate._run_loop`` on
:class:`~auv_mujoco.engines.MujocoEngine` without entering Python: it reads MuJoCo's
state through numpy views of ``mjData`` (``eta = qpos``, ``nu = R(psi)^T qvel``, as
``MujocoEngine.state``), computes tau with the laws of :mod:`~auv_mujoco.compiled.kernels`
(``sliding_tau`` / ``pd_tau`` / ``yaw_and_limits``), writes ``data.ctrl`` and the held
disturbance E of the passive terms (``PassiveForces.coefficients``), and calls libmujoco's
own C ``mj_step(const mjModel*, mjData*)`` through its address (the very function the
bindings' ``mujoco.mj_step`` wraps, so the plant is bit for bit the pure loop's).

Around the whole run the engine's ``session()`` registers the vehicle with the compiled
``mjcb_passive`` of :mod:`~auv_mujoco.mujoco.capi` (released on any exception,
KeyboardInterrupt included);
between kernel calls Python commits FastGL's block updates, as in
:mod:`~auv_mujoco.compiled.loop`.

Safety checks are the engine's own. After every step the kernel stops at the first
non-zero MuJoCo warning counter (``data.warning.number``: MuJoCo ignores a bad ctrl and
resets mjData on a bad qpos/qvel/qacc, with a warning only), and Python re-raises it
through ``MujocoEngine.check_step`` with the step's start time, so the
:class:`~auv_mujoco.DivergenceError` is the pure loop's. The kernel keeps MuJoCo's clock
as MuJoCo does (``time + timestep`` per step, exactly), and every block ends with
``check_step`` and a check that ``data.time`` is that clock (no silent reset).
Failed state/tau checks are re-raised by ``check_state`` / ``check_tau`` as in
:mod:`~auv_mujoco.compiled.loop`.

Not covered (``registry.unsupported_reason``): ``passive="python"`` (a Python callback per
RK4 stage is the cost this loop removes). A MuJoCo *error* (not a warning) inside the
kernel's ``mj_step`` would end the process, since no Python frame can catch it there;
this model's ``mj_step`` has none to raise (fixed-size model, no contacts).

The kernel is cached on disk; it inlines ``kernels.py``, so a hash of that file is part
of the cache key (numba itself only watches the file that defines a function).
"""

from __future__ import annotations

import hashlib
import math
from pathlib import Path

import numpy as np
from numba import njit

from auv_mujoco.compiled import kernels as K
from auv_mujoco.compiled.loop import (
    _gains_array,
    _gl_arrays,
    _operators,
    _options_array,
    _raise_failed_check,
    run_blocks,
    vehicle_array,
)
from auv_mujoco.compiled.registry import REFERENCES
from auv_mujoco.mujoco import capi
from auv_mujoco.mujoco.hydrodynamics import DISTURBANCE
from auv_mujoco.scenario import Scenario

__all__ = ["STATUS_MUJOCO", "run_loop", "run_mujoco_steps"]

# Integer layout "io": the C function, the structs, and where the vehicle lives in them.
(IO_STEP, IO_MODEL, IO_DATA, IO_QX, IO_QY, IO_QYAW, IO_DX, IO_DY, IO_DYAW, IO_AX, IO_AY,
 IO_AN, IO_E) = range(13)
IO_SIZE = 13
# MuJoCo's clock [s]: time before the latest step, time now, timestep.
CLOCK_PREV, CLOCK_NOW, CLOCK_H = range(3)
STATUS_MUJOCO = 3  # after kernels.STATUS_OK / STATE / TAU: MuJoCo raised a warning


_call_mj_step = capi.c_call()  # ((void (*)(mjModel*, mjData*)) io[IO_STEP])(model, data)


@njit(cache=True, inline="always")
def _read_state(io, qpos, qvel, x):
    """x = (eta, nu): qpos, and R2(psi)^T qvel in the body frame (``MujocoEngine.state``)."""
    psi = qpos[io[IO_QYAW]]
    w_x, w_y = qvel[io[IO_DX]], qvel[io[IO_DY]]
    c, s = math.cos(psi), math.sin(psi)
    x[0], x[1], x[2] = qpos[io[IO_QX]], qpos[io[IO_QY]], psi
    x[3], x[4], x[5] = c * w_x + s * w_y, -s * w_x + c * w_y, qvel[io[IO_DYAW]]


@njit(cache=True, inline="always")
def _warned(warnings):
    """Any MuJoCo warning counter non-zero (``data.warning.number``)."""
    for i in range(warnings.shape[0]):
        if warnings[i] != 0:
            return True
    return False


def _kernels_key() -> int:
    """63 bits of kernels.py's SHA-256: enters the kernel's cache key as a closure value."""
    digest = hashlib.sha256(Path(K.__file__).read_bytes()).digest()
    return int.from_bytes(digest[:8], "little") >> 1


def _build(kernels_key: int):
    """The kernel, closing over ``kernels_key`` (numba hashes closure values into the
    cache index key, so an edit of kernels.py recompiles it instead of reusing it)."""

    @njit(cache=True)
    def run_mujoco_steps(n0, n1, t, E, eta, nu, tau, x, mem, Pn, G, opts, RP,
                         xs1, acc1, w1, xs2, acc2, w2, io, qpos, qvel, ctrl, coef,
                         warnings, clock):
        """Steps n0 .. n1-1: read, record, check, control, ``mj_step`` (in place).

        Returns ``(status, n)``: ``STATUS_OK`` and n1, or the failed check
        (``kernels.STATUS_STATE`` / ``STATUS_TAU``, or ``STATUS_MUJOCO`` after step n).
        """
        if kernels_key < 0:  # never: makes the key a closure value of this function
            return -1, n0
        n_steps = t.shape[0] - 1
        for n in range(n0, n1):
            _read_state(io, qpos, qvel, x)
            for i in range(3):
                eta[n, i] = x[i]
                nu[n, i] = x[3 + i]
            if not K._state_ok(x, G[K.G_POS_LIM], G[K.G_VEL_LIM]):
                return K.STATUS_STATE, n
            if opts[K.O_LAW] == K.LAW_PD:
                tX, tY = K.pd_tau(t[n], x, G, opts, RP)
            else:
                tX, tY = K.sliding_tau(n, t[n], x, Pn, G, opts, RP, mem, xs1, acc1, w1,
                                       xs2, acc2, w2)
            tX, tY, tN = K.yaw_and_limits(G, opts, x, tX, tY)
            tau[n, 0], tau[n, 1], tau[n, 2] = tX, tY, tN
            if not (math.isfinite(tX) and math.isfinite(tY) and math.isfinite(tN)):
                return K.STATUS_TAU, n
            if n < n_steps:
                ctrl[io[IO_AX]], ctrl[io[IO_AY]], ctrl[io[IO_AN]] = tX, tY, tN
                e = io[IO_E]
                coef[e], coef[e + 1], coef[e + 2] = E[n, 0], E[n, 1], E[n, 2]
                clock[CLOCK_PREV] = clock[CLOCK_NOW]
                _call_mj_step(io[IO_STEP], io[IO_MODEL], io[IO_DATA])
                clock[CLOCK_NOW] = clock[CLOCK_PREV] + clock[CLOCK_H]
                if _warned(warnings):
                    return STATUS_MUJOCO, n
        return K.STATUS_OK, n1

    return run_mujoco_steps


run_mujoco_steps = _build(_kernels_key())


def _io_array(engine) -> np.ndarray:
    ids = engine.ids
    return np.array([capi.mj_step_address(), capi.address(engine.model),
                     capi.address(engine.data),
                     *ids.qpos, *ids.dof, *ids.actuators, DISTURBANCE.start], dtype=np.int64)


def _check_block(engine, clock, stepped: bool) -> None:
    """The engine's post-step check for a block's last step, and MuJoCo's clock intact."""
    if not stepped:
        return
    engine.check_step(float(clock[CLOCK_PREV]))
    if engine.data.time != clock[CLOCK_NOW]:
        raise RuntimeError(f"MuJoCo's time {engine.data.time!r} is not the compiled loop's "
                           f"{float(clock[CLOCK_NOW])!r}: mjData was reset without a warning")


def run_loop(ctrl, plant_engine, scenario: Scenario, E: np.ndarray):
    """``simulate._run_loop`` for a compiled law on the MuJoCo engine."""
    n_steps = scenario.n_steps
    t = np.arange(n_steps + 1) * scenario.dt
    eta, nu, tau = (np.empty((n_steps + 1, 3)) for _ in range(3))
    gls = _operators(ctrl, n_steps + 1)
    law = (vehicle_array(ctrl.params), _gains_array(ctrl, scenario, gls),
           _options_array(ctrl, gls),
           np.array(REFERENCES[type(ctrl.reference)][1](ctrl.reference), dtype=float))
    x = np.empty(6)
    mem = np.zeros(K.MEMORY_SIZE)
    mem[K.MEM_PEND_N] = -1.0
    E = np.ascontiguousarray(E, dtype=float)
    operators = _gl_arrays(gls)
    block = gls[0].block if gls else n_steps + 1
    plant_engine.reset(np.asarray(scenario.eta0), np.asarray(scenario.nu0))
    data = plant_engine.data
    clock = np.array([data.time, data.time, plant_engine.model.opt.timestep])
    mujoco_arrays = (_io_array(plant_engine), data.qpos, data.qvel, data.ctrl,
                     plant_engine.forces.coefficients, data.warning.number, clock)

    def run_block(n, stop):
        status, bad = run_mujoco_steps(n, stop, t, E, eta, nu, tau, x, mem, *law,
                                       *operators, *mujoco_arrays)
        if status == STATUS_MUJOCO:
            plant_engine.check_step(float(clock[CLOCK_PREV]))
            raise RuntimeError(f"compiled loop flagged MuJoCo at step {bad} but "
                               "the engine's check passed")
        if status != K.STATUS_OK:
            _raise_failed_check(status, bad, scenario, t, eta, nu, tau)
        _check_block(plant_engine, clock, min(stop, n_steps) > n)

    with plant_engine.session():
        run_blocks(n_steps, block, gls, run_block)
    return t, eta, nu, tau
