"""One closed loop shared by every engine and controller: :func:`simulate`."""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable

import numpy as np

from auv_mujoco.actuation.dynamics import Actuation, check_actuators, check_faults, fault_dicts
from auv_mujoco.checks import STATE_NAMES, check_state, check_tau
from auv_mujoco.compiled import run_compiled, unsupported_reason
from auv_mujoco.controllers import CONTROLLERS, ControllerGains, make_controller
from auv_mujoco.controllers.six_dof import on_vehicle
from auv_mujoco.current import current_sequence
from auv_mujoco.engines import make_engine
from auv_mujoco.errors import ConfigError
from auv_mujoco.keywords import resolve, split_options
from auv_mujoco.memory import check_run_memory
from auv_mujoco.noise import disturbance_sequence
from auv_mujoco.params import AUVParams
from auv_mujoco.reference import make_reference
from auv_mujoco.result import Result
from auv_mujoco.runconfig import CALLABLE_PREFIX, RunConfig
from auv_mujoco.scenario import Scenario
from auv_mujoco.sensing import Sensing, check_sensors, sensed_key
from auv_mujoco.validation import closest_name
from auv_mujoco.vehicles import vehicle_of
from auv_mujoco.versions import versions

__all__ = ["STATE_NAMES", "check_state", "simulate", "split_options"]


