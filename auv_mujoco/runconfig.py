"""One closed-loop run: its full configuration, canonical form and hash.

The one description of a run shared by :func:`auv_mujoco.simulate` (its metadata's
``config_hash`` is :meth:`RunConfig.run_key`), the sweeps (their result files are keyed
by :meth:`RunConfig.key`) and the tuner. A :class:`RunConfig` holds everything
:func:`auv_mujoco.simulate` needs, in a
normalised, hashable, JSON-able form: ``controller`` and ``engine`` names,
``duration`` and ``dt`` [s], disturbance ``seed`` and ``noise_std`` sigma [N, N, N m]
(Eq. 33), the plant's relative parameter changes ``perturbation`` (Eq. 8; the
controller keeps the nominal parameters), overrides of the nominal parameters
``vehicle`` (Table 1 fields, changes of the run's vehicle's ``defaults``), of the
controller ``gains``, of further ``scenario`` fields (the vehicle itself is
``scenario.vehicle``, its name; absent for the planar vehicle) and of
``engine_options``, and the start ``t_from`` [s] of the steady-state window in which
the metrics are taken. Only values that differ from the defaults are stored (a
default value and no value are the same run). :meth:`run_key` hashes the run itself;
:meth:`key` adds ``t_from`` and the record schema, so two sweep runs share a result file
exactly when they are the same run measured the same way.
"""

from __future__ import annotations

import dataclasses
import functools
from pathlib import Path

from auv_mujoco.actuation.dynamics import actuated_key
from auv_mujoco.controllers import ControllerGains
from auv_mujoco.engines import ENGINES
from auv_mujoco.errors import ConfigError
from auv_mujoco.keywords import RunParts, overridden, resolve, split_options, unknown_option
from auv_mujoco.params import AUVParams
from auv_mujoco.scenario import Scenario, chosen_vehicle
from auv_mujoco.validation import (
    check_finite,
    check_int,
    check_nesting,
    closest_name,
    shown,
)
from auv_mujoco.vehicles import dof_alias, vehicle_named
from auv_mujoco.versions import config_hash

__all__ = ["CALLABLE_PREFIX", "SCHEMA", "RunConfig", "RunParts", "checked_pairs", "freeze",
           "given_options", "hashed_form", "inactive_of", "pairs", "resolve",
           "split_options"]

SCHEMA = 1  # bump when the meaning of a stored record changes: it enters every key


