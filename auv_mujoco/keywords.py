"""simulate()'s keywords, checked and grouped before anything is built.

Every keyword of :func:`auv_mujoco.simulate` but the controller is a
:class:`~auv_mujoco.controllers.ControllerGains` field, a
:class:`~auv_mujoco.scenario.Scenario` field or an option of the chosen engine
(:func:`split_options`); :func:`resolve` checks their names and types (an unknown one
names the closest valid name, or the engine that has it) and builds the run's objects
(:class:`RunParts`). ``vehicle=`` (a Scenario field) names the vehicle, ``dof=`` is
its alias; without ``params`` the run's nominal parameters are the vehicle's
``defaults``.
"""

from __future__ import annotations

from typing import NamedTuple

from auv_mujoco.controllers import ControllerGains
from auv_mujoco.engines import ENGINES
from auv_mujoco.errors import ConfigError
from auv_mujoco.params import AUVParams
from auv_mujoco.scenario import Scenario
from auv_mujoco.validation import check_path, closest_name
from auv_mujoco.vehicles import vehicle_named

__all__ = ["RunParts", "overridden", "resolve", "split_options", "unknown_option"]

VEHICLE_KEYWORDS = ("vehicle", "dof")  # one choice: the vehicle and its alias


def split_options(options: dict) -> tuple[dict, dict, dict]:
    """Route keyword options to (gains, scenario, engine) by field name."""
    gains, scenario, engine = {}, {}, {}
    g_names, s_names = set(ControllerGains.field_names()), set(Scenario.field_names())
    for key, value in options.items():
        (gains if key in g_names else scenario if key in s_names else engine)[key] = value
    return gains, scenario, engine


def overridden(base: dict, changes: dict) -> dict:
    """simulate() keywords ``base`` with ``changes`` on top, ``vehicle`` and its alias
    ``dof`` counting as one keyword (a change of either replaces the base's vehicle)."""
    if any(k in changes for k in VEHICLE_KEYWORDS):
        base = {k: v for k, v in base.items() if k not in VEHICLE_KEYWORDS}
    return {**base, **changes}


def unknown_option(key: str, engine: str, known, engine_options) -> str:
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
            raise ConfigError(key, value, unknown_option(key, engine, known, engine_options))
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
    of ``engine``, else a ConfigError naming it with the closest valid name.
    ``vehicle`` names a registered vehicle (``dof=3|6`` is the alias of the planar and
    the free one; both given must agree); ``params`` None: the vehicle's ``defaults``."""
    _check_arguments(engine, params, gains, options)
    g_opts, s_opts, e_opts = split_options(options)
    scenario = Scenario(duration=duration, dt=dt, seed=seed, noise_std=noise_std, **s_opts)
    params = vehicle_named(scenario.vehicle).defaults if params is None else params
    gains = (ControllerGains() if gains is None else gains).replace(**g_opts)
    return RunParts(scenario, params, gains, e_opts)

