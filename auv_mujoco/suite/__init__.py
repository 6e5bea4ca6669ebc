"""dm_control task suite for the AUV: ``load(task_name)`` -> ``control.Environment``.

Tasks (``ALL_TASKS``): ``track_lissajous`` (the paper's path), ``track_noise`` (with
the Eq. 33 disturbance), ``track_circle``, ``station_keep``, and ``depth_track`` (the
vehicle free in six degrees of freedom on the paper's path, holding depth and level
attitude); each task's vehicle (:data:`TASK_VEHICLES`) selects its model, motors,
thrust limits and observed pose. ``task_kwargs`` go to the task factory (``random``,
``time_limit`` [s], a whole number of control steps, ``thrust_limits``, ``noise_std``
for ``track_noise``, ``depth_offset``, ``tilt_offset`` for ``depth_track``:
:data:`TASK_OPTIONS`, every one acting; any other is refused); ``environment_kwargs``
to ``control.Environment`` (``control_timestep`` [s], default 0.01, a whole number of
1 ms physics steps; ``flat_observation``...). An environment after ``close()``, copied
or pickled: see :mod:`auv_mujoco.suite.common`. ``policy`` runs the study's controllers
as dm_env policies. See ``README.md`` beside this file for adding the domain to
``dm_control.suite``.

Importing this package on a machine without a display, with ``MUJOCO_GL`` unset, sets
``MUJOCO_GL`` to an off-screen backend (``egl``, else ``osmesa``) before dm_control is
imported (:mod:`auv_mujoco.glenv`), so rendering works and GLFW does not warn.
"""

from __future__ import annotations

from auv_mujoco import glenv

glenv.configure()  # before dm_control's first import: it reads MUJOCO_GL then

from auv_mujoco.errors import ConfigError  # noqa: E402
from auv_mujoco.suite import auv  # noqa: E402
from auv_mujoco.suite.actions import THRUST_LIMITS, THRUST_LIMITS6  # noqa: E402
from auv_mujoco.suite.common import CONTROL_TIMESTEP, REWARD  # noqa: E402
from auv_mujoco.suite.options import TASK_OPTIONS, TASK_VEHICLES  # noqa: E402
from auv_mujoco.suite.policy import ControllerPolicy  # noqa: E402

__all__ = [
    "ALL_TASKS",
    "CONTROL_TIMESTEP",
    "DOMAIN",
    "REWARD",
    "TASKS_BY_TAG",
    "TASK_OPTIONS",
    "TASK_VEHICLES",
    "THRUST_LIMITS",
    "THRUST_LIMITS6",
    "ControllerPolicy",
    "load",
]

DOMAIN = "auv"
ALL_TASKS = tuple(auv.SUITE)
TASKS_BY_TAG = {tag: tuple(auv.SUITE.tagged(tag)) for tag in ("benchmarking", "tracking",
                                                              "station", "six_dof")}


def load(task_name: str, task_kwargs: dict | None = None,
         environment_kwargs: dict | None = None):
    """Build the AUV task ``task_name`` (one of :data:`ALL_TASKS`), an
    :class:`~auv_mujoco.suite.common.AUVEnvironment`.

    ``task_kwargs``: the task's keywords (:data:`TASK_OPTIONS`); ``environment_kwargs``:
    ``control_timestep`` [s] or ``n_sub_steps``, ``flat_observation``, ``legacy_step``.
    Raises ConfigError naming an unknown task or keyword (and the closest valid one), or
    a bad value, before anything is built.
    """
    if not isinstance(task_name, str) or task_name not in auv.SUITE:
        raise ConfigError("task_name", task_name, "one of " + ", ".join(ALL_TASKS))
    return auv.build(task_name, task_kwargs, environment_kwargs)