def freeze(value):
    """Lists become tuples (recursively) and frozen dataclasses (a Current) their field
    pairs, so a value is hashable, JSON-able and compares by value."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return pairs(dataclasses.asdict(value))
    if isinstance(value, (list, tuple)):
        return tuple(freeze(v) for v in value)
    return value


def pairs(mapping) -> tuple[tuple[str, object], ...]:
    """``{name: value}`` or ``((name, value), ...)`` as sorted, frozen pairs."""
    items = mapping.items() if isinstance(mapping, dict) else mapping
    return tuple(sorted((str(k), freeze(v)) for k, v in items))


CALLABLE_PREFIX = "callable:"  # a run of a user's callable controller: recorded, not rerun
_PAIR_FIELDS = ("perturbation", "vehicle", "gains", "scenario", "engine_options")


@dataclasses.dataclass(frozen=True)
class RunConfig:
    """The full configuration of one closed-loop run (see the module docstring).

    Every way of building one (the constructor, :meth:`from_dict`, :meth:`from_options`)
    validates exactly as :func:`auv_mujoco.simulate` does: nothing is coerced (a float
    seed, a boolean or numeric string for a number are refused), names are checked
    (the closest valid one is suggested), an option without effect on the run is
    refused (:mod:`auv_mujoco.vehicles.options`), and the stored form is canonical:
    only values that differ from the defaults, as the validators return them, so one
    run has one form and one hash."""

    controller: str
    engine: str = "analytic"
    duration: float = 100.0
    dt: float = 1e-3
    seed: int = 0
    noise_std: float = 0.1
    perturbation: tuple[tuple[str, float], ...] = ()
    vehicle: tuple[tuple[str, object], ...] = ()
    gains: tuple[tuple[str, object], ...] = ()
    scenario: tuple[tuple[str, object], ...] = ()
    engine_options: tuple[tuple[str, object], ...] = ()
    t_from: float = 0.0

    def __post_init__(self):
        scenario, gains = self._normalise()
        _check_active(self, scenario, gains)

    @classmethod
    def active(cls, **fields) -> RunConfig:
        """The run of these fields with the options that have no effect on it left out
        (instead of refused): what a study or a sweep applying one set of options to
        runs of several controllers and vehicles runs for each."""
        probe = object.__new__(cls)
        for f in dataclasses.fields(cls):
            value = fields.pop(f.name, f.default)
            if value is dataclasses.MISSING:
                raise ConfigError(f"RunConfig.{f.name}", None, "a value")
            object.__setattr__(probe, f.name, value)
        if fields:
            name = sorted(fields)[0]
            raise ConfigError(f"RunConfig.{name}", fields[name], "a RunConfig field")
        scenario, gains = probe._normalise()
        data = {f.name: getattr(probe, f.name) for f in dataclasses.fields(cls)}
        for found in inactive_of(cls, data, scenario, gains):
            _drop(data, found.field)
        return cls(**data)

    def _normalise(self):
        """Validate every field and store its canonical form; returns the run's
        Scenario and ControllerGains."""
        set_ = object.__setattr__
        p = "RunConfig."
        controller = self.controller
        if not isinstance(controller, str) or not (
                controller in _controllers() or (controller.startswith(CALLABLE_PREFIX)
                                                 and len(controller) > len(CALLABLE_PREFIX))):
            close = closest_name(controller, _controllers()) \
                if isinstance(controller, str) else None
            raise ConfigError(p + "controller", controller,
                              "one of " + ", ".join(map(repr, sorted(_controllers())))
                              + (f"; did you mean {close!r}?" if close else ""))
        if not isinstance(self.engine, str) or self.engine not in ENGINES:
            raise ConfigError(p + "engine", self.engine,
                              "one of " + ", ".join(map(repr, ENGINES)))
        for name in ("duration", "dt", "noise_std", "t_from"):
            set_(self, name, check_finite(p + name, getattr(self, name)) + 0.0)
        set_(self, "seed", check_int(p + "seed", self.seed, minimum=0))
        if isinstance(self.vehicle, str):  # a vehicle's name where its parameters go
            raise ConfigError(p + "vehicle", self.vehicle,
                              "a mapping {name: value} of AUVParams changes (the vehicle "
                              f"itself is scenario={{'vehicle': {self.vehicle!r}}}, or "
                              f"RunConfig.from_options(..., vehicle={self.vehicle!r}))")
        for name in _PAIR_FIELDS:
            set_(self, name, checked_pairs(p + name, getattr(self, name)))
        scenario, params, gains, engine_options = self.parts()
        set_(self, "duration", scenario.duration)
        set_(self, "dt", scenario.dt)
        set_(self, "noise_std", scenario.noise_std)
        if not 0.0 <= self.t_from < scenario.duration:
            raise ConfigError(p + "t_from", self.t_from,
                              f"a start of the metrics window in [0, {scenario.duration:g}) s "
                              "(inside the run)")
        canonical = _canonical(scenario, params, gains, engine_options, self.engine)
        for name, value in canonical.items():
            set_(self, name, value)
        return scenario, gains

    def parts(self) -> RunParts:
        """The run's validated objects (Scenario, AUVParams, ControllerGains, engine
        options), each field's error named as a RunConfig field."""
        p = "RunConfig."
        top = ("duration", "dt", "seed", "noise_std", "plant_perturbation")
        scenario_fields = [n for n in Scenario.field_names() if n not in top]
        overrides = _known(p + "vehicle", dict(self.vehicle), AUVParams.field_names())
        extra = _known(p + "scenario", dict(self.scenario), scenario_fields)
        try:
            nominal = chosen_vehicle(extra.get("vehicle"), extra.get("dof"), p).defaults
        except ConfigError as exc:  # RunConfig.vehicle is the Table 1 overrides
            raise _renamed(exc, p + "vehicle", p + "scenario.vehicle") from None
        try:
            vehicle = dataclasses.replace(nominal, **overrides)
        except ConfigError as exc:
            raise _renamed(exc, "AUVParams.", p + "vehicle.") from None
        try:
            gains = ControllerGains(**_known(p + "gains", dict(self.gains),
                                             ControllerGains.field_names()))
        except ConfigError as exc:
            raise _renamed(exc, "ControllerGains.", p + "gains.") from None
        try:
            scenario = Scenario(duration=self.duration, dt=self.dt, seed=self.seed,
                                noise_std=self.noise_std,
                                plant_perturbation=self.perturbation, **extra)
        except ConfigError as exc:
            raise _renamed(exc, "Scenario.", p) from None
        options = dict(self.engine_options)
        engine = ENGINES.lookup(self.engine)
        for key, value in options.items():
            if key not in engine.options:
                raise ConfigError(f"{p}engine_options.{key}", value,
                                  unknown_option(key, self.engine, (), engine.options))
        if options and hasattr(engine, "check_options"):
            try:
                engine.check_options(options)
            except ConfigError as exc:
                raise ConfigError(f"{p}engine_options.{exc.field}", exc.value,
                                  exc.expected) from None
        return RunParts(scenario, vehicle, gains, options)

    def to_dict(self) -> dict:
        """Plain JSON-able dict (pairs become objects); inverse of :meth:`from_dict`."""
        out = dataclasses.asdict(self)
        for name in ("perturbation", "vehicle", "gains", "scenario", "engine_options"):
            out[name] = {k: _listify(v) for k, v in getattr(self, name)}
        return out

    @classmethod
    def from_dict(cls, data: dict) -> RunConfig:
        """The run of a :meth:`to_dict` mapping (as saved in every run's metadata);
        an unknown key is refused with the closest field's name."""
        if not isinstance(data, dict):
            raise ConfigError("RunConfig", shown(data), "a mapping of RunConfig fields")
        names = [f.name for f in dataclasses.fields(cls)]
        if isinstance(data.get("actuation"), dict):  # runs saved before thrusters were
            data = dict(data)                       # scenario fields
            actuation = data.pop("actuation")
            data["scenario"] = {**data.get("scenario", {}),
                                "actuators": actuation.get("actuators"),
                                "thruster_faults": actuation.get("faults", [])}
        for key in data:
            if not isinstance(key, str) or key not in names:
                close = closest_name(key, names) if isinstance(key, str) else None
                raise ConfigError(f"RunConfig.{key}", data[key], "a RunConfig field ("
                                  + ", ".join(names) + ")"
                                  + (f"; did you mean {close!r}?" if close else ""))
        if "controller" not in data:
            raise ConfigError("RunConfig.controller", None, "a controller name")
        return cls(**data)

    def key(self) -> str:
        """:func:`auv_mujoco.versions.config_hash` (SHA-256 prefix of the canonical JSON)
        of the schema version and the configuration (the sweep's record key; the
        vehicle spelled as in :func:`hashed_form`)."""
        return config_hash({"schema": SCHEMA, "config": hashed_form(self.to_dict())})

    def run_key(self) -> str:
        """The hash of the run alone (everything but the metrics window ``t_from``):
        the ``config_hash`` in every saved run's metadata."""
        config = hashed_form(self.to_dict())
        del config["t_from"]
        actuation = config.pop("actuation", None)
        key = config_hash({"run": config})
        # with thrusters: the key of the same run on ideal forces and its thrusters,
        # hashed together (actuated_key), as simulate() has keyed such runs from the start
        return key if actuation is None else actuated_key(key, actuation)

    @classmethod
    def from_options(cls, controller: str, engine: str = "analytic", *,
                     drop_inactive: bool = False, **kwargs) -> RunConfig:
        """The configuration :func:`auv_mujoco.simulate` would run for the same
        arguments (checked the same way, before anything runs). ``drop_inactive``:
        leave out the options that have no effect on this run instead of refusing them
        (a study applying one set of options to runs of several controllers)."""
        return cls.of(controller, engine, *resolve(engine, **kwargs),
                      drop_inactive=drop_inactive)

    def with_options(self, *, drop_inactive: bool = False, **kwargs) -> RunConfig:
        """This run with some keywords of :func:`auv_mujoco.simulate` changed
        (``controller`` and ``engine`` included; ``drop_inactive`` as in
        :meth:`from_options`)."""
        controller = kwargs.pop("controller", self.controller)
        engine = kwargs.pop("engine", self.engine)
        changed = RunConfig.from_options(controller, engine, drop_inactive=drop_inactive,
                                         **overridden(self.simulate_kwargs(), kwargs))
        return dataclasses.replace(changed, t_from=self.t_from)

    @classmethod
    def of(cls, controller: str, engine: str, scenario, params, gains,
           engine_options: dict | None = None, t_from: float = 0.0, *,
           drop_inactive: bool = False) -> RunConfig:
        """The canonical configuration of a run built from its objects (a
        :class:`~auv_mujoco.scenario.Scenario`, :class:`~auv_mujoco.params.AUVParams`
        and :class:`~auv_mujoco.controllers.ControllerGains`): only non-default values;
        ``drop_inactive`` as in :meth:`from_options`."""
        fields = {"controller": controller, "engine": engine, "duration": scenario.duration,
                  "dt": scenario.dt, "seed": scenario.seed, "noise_std": scenario.noise_std,
                  **_canonical(scenario, params, gains, dict(engine_options or {}), engine),
                  "t_from": t_from}
        return cls.active(**fields) if drop_inactive else cls(**fields)

    @property
    def perturbation_size(self) -> float:
        """Largest relative parameter error ``max_i |delta_i|`` (0 for the nominal plant)."""
        return max((abs(v) for _, v in self.perturbation), default=0.0)

    def simulate_kwargs(self) -> dict:
        """Keyword arguments of :func:`auv_mujoco.simulate` for this run."""
        nominal = vehicle_named(dict(self.scenario).get("vehicle", "planar")).defaults
        kwargs = {"duration": self.duration, "dt": self.dt, "seed": self.seed,
                  "noise_std": self.noise_std,
                  "params": dataclasses.replace(nominal, **dict(self.vehicle)),
                  "gains": ControllerGains(**dict(self.gains)),
                  "plant_perturbation": dict(self.perturbation)}
        kwargs.update(dict(self.scenario))
        kwargs.update(dict(self.engine_options))
        return kwargs


