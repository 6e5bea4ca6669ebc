"""The sweep specification: which runs a robustness study makes.

A :class:`SweepSpec` is validated whole when it is built, so an invalid grid fails
before any run starts, with a :class:`ConfigError` naming the field (``sweep.noise[2]``,
``sweep.perturb.masss``, ``sweep.gains.K_s[0]``...). :meth:`SweepSpec.runs` expands it
into :class:`RunConfig` s, in a fixed order, without duplicates:

    engines x controllers x gain grid x (perturb grid x noise x seeds | random draws)

``perturb`` and ``gains`` are product grids ``{field: [values...]}``: relative changes
of Table 1 parameters in the plant only (Eq. 8; the controller keeps the nominal
``vehicle``), and :class:`ControllerGains` fields on top of ``base_gains`` (a scalar for a
vector gain such as ``K_s`` means the same value on every axis). ``random`` replaces
the seeds, noise and perturb axes by seeded draws (:class:`RandomDraws`). ``t_from``
[s] starts the steady-state metrics window (default half the duration); ``tolerance``
[m] is the success bound on ``max |e_x|, |e_y|`` in that window.
"""

from __future__ import annotations

import dataclasses
import itertools
import numbers
from collections.abc import Sequence

import numpy as np

from auv_mujoco.controllers import CONTROLLERS, ControllerGains
from auv_mujoco.engines import ENGINES, make_engine
from auv_mujoco.errors import ConfigError
from auv_mujoco.params import AUVParams
from auv_mujoco.runconfig import RunConfig, checked_pairs, freeze, inactive_of
from auv_mujoco.scenario import ALIASES, Scenario
from auv_mujoco.sweep.draws import RandomDraws
from auv_mujoco.validation import (
    check_choice,
    check_finite,
    check_int,
    check_path,
    check_positive,
)

__all__ = ["SweepSpec"]

AXES = ("seed", "noise_std", "plant_perturbation", "duration", "dt")  # not scenario extras
SATURATION_AXES = 3  # ControllerGains.saturation is an (X, Y, N) triple


def _renamed(prefix: str, strip: str, build, *args, **kwargs):
    """Call ``build``; re-raise its ConfigError with the field renamed into the sweep."""
    try:
        return build(*args, **kwargs)
    except ConfigError as err:
        field = err.field.removeprefix(strip)
        raise ConfigError(prefix + field, err.value, err.expected) from None


def _known(prefix: str, mapping: dict, allowed, what: str) -> None:
    for name, value in mapping.items():
        if name not in allowed:
            raise ConfigError(prefix + name, value,
                              f"one of the {what} fields: " + ", ".join(allowed))


def _changed(obj, default, names) -> tuple:
    """``(name, value)`` of ``obj`` for each of ``names`` that differs from ``default``
    (so an explicit default and an omitted one give the same run and key)."""
    return tuple((k, freeze(getattr(obj, k))) for k in names
                 if getattr(obj, k) != getattr(default, k))


def _nonempty(field: str, values) -> tuple:
    """One value or a non-empty list of values, as a tuple."""
    if isinstance(values, (str, bytes, numbers.Number)):
        values = (values,)
    elif isinstance(values, np.ndarray) and values.ndim == 1:
        values = tuple(values)
    elif not isinstance(values, Sequence):
        raise ConfigError(field, values, "a value or a list of values")
    values = tuple(values)
    if not values:
        raise ConfigError(field, values, "at least one value")
    return values


def table(field: str, value) -> tuple[tuple[str, object], ...]:
    """A table ``{name: value}`` (or ``(name, value)`` pairs) as sorted, frozen pairs;
    anything else is a ConfigError naming ``field``."""
    return checked_pairs(field, value, expected="a table {name = value, ...}",
                         keys="a table whose keys are names (strings)")


def _is_default(field: str, name: str, value) -> bool:
    """Whether ``value`` is the default of option ``name`` (the same run as none)."""
    default = {"gains": ControllerGains, "vehicle": AUVParams, "scenario": Scenario}.get(field)
    if default is None or name not in default.__dataclass_fields__:
        return False
    return freeze(getattr(default(), name)) == freeze(value)


# simulate()'s names of what it refuses when it builds a run, as the sweep's fields.
_RUN_FIELDS = {"controller": "sweep.controllers", "reference": "scenario.reference",
               "vehicle": "scenario.vehicle", "ControllerGains.": "controller."}


