"""Which runs a study consists of, from the command line's choices."""

from __future__ import annotations

from collections.abc import Sequence

from auv_mujoco.controllers import CONTROLLERS
from auv_mujoco.errors import ConfigError
from auv_mujoco.memory import available_memory, format_bytes
from auv_mujoco.studies.six_dof import CASES as SIX_DOF_CASES
from auv_mujoco.studies.six_dof import SIX_DOF_CONTROLLERS
from auv_mujoco.study import RunSpec

__all__ = ["NOISE_CONTROLLERS", "available_memory", "check_memory", "estimated_cost",
           "estimated_peak_bytes", "plan_study"]

NOISE_CONTROLLERS = ("fsmc", "hybrid")  # the paper's Fig. 7 compares these two
# Relative cost of a run (for scheduling the longest first), per engine label.
_ENGINE_COST = {"analytic": 1.0, "mujoco": 3.0, "mujoco-fluid": 3.0}  # measured, compiled loops
_CONTROLLER_COST = {"pd": 0.3}
_SIX_DOF_COST = 1.4  # a 6-DOF run against its planar run (MuJoCo, compiled loops)


def plan_study(controllers: Sequence[str], engines: Sequence[str], *, noise: float,
               noise_run: float = 10.0, fluid: Sequence[str] | None = None,
               sat: bool = True, dof: int | None = None,
               six_dof: Sequence[str] = SIX_DOF_CONTROLLERS) -> list[RunSpec]:
    """The runs of a study, in report order.

    The planar study (``dof`` None or 3):

    - ``paper``: every controller on every engine at the paper's ``noise`` sigma;
    - ``fluid`` controllers also on MuJoCo with ``hydrodynamics="fluid"`` (None: the
      hybrid, when ``engines`` includes ``"mujoco"``);
    - the noise run, when ``noise_run > 0``: FSMC and hybrid (those selected) at
      sigma = ``noise_run`` and at sigma = 0, on the analytic engine if selected;
    - with ``sat``, the hybrid with ``switching="sat"`` (boundary layer) at ``noise``.

    The 6-DOF study (``dof`` 6, or None when ``engines`` has MuJoCo): each ``six_dof``
    controller in every case of :data:`auv_mujoco.studies.six_dof.CASES`, on MuJoCo if
    ``engines`` has it (else the first engine), after the planar run it is compared
    with (the ``paper`` run, added if the planar study does not have it, or the planar
    run in the same current).
    """
    specs: list[RunSpec] = []
    if dof in (None, 3):
        specs += _planar_specs(controllers, engines, noise=noise, noise_run=noise_run,
                               fluid=fluid, sat=sat)
    if six_dof and (dof == 6 or (dof is None and "mujoco" in engines)):
        engine6 = "mujoco" if "mujoco" in engines else engines[0]
        for c in six_dof:
            for case in SIX_DOF_CASES:
                planar = RunSpec(c, engine6, noise, case.reference, case.reference_options)
                if planar not in specs:
                    specs.append(planar)
        specs += [RunSpec(c, engine6, noise, case.role, case.spec_options())
                  for c in six_dof for case in SIX_DOF_CASES]
    return specs


def _planar_specs(controllers, engines, *, noise, noise_run, fluid, sat) -> list[RunSpec]:
    specs = [RunSpec(c, e, noise, "paper") for e in engines for c in controllers]
    if fluid is None:
        fluid = ("hybrid",) if "mujoco" in engines and "hybrid" in controllers else ()
    fluid_opts = (("hydrodynamics", "fluid"),)
    specs += [RunSpec(c, "mujoco", noise, "paper", fluid_opts) for c in fluid]
    side = "analytic" if "analytic" in engines else engines[0]
    if noise_run > 0:
        for c in (c for c in NOISE_CONTROLLERS if c in controllers):
            specs += [RunSpec(c, side, 0.0, "noise-free"),
                      RunSpec(c, side, noise_run, "noise")]
    if sat and "hybrid" in controllers:
        specs.append(RunSpec("hybrid", side, noise, "boundary-layer", (("switching", "sat"),)))
    return specs


def estimated_cost(spec: RunSpec) -> float:
    """A relative cost, to start the longest runs first."""
    six = _SIX_DOF_COST if _is_6dof(spec) else 1.0
    return (_ENGINE_COST.get(spec.engine_label, 10.0) * _CONTROLLER_COST.get(spec.controller, 1.0)
            * six)


