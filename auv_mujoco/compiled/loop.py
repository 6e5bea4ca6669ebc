"""Driver of the compiled closed loop: pack the model, run kernels, update GL blocks.

The kernel :func:`~auv_mujoco.compiled.kernels.run_steps` runs up to one GL block
(``FastGL.block`` steps) at a time; between calls numpy does the block's FFT updates
(:meth:`FastGL.commit`). Failed checks are re-raised by the pure loop's own
``check_state`` / ``check_tau`` on the recorded row, so messages are identical.
"""

from __future__ import annotations

import gc

import numpy as np

from auv_mujoco.checks import check_state, check_tau
from auv_mujoco.compiled import kernels as K
from auv_mujoco.compiled.registry import LAWS, REFERENCES
from auv_mujoco.fractional.fast import FastGL
from auv_mujoco.scenario import Scenario

__all__ = ["run_blocks", "run_loop"]

LAW_CODES = {"pd": K.LAW_PD, "sliding": K.LAW_SLIDING}
REFERENCE_CODES = {"sine": K.REF_SINE, "circle": K.REF_CIRCLE}
SURFACE_CODES = {"rl": K.SURFACE_RL, "caputo": K.SURFACE_CAPUTO}
EQUIVALENT_CODES = {"discrete": K.EQ_DISCRETE, "continuous": K.EQ_CONTINUOUS,
                    "paper": K.EQ_PAPER}
YAW_CODES = {"free": K.YAW_FREE, "hold": K.YAW_HOLD}
SWITCHING_CODES = {"sign": K.SWITCH_SIGN, "sat": K.SWITCH_SAT}


def vehicle_array(params) -> np.ndarray:
    """(m_u, m_v, m_r, linear damping (3), quadratic damping (3)) of ``AUVParams``."""
    return np.array([params.m_u, params.m_v, params.m_r, *params.linear_damping,
                     *params.quadratic_damping], dtype=float)


def _operators(ctrl, total: int) -> list[FastGL]:
    """The law's fractional operators: D^mu e, and D^(mu-1) e for the paper's Eq. 13."""
    if LAWS[type(ctrl)] != "sliding":
        return []
    g = ctrl.gains
    orders = [g.mu] + ([g.mu - 1.0] if g.equivalent == "paper" else [])
    return [FastGL(mu, ctrl.dt, dim=2, capacity=total, window=g.memory_window)
            for mu in orders]


def _gains_array(ctrl, scenario: Scenario, gls: list[FastGL]) -> np.ndarray:
    g = ctrl.gains
    G = np.zeros(K.GAINS_SIZE)
    G[K.G_DT], G[K.G_ALPHA], G[K.G_MU] = ctrl.dt, g.alpha, g.mu
    G[K.G_KS_X], G[K.G_KS_Y] = g.K_s
    G[K.G_K1_X], G[K.G_K1_Y] = g.K1
    G[K.G_K2_X], G[K.G_K2_Y] = g.K2
    G[K.G_K3_X], G[K.G_K3_Y] = g.K3
    G[K.G_YAW_KP], G[K.G_YAW_KD], G[K.G_PHI] = g.yaw_kp, g.yaw_kd, g.boundary_layer
    if g.saturation is not None:
        G[K.G_SAT_X], G[K.G_SAT_Y], G[K.G_SAT_N] = g.saturation
    G[K.G_H_MU] = ctrl.dt ** (-g.mu)  # as FSMCController
    for index, gl in zip((K.G_SCALE1, K.G_SCALE2), gls, strict=False):
        G[index] = gl.scale
    G[K.G_HYBRID] = getattr(ctrl, "hybrid", 0.0)
    G[K.G_POS_LIM], G[K.G_VEL_LIM] = scenario.position_limit, scenario.velocity_limit
    return G


def _options_array(ctrl, gls: list[FastGL]) -> np.ndarray:
    g = ctrl.gains
    opts = np.zeros(K.OPTIONS_SIZE, dtype=np.int64)
    opts[K.O_LAW] = LAW_CODES[LAWS[type(ctrl)]]
    opts[K.O_SURFACE] = SURFACE_CODES[g.surface]
    opts[K.O_EQUIV] = EQUIVALENT_CODES[g.equivalent]
    opts[K.O_YAW] = YAW_CODES[g.yaw]
    opts[K.O_SWITCH] = SWITCHING_CODES[g.switching]
    opts[K.O_SATURATE] = g.saturation is not None
    opts[K.O_REF] = REFERENCE_CODES[REFERENCES[type(ctrl.reference)][0]]
    for index, gl in zip((K.O_HEAD1, K.O_HEAD2), gls, strict=False):
        opts[index] = gl.head
    return opts


def _gl_arrays(gls: list[FastGL]) -> tuple[np.ndarray, ...]:
    """(samples, accumulator, head weights) of two operators; unused ones are dummies."""
    arrays = []
    for i in range(2):
        if i < len(gls):
            arrays += [gls[i].samples, gls[i].accumulator, gls[i].head_weights]
        else:
            arrays += [np.zeros((2, 1)), np.zeros((2, 1)), np.zeros(1)]
    return tuple(arrays)


def _raise_failed_check(status, n, scenario, t, eta, nu, tau):
    if status == K.STATUS_STATE:
        check_state(scenario, n, t[n], eta[n], nu[n])
    else:
        check_tau(n, t[n], tau[n])
    raise RuntimeError(f"compiled loop flagged step {n} but the pure check passed")


def run_loop(ctrl, plant_engine, scenario: Scenario, E: np.ndarray):
    """``simulate._run_loop`` for a compiled law on the analytic engine."""
    n_steps = scenario.n_steps
    t = np.arange(n_steps + 1) * scenario.dt
    eta, nu, tau = (np.empty((n_steps + 1, 3)) for _ in range(3))
    gls = _operators(ctrl, n_steps + 1)
    model = (vehicle_array(plant_engine.params), vehicle_array(ctrl.params),
             _gains_array(ctrl, scenario, gls), _options_array(ctrl, gls),
             np.array(REFERENCES[type(ctrl.reference)][1](ctrl.reference), dtype=float))
    x = np.concatenate([np.asarray(scenario.eta0, float), np.asarray(scenario.nu0, float)])
    mem = np.zeros(K.MEMORY_SIZE)
    mem[K.MEM_PEND_N] = -1.0
    E = np.ascontiguousarray(E, dtype=float)
    operators = _gl_arrays(gls)
    block = gls[0].block if gls else n_steps + 1

    def run_block(n, stop):
        status, bad = K.run_steps(n, stop, t, E, eta, nu, tau, x, mem, *model, *operators)
        if status != K.STATUS_OK:
            _raise_failed_check(status, bad, scenario, t, eta, nu, tau)

    run_blocks(n_steps, block, gls, run_block)
    return t, eta, nu, tau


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
