"""A tuning study's full, validated description (:class:`TuneSpec`).

Three groups of fields:

- what is searched: ``family``, ``ranges``, ``fixed`` (see :mod:`auv_mujoco.tune.space`);
- what a trial measures: ``objectives``, the scenario (``engine``, ``duration``, ``dt``,
  ``reference``, ``perturb``, ``t_from``) repeated over ``seeds`` x ``noise`` and
  combined by ``aggregate`` (``mean`` or ``worst``);
- how: ``sampler`` (``nsga2``, ``tpe``), ``seed``, ``population``, ``trials`` (the
  study's total), ``workers`` (at most :data:`WORKERS_PER_CPU` per CPU of this
  machine), ``storage`` (default the journal file ``out/study.journal``, see
  :func:`auv_mujoco.tune.storage.default_storage`; ``journal:PATH``, or an Optuna RDB
  URL: ``sqlite:///FILE``, ``postgresql://...``), ``study`` (its name in the storage),
  ``out``, ``confirm`` (re-run the best chattering-free hybrid on MuJoCo).

The first two groups are the study's *definition*: stored with the study, and a rerun
with a different definition under the same storage and name is refused (naming the
field), so one study never mixes trials measured two ways.
"""

from __future__ import annotations

import dataclasses
import os
from pathlib import Path

from auv_mujoco.engines import ENGINES
from auv_mujoco.errors import ConfigError
from auv_mujoco.reference import REFERENCES
from auv_mujoco.scenario import Scenario
from auv_mujoco.tune.objectives import AGGREGATES, OBJECTIVES, default_t_from
from auv_mujoco.tune.space import SearchSpace
from auv_mujoco.validation import (
    check_choice,
    check_finite,
    check_int,
    check_positive,
)

__all__ = ["DEFINITION", "SAMPLERS", "WORKERS_PER_CPU", "TuneSpec", "max_workers"]

SAMPLERS = ("nsga2", "tpe")
DEFINITION = ("family", "ranges", "fixed", "objectives", "engine", "duration", "dt",
              "reference", "perturb", "t_from", "seeds", "noise", "aggregate")
MAX_SCENARIOS = 1000
# simulate()'s names of what it refuses when it builds a run, as this spec's fields.
_RUN_FIELDS = {"controller": "family", "reference": "reference",
               "ControllerGains.": "fixed."}
WORKERS_PER_CPU = 4  # more worker processes than this only share the same CPUs


def max_workers() -> int:
    """The most worker processes a study may start on this machine."""
    return WORKERS_PER_CPU * (os.cpu_count() or 1)


def _pairs(field: str, value) -> tuple:
    if isinstance(value, dict):
        value = tuple(value.items())
    try:
        pairs = tuple((str(k), v) for k, v in value)
    except (TypeError, ValueError):
        raise ConfigError(field, value, "a mapping {name: value}") from None
    return tuple(sorted((k, tuple(v) if isinstance(v, list) else v) for k, v in pairs))


def _floats(field: str, value, *, positive: bool = True) -> tuple[float, ...]:
    if not isinstance(value, (list, tuple)) or not value:
        raise ConfigError(field, value, "a non-empty list of numbers")
    return tuple(check_positive(field, v, allow_zero=True) if positive
                 else check_finite(field, v) for v in value)