def hashed_form(config: dict) -> dict:
    """A :meth:`RunConfig.to_dict` mapping as it is hashed: a built-in vehicle spelled as
    its alias ``dof`` (``scenario.vehicle = "free"`` as ``scenario.dof = 6``; the planar
    vehicle is the default and appears in neither), as runs were hashed before vehicles
    had names, so saved runs and sweep records keep their hashes; any other vehicle by
    its name and its value (family, slots, model, motors and nominal parameters), so a
    vehicle registered again under the same name with other data is another run."""
    config = _actuated(config)
    scenario = config.get("scenario", {})
    alias = dof_alias(scenario["vehicle"]) if "vehicle" in scenario else None
    if alias is None:
        if "vehicle" not in scenario:
            return dict(config)
        v = vehicle_named(scenario["vehicle"], "RunConfig.scenario.vehicle")
        return {**config, "vehicle_value": {
            "family": v.family, "slots": list(v.slots), "scene": v.scene, "body": v.body,
            "actuators": list(v.actuators), "defaults": v.defaults.as_dict()}}
    scenario = {k: v for k, v in scenario.items() if k != "vehicle"}
    return {**config, "scenario": {**scenario, "dof": alias}}


def _actuated(config: dict) -> dict:
    """A run with thrusters: its scenario without ``actuators`` and
    ``thruster_faults``, and ``actuation``, the layout and faults as
    :func:`~auv_mujoco.actuation.dynamics.actuation_metadata` records them (so the key
    holds the layout's values, not only the vehicle's name)."""
    scenario = config.get("scenario", {})
    if scenario.get("actuators", "ideal") == "ideal":
        return config
    from auv_mujoco.actuation.dynamics import actuation_metadata, check_faults, fault_dicts

    layout = vehicle_named(scenario.get("vehicle", "planar")).thrusters
    faults = check_faults(fault_dicts(scenario.get("thruster_faults", ())), layout)
    rest = {k: v for k, v in scenario.items() if k not in ("actuators", "thruster_faults")}
    return {**config, "scenario": rest, "actuation": actuation_metadata(layout, faults)}


