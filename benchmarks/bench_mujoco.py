"""MuJoCo engine throughput against a raw ``mj_step`` loop on the same model.

Target: the closed loop's MuJoCo stepping at >= 0.7x the steps/s of a raw
``mujoco.mj_step`` loop on the same compiled model and integrator (RK4, dt = 1 ms,
table1 mode). Rows, all measured in this one run, interleaved over ``--repeat`` rounds
(the best round of each is kept; the machine may be shared, so only ratios within this
run mean anything):

* ``raw mj_step``: ``for n: mj_step(model, data)`` on the engine's own model, no
  callback (native terms only): the baseline.
* ``mj_step nstep in C``: ``mj_step(model, data, nstep=N)``, the same steps with no
  Python between them, without and with the compiled ``mjcb_passive`` installed: the
  floor for any closed loop on this model (context, not the target's baseline).
* ``engine loop``: what the closed loop asks of the engine each step:
  ``state()`` then ``step(tau_n, E_n)`` (ctrl, held E, ``mj_step``) inside the engine's
  ``session()`` (the compiled mjcb_passive installed once), with a precomputed tau
  sequence.
* ``engine loop, python callback``: the same with ``passive="python"``.
* ``engine steps alone``: the compiled-callback engine loop outside a session: each
  ``step`` registers the vehicle with MuJoCo's process-wide callback and warning handler
  and releases them (what stepping an engine by hand costs).
* ``simulate(hybrid, compiled)``: the whole closed loop, control law included, in the
  compiled MuJoCo loop (``auv_mujoco/compiled/mujoco_loop.py``: one numba kernel call per GL
  block calls libmujoco's ``mj_step`` itself), as ``simulate`` runs it by default. Its
  ratio to ``raw mj_step`` is the target (>= 0.7); it includes the
  compiled ``mjcb_passive`` the raw loop does without.
* ``simulate(hybrid, pure)``: the same closed loop with ``compiled=False`` (pure-Python
  FSMC + GL history per step), for context; the law dominates its cost.
* ``raw mj_step, 6-DOF`` and ``simulate(hybrid, compiled), 6-DOF``: the same target for
  the vehicle free in six degrees of freedom (``models/scene6.xml``, ``dof=6``; the
  free-family kernel of ``auv_mujoco/compiled/mujoco_loop.py``, attitude regulator
  included).
* ``628 s hybrid, analytic``: the paper's whole period (628,000 steps at 1 ms, exact
  full-memory GL) through ``simulate("hybrid")`` on the analytic engine, as a fraction
  of the time of 628,000 ``raw mj_step`` of the planar model at this run's rate
  (``--no-period`` leaves it out).

``--cpu`` times this process's CPU time (``time.process_time``) instead of wall time, and
the closed loops by their marginal cost (runs of N and 2N steps): on a machine shared
with other work, wall times swing by tens of percent between rounds, CPU times far less.

    python benchmarks/bench_mujoco.py [--steps 20000] [--repeat 3] [--no-period]
"""

from __future__ import annotations

import argparse
import contextlib
import os
import time

import mujoco
import numpy as np

from auv_mujoco import AUVParams, simulate
from auv_mujoco.engines import MujocoEngine, make_engine
from auv_mujoco.noise import disturbance_sequence

DT = 1e-3
CLOCK = time.perf_counter  # time.process_time with --cpu


def raw_loop(steps: int, vehicle: str = "planar") -> float:
    """Seconds per step of raw mj_step calls on the engine's model (no callback)."""
    engine = make_engine("mujoco", AUVParams(), DT, vehicle=vehicle)
    model, data = engine.model, engine.data
    data.ctrl[:3] = (10.0, 5.0, 1.0)
    start = CLOCK()
    for _ in range(steps):
        mujoco.mj_step(model, data)
    return (CLOCK() - start) / steps


def c_loop(steps: int, callback: bool) -> float:
    """Seconds per step of one mj_step(..., nstep=steps) call (the loop in C)."""
    engine = MujocoEngine(AUVParams(), DT)
    engine.reset(np.zeros(3), np.zeros(3))
    engine.data.ctrl[:] = (10.0, 5.0, 1.0)
    with engine.forces.installed() if callback else contextlib.nullcontext():
        start = CLOCK()
        mujoco.mj_step(engine.model, engine.data, nstep=steps)
        return (CLOCK() - start) / steps


def engine_loop(steps: int, passive: str, session: bool = True) -> float:
    """Seconds per step of state() + step(tau, E), as the closed loop calls them: inside
    the engine's session (``simulate`` opens one per run), or step by step alone (each
    step then registers the vehicle with the process-wide callback itself)."""
    engine = MujocoEngine(AUVParams(), DT, passive=passive)
    t = np.arange(steps) * DT
    tau = np.column_stack([50 * np.sin(0.5 * t), 30 * np.cos(0.3 * t), 5 * np.sin(0.7 * t)])
    E = disturbance_sequence(steps, 0.1, 0)
    engine.reset(np.zeros(3), np.zeros(3))
    with engine.session() if session else contextlib.nullcontext():
        start = CLOCK()
        for n in range(steps):
            engine.state()
            engine.step(tau[n], E[n])
        return (CLOCK() - start) / steps


