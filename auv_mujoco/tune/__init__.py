"""Which gains are best? Multi-objective tuning of the controllers' gains on Optuna.

    from auv_mujoco.tune import TuneSpec, tune

    result = tune(TuneSpec(family="hybrid", trials=1000, workers=2, out="runs/tune"))
    result.summary["verdict_text"]      # is the paper's point dominated, by how much

Objectives (minimised): tracking (RMS |e| after the transient), chattering (RMS of tau
above 5 Hz), effort (RMS tau); see :mod:`auv_mujoco.tune.objectives`. The study lives
in an Optuna storage (a SQLite file by default, any RDB URL, or a local journal file) and resumes to
its total exactly; see :mod:`auv_mujoco.tune.driver`. Command line:
``python -m auv_mujoco.tune --help``.
"""

from auv_mujoco.tune.api import TuneResult, tune
from auv_mujoco.tune.objectives import OBJECTIVES
from auv_mujoco.tune.space import FAMILIES, PARAMETERS, SearchSpace
from auv_mujoco.tune.spec import TuneSpec

__all__ = ["FAMILIES", "OBJECTIVES", "PARAMETERS", "SearchSpace", "TuneResult", "TuneSpec",
           "tune"]
