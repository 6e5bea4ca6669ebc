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

from auv_mujoco.versions import config_hash

__all__ = ["SCHEMA", "RunConfig", "freeze", "pairs"]

SCHEMA = 1  # bump when the meaning of a stored record changes: it enters every key


def freeze(value):
    """Lists become tuples (recursively), so a value is hashable and compares by value."""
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
    def of(cls, controller: str, engine: str, scenario, params, gains,
           engine_options: dict | None = None, t_from: float = 0.0) -> RunConfig:
        """The canonical configuration of a run built from its objects (a
        :class:`~auv_mujoco.scenario.Scenario`, :class:`~auv_mujoco.params.AUVParams`
        and :class:`~auv_mujoco.controllers.ControllerGains`): only non-default values."""
        from auv_mujoco.controllers import ControllerGains
        from auv_mujoco.params import AUVParams
        from auv_mujoco.scenario import Scenario

        top = ("duration", "dt", "seed", "noise_std", "plant_perturbation")
        return cls(controller=controller, engine=engine, duration=scenario.duration,
                   dt=scenario.dt, seed=scenario.seed, noise_std=scenario.noise_std,
                   perturbation=dict(scenario.plant_perturbation),
                   vehicle=_overrides(params, AUVParams()),
                   gains=_overrides(gains, ControllerGains()),
                   scenario={k: v for k, v in _overrides(scenario, Scenario()).items()
                             if k not in top},
                   engine_options=dict(engine_options or {}), t_from=t_from)

    @property
    def perturbation_size(self) -> float:
        """Largest relative parameter error ``max_i |delta_i|`` (0 for the nominal plant)."""
        return max((abs(v) for _, v in self.perturbation), default=0.0)

    def simulate_kwargs(self) -> dict:
        """Keyword arguments of :func:`auv_mujoco.simulate` for this run."""
        from auv_mujoco.controllers import ControllerGains
        from auv_mujoco.params import AUVParams

        kwargs = {"duration": self.duration, "dt": self.dt, "seed": self.seed,
                  "noise_std": self.noise_std, "params": AUVParams(**dict(self.vehicle)),
                  "gains": ControllerGains(**dict(self.gains)),
                  "plant_perturbation": dict(self.perturbation)}
        kwargs.update(dict(self.scenario))
        kwargs.update(dict(self.engine_options))
        return kwargs


def _overrides(value, default) -> dict:
    """The fields of a frozen dataclass ``value`` that differ from ``default``'s."""
    return {f.name: getattr(value, f.name) for f in dataclasses.fields(value)
            if getattr(value, f.name) != getattr(default, f.name)}


def _listify(value):
    if isinstance(value, tuple):
        return [_listify(v) for v in value]
    return value
