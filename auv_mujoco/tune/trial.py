"""One trial: draw gains, simulate every scenario, return the objectives.

:class:`Objective` is what each worker hands to ``study.optimize``. A trial whose run
diverges or fails in any other way (a gain the controller refuses, an objective that is
not a finite number...) is *failed with a reason*: the reason is stored as the trial's
``failure`` attribute and the trial ends in Optuna's FAIL state; the study goes on. A
complete trial stores the objectives' own values (``objectives``: m, N, N), the gains it
ran (``gains``) and the seconds spent inside ``simulate`` (``sim_s``) as attributes; its
study values are their ``log10``.
"""

from __future__ import annotations

import math
import time

from auv_mujoco.errors import AUVError, DivergenceError
from auv_mujoco.tune.objectives import aggregate, measure, to_study_values
from auv_mujoco.tune.space import gains_from
from auv_mujoco.tune.spec import TuneSpec
from auv_mujoco.tune.storage import FAILURE_ATTR

__all__ = ["Objective", "TrialFailed", "evaluate"]


class TrialFailed(Exception):
    """A trial that could not be measured (its reason is on the trial)."""


def evaluate(spec: TuneSpec, values: dict, *, engine: str | None = None,
             controller: str | None = None,
             drop_inactive: bool = False) -> tuple[dict, float]:
    """The aggregated objectives of ``values`` (gains) over the spec's scenarios, and
    the seconds spent inside simulate(); raises what simulate() raises.
    ``drop_inactive``: leave out the values that do not act on ``controller`` (a
    baseline of another controller than the tuned one) instead of refusing them."""
    from auv_mujoco.runconfig import RunConfig
    from auv_mujoco.simulate import simulate

    gains = gains_from(values)
    family = controller or spec.family
    per, sim_s = [], 0.0
    for kwargs in spec.scenarios():
        config = RunConfig.from_options(family, engine or spec.engine, gains=gains,
                                        drop_inactive=drop_inactive, **kwargs)
        start = time.perf_counter()
        result = simulate(config)
        sim_s += time.perf_counter() - start
        per.append(measure(result, spec.window_from))
    return aggregate(per, spec.aggregate), sim_s


def _check_finite(objectives: dict) -> None:
    """A NaN or infinite objective is a measured failure (Optuna would fail the trial
    without a reason, and the study would redraw it forever)."""
    bad = {k: v for k, v in objectives.items() if not math.isfinite(v)}
    if bad:
        raise ArithmeticError("non-finite objective " + ", ".join(f"{k}={v!r}"
                                                                  for k, v in bad.items()))


def failure_reason(exc: BaseException) -> str:
    if isinstance(exc, DivergenceError):
        return "diverged: " + str(exc)
    return f"{type(exc).__name__}: " + " ".join(str(exc).split())


class Objective:
    """``study.optimize``'s function for ``spec`` (see the module docstring).
    ``on_start(trial)`` runs first in every trial (after Optuna created it): the worker
    notes the trial as its own and releases its claim lock there."""

    def __init__(self, spec: TuneSpec, on_start=None):
        self.spec = spec
        self.space = spec.space
        self.on_start = on_start
        self.sim_s = 0.0

    def __call__(self, trial):
        if self.on_start is not None:
            self.on_start(trial)
        values = self.space.suggest(trial)
        try:
            objectives, sim_s = evaluate(self.spec, values)
            _check_finite(objectives)
        except (AUVError, ArithmeticError, ValueError) as exc:
            trial.set_user_attr(FAILURE_ATTR, failure_reason(exc))
            raise TrialFailed(failure_reason(exc)) from None
        self.sim_s += sim_s
        trial.set_user_attr("result", {"objectives": objectives, "sim_s": sim_s,
                                       "gains": {k: v for k, v in values.items()}})
        return to_study_values(objectives, self.spec.objectives)