def check_runnable(config: RunConfig, checked: set | None = None,
                   fields: dict | None = None) -> None:
    """Refuse (a ConfigError named as the sweep's field) a run that :func:`simulate`
    would refuse when it builds it (a controller on a vehicle or reference it cannot
    drive, a reference in depth on the planar vehicle, thruster faults, the memory a
    run needs), before any run starts. ``checked``: the builds already checked (the
    parts of a run these checks read), so a large grid builds each once. ``fields``:
    the names to give simulate()'s fields (default the sweep's)."""
    from auv_mujoco.actuation.dynamics import check_faults, fault_dicts
    from auv_mujoco.controllers import make_controller
    from auv_mujoco.controllers.six_dof import on_vehicle
    from auv_mujoco.memory import check_run_memory
    from auv_mujoco.reference import make_reference
    from auv_mujoco.vehicles import vehicle_of

    build = (config.controller, config.duration, config.dt, config.vehicle, config.gains,
             config.scenario)
    if checked is not None:
        if build in checked:
            return
        checked.add(build)
    try:
        scenario, params, gains, _ = config.parts()
        vehicle = vehicle_of(scenario)
        if scenario.actuators == "thrusters":
            check_faults(fault_dicts(scenario.thruster_faults), vehicle.thrusters,
                         scenario.duration)
        check_run_memory(scenario)
        reference = make_reference(scenario.reference)
        on_vehicle(make_controller(config.controller, params, gains, reference, scenario.dt,
                                   capacity=2), vehicle)
    except ConfigError as err:
        field = err.field.removeprefix("RunConfig.")
        for old, new in (_RUN_FIELDS if fields is None else fields).items():
            if field == old or (old.endswith(".") and field.startswith(old)):
                field = new + field.removeprefix(old) if old.endswith(".") else new
                break
        raise ConfigError(field, err.value, f"{err.expected} (run {config.controller!r} on "
                          f"{config.engine!r})") from None


def _broadcast_gain(name: str, value):
    """A scalar for a vector gain means the same value on every axis."""
    default = getattr(ControllerGains(), name)
    size = len(default) if isinstance(default, tuple) else (
        SATURATION_AXES if name == "saturation" else 0)
    if size and isinstance(value, (int, float)) and not isinstance(value, bool):
        return (value,) * size
    return value