def given_options(kwargs: dict, engine: str = "analytic") -> dict:
    """The options that :func:`auv_mujoco.simulate` keywords ``kwargs`` give (their
    values that differ from the defaults), validated but not checked against a run:
    ``{"seed": int, "perturbation"|"vehicle"|"gains"|"scenario"|"engine_options":
    pairs}``."""
    scenario, params, gains, engine_options = resolve(engine, **kwargs)
    return {"seed": scenario.seed,
            **_canonical(scenario, params, gains, engine_options, engine)}


def _controllers() -> tuple[str, ...]:
    from auv_mujoco.controllers import CONTROLLERS

    return tuple(CONTROLLERS)


def checked_pairs(field: str, value, *, expected: str = "a mapping {name: value}",
                  keys: str = "string names") -> tuple[tuple[str, object], ...]:
    """A mapping or ``((name, value), ...)`` pairs with string names, each once, as
    sorted frozen pairs; else a ConfigError naming ``field`` (``expected``: what a
    value should have been; ``keys``: what its names should have been)."""
    if isinstance(value, dict):
        items = list(value.items())
    elif isinstance(value, (list, tuple)) and all(
            isinstance(p, (list, tuple)) and len(p) == 2 for p in value):
        items = [tuple(p) for p in value]
    else:
        raise ConfigError(field, shown(value), expected)
    names = [k for k, _ in items]
    for key in names:
        if not isinstance(key, str):
            raise ConfigError(field, shown(key), keys)
    if len(set(names)) != len(names):
        raise ConfigError(field, shown(value), "each name once")
    check_nesting(field, value)
    return pairs(items)