def simulate(controller: str | Callable | RunConfig = "hybrid", engine: str = "analytic", *,
             duration: float = 100.0, dt: float = 1e-3, seed: int = 0,
             noise_std: float = 0.1, params: AUVParams | None = None,
             gains: ControllerGains | None = None, compiled: bool | None = None,
             actuators: str = "ideal", thruster_faults=None, sensors=None,
             **options) -> Result:
    """Run one closed loop and return its :class:`Result`.

    ``controller`` is a registered name (``"fsmc"``, ``"hybrid"``, ``"pd"``), any
    callable ``(t, eta, nu) -> tau`` (six values each with ``dof=6``), or a
    :class:`~auv_mujoco.runconfig.RunConfig`
    (alone: ``simulate(config)`` runs the run it describes). ``engine`` is
    ``"analytic"`` or ``"mujoco"``.
    ``params`` are the nominal vehicle the controller knows; the plant uses them
    scaled by ``plant_perturbation``. Other keyword ``options`` are routed by name:
    :class:`ControllerGains` fields (``equivalent="paper"``...), :class:`Scenario`
    fields (``reference``, ``plant_perturbation``, ``eta0``, ``dof``, ``thrust_offset``,
    ``current``...) and engine options
    (``hydrodynamics="fluid"``...). ``compiled``: None (auto: the numba loop of
    :mod:`auv_mujoco.compiled` when it supports the case), True (required) or False
    (the pure-numpy reference loop). ``actuators``: ``"ideal"`` (the controller's
    body-frame forces act as they are) or ``"thrusters"`` (they are allocated to the
    vehicle's thrusters, ``Vehicle.thrusters``, with their limits, dead band and lag;
    the pure-numpy loop; docs/thrusters.md); ``thruster_faults``: with thrusters, a list
    of ``{"thruster": index or name, "at": t [s], "efficiency": e in [0, 1]}``. Both are
    :class:`Scenario` fields (a run's configuration file, its RunConfig and a sweep's
    scenario hold them too).
    ``sensors``: None (the controller sees the exact state) or
    ``{name: {"std": ..., "rate": [Hz], "latency": [s]}}`` for ``"position"``,
    ``"heading"``, ``"attitude"``, ``"velocity"``, ``"angular_rate"``: the controller
    sees those parts of the state sampled, delayed, noisy and held (the pure-numpy
    loop; ``Result.measured``; docs/sensors.md).
    """
    if isinstance(controller, RunConfig):
        if actuators != "ideal" or thruster_faults is not None:
            options = {**options, "actuators": actuators, "thruster_faults": thruster_faults}
        if sensors is not None:  # not a RunConfig field: with_options cannot add them
            raise ConfigError("sensors", "given with a RunConfig",
                              "None with a RunConfig (sensors are not part of one: run "
                              "simulate(config.controller, config.engine, "
                              "**config.simulate_kwargs(), sensors=...))")
        return _simulate_config(controller, engine, compiled, duration, dt, seed, noise_std,
                                params, gains, options)
    actuators = check_actuators(actuators)
    if actuators == "ideal" and thruster_faults is not None and (
            not isinstance(thruster_faults, (list, tuple)) or len(thruster_faults)):
        raise ConfigError("thruster_faults", thruster_faults,
                          'None unless actuators="thrusters" (ideal forces have no thrusters)')
    if actuators != "ideal":  # Scenario fields (checked there, with the vehicle's layout)
        options = {**options, "actuators": actuators}
        if thruster_faults is not None:
            options["thruster_faults"] = thruster_faults
    scenario, params, gains, e_opts = resolve(engine, duration=duration, dt=dt, seed=seed,
                                              noise_std=noise_std, params=params, gains=gains,
                                              **options)
    if isinstance(controller, str):
        if controller not in CONTROLLERS:
            close = closest_name(controller, CONTROLLERS)
            raise ConfigError("controller", controller, "a callable (t, eta, nu) -> tau or "
                              "one of " + ", ".join(map(repr, sorted(CONTROLLERS)))
                              + (f"; did you mean {close!r}?" if close else ""))
        name = controller
        run_name = controller
    elif callable(controller):
        name = getattr(controller, "__name__", type(controller).__name__)
        run_name = CALLABLE_PREFIX + str(name)
    else:
        raise ConfigError("controller", controller,
                          "a callable (t, eta, nu) -> tau or one of "
                          + ", ".join(map(repr, sorted(CONTROLLERS))))
    # The run's canonical description, checked before anything is built: names, types
    # and the option table (an option without effect on this run is refused).
    sensor_specs = check_sensors(sensors, vehicle_of(scenario), scenario.dt,
                                 scenario.duration)
    run = _run_config(run_name, engine, scenario, params, gains, e_opts, sensor_specs)
    layout = vehicle_of(scenario).thrusters if scenario.actuators == "thrusters" else None
    faults = (check_faults(fault_dicts(scenario.thruster_faults), layout, scenario.duration)
              if layout is not None else ())
    check_run_memory(scenario)
    plant = params.perturbed(dict(scenario.plant_perturbation))
    reference = make_reference(scenario.reference)
    n_steps = scenario.n_steps
    if isinstance(controller, str):
        ctrl = on_vehicle(make_controller(controller, params, gains, reference, scenario.dt,
                                          capacity=n_steps + 2), vehicle_of(scenario))
    else:
        ctrl = controller
    plant_engine = make_engine(engine, plant, scenario.dt, vehicle=vehicle_of(scenario),
                               thrust_offset=scenario.thrust_offset,
                               current=scenario.current is not None, thrusters=layout,
                               **e_opts)
    actuation = None if layout is None else Actuation(
        layout, vehicle_of(scenario).slots, scenario.dt, n_steps + 1, faults)
    sensing = (Sensing(sensor_specs, vehicle_of(scenario), n_steps + 1, scenario.seed)
               if sensor_specs else None)
    E = disturbance_sequence(n_steps, scenario.noise_std, scenario.seed)
    C = current_sequence(scenario.current, n_steps, scenario.dt, scenario.seed)

    loop = _choose_loop(compiled, ctrl if isinstance(controller, str) else None, plant_engine,
                        C, sensing)
    clock = _Clock()
    # Only the options a run uses reach the loop (the compiled loop takes neither).
    extras = {k: v for k, v in (("actuation", actuation), ("sensing", sensing))
              if v is not None}
    with plant_engine.session():
        t, eta, nu, tau = loop(ctrl, plant_engine, scenario, E, ready=clock.start,
                               current=C, **extras)
    clock.stop()

    metadata = {
        "controller": name, "engine": engine, "engine_info": plant_engine.metadata(),
        "scenario": dataclasses.asdict(scenario), "params": params.as_dict(),
        "plant_params": plant.as_dict(), "gains": dataclasses.asdict(gains),
        "engine_options": {k: repr(v) for k, v in sorted(e_opts.items())},
    }
    metadata["run"] = _json_run(run)
    metadata["config_hash"] = run.run_key()
    records = {}
    if actuation is not None:
        metadata["actuators"] = actuation.metadata()
        records = dict(thrust=actuation.thrust, thrust_command=actuation.commanded,
                       unmet=actuation.unmet)
    if sensing is not None:
        metadata["sensors"] = sensing.metadata()
        metadata["run"]["sensing"] = sensing.metadata()
        metadata["config_hash"] = sensed_key(metadata["config_hash"], sensing.metadata())
        records["measured"] = sensing.measured
    estimate = getattr(ctrl, "disturbance_estimate", None) if isinstance(controller, str) \
        else None
    if estimate is not None:  # the free vehicle's disturbance observer (in memory only)
        records["disturbance_estimate"] = estimate
    metadata.update(seed=scenario.seed, versions=versions(), wall_s=clock.run_s,
                    compile_s=clock.warm_up_s, n_steps=n_steps, compiled=loop is run_compiled)
    return Result(t=t, eta=eta, nu=nu, eta_d=reference.sample(t), tau=tau, metadata=metadata,
                  **records)


def _run_config(run_name, engine, scenario, params, gains, e_opts, sensor_specs) -> RunConfig:
    """The run's :class:`RunConfig`, checked against the option table. The table knows
    nothing of sensors: a seed that draws only the sensors' noise (``noise_std=0``, no
    random current) acts all the same, so such a run is described with seed 0 and its
    seed enters its hash with the sensors (:func:`~auv_mujoco.sensing.sensed_key`)."""
    try:
        return RunConfig.of(run_name, engine, scenario, params, gains, e_opts)
    except ConfigError as exc:
        if exc.field != "seed" or not any(spec.std > 0 for spec in sensor_specs):
            raise
    return RunConfig.of(run_name, engine, dataclasses.replace(scenario, seed=0), params,
                        gains, e_opts)