# Peak memory of a job (resident set of the main process and its simulation processes),
# calibrated on measured runs (Linux, Python 3.11, numba-compiled loops, MuJoCo 4.0.1):
# - one run of 2e5 and 1e6 steps, alone in a fresh process (ru_maxrss above that of a
#   1 s run): pd 235 B/step; fsmc/hybrid 246-409 B/step on analytic, mujoco and mujoco
#   fluid; hybrid with equivalent="paper" (two GL operators) 317-431 B/step;
# - FastGL alone, 4e5 samples of dim 2: 171 B/step (samples, accumulator, block spectra;
#   a memory window does not shrink it: every sample is stored);
# - the default study (12 runs) on 1 process: 235 MiB at 1 s, 390 MiB at 100 s, 729 MiB
#   at 300 s (735 MiB with figures), i.e. ~110 B/step held per finished run (its Result
#   arrays: t, eta, nu, eta_d, tau) on top of the run in progress;
# - the same on 2 processes (peak of the summed RSS of the process tree, sampled every
#   20 ms): 588 MiB at 1 s, 811 MiB at 100 s, 1243 MiB at 300 s.
# The model below gives 242 / 405 / 735 MiB and 642 / 844 / 1252 MiB for those jobs;
# for 4 runs of hybrid on analytic, 1e6 steps each, 2 processes: 1842 MiB (measured 1509).
MAIN_PROCESS_BYTES = 240 * 2**20  # imports, compiled loops, MuJoCo model
WORKER_PROCESS_BYTES = 200 * 2**20  # each simulation process before its first run
RUN_BYTES_PER_STEP = 240  # a run being simulated and saved (Result, disturbance, CSV)
GL_BYTES_PER_STEP = 170  # each fractional operator's history, per run in progress
HELD_BYTES_PER_STEP = 110  # each finished run, kept for the figures, videos and report
# A 6-DOF run (hybrid on MuJoCo, 2e5 steps, saved, alone in a fresh process, MuJoCo
# 4.1.0): 569 B/step against the planar run's 381, so 190 B/step more while it runs;
# held, its Result has 21 floats a step (t, eta 6, nu 6, eta_d 3, tau 6) against 13.
SIX_DOF_RUN_BYTES_PER_STEP = 190
SIX_DOF_HELD_BYTES_PER_STEP = 170


def _gl_operators(spec: RunSpec, gains) -> int:
    """Fractional operators a run keeps a full history of: D^mu e for a sliding-mode
    law, plus D^(mu-1) e for its equivalent="paper" form."""
    cls = CONTROLLERS.lookup(spec.controller)
    if getattr(cls, "gl_operator", None) is None:
        return 0
    equivalent = dict(spec.options).get("equivalent", getattr(gains, "equivalent", None))
    return 2 if equivalent == "paper" else 1


def estimated_peak_bytes(specs: Sequence[RunSpec], n_steps: int, workers: int,
                         gains=None) -> int:
    """Peak resident memory [bytes] of simulating ``specs`` (``n_steps`` steps each) on
    ``workers`` processes, the main process holding every finished run."""
    parallel = workers > 1 and len(specs) > 1
    at_once = min(workers, len(specs)) if parallel else 1
    per_run = sorted((RUN_BYTES_PER_STEP + GL_BYTES_PER_STEP * _gl_operators(s, gains)
                      + SIX_DOF_RUN_BYTES_PER_STEP * _is_6dof(s) for s in specs), reverse=True)
    running = sum(per_run[:at_once])
    held = sum(SIX_DOF_HELD_BYTES_PER_STEP if _is_6dof(s) else HELD_BYTES_PER_STEP
               for s in specs)
    processes = MAIN_PROCESS_BYTES + (at_once * WORKER_PROCESS_BYTES if parallel else 0)
    return processes + n_steps * (running + held)


def _is_6dof(spec: RunSpec) -> bool:
    """Whether the run moves six degrees of freedom (the costs above were measured on
    the free vehicle against the planar one)."""
    return spec.vehicle.dof == 6


def check_memory(specs: Sequence[RunSpec], sim_kwargs: dict, n_steps: int, workers: int,
                 available: int | None = None) -> int:
    """The job's estimated peak memory [bytes]; a ConfigError naming ``--duration`` (and
    ``--dt``) if it exceeds the memory available (``available``, default
    :func:`available_memory`; unknown: not checked)."""
    need = estimated_peak_bytes(specs, n_steps, workers, sim_kwargs.get("gains"))
    room = available_memory() if available is None else available
    processes = min(workers, len(specs)) if workers > 1 and len(specs) > 1 else 1
    if room is not None and need > room:
        raise ConfigError(
            "--duration", sim_kwargs["duration"],
            f"a job that fits in memory: {len(specs)} runs of {n_steps} steps each "
            f"(--duration {sim_kwargs['duration']:g} s / --dt {sim_kwargs['dt']:g} s) on "
            f"{processes} process{'es' if processes > 1 else ''} need about "
            f"{format_bytes(need)}, and {format_bytes(room)} is available; shorten "
            "--duration, raise --dt, lower --workers or run fewer runs")
    return need
