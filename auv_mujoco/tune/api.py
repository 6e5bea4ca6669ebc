"""``auv_mujoco.tune.tune``: run a study to its total and write its outputs."""

from __future__ import annotations

import dataclasses

from auv_mujoco.errors import ConfigError
from auv_mujoco.outputs import claim_directory
from auv_mujoco.tune.driver import StudyRun, run_study
from auv_mujoco.tune.report import write_outputs
from auv_mujoco.tune.spec import TuneSpec
from auv_mujoco.tune.storage import open_storage

__all__ = ["TuneResult", "tune"]


@dataclasses.dataclass
class TuneResult:
    """The Optuna ``study``, the ``summary`` of :func:`write_outputs` (None with
    ``write=False``) and what this call ran (``run``: trials, seconds inside simulate,
    wall seconds)."""

    study: object
    summary: dict | None
    run: StudyRun


def tune(spec: TuneSpec | None = None, *, progress: bool = False, write: bool = True,
         **fields) -> TuneResult:
    """Run ``spec`` (or ``TuneSpec(**fields)``) until its study holds ``spec.trials``
    finished trials, then (``write``) write its outputs into ``spec.out``.

    A rerun with the same storage and study name continues the study; the output
    directory is locked for the call (another job writing there is refused)."""
    if spec is None:
        spec = TuneSpec(**fields)
    elif fields:
        spec = dataclasses.replace(spec, **fields)
    if not isinstance(spec, TuneSpec):
        raise ConfigError("spec", spec, "a TuneSpec")
    lock = claim_directory(spec.out, "--out", reuse=True)
    try:
        open_storage(spec.storage_url)  # an unreachable URL: one line, before any work
        study, run = run_study(spec, progress=progress)
        summary = write_outputs(study, spec) if write else None
    finally:
        lock.release()
    return TuneResult(study, summary, run)