def _simulate_config(config: RunConfig, engine, compiled, *given) -> Result:
    """``simulate(config)``: the run a :class:`RunConfig` describes (nothing else may be
    given beside it but ``compiled``)."""
    defaults = ("analytic", 100.0, 1e-3, 0, 0.1, None, None, {})
    if (engine, *given) != defaults:
        raise ConfigError("simulate", "a RunConfig and other arguments",
                          "a RunConfig alone (change it with RunConfig.with_options)")
    return simulate(config.controller, config.engine, compiled=compiled,
                    **config.simulate_kwargs())


class _Clock:
    """A run's timing: ``warm_up_s`` [s] from entering the loop to its first step (the
    compiled kernels' compilation or cache load), ``run_s`` [s] the steps themselves
    (``metadata["wall_s"]``), so identical runs report the same cost."""

    def __init__(self):
        self._entered = self._started = time.perf_counter()
        self.warm_up_s = self.run_s = 0.0

    def start(self) -> None:
        self._started = time.perf_counter()
        self.warm_up_s = self._started - self._entered

    def stop(self) -> None:
        self.run_s = time.perf_counter() - self._started


def _json_run(run: RunConfig) -> dict:
    """The run's configuration as JSON (:meth:`RunConfig.to_dict`; an engine option
    that JSON cannot hold: its repr)."""
    import json

    out = run.to_dict()
    for k, v in out["engine_options"].items():
        try:
            json.dumps(v, allow_nan=False)
        except (TypeError, ValueError):
            out["engine_options"][k] = repr(v)
    return out


def _choose_loop(compiled, ctrl, plant_engine, current=None, sensing=None):
    """``run_compiled`` or ``_run_loop`` for ``compiled`` = None (auto), True or False."""
    if compiled is not None and not isinstance(compiled, bool):
        raise ConfigError("compiled", compiled, "None (auto), True or False")
    reason = None if compiled is False else unsupported_reason(ctrl, plant_engine, current,
                                                               sensing)
    if compiled is True and reason is not None:
        raise ConfigError("compiled", compiled, f"a supported case: {reason}")
    return _run_loop if compiled is False or reason is not None else run_compiled


def _run_loop(ctrl, plant_engine, scenario: Scenario, E: np.ndarray, ready=None,
              current=None, actuation=None, sensing=None):
    """The loop proper: measure, control, record, step (zero-order hold of tau, E and
    the ``current`` (n_steps, 2) or None); ``ready()`` before the first step. With
    ``actuation`` (an :class:`~auv_mujoco.actuation.dynamics.Actuation`) the controller's
    tau is the wrench its thrusters are asked for, and their forces drive the plant.
    With ``sensing`` (a :class:`~auv_mujoco.sensing.Sensing`) the controller sees the
    measured state, made from the true states recorded so far."""
    n_steps, dt, dof = scenario.n_steps, scenario.dt, scenario.dof
    t = np.arange(n_steps + 1) * dt
    eta = np.empty((n_steps + 1, dof))
    nu = np.empty((n_steps + 1, dof))
    tau = np.empty((n_steps + 1, dof))
    if hasattr(ctrl, "reset"):
        ctrl.reset()
    eta0, nu0 = scenario.state0()
    plant_engine.reset(np.asarray(eta0), np.asarray(nu0))
    if ready is not None:
        ready()
    for n in range(n_steps + 1):
        eta_n, nu_n = plant_engine.state()
        check_state(scenario, n, t[n], eta_n, nu_n)
        # The loop owns the state: it records the plant's state, then hands the
        # controller read-only copies (what it does to them reaches neither the record
        # nor the plant; an edit in place is refused).
        eta[n], nu[n] = eta_n, nu_n
        if sensing is None:
            eta_view, nu_view = eta[n].copy(), nu[n].copy()
        else:
            eta_view, nu_view = sensing.measure(n, eta, nu)
        eta_view.flags.writeable = nu_view.flags.writeable = False
        try:
            out = ctrl(t[n], eta_view, nu_view)
        except ValueError as exc:
            if str(exc) != "assignment destination is read-only":
                raise
            raise ConfigError("controller", ctrl, "a controller that leaves eta and nu "
                              "unchanged (they are read-only copies of the recorded "
                              "state; copy them to change them)") from None
        tau[n] = check_tau(n, t[n], out, plant_engine.vehicle)
        if actuation is not None:
            forces = actuation.step(n, t[n], tau[n])
            if n < n_steps:
                plant_engine.step_thrust(forces, E[n], None if current is None else
                                         current[n])
            continue
        if n < n_steps:
            if current is None:
                plant_engine.step(tau[n], E[n])
            else:
                plant_engine.step(tau[n], E[n], current[n])
    return t, eta, nu, tau
