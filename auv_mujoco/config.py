"""TOML configuration files: ``[vehicle]``, ``[controller]``, ``[scenario]``.

Example::

    [vehicle]
    mass = 200.0

    [controller]
    K_s = [500.0, 500.0]
    switching = "sat"

    [scenario]
    vehicle = "planar"       # a registered vehicle; dof = 3 | 6 is the alias
    duration = 50.0
    noise_std = 1.0

``[vehicle]`` holds the nominal parameters that differ from the scenario's vehicle's
``defaults`` (Table 1 for the built-in ones). Unknown tables and keys are errors that
suggest the closest valid name; values are validated by :class:`AUVParams`,
:class:`ControllerGains` and :class:`Scenario`, and every error names the file, the
table and the key (``study.toml: [scenario] seed``) and the allowed range. Values nested
deeper than :data:`MAX_DEPTH` are refused; the file must be a regular file of at most
1 MiB (:data:`auv_mujoco.clitools.MAX_CONFIG_BYTES`), read by
:func:`auv_mujoco.clitools.read_toml`.
"""

from __future__ import annotations

import dataclasses
import difflib

from auv_mujoco.clitools import read_toml
from auv_mujoco.controllers import ControllerGains
from auv_mujoco.errors import ConfigError
from auv_mujoco.params import AUVParams
from auv_mujoco.scenario import Scenario
from auv_mujoco.validation import MAX_NESTING, check_nesting
from auv_mujoco.vehicles import vehicle_named

__all__ = ["MAX_DEPTH", "Config", "config_from_dict", "load_config"]

MAX_DEPTH = MAX_NESTING  # tables and arrays in each other; a valid file needs 3 at most
_TABLES = {"vehicle": AUVParams, "controller": ControllerGains, "scenario": Scenario}


@dataclasses.dataclass(frozen=True)
class Config:
    """A validated configuration: nominal parameters, controller gains and scenario
    (with the vehicle)."""

    params: AUVParams = AUVParams()
    gains: ControllerGains = ControllerGains()
    scenario: Scenario = Scenario()

    def simulate_kwargs(self) -> dict:
        """Keyword arguments for :func:`auv_mujoco.simulate` (after the controller)."""
        kw = dataclasses.asdict(self.scenario)
        kw.update(params=self.params, gains=self.gains)
        return kw


def _suggest(name: str, choices) -> str:
    close = difflib.get_close_matches(name, list(choices), n=1, cutoff=0.5)
    hint = f"; did you mean {close[0]!r}?" if close else ""
    return "one of " + ", ".join(sorted(choices)) + hint


def _coerce(value):
    """TOML arrays become tuples (the dataclasses' vector fields)."""
    if isinstance(value, list):
        return tuple(_coerce(v) for v in value)
    return value


def _field(source: str, table: str, key: str | None = None) -> str:
    """The name of a TOML field in errors: ``study.toml: [scenario] seed``."""
    return f"{source}: [{table}]" + ("" if key is None else f" {key}")


def _renamed(exc: ConfigError, cls, table: str, values: dict, source: str) -> ConfigError:
    """``exc`` raised by ``cls`` for ``values``, renamed after the TOML field
    (``Scenario.seed`` -> ``study.toml: [scenario] seed``)."""
    prefix = cls.__name__ + "."
    if exc.field.startswith(prefix):  # a field of the table, from the file or a default
        name = exc.field[len(prefix):]
    elif exc.field.startswith("perturbation.") and "plant_perturbation" in values:
        name = "plant_" + exc.field  # AUVParams.perturbed checks plant_perturbation
    else:
        name = exc.field
    return ConfigError(_field(source, table, name), exc.value, exc.expected)


def _build(table: str, cls, values, source: str):
    if not isinstance(values, dict):
        raise ConfigError(_field(source, table), values, "a table of key = value pairs")
    names = list(cls.field_names())  # a Scenario's include the alias dof
    for key in values:
        if key not in names:
            raise ConfigError(_field(source, table, key), values[key], _suggest(key, names))
    kwargs = {k: _coerce(v) for k, v in values.items()}
    if table == "scenario" and isinstance(kwargs.get("plant_perturbation"), dict):
        kwargs["plant_perturbation"] = tuple(sorted(values["plant_perturbation"].items()))
    try:
        return cls(**kwargs)
    except ConfigError as exc:
        raise _renamed(exc, cls, table, values, source) from None
    except TypeError as exc:  # a value of a type the dataclass cannot even hold
        raise ConfigError(_field(source, table), values, str(exc)) from None


def config_from_dict(data: dict, source: str = "config") -> Config:
    """Validate a parsed configuration mapping into a :class:`Config`."""
    if not isinstance(data, dict):
        raise ConfigError(source, data, "a mapping of tables")
    check_nesting(f"{source}: nesting", data, MAX_DEPTH)
    for table in data:
        if table not in _TABLES:
            raise ConfigError(_field(source, table), "table", _suggest(table, _TABLES))
    built = {t: _build(t, cls, data.get(t, {}), source) for t, cls in _TABLES.items()}
    if built["scenario"].plant_perturbation:
        try:
            built["vehicle"].perturbed(dict(built["scenario"].plant_perturbation))
        except ConfigError as exc:
            raise _renamed(exc, Scenario, "scenario", data["scenario"], source) from None
    params = built["vehicle"]
    nominal = vehicle_named(built["scenario"].vehicle).defaults
    if nominal != AUVParams():  # [vehicle] changes the scenario's vehicle's defaults
        params = dataclasses.replace(nominal, **{k: getattr(params, k)
                                                 for k in data.get("vehicle", {})})
    return Config(params=params, gains=built["controller"], scenario=built["scenario"])


def load_config(path) -> Config:
    """Read and validate a TOML file; errors name the file, the table and the key."""
    return config_from_dict(read_toml(path), source=str(path))
