"""Sweep configuration files (TOML), in the style of the run's configuration files.

The ``[vehicle]``, ``[controller]`` and ``[scenario]`` tables are those of
:mod:`auv_mujoco.config` (the same file works for ``python -m auv_mujoco.run``): the
nominal Table 1 parameters the controller knows, the base gains, and the scenario. In a
sweep, ``scenario.duration``/``dt`` are defaults of the sweep's, ``seed``,
``noise_std`` and ``plant_perturbation`` a one-point axis, unless ``[sweep]`` sets them.

``[sweep]`` holds the :class:`SweepSpec` axes and options and where to run and write
(``workers``, ``dask``, ``out``), with sub-tables ``[sweep.perturb]`` and
``[sweep.gains]`` (product grids ``field = [values...]``), ``[sweep.random]`` (seeded
draws: ``draws``, ``seed``, ``noise = [lo, hi]``, ``perturb = {field = r}``) and
``[sweep.engine_options.<engine>]``. Unknown tables and keys are errors naming them, and
so are values of the wrong type and tables or arrays nested more than
:data:`~auv_mujoco.validation.MAX_NESTING` deep. ``[sweep.random]`` replaces the seeds,
noise and perturb axes: it cannot be combined with ``[sweep]`` ``seeds``, ``noise`` or
``perturb`` nor with ``[scenario]`` ``seed``, ``noise_std`` or ``plant_perturbation``;
``workers`` (a local pool) and ``dask`` (a cluster) exclude each other. Example::

    [sweep]
    controllers = ["fsmc", "hybrid"]
    seeds = "0:4"            # the 4 seeds 0, 1, 2, 3 (as [0, 1, 2, 3])
    noise = [0.1, 1.0, 10.0, 100.0]
    duration = 20.0
    [sweep.perturb]
    mass = [-0.2, 0.0, 0.2]
"""

from __future__ import annotations

import dataclasses
import os
from pathlib import Path

from auv_mujoco.clitools import read_toml
from auv_mujoco.config import config_from_dict
from auv_mujoco.errors import ConfigError
from auv_mujoco.processes import check_workers
from auv_mujoco.scenario import ALIASES
from auv_mujoco.sweep.grid import SweepSpec
from auv_mujoco.sweep.parse import parse_seeds
from auv_mujoco.validation import MAX_NESTING, check_nesting, check_path

__all__ = ["EXECUTION_KEYS", "load_sweep_file", "sweep_from_dict"]

EXECUTION_KEYS = ("workers", "dask", "out")
FROM_TABLES = ("vehicle", "base_gains", "scenario")
SCENARIO_AS_SWEEP = {"duration": "duration", "dt": "dt"}
SCENARIO_AS_AXIS = {"seed": "seeds", "noise_std": "noise"}
RANDOM_REPLACES = {"sweep": ("seeds", "noise", "perturb"),
                   "scenario": ("seed", "noise_std", "plant_perturbation")}


def _changed(obj, keys) -> dict:
    return {k: getattr(obj, k) for k in keys}


def sweep_from_dict(data: dict, source: str = "config") -> tuple[dict, dict]:
    """``(spec_kwargs, execution)`` of a parsed sweep file (see the module docstring)."""
    if not isinstance(data, dict):
        raise ConfigError(source, data, "a mapping of tables")
    for table, value in data.items():
        items = value.items() if isinstance(value, dict) else ()
        for key, item in items:  # bounded, so no later step recurses too deep
            check_nesting(f"{source}[{table}].{key}", item, MAX_NESTING)
    data = dict(data)
    sweep = data.pop("sweep", {})
    if not isinstance(sweep, dict):
        raise ConfigError(f"{source}[sweep]", sweep, "a table of key = value pairs")
    sweep = dict(sweep)
    allowed = [f.name for f in dataclasses.fields(SweepSpec) if f.name not in FROM_TABLES]
    allowed += list(EXECUTION_KEYS)
    for key in sweep:
        if key not in allowed:
            raise ConfigError(f"{source}[sweep].{key}", sweep[key], "one of " + ", ".join(allowed))
    _check_exclusive(data, sweep, source)
    base = config_from_dict(data, source)  # validates [vehicle], [controller], [scenario]
    tables = {t: dict(data.get(t, {})) for t in ("vehicle", "controller", "scenario")}
    spec = {"vehicle": _changed(base.params, tables["vehicle"]),
            "base_gains": _changed(base.gains, tables["controller"])}
    given = set(tables["scenario"])
    for key, name in SCENARIO_AS_SWEEP.items():
        if key in given:
            spec[name] = getattr(base.scenario, key)
    for key, name in SCENARIO_AS_AXIS.items():
        if key in given:
            spec[name] = (getattr(base.scenario, key),)
    if "plant_perturbation" in given:
        spec["perturb"] = {k: (v,) for k, v in base.scenario.plant_perturbation}
    spec["scenario"] = _changed(base.scenario, sorted(
        {ALIASES.get(k, k) for k in given}  # dof=6 is vehicle="free"
        - set(SCENARIO_AS_SWEEP) - set(SCENARIO_AS_AXIS) - {"plant_perturbation"}))
    execution = _execution({k: sweep.pop(k) for k in EXECUTION_KEYS if k in sweep}, source)
    if isinstance(sweep.get("seeds"), str):
        sweep["seeds"] = parse_seeds(f"{source}[sweep].seeds", sweep["seeds"])
    spec.update(sweep)
    return spec, execution


def _check_exclusive(data: dict, sweep: dict, source: str) -> None:
    """Keys that exclude each other: random draws vs the axes they replace, a local
    pool vs a Dask cluster."""
    if "workers" in sweep and "dask" in sweep:
        raise ConfigError(f"{source}[sweep].workers", sweep["workers"],
                          f"no workers with {source}[sweep].dask (the Dask cluster's workers "
                          "run the sweep; workers sizes a local pool)")
    if "random" not in sweep:
        return
    scenario = data.get("scenario", {})
    given = {"sweep": sweep, "scenario": scenario if isinstance(scenario, dict) else {}}
    for table, keys in RANDOM_REPLACES.items():
        for key in keys:
            if key in given[table]:
                raise ConfigError(f"{source}[{table}].{key}", given[table][key],
                                  f"no {key} with {source}[sweep.random] (the random draws "
                                  "replace the seeds, noise and perturb axes: set "
                                  "[sweep.random] seed, noise and perturb instead)")


def _execution(execution: dict, source: str) -> dict:
    """``workers`` (an integer >= 0), ``dask`` (a scheduler address), ``out`` (a path)."""
    p = f"{source}[sweep]."
    if "workers" in execution:
        execution["workers"] = check_workers(p + "workers", execution["workers"], minimum=0)
    if "dask" in execution:
        dask = execution["dask"]
        if not isinstance(dask, str) or not dask.strip():
            raise ConfigError(p + "dask", dask, "a scheduler address, e.g. "
                              "'tcp://127.0.0.1:8786'")
    if "out" in execution:
        execution["out"] = Path(check_path(p + "out", execution["out"]))
    return execution


def load_sweep_file(path) -> tuple[dict, dict]:
    """Read ``path`` and return :func:`sweep_from_dict` of it; errors name the file."""
    if not isinstance(path, (str, os.PathLike)):
        raise ConfigError("--config", path, "a TOML file path")
    return sweep_from_dict(read_toml(path), source=str(path))