def closed_loop(steps: int, compiled: bool, dof: int = 3) -> float:
    """Seconds per step of simulate("hybrid", "mujoco"): its own loop timer (wall_s), or
    with ``--cpu`` the marginal CPU time per step of runs of ``steps`` and 2 ``steps``
    (what a run costs beyond its setup)."""
    if not compiled:
        steps = max(steps // 4, 1000)  # the pure-Python law is slow: a shorter run

    def run(n: int) -> float:
        start = CLOCK()
        result = simulate("hybrid", "mujoco", duration=n * DT, dt=DT, compiled=compiled,
                          dof=dof)
        return CLOCK() - start if CLOCK is time.process_time else result.metadata["wall_s"]

    if CLOCK is time.process_time:
        return (run(2 * steps) - run(steps)) / steps
    return run(steps) / steps


PERIOD_STEPS = 628_000


def period_run(_steps: int) -> float:
    """Seconds per step of the whole simulate("hybrid") over 628 s (analytic engine)."""
    start = CLOCK()
    simulate("hybrid", duration=PERIOD_STEPS * DT, dt=DT)
    return (CLOCK() - start) / PERIOD_STEPS


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--steps", type=int, default=20000, help="steps per timed loop")
    p.add_argument("--repeat", type=int, default=3, help="interleaved rounds (best kept)")
    p.add_argument("--no-period", action="store_true", help="leave the 628 s run out")
    p.add_argument("--cpu", action="store_true",
                   help="time this process's CPU time instead of wall time (a shared "
                        "machine: other processes then count less)")
    args = p.parse_args()
    if args.cpu:
        global CLOCK
        CLOCK = time.process_time
    rows = {"raw mj_step": raw_loop,
            "mj_step nstep in C": lambda n: c_loop(n, False),
            "mj_step nstep in C + callback": lambda n: c_loop(n, True),
            "engine loop (compiled callback)": lambda n: engine_loop(n, "compiled"),
            "engine loop (python callback)": lambda n: engine_loop(n, "python"),
            "engine steps alone (no session)": lambda n: engine_loop(n, "compiled", False),
            "simulate(hybrid, compiled)": lambda n: closed_loop(n, True),
            "simulate(hybrid, pure)": lambda n: closed_loop(n, False),
            "raw mj_step, 6-DOF": lambda n: raw_loop(n, "free"),
            "simulate(hybrid, compiled), 6-DOF": lambda n: closed_loop(n, True, 6)}
    if not args.no_period:
        rows["628 s hybrid, analytic"] = period_run
    engine_loop(100, "compiled")  # compile the callback outside the timings
    closed_loop(100, True)  # load (or compile) the cached loop kernels outside the timings
    closed_loop(100, True, 6)
    best = {name: np.inf for name in rows}
    for _ in range(args.repeat):
        for name, run in rows.items():
            best[name] = min(best[name], run(args.steps))
    base = 1.0 / best["raw mj_step"]
    print(f"MuJoCo {mujoco.__version__}, RK4, dt={DT:g} s, {args.steps} steps per loop, "
          f"best of {args.repeat}, {'CPU' if args.cpu else 'wall'} time; cores "
          f"{os.cpu_count()}, load {os.getloadavg()[0]:.2f}")
    print(f"{'loop':34s} {'steps/s':>10s} {'us/step':>8s} {'ratio':>6s}")
    for name, seconds in best.items():
        rate = 1.0 / seconds
        print(f"{name:34s} {rate:10.0f} {1e6 / rate:8.2f} {rate / base:6.3f}")
    ratio = best["raw mj_step"] / best["simulate(hybrid, compiled)"]
    print(f"compiled closed loop / raw mj_step = {ratio:.3f} (target >= 0.7: "
          f"{'met' if ratio >= 0.7 else 'NOT met'}); compiled / pure closed loop = "
          f"{best['simulate(hybrid, pure)'] / best['simulate(hybrid, compiled)']:.1f}x")
    ratio6 = best["raw mj_step, 6-DOF"] / best["simulate(hybrid, compiled), 6-DOF"]
    print(f"6-DOF compiled closed loop / raw mj_step of the 6-DOF model = {ratio6:.3f} "
          f"(target >= 0.7: {'met' if ratio6 >= 0.7 else 'NOT met'})")
    if not args.no_period:
        wall, raw = (best[name] * PERIOD_STEPS for name in ("628 s hybrid, analytic",
                                                             "raw mj_step"))
        print(f"628 s hybrid on the analytic engine: {wall:.3f} s = {wall / raw:.3f} of "
              f"{PERIOD_STEPS} raw mj_step of the planar model ({raw:.2f} s)")


if __name__ == "__main__":
    main()
