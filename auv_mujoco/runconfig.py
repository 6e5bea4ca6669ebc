"""One closed-loop run: its full configuration, canonical form and hash.

The one description of a run shared by :func:`auv_mujoco.simulate` (its metadata's
``config_hash`` is :meth:`RunConfig.run_key`), the sweeps (their result files are keyed
by :meth:`RunConfig.key`) and the tuner. A :class:`RunConfig` holds everything
:func:`auv_mujoco.simulate` needs, in a
normalised, hashable, JSON-able form: ``controller`` and ``engine`` names,
``duration`` and ``dt`` [s], disturbance ``seed`` and ``noise_std`` sigma [N, N, N m]
(Eq. 33), the plant's relative parameter changes ``perturbation`` (Eq. 8; the
controller keeps the nominal parameters), overrides of the nominal ``vehicle``
(Table 1 fields), of the controller ``gains``, of further ``scenario`` fields and of
``engine_options``, and the start ``t_from`` [s] of the steady-state window in which
the metrics are taken. Only values that differ from the defaults are stored (a
default value and no value are the same run). :meth:`run_key` hashes the run itself;
:meth:`key` adds ``t_from`` and the record schema, so two sweep runs share a result file
exactly when they are the same run measured the same way.
"""

from __future__ import annotations

import dataclasses
import functools
from typing import NamedTuple

from auv_mujoco.controllers import ControllerGains
from auv_mujoco.engines import ENGINES
from auv_mujoco.errors import ConfigError
from auv_mujoco.params import AUVParams
from auv_mujoco.scenario import Scenario
from auv_mujoco.validation import check_path, closest_name
from auv_mujoco.versions import config_hash

__all__ = ["SCHEMA", "RunConfig", "RunParts", "freeze", "pairs", "resolve", "split_options"]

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


@dataclasses.dataclass(frozen=True)
class RunConfig:
    """The full configuration of one closed-loop run (see the module docstring)."""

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
        set_ = object.__setattr__
        for name in ("duration", "dt", "noise_std", "t_from"):
            set_(self, name, float(getattr(self, name)))
        set_(self, "seed", int(self.seed))
        set_(self, "perturbation",  # a zero change is the nominal value: dropped
             tuple((k, float(v)) for k, v in pairs(self.perturbation) if v != 0.0))
        for name in ("vehicle", "gains", "scenario", "engine_options"):
            set_(self, name, pairs(getattr(self, name)))

    def to_dict(self) -> dict:
        """Plain JSON-able dict (pairs become objects); inverse of :meth:`from_dict`."""
        out = dataclasses.asdict(self)
        for name in ("perturbation", "vehicle", "gains", "scenario", "engine_options"):
            out[name] = {k: _listify(v) for k, v in getattr(self, name)}
        return out

    @classmethod
    def from_dict(cls, data: dict) -> RunConfig:
        return cls(**data)

    def key(self) -> str:
        """:func:`auv_mujoco.versions.config_hash` (SHA-256 prefix of the canonical JSON)
        of the schema version and the configuration (the sweep's record key)."""
        return config_hash({"schema": SCHEMA, "config": self.to_dict()})

    def run_key(self) -> str:
        """The hash of the run alone (everything but the metrics window ``t_from``):
        the ``config_hash`` in every saved run's metadata."""
        config = self.to_dict()
        del config["t_from"]
        return config_hash({"run": config})

    @classmethod
    def from_options(cls, controller: str, engine: str = "analytic", **kwargs) -> RunConfig:
        """The configuration :func:`auv_mujoco.simulate` would run for the same
        arguments (checked the same way, before anything runs)."""
        return cls.of(controller, engine, *resolve(engine, **kwargs))

    def with_options(self, **kwargs) -> RunConfig:
        """This run with some keywords of :func:`auv_mujoco.simulate` changed
        (``controller`` and ``engine`` included)."""
        controller = kwargs.pop("controller", self.controller)
        engine = kwargs.pop("engine", self.engine)
        changed = RunConfig.from_options(controller, engine,
                                         **{**self.simulate_kwargs(), **kwargs})
        return dataclasses.replace(changed, t_from=self.t_from)

    @classmethod
    def of(cls, controller: str, engine: str, scenario, params, gains,
           engine_options: dict | None = None, t_from: float = 0.0) -> RunConfig:
        """The canonical configuration of a run built from its objects (a
        :class:`~auv_mujoco.scenario.Scenario`, :class:`~auv_mujoco.params.AUVParams`
        and :class:`~auv_mujoco.controllers.ControllerGains`): only non-default values."""
        top = ("duration", "dt", "seed", "noise_std", "plant_perturbation")
        return cls(controller=controller, engine=engine, duration=scenario.duration,
                   dt=scenario.dt, seed=scenario.seed, noise_std=scenario.noise_std,
                   perturbation=dict(scenario.plant_perturbation),
                   vehicle=_overrides(params, _default(AUVParams)),
                   gains=_overrides(gains, _default(ControllerGains)),
                   scenario={k: v for k, v in _overrides(scenario, _default(Scenario)).items()
                             if k not in top},
                   engine_options=dict(engine_options or {}), t_from=t_from)

    @property
    def perturbation_size(self) -> float:
        """Largest relative parameter error ``max_i |delta_i|`` (0 for the nominal plant)."""
        return max((abs(v) for _, v in self.perturbation), default=0.0)

    def simulate_kwargs(self) -> dict:
        """Keyword arguments of :func:`auv_mujoco.simulate` for this run."""
        kwargs = {"duration": self.duration, "dt": self.dt, "seed": self.seed,
                  "noise_std": self.noise_std, "params": AUVParams(**dict(self.vehicle)),
                  "gains": ControllerGains(**dict(self.gains)),
                  "plant_perturbation": dict(self.perturbation)}
        kwargs.update(dict(self.scenario))
        kwargs.update(dict(self.engine_options))
        return kwargs