def _known(field: str, values: dict, names) -> dict:
    """``values`` if every key is one of ``names``; else a ConfigError naming the key
    and the closest name."""
    for key, value in values.items():
        if key not in names:
            close = closest_name(key, names)
            raise ConfigError(f"{field}.{key}", value, "one of " + ", ".join(names)
                              + (f"; did you mean {close!r}?" if close else ""))
    return values


def _renamed(exc: ConfigError, prefix: str, new: str) -> ConfigError:
    field = exc.field
    if field.startswith(prefix):
        field = new + field[len(prefix):]
    return ConfigError(field, exc.value, exc.expected)


def _canonical(scenario, params, gains, engine_options: dict,
               engine: str = "analytic") -> dict:
    """The pair fields of a run's objects: only the values that differ from the
    defaults (a default value and no value are the same run), each in one form: -0.0
    as 0.0; the vehicle by its name (``dof`` is its alias); the start as the vehicle's
    own state (a 6-DOF run's planar start as its six values); the nominal parameters as
    changes of the vehicle's ``defaults``; an engine option at its
    default, or one that selects only an implementation of the same numbers
    (``implementation_options``: MuJoCo's ``passive`` callback), left out; a model path
    as an absolute string."""
    top = ("duration", "dt", "seed", "noise_std", "plant_perturbation")
    extra = {k: v for k, v in _overrides(scenario, _default(Scenario)).items() if k not in top}
    eta0, nu0 = scenario.state0()
    for name, value in (("eta0", eta0), ("nu0", nu0)):
        extra.pop(name, None)
        if any(value):
            extra[name] = tuple(value)
    nominal = vehicle_named(scenario.vehicle).defaults
    return {
        "perturbation": _signless(pairs({k: v for k, v in scenario.plant_perturbation
                                         if v != 0.0})),
        "vehicle": _signless(pairs(_overrides(params, nominal))),
        "gains": _signless(pairs(_overrides(gains, _default(ControllerGains)))),
        "scenario": _signless(pairs(extra)),
        "engine_options": _signless(pairs(_engine_identity(engine, engine_options,
                                                           vehicle_named(scenario.vehicle)))),
    }