@dataclasses.dataclass(frozen=True)
class SweepSpec:
    """A robustness study (see the module docstring for every field)."""

    controllers: tuple[str, ...] | None = None  # None: every registered one that can run
    engines: tuple[str, ...] = ("analytic",)
    seeds: tuple[int, ...] = (0,)
    noise: tuple[float, ...] = (0.1,)
    perturb: tuple[tuple[str, tuple[float, ...]], ...] = ()
    gains: tuple[tuple[str, tuple], ...] = ()
    duration: float = 100.0
    dt: float = 1e-3
    t_from: float | None = None
    tolerance: float = 0.1
    vehicle: tuple[tuple[str, float], ...] = ()
    base_gains: tuple[tuple[str, object], ...] = ()
    scenario: tuple[tuple[str, object], ...] = ()
    engine_options: tuple[tuple[str, tuple], ...] = ()
    random: RandomDraws | None = None

    def __post_init__(self):
        set_ = object.__setattr__
        default_controllers = self.controllers is None
        if not default_controllers:
            set_(self, "controllers", tuple(
                check_choice(f"sweep.controllers[{i}]", c, CONTROLLERS)
                for i, c in enumerate(_nonempty("sweep.controllers", self.controllers))))
        else:
            set_(self, "controllers", tuple(CONTROLLERS))
        set_(self, "engines", tuple(
            check_choice(f"sweep.engines[{i}]", e, ENGINES)
            for i, e in enumerate(_nonempty("sweep.engines", self.engines))))
        set_(self, "seeds", tuple(check_int(f"sweep.seeds[{i}]", s, minimum=0)
                                  for i, s in enumerate(_nonempty("sweep.seeds", self.seeds))))
        set_(self, "noise", tuple(
            check_positive(f"sweep.noise[{i}]", s, allow_zero=True)
            for i, s in enumerate(_nonempty("sweep.noise", self.noise))))
        if isinstance(self.random, dict):
            _known("sweep.random.", self.random, RandomDraws.__dataclass_fields__,
                   "[sweep.random]")
            if "draws" not in self.random:
                raise ConfigError("sweep.random.draws", None, "a number of draws >= 1")
            set_(self, "random", RandomDraws(**self.random))
        elif self.random is not None and not isinstance(self.random, RandomDraws):
            raise ConfigError("sweep.random", self.random,
                              "a table {draws, seed, noise, perturb} or a RandomDraws")
        self._check_timing()
        self._check_vehicle()
        self._check_perturb()
        self._check_random_axes()
        self._check_gains()
        self._check_scenario()
        self._check_engine_options()
        if default_controllers:
            set_(self, "controllers", self._runnable_controllers())

    def _check_timing(self):
        set_ = object.__setattr__
        scenario = _renamed("sweep.", "Scenario.", Scenario, duration=self.duration, dt=self.dt)
        set_(self, "duration", scenario.duration)
        set_(self, "dt", scenario.dt)
        t_from = 0.5 * scenario.duration if self.t_from is None else self.t_from
        t_from = check_finite("sweep.t_from", t_from)
        if not 0.0 <= t_from < scenario.duration:
            raise ConfigError("sweep.t_from", self.t_from,
                              f"a time in [0, duration) = [0, {scenario.duration:g}) s")
        set_(self, "t_from", t_from)
        set_(self, "tolerance", check_positive("sweep.tolerance", self.tolerance))

    def _check_random_axes(self):
        """Random draws replace the seeds, noise and perturb axes: setting both is a
        conflict, not a silent choice."""
        if self.random is None:
            return
        for name, default in (("seeds", (0,)), ("noise", (0.1,)), ("perturb", ())):
            value = getattr(self, name)
            if value != default:
                raise ConfigError(f"sweep.{name}", value if name != "perturb" else dict(value),
                                  f"no sweep.{name} with sweep.random (the random draws "
                                  "replace the seeds, noise and perturb axes: set "
                                  "sweep.random's seed, noise and perturb instead)")

    def _check_vehicle(self):
        vehicle = table("vehicle", self.vehicle)
        _known("vehicle.", dict(vehicle), tuple(AUVParams.__dataclass_fields__), "AUVParams")
        params = _renamed("vehicle.", "AUVParams.", AUVParams, **dict(vehicle))
        object.__setattr__(self, "vehicle", _changed(params, AUVParams(), dict(vehicle)))

    def _check_perturb(self):
        grid = []
        names = tuple(AUVParams.__dataclass_fields__)
        for name, values in table("sweep.perturb", self.perturb):
            _known("sweep.perturb.", {name: values}, names, "AUVParams")
            out = []
            for i, rel in enumerate(_nonempty(f"sweep.perturb.{name}", values)):
                rel = check_finite(f"sweep.perturb.{name}[{i}]", rel)
                if rel <= -1.0:
                    raise ConfigError(f"sweep.perturb.{name}[{i}]", rel, "a relative change > -1")
                out.append(rel)
            grid.append((name, tuple(out)))
        object.__setattr__(self, "perturb", tuple(grid))

    def _check_gains(self):
        names = ControllerGains.field_names()
        base = dict(table("controller", self.base_gains))
        _known("controller.", base, names, "ControllerGains")
        base = {k: _broadcast_gain(k, v) for k, v in base.items()}
        _renamed("controller.", "ControllerGains.", ControllerGains, **base)
        grid = []
        for name, values in table("sweep.gains", self.gains):
            _known("sweep.gains.", {name: values}, names, "ControllerGains")
            values = _nonempty(f"sweep.gains.{name}", values)
            grid.append((name, tuple(freeze(_broadcast_gain(name, v)) for v in values)))
        object.__setattr__(self, "base_gains", tuple(sorted(base.items())))
        object.__setattr__(self, "gains", tuple(grid))
        self._gain_combos()

    def _check_scenario(self):
        extras = table("scenario", self.scenario)
        _known("scenario.", dict(extras),
               tuple(n for n in Scenario.field_names() if n not in AXES), "Scenario")
        scenario = _renamed("scenario.", "Scenario.", Scenario, duration=self.duration,
                            dt=self.dt, **dict(extras))
        object.__setattr__(self, "scenario",
                           _changed(scenario, Scenario(),
                                    sorted({ALIASES.get(n, n) for n in dict(extras)})))

    def _check_engine_options(self):
        options = []
        for engine, opts in table("sweep.engine_options", self.engine_options):
            if engine not in self.engines:
                raise ConfigError(f"sweep.engine_options.{engine}", opts,
                                  "options of an engine in sweep.engines: "
                                  + ", ".join(self.engines))
            prefix = f"sweep.engine_options.{engine}"
            opts = table(prefix, opts)
            for key, value in opts:
                if key.endswith("_path") and value is not None:
                    check_path(f"{prefix}.{key}", value)
            try:
                _renamed(prefix + ".", "", make_engine, engine,
                         AUVParams(**dict(self.vehicle)), self.dt, **dict(opts))
            except (TypeError, ValueError) as exc:  # a ConfigError is renamed above
                if isinstance(exc, ConfigError):
                    raise
                raise ConfigError(prefix, dict(opts),
                                  f"options engine {engine!r} accepts ({exc})") from None
            options.append((engine, opts))
        object.__setattr__(self, "engine_options", tuple(options))

    def _gain_combos(self) -> list[tuple]:
        """Base gains updated by each point of the gains grid, validated and normalised
        (only the fields that differ from the defaults)."""
        names = [n for n, _ in self.gains]
        combos = []
        for values in itertools.product(*(v for _, v in self.gains)):
            merged = dict(self.base_gains)
            merged.update(zip(names, values, strict=True))
            prefix = "sweep.gains." if names else "controller."
            gains = _renamed(prefix, "ControllerGains.", ControllerGains, **merged)
            combos.append(_changed(gains, ControllerGains(), sorted(merged)))
        return combos

    def _samples(self) -> list[tuple[int, float, tuple]]:
        """(seed, sigma, perturbation) of each disturbance/plant sample."""
        if self.random is not None:
            return [(d.seed, d.noise_std, d.perturbation) for d in self.random.sample()]
        names = [n for n, _ in self.perturb]
        perts = [tuple(zip(names, v, strict=True))
                 for v in itertools.product(*(v for _, v in self.perturb))]
        return [(s, n, p) for p in perts for n in self.noise for s in self.seeds]

    def runs(self) -> list[RunConfig]:
        """Every run of the sweep, in a fixed order, without duplicates."""
        samples = self._samples()
        opts = dict(self.engine_options)
        out = {}
        for engine in self.engines:
            for controller in self.controllers:
                for gains in self._gain_combos():
                    for seed, sigma, pert in samples:
                        cfg = RunConfig.active(
                            controller=controller, engine=engine, duration=self.duration,
                            dt=self.dt, seed=seed, noise_std=sigma, perturbation=pert,
                            vehicle=self.vehicle, gains=gains, scenario=self.scenario,
                            engine_options=opts.get(engine, ()), t_from=self.t_from)
                        out.setdefault(cfg, None)
        runs = list(out)
        self._check_axes_act(runs)
        checked: set = set()
        for run in runs:
            check_runnable(run, checked)
        return runs

    def _runnable_controllers(self) -> tuple[str, ...]:
        """The registered controllers that can run this sweep's scenario (``"pid"`` only
        on the free vehicle tracking a reference in depth, the paper's laws elsewhere);
        all of them if none can (the check of :meth:`runs` then names why)."""
        runnable = []
        for controller in CONTROLLERS:
            try:
                for engine in self.engines:
                    check_runnable(RunConfig.active(
                        controller=controller, engine=engine, duration=self.duration,
                        dt=self.dt, vehicle=self.vehicle, gains=self._gain_combos()[0],
                        scenario=self.scenario))
            except ConfigError:
                continue
            runnable.append(controller)
        return tuple(runnable) or tuple(CONTROLLERS)

    def _check_axes_act(self, runs: list[RunConfig]) -> None:
        """Each option of the sweep acts on some run (a run it has no effect on leaves
        it out, :meth:`RunConfig.active`); one that acts on none is refused, naming it
        and why: the sweep would tabulate identical runs as if it mattered. (A value
        equal to the default is no option: it is the same run.)"""
        axes = [("sweep.gains", "gains", n, v) for n, values in self.gains for v in values]
        axes += [("controller", "gains", n, v) for n, v in self.base_gains]
        axes += [("sweep.perturb", "perturbation", n, v) for n, values in self.perturb
                 for v in values if v != 0.0]
        if self.random is not None:
            axes += [("sweep.random.perturb", "perturbation", n, r)
                     for n, r in self.random.perturb if r != 0.0]
        axes += [("vehicle", "vehicle", n, v) for n, v in self.vehicle]
        axes += [("scenario", "scenario", n, v) for n, v in self.scenario]
        axes += [(f"engine_options.{e}", "engine_options", n, v)
                 for e, opts in self.engine_options for n, v in opts]
        used = {(field, n) for r in runs for field in
                ("gains", "perturbation", "vehicle", "scenario", "engine_options")
                for n, _ in getattr(r, field)}
        for prefix, field, name, value in axes:
            if (field, name) in used or _is_default(field, name, value):
                continue
            probe = dataclasses.replace(runs[0], **{field: ()})  # runs[0] without it
            fields = {f.name: getattr(probe, f.name) for f in dataclasses.fields(probe)}
            fields[field] = ((name, value),)
            scenario, _, gains, _ = probe.parts()
            why = next((f.why for f in inactive_of(RunConfig, fields, scenario, gains)),
                       "it has no effect on any run")
            raise ConfigError(f"{prefix}.{name}", value,
                              f"an option that acts on at least one run of the sweep ({why})")
        if self.random is None and len(self.seeds) > 1 and all(r.seed == 0 for r in runs):
            raise ConfigError("sweep.seeds", self.seeds, "a single seed: every run has "
                              "noise_std=0 and no random current, so the seed draws nothing")

    def to_dict(self) -> dict:
        """JSON-able form (written beside the results as ``sweep.json``)."""
        out = dataclasses.asdict(self)
        for name in ("perturb", "gains", "vehicle", "base_gains", "scenario"):
            out[name] = dict(getattr(self, name))
        out["engine_options"] = {k: dict(v) for k, v in self.engine_options}
        if self.random is not None:
            out["random"]["perturb"] = dict(self.random.perturb)
        return out