def split_options(options: dict) -> tuple[dict, dict, dict]:
    """Route keyword options to (gains, scenario, engine) by field name."""
    gains, scenario, engine = {}, {}, {}
    g_names, s_names = set(ControllerGains.field_names()), set(Scenario.field_names())
    for key, value in options.items():
        (gains if key in g_names else scenario if key in s_names else engine)[key] = value
    return gains, scenario, engine


def _unknown_option(key: str, engine: str, known, engine_options) -> str:
    """What an unknown keyword should have been: the closest name, or the engine that
    has such an option."""
    owners = [name for name in ENGINES if key in ENGINES.lookup(name).options]
    if owners:
        return f"an option of engine {owners[0]!r}, not of {engine!r}"
    text = (f"a ControllerGains field, a Scenario field or an option of engine {engine!r} "
            f"({', '.join(engine_options) or 'none'})")
    close = closest_name(key, (*known, *engine_options))
    return text + (f"; did you mean {close!r}?" if close else "")


def _check_arguments(engine, params, gains, options: dict) -> None:
    """Types a run needs before anything is built (values: the dataclasses)."""
    if not isinstance(engine, str):
        raise ConfigError("engine", engine, "one of " + ", ".join(map(repr, ENGINES)))
    if params is not None and not isinstance(params, AUVParams):
        raise ConfigError("params", params, "None or an AUVParams, e.g. AUVParams(mass=200.0)")
    if gains is not None and not isinstance(gains, ControllerGains):
        raise ConfigError("gains", gains,
                          "None or a ControllerGains, e.g. ControllerGains(alpha=5.0)")
    known = (*ControllerGains.field_names(), *Scenario.field_names())
    engine_options = ENGINES.lookup(engine).options
    for key, value in options.items():
        if key not in known and key not in engine_options:
            raise ConfigError(key, value, _unknown_option(key, engine, known, engine_options))
        if key.endswith("_path") and value is not None:
            check_path(key, value)


class RunParts(NamedTuple):
    """A run's validated objects: what :func:`auv_mujoco.simulate` builds the loop from."""

    scenario: Scenario
    params: AUVParams
    gains: ControllerGains
    engine_options: dict


def resolve(engine: str = "analytic", *, duration: float = 100.0, dt: float = 1e-3,
            seed: int = 0, noise_std: float = 0.1, params: AUVParams | None = None,
            gains: ControllerGains | None = None, **options) -> RunParts:
    """Check and group :func:`auv_mujoco.simulate`'s keywords (everything but the
    controller): each option is a ControllerGains field, a Scenario field or an option
    of ``engine``, else a ConfigError naming it with the closest valid name."""
    _check_arguments(engine, params, gains, options)
    g_opts, s_opts, e_opts = split_options(options)
    scenario = Scenario(duration=duration, dt=dt, seed=seed, noise_std=noise_std, **s_opts)
    params = AUVParams() if params is None else params
    gains = (ControllerGains() if gains is None else gains).replace(**g_opts)
    return RunParts(scenario, params, gains, e_opts)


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