@dataclasses.dataclass(frozen=True)
class TuneSpec:
    family: str = "hybrid"
    ranges: tuple = ()
    fixed: tuple = ()
    objectives: tuple[str, ...] = OBJECTIVES
    engine: str = "analytic"
    duration: float = 20.0
    dt: float = 1e-3
    reference: str = "paper"
    perturb: tuple = ()
    t_from: float | None = None
    seeds: tuple[int, ...] = (0,)
    noise: tuple[float, ...] = (0.1,)
    aggregate: str = "mean"
    sampler: str = "nsga2"
    seed: int = 0
    population: int = 50
    trials: int = 100
    workers: int = 1
    storage: str | None = None
    study: str | None = None
    out: Path = Path("runs/tune")
    confirm: bool = True

    def __post_init__(self):
        set_ = object.__setattr__
        set_(self, "ranges", _pairs("ranges", self.ranges))
        set_(self, "fixed", _pairs("fixed", self.fixed))
        self.space  # validates family, ranges and fixed  # noqa: B018
        objectives = tuple(self.objectives) if isinstance(self.objectives, (list, tuple)) \
            else self.objectives
        if not isinstance(objectives, tuple) or len(objectives) < 2:
            raise ConfigError("objectives", self.objectives,
                              "two or three of " + ", ".join(OBJECTIVES))
        for name in objectives:
            check_choice("objectives", name, OBJECTIVES)
        if len(set(objectives)) != len(objectives):
            raise ConfigError("objectives", self.objectives, "each objective once")
        set_(self, "objectives", objectives)
        check_choice("engine", self.engine, ENGINES)
        check_choice("reference", self.reference, REFERENCES)
        check_choice("aggregate", self.aggregate, AGGREGATES)
        check_choice("sampler", self.sampler, SAMPLERS)
        set_(self, "perturb", _pairs("perturb", self.perturb))
        seeds = self.seeds if isinstance(self.seeds, (list, tuple)) else [self.seeds]
        set_(self, "seeds", tuple(check_int("seeds", s, minimum=0) for s in seeds))
        if not self.seeds or len(set(self.seeds)) != len(self.seeds):
            raise ConfigError("seeds", self.seeds, "a non-empty list of distinct seeds")
        set_(self, "noise", _floats("noise", self.noise))
        if len(self.seeds) * len(self.noise) > MAX_SCENARIOS:
            raise ConfigError("seeds", self.seeds, f"at most {MAX_SCENARIOS} scenarios "
                              "(seeds x noise) per trial")
        for name in ("seed", "population", "trials", "workers"):
            minimum = {"seed": 0, "population": 2, "trials": 1, "workers": 0}[name]
            set_(self, name, check_int(name, getattr(self, name), minimum=minimum))
        if self.workers > max_workers():
            raise ConfigError("workers", self.workers, f"at most {max_workers()} "
                              f"({WORKERS_PER_CPU} per CPU of this machine)")
        Scenario(duration=self.duration, dt=self.dt, reference=self.reference,
                 plant_perturbation=self.perturb)  # each value checked, named
        set_(self, "duration", float(self.duration))
        set_(self, "dt", float(self.dt))
        if self.t_from is not None:
            t_from = check_positive("t_from", self.t_from, allow_zero=True)
            if t_from >= self.duration:
                raise ConfigError("t_from", self.t_from, f"< duration ({self.duration:g} s)")
            set_(self, "t_from", t_from)
        for name in ("storage", "study"):
            value = getattr(self, name)
            if value is not None and (not isinstance(value, str) or not value.strip()):
                raise ConfigError(name, value, "a non-empty string")
        if not isinstance(self.out, (str, os.PathLike)) or not str(self.out).strip():
            raise ConfigError("out", self.out, "a directory path")
        set_(self, "out", Path(self.out))
        if not isinstance(self.confirm, bool):
            raise ConfigError("confirm", self.confirm, "true or false")
        self._check_scenarios()

    def _check_scenarios(self) -> None:
        """Every run of a trial, built with the paper's gains, is checked as
        :func:`auv_mujoco.simulate` would check it: an option no run acts on (a
        perturbation of a parameter the planar plant does not read, a seed with no
        noise) is a ConfigError naming this spec's field, before any trial; so is a
        run simulate() would refuse when it builds it with the fixed values (a
        reference in depth for the planar vehicle)."""
        from auv_mujoco.runconfig import RunConfig
        from auv_mujoco.sweep.grid import check_runnable
        from auv_mujoco.tune.space import gains_from

        fields = {"seed": ("seeds", self.seeds), "noise_std": ("noise", self.noise)}
        checked: set = set()
        for kwargs in self.scenarios():
            try:
                config = RunConfig.from_options(self.family, self.engine, **kwargs)
                fixed = RunConfig.from_options(
                    self.family, self.engine, drop_inactive=True,
                    gains=gains_from({**self.space.paper_values(), **dict(self.fixed)}),
                    **kwargs) if self.fixed else config
                check_runnable(fixed, checked, _RUN_FIELDS)  # as simulate() builds it
            except ConfigError as exc:
                name = exc.field.removeprefix("RunConfig.")
                if name.startswith("plant_perturbation."):
                    field, value = "perturb." + name.split(".", 1)[1], exc.value
                else:
                    field, value = fields.get(name, (exc.field, exc.value))
                raise ConfigError(field, value, exc.expected) from None

    @property
    def space(self) -> SearchSpace:
        return SearchSpace.build(self.family, dict(self.ranges), dict(self.fixed))

    @property
    def window_from(self) -> float:
        """Start of the objectives' window [s]."""
        return default_t_from(self.duration) if self.t_from is None else self.t_from

    @property
    def storage_url(self) -> str:
        """``storage``, else the default of ``out``: the journal file
        ``out/study.journal``, or the ``out/study.db`` an earlier version left there
        (:func:`auv_mujoco.tune.storage.default_storage`)."""
        if self.storage is not None:
            return self.storage
        from auv_mujoco.tune.storage import default_storage

        return default_storage(self.out)

    @property
    def storage_shown(self) -> str:
        """:attr:`storage_url` as every message and output names it: a password masked."""
        from auv_mujoco.tune.masking import masked

        return masked(self.storage_url)

    @property
    def study_name(self) -> str:
        return self.study or self.family

    def scenarios(self) -> list[dict]:
        """The keyword arguments of every simulate() call of one trial."""
        base = {"duration": self.duration, "dt": self.dt, "reference": self.reference,
                "plant_perturbation": dict(self.perturb)}
        return [dict(base, seed=s, noise_std=n) for n in self.noise for s in self.seeds]

    def definition(self) -> dict:
        """The fields that define what a trial measures, as JSON-ready values."""
        out = {}
        for name in DEFINITION:
            value = getattr(self, name)
            out[name] = [list(v) if isinstance(v, tuple) else v for v in value] \
                if isinstance(value, tuple) else value
        out["t_from"] = self.window_from
        return out

    def to_dict(self) -> dict:
        out = self.definition()
        out.update({k: getattr(self, k) for k in ("sampler", "seed", "population", "trials",
                                                   "workers", "confirm")})
        out.update(storage=self.storage_shown, study=self.study_name, out=str(self.out))
        return out
