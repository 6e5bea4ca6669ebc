"""What each AUV suite task takes, in one declaration (:data:`TASK_OPTIONS`), and the
checks of ``task_kwargs`` and ``environment_kwargs`` against it.

Every keyword a task accepts acts on its episodes; a keyword it does not list is
refused, naming the closest valid one, or saying which task (or which other part of
the package: :data:`ELSEWHERE`) it acts on. Values are checked by the validators
``simulate`` and ``Scenario`` use for the same quantity (a seed as ``Scenario.seed``, a
time limit as ``Scenario.duration``: a whole number of steps, at most
``scenario.MAX_STEPS``; a control step as ``Scenario.dt``), before anything is built,
and kept as given (a number is never rounded or cast to another kind).
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from auv_mujoco.errors import ConfigError
from auv_mujoco.scenario import MAX_STEPS, _check_whole_steps
from auv_mujoco.suite.actions import LIMITS, limits_of
from auv_mujoco.validation import (
    check_int,
    check_positive,
    check_range,
    check_vector,
    closest_name,
)
from auv_mujoco.vehicles import FREE, PLANAR

__all__ = ["CONTROL_TIMESTEP", "ELSEWHERE", "ENVIRONMENT_OPTIONS", "MAX_SEED", "MAX_SUB_STEPS",
           "MAX_THRUST_LIMIT", "PHYSICS_TIMESTEP", "SIX_DOF_GAINS", "SIX_DOF_TASKS",
           "TASK_OPTIONS", "TASK_VEHICLES", "check_environment_kwargs", "check_mapping",
           "check_task_kwargs", "control_steps", "episode_steps"]

PHYSICS_TIMESTEP = 0.001  # [s] models/auv.xml and models/auv6.xml (checked when built)
CONTROL_TIMESTEP = 0.01  # [s] default: 10 physics steps
MAX_SEED = 2**32 - 1  # np.random.RandomState takes seeds up to this
MAX_CONTROL_TIMESTEP = 1.0  # [s] as Scenario.dt
MAX_SUB_STEPS = round(MAX_CONTROL_TIMESTEP / PHYSICS_TIMESTEP)
MAX_THRUST_LIMIT = 1e6  # [N, N m] 200 times the defaults; MuJoCo refuses controls past 1e10
MAX_DEPTH_OFFSET = 1e4  # [m] Scenario.position_limit's default: farther is a runaway
MAX_TILT_OFFSET = math.pi / 2  # [rad] pitch beyond it leaves the ZYX Euler range

# The ONE declaration: per task, the task_kwargs it accepts, every one acting on its
# episodes (time_limit: their length; random: their starts, targets and disturbance
# seeds; thrust_limits: the action's scale and the actuators' ctrlrange; noise_std: the
# Eq. 33 disturbance; depth_offset, tilt_offset: the 6-DOF start).
_COMMON = ("time_limit", "random", "thrust_limits")
TASK_OPTIONS: dict[str, tuple[str, ...]] = {
    "track_lissajous": _COMMON,
    "track_noise": (*_COMMON, "noise_std"),
    "track_circle": _COMMON,
    "station_keep": _COMMON,
    "depth_track": (*_COMMON, "depth_offset", "tilt_offset"),
}
# Per task, the vehicle it runs (a name of auv_mujoco.vehicles.VEHICLES): its model,
# motors, thrust limits' type and state.
TASK_VEHICLES: dict[str, str] = {
    "track_lissajous": PLANAR.name,
    "track_noise": PLANAR.name,
    "track_circle": PLANAR.name,
    "station_keep": PLANAR.name,
    "depth_track": FREE.name,
}
SIX_DOF_TASKS = tuple(t for t, v in TASK_VEHICLES.items() if v == FREE.name)
# ControllerGains fields that act on a 6-DOF task only (the depth and attitude regulator):
# the free vehicle's own gains.
SIX_DOF_GAINS = FREE.gains
# Options of simulate/Scenario that no suite task has: name -> what to do instead.
ELSEWHERE = {
    "current": "no suite task has a current (simulate(..., current=...) has one)",
    "thrust_offset": "the suite's 6-DOF vehicle has its thrust line through the centre of "
                     "gravity (simulate(..., dof=6, thrust_offset=...) moves it)",
    "dof": "the task fixes it (depth_track is the 6-DOF task)",
    "duration": "time_limit [s] is the suite's episode length",
    "seed": "random (an integer seed or a numpy RandomState) seeds the suite's tasks",
    "dt": "environment_kwargs control_timestep [s] is the suite's control step",
    "control_timestep": "it is an environment keyword: "
                        "environment_kwargs={'control_timestep': ...}",
    "n_sub_steps": "it is an environment keyword: environment_kwargs={'n_sub_steps': ...}",
    "environment_kwargs": "pass it as load's own environment_kwargs argument",
}
# environment_kwargs, all acting: the control step (control_timestep [s] or n_sub_steps,
# not both), the observation's form, and when kinematics are refreshed (legacy_step: the
# rendered frame and derived quantities; the trajectory is the same).
ENVIRONMENT_OPTIONS = ("control_timestep", "n_sub_steps", "flat_observation", "legacy_step")


def check_mapping(field: str, kwargs) -> dict:
    """``kwargs`` (None or a mapping of keyword names) as a dict."""
    if kwargs is None:
        return {}
    if not isinstance(kwargs, Mapping):
        raise ConfigError(field, kwargs, "None or a mapping of keyword names to values")
    for key in kwargs:
        if not isinstance(key, str):
            raise ConfigError(field, key, "keyword names (strings) as the mapping's keys")
    return dict(kwargs)


def _unknown(field: str, key: str, value, allowed, where: str) -> ConfigError:
    hint = ""
    others = [t for t, names in TASK_OPTIONS.items() if key in names]
    if key in ELSEWHERE:
        hint = f" ({key}: {ELSEWHERE[key]})"
    elif others:
        hint = f" ({key} acts only on {', '.join(others)})"
    elif (near := closest_name(key, allowed)) is not None:
        hint = f" (did you mean {near}?)"
    return ConfigError(f"{field}.{key}", value, f"{where}: {', '.join(allowed)}{hint}")


def _check_bool(field: str, value) -> bool:
    if not isinstance(value, (bool, np.bool_)):
        raise ConfigError(field, value, "True or False")
    return bool(value)


def control_steps(control_timestep, physics_timestep: float = PHYSICS_TIMESTEP) -> int:
    """Physics steps per control step; ConfigError unless ``control_timestep`` is in
    (0, 1] s (as ``Scenario.dt``) and a whole number of physics steps."""
    dt = check_range("control_timestep", control_timestep, 0.0, MAX_CONTROL_TIMESTEP,
                     hi_open=False)
    ratio = dt / physics_timestep
    n = round(ratio)
    if n < 1 or abs(ratio - n) > 1e-8:
        raise ConfigError("control_timestep", control_timestep,
                          f"a whole multiple of the physics timestep {physics_timestep:g} s "
                          f"(control_timestep / physics timestep = {ratio:g})")
    return n


def check_environment_kwargs(environment_kwargs) -> dict:
    """Checked ``environment_kwargs`` for ``control.Environment``: ``n_sub_steps`` (from
    ``control_timestep`` [s], default 0.01 s, or given, 1 to :data:`MAX_SUB_STEPS`),
    ``flat_observation`` and ``legacy_step`` (booleans), as given."""
    kwargs = check_mapping("environment_kwargs", environment_kwargs)
    for key, value in kwargs.items():
        if key not in ENVIRONMENT_OPTIONS:
            raise _unknown("environment_kwargs", key, value, ENVIRONMENT_OPTIONS,
                           "one of")
    if "n_sub_steps" in kwargs:
        if "control_timestep" in kwargs:
            raise ConfigError("environment_kwargs", kwargs,
                              "control_timestep or n_sub_steps, not both")
        n = check_int("n_sub_steps", kwargs["n_sub_steps"], minimum=1)
        if n > MAX_SUB_STEPS:
            raise ConfigError("n_sub_steps", kwargs["n_sub_steps"],
                              f"an integer from 1 to {MAX_SUB_STEPS} (a control step of at "
                              f"most {MAX_CONTROL_TIMESTEP:g} s)")
        kwargs["n_sub_steps"] = n
    else:
        kwargs["n_sub_steps"] = control_steps(kwargs.pop("control_timestep", CONTROL_TIMESTEP))
    for key in ("flat_observation", "legacy_step"):
        if key in kwargs:
            kwargs[key] = _check_bool(key, kwargs[key])
    return kwargs


def episode_steps(time_limit, control_timestep: float) -> int:
    """Control steps in an episode of ``time_limit`` [s]: a whole number from 1 to
    ``MAX_STEPS`` (as ``Scenario.duration`` with ``dt`` the control step)."""
    t = check_positive("time_limit", time_limit)
    steps = t / control_timestep
    if steps < 1 - 1e-9 or steps > MAX_STEPS:
        raise ConfigError("time_limit", time_limit,
                          f"from one control step ({control_timestep:g} s) to {MAX_STEPS:.0e} "
                          f"control steps ({MAX_STEPS * control_timestep:g} s)")
    _check_whole_steps(t, control_timestep, field="time_limit", step="control_timestep")
    return max(1, math.floor(steps + 0.5))


def _random(value):
    if value is None or isinstance(value, np.random.RandomState):
        return value
    seed = check_int("random", value) if not isinstance(value, np.random.Generator) else None
    if seed is None or not 0 <= seed <= MAX_SEED:
        raise ConfigError("random", value, f"None, a numpy RandomState or an integer seed "
                          f"from 0 to {MAX_SEED}")
    return value


def _thrust_limits(kind):
    def check(value):
        if value is None or isinstance(value, kind):
            return value
        if isinstance(value, tuple(LIMITS.values())):
            raise ConfigError("thrust_limits", value, f"a {kind.__name__} or "
                              f"{len(kind().names)} positive numbers ({', '.join(kind().names)})")
        limits = check_vector("thrust_limits", value, len(kind().names), positive=True,
                              allow_zero=False)
        for i, x in enumerate(limits):
            if x > MAX_THRUST_LIMIT:
                raise ConfigError(f"thrust_limits[{i}]", value[i],
                                  f"> 0 and at most {MAX_THRUST_LIMIT:g} (N or N m)")
        return limits
    return check


def _at_most(field: str, maximum: float, unit: str):
    def check(value):
        x = check_positive(field, value, allow_zero=True)
        if x > maximum:
            raise ConfigError(field, value, f"from 0 to {maximum:g} {unit}")
        return value
    return check


def _kept(check):
    """A validator that returns the value as given once it passes."""
    def kept(value):
        check(value)
        return value
    return kept


_CHECKS = {
    "random": _random,
    "noise_std": _kept(lambda v: check_positive("noise_std", v, allow_zero=True)),
    "depth_offset": _at_most("depth_offset", MAX_DEPTH_OFFSET, "m"),
    "tilt_offset": _at_most("tilt_offset", MAX_TILT_OFFSET, "rad"),
}


def check_task_kwargs(task: str, task_kwargs, n_sub_steps: int,
                      default_time_limit: float) -> dict:
    """Checked ``task_kwargs`` of ``task`` (one of :data:`TASK_OPTIONS`) for a control
    step of ``n_sub_steps`` physics steps: the given keywords, values as given
    (``time_limit`` None or absent: ``default_time_limit`` [s], rounded up to a whole
    control step;
    ``thrust_limits`` a sequence: as a tuple of floats)."""
    kwargs = check_mapping("task_kwargs", task_kwargs)
    allowed = TASK_OPTIONS[task]
    for key, value in kwargs.items():
        if key not in allowed:
            raise _unknown("task_kwargs", key, value, allowed, f"a keyword of task {task!r}")
    h = n_sub_steps * PHYSICS_TIMESTEP
    if kwargs.get("time_limit") is None:
        kwargs["time_limit"] = math.ceil(default_time_limit / h - 1e-9) * h
    episode_steps(kwargs["time_limit"], h)
    kind = limits_of(TASK_VEHICLES[task])
    if "thrust_limits" in kwargs:
        kwargs["thrust_limits"] = _thrust_limits(kind)(kwargs["thrust_limits"])
    for key, check in _CHECKS.items():
        if key in kwargs:
            kwargs[key] = check(kwargs[key])
    return kwargs
