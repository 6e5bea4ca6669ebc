"""The unit of work of a sweep: one :func:`simulate` call, reduced to a small record.

:func:`run_one` is a top-level function so any executor can pickle it by reference
(a local process pool, a Dask cluster). It returns plain data, never the trajectory:
the configuration, its key, the outcome and the steady-state metrics (``None`` where
a value is undefined or not finite, e.g. every metric of a diverged run). A
:class:`DivergenceError` is an outcome (``"diverged"``, with where and why), not a
failure of the sweep; any other exception propagates and the run stays missing.
"""

from __future__ import annotations

import functools
import math
import time

from auv_mujoco.errors import DivergenceError
from auv_mujoco.metrics import max_abs_error
from auv_mujoco.runconfig import SCHEMA, RunConfig
from auv_mujoco.versions import versions

__all__ = ["METRIC_NAMES", "OUTCOMES", "json_safe", "run_one"]

OUTCOMES = ("ok", "diverged")
METRIC_NAMES = ("e_x_max", "e_x_min", "e_y_max", "e_y_min", "rms_e_x", "rms_e_y",
                "final_e_x", "final_e_y", "tv_tau_X", "tv_tau_Y", "tv_tau_N",
                "hf_power_fraction")


@functools.cache
def _versions() -> dict:
    """Package versions, looked up once per worker process (a lookup costs milliseconds)."""
    return versions()


def run_one(config: RunConfig) -> dict:
    """Simulate ``config`` and return its record (see the module docstring)."""
    from auv_mujoco.simulate import simulate

    start = time.perf_counter()
    divergence = None
    try:
        result = simulate(config.controller, config.engine, **config.simulate_kwargs())
        metrics = result.metrics(config.t_from)
        outcome = "ok"
    except DivergenceError as exc:
        metrics = dict.fromkeys(METRIC_NAMES)
        metrics["t_from"] = config.t_from
        divergence = {"t": float(exc.t), "step": int(exc.step), "variable": exc.variable,
                      "value": float(exc.value), "message": str(exc)}
        outcome = "diverged"
    metrics["max_abs_e"] = max_abs_error(metrics)
    metrics["wall_s"] = time.perf_counter() - start
    return json_safe({"schema": SCHEMA, "key": config.key(), "config": config.to_dict(),
                      "outcome": outcome, "metrics": metrics, "divergence": divergence,
                      "versions": dict(_versions())})


def json_safe(value):
    """Non-finite floats become ``None`` (strict JSON has no NaN or infinity)."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_safe(v) for v in value]
    return value