def _engine_identity(engine: str, options: dict, vehicle) -> dict:
    """The engine options that make the run what it is (see :func:`_canonical`): a model
    path left out when it is the engine's default model for ``vehicle``."""
    if not options:
        return {}
    cls = ENGINES.lookup(engine)
    defaults = getattr(cls, "option_defaults", {})
    skip = getattr(cls, "implementation_options", ())
    out = {}
    for name, value in options.items():
        if name in skip:
            continue
        if name.endswith("_path") and value is not None:
            value = str(Path(value).resolve())
            default = getattr(cls, "default_model", None)
            default = default(vehicle) if callable(default) else default
            if default is not None and value == str(Path(default).resolve()):
                continue
        if name in defaults and freeze(defaults[name]) == freeze(value):
            continue
        out[name] = value
    return out


def _signless(value):
    """-0.0 as 0.0, everywhere in frozen pairs (the same number, one spelling)."""
    if isinstance(value, float):
        return value + 0.0
    if isinstance(value, tuple):
        return tuple(_signless(v) for v in value)
    return value


def inactive_of(cls, fields: dict, scenario, gains) -> list:
    """The options of a run (its RunConfig fields) that have no effect on it."""
    from auv_mujoco.vehicles.options import inactive_options, stays_in_plane

    controller = fields["controller"]
    vehicle = vehicle_named(scenario.vehicle)
    nominal = dict(fields["vehicle"]).get("buoyancy_ratio", 1.0)
    plant_ratio = nominal * (1.0 + dict(fields["perturbation"]).get("buoyancy_ratio", 0.0))
    in_plane = stays_in_plane(vehicle, eta0=scenario.eta0, nu0=scenario.nu0,
                              thrust_offset=scenario.thrust_offset, buoyancy_ratio=plant_ratio,
                              callable_controller=controller.startswith(CALLABLE_PREFIX))
    return inactive_options(
        vehicle=vehicle, engine=fields["engine"],
        controller=None if controller.startswith(CALLABLE_PREFIX) else controller,
        gains=gains, gain_overrides=dict(fields["gains"]),
        param_overrides=dict(fields["vehicle"]), perturbation=dict(fields["perturbation"]),
        scenario_overrides=dict(fields["scenario"]),
        engine_options=dict(fields["engine_options"]), seed=fields["seed"],
        noise_std=fields["noise_std"], current=scenario.current, n_steps=scenario.n_steps,
        in_plane=in_plane)


def _drop(fields: dict, name: str) -> None:
    """Remove the option ``name`` (as :class:`~.vehicles.options.Inactive` names it)."""
    if name == "seed":
        fields["seed"] = 0
        return
    for prefix, key in (("params.", "vehicle"), ("plant_perturbation.", "perturbation")):
        if name.startswith(prefix):
            fields[key] = tuple(p for p in fields[key] if p[0] != name[len(prefix):])
            return
    if name.startswith("current."):  # that field of the current back to its default
        field = name[len("current."):]
        fields["scenario"] = tuple(
            (k, tuple(p for p in v if p[0] != field) if k == "current" else v)
            for k, v in fields["scenario"])
        return
    for key in ("gains", "scenario", "engine_options"):
        fields[key] = tuple(p for p in fields[key] if p[0] != name)


def _check_active(config: RunConfig, scenario, gains) -> None:
    found = inactive_of(type(config), {f.name: getattr(config, f.name)
                                     for f in dataclasses.fields(config)}, scenario, gains)
    if found:
        raise found[0].error()


@functools.cache
def _default(cls):
    """The default instance of a frozen configuration dataclass (built once)."""
    return cls()


def _overrides(value, default) -> dict:
    """The fields of a frozen dataclass ``value`` that differ from ``default``'s."""
    return {f.name: getattr(value, f.name) for f in dataclasses.fields(value)
            if getattr(value, f.name) != getattr(default, f.name)}


def _listify(value):
    if isinstance(value, tuple):
        return [_listify(v) for v in value]
    return value
