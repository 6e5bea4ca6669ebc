"""The study's runs: what each run is (:class:`RunSpec`) and the loaded set (:class:`Study`).

A study is a list of closed-loop runs that differ in controller, engine, hydrodynamics,
disturbance sigma or a controller option. Each run has a *role* that says what it is for:

- ``"paper"``: the Section 6 scenario (sigma as given, 0.1 N by default);
- ``"noise-free"``: the same with sigma = 0, the reference the noise runs are measured from;
- ``"noise"``: the noise run, a larger sigma (Fig. 7's robustness study);
- ``"boundary-layer"``: the hybrid with ``sat(s / phi)`` instead of ``sign(s)`` (docs/readings.md);
- ``"6dof"``, ``"6dof-offset"``, ``"6dof-current"``: the paper's scenario on the vehicle
  free in six degrees of freedom (plane released; thrust line below the centre of
  gravity; in a current), see :mod:`auv_mujoco.studies.six_dof`.

The figures and the report look runs up by ``(role, engine label, controller)``.
"""

from __future__ import annotations

import dataclasses
import json
from collections.abc import Iterable, Iterator
from pathlib import Path

from auv_mujoco.errors import ConfigError
from auv_mujoco.keywords import overridden
from auv_mujoco.metrics import steady_metrics
from auv_mujoco.result import Result
from auv_mujoco.runconfig import RunConfig

__all__ = ["PER_CASE_FIELDS", "ROLES", "STEADY_FILE", "RunSpec", "Study", "check_study_options",
           "engine_label", "save_run"]

STEADY_FILE = "steady_metrics.json"
ROLES = ("paper", "noise-free", "noise", "boundary-layer", "6dof", "6dof-offset",
         "6dof-current")


def engine_label(engine: str, hydrodynamics: str | None = None) -> str:
    """``"analytic"``, ``"mujoco"`` (Table 1 hydrodynamics) or ``"mujoco-fluid"``."""
    if hydrodynamics in (None, "table1"):
        return engine
    return f"{engine}-{hydrodynamics}"


@dataclasses.dataclass(frozen=True)
class RunSpec:
    """One run of the study: ``simulate(controller, engine, noise_std=..., **options)``.

    ``options`` are extra keyword options as ``((name, value), ...)`` (e.g.
    ``(("hydrodynamics", "fluid"),)`` or ``(("switching", "sat"),)``).
    """

    controller: str
    engine: str = "analytic"
    noise_std: float = 0.1
    role: str = "paper"
    options: tuple[tuple[str, object], ...] = ()

    @property
    def vehicle(self):
        """The :class:`~auv_mujoco.vehicles.Vehicle` this run's options select
        (``vehicle=`` or its alias ``dof=``; the planar one by default)."""
        from auv_mujoco.scenario import chosen_vehicle

        options = dict(self.options)
        return chosen_vehicle(options.get("vehicle"), options.get("dof"), "")

    @property
    def hydrodynamics(self) -> str | None:
        return dict(self.options).get("hydrodynamics")

    @property
    def engine_label(self) -> str:
        return engine_label(self.engine, self.hydrodynamics)

    @property
    def label(self) -> str:
        """Directory name of the run, e.g. ``mujoco-fluid-hybrid``,
        ``analytic-fsmc-sigma10`` or ``mujoco-hybrid-6dof-offset``."""
        base = f"{self.engine_label}-{self.controller}"
        suffix = {"paper": "", "noise-free": "-sigma0", "noise": f"-sigma{self.noise_std:g}",
                  "boundary-layer": "-sat"}.get(self.role, f"-{self.role}")
        return base + suffix

    def config(self, base: RunConfig | dict) -> RunConfig:
        """This run: the study's ``base`` configuration (scenario, vehicle, gains from
        the command line or a TOML file) with this run's controller, engine, sigma and
        options; checked as :func:`auv_mujoco.simulate` checks its arguments. The
        study's options that do not act on this run (the hybrid's gains on the FSMC
        run, a seed on the noise-free run) are left out of it: the job checks that each
        acts on some run (:func:`auv_mujoco.study.check_study_options`)."""
        kwargs = base.simulate_kwargs() if isinstance(base, RunConfig) else dict(base)
        kwargs = overridden(kwargs, {"noise_std": self.noise_std, **dict(self.options)})
        return RunConfig.from_options(self.controller, self.engine, drop_inactive=True,
                                      **kwargs)

    def as_dict(self) -> dict:
        d = dataclasses.asdict(self)
        d["options"] = dict(self.options)
        d["label"] = self.label
        return d


@dataclasses.dataclass
class Study:
    """The runs of one study directory, in plan order: ``specs[i]`` produced ``results[i]``."""

    specs: list[RunSpec]
    results: list[Result]
    settings: dict = dataclasses.field(default_factory=dict)
    metrics: list[dict] | None = None
    steady: list[dict] | None = None

    def __post_init__(self):
        if self.metrics is None:
            self.metrics = [r.metrics() for r in self.results]
        if self.steady is None:
            self.steady = [steady_metrics(r) for r in self.results]

    def __iter__(self) -> Iterator[tuple[RunSpec, Result]]:
        return iter(zip(self.specs, self.results, strict=True))

    def get(self, role: str, engine: str, controller: str) -> Result | None:
        """The run with this role, engine label and controller, or None."""
        i = self._index(role, engine, controller)
        return None if i is None else self.results[i]

    def _index(self, role: str, engine: str, controller: str) -> int | None:
        for i, spec in enumerate(self.specs):
            if (spec.role, spec.engine_label, spec.controller) == (role, engine, controller):
                return i
        return None

    def metrics_of(self, role: str, engine: str, controller: str) -> dict | None:
        """The run's ``metrics.json`` content (as saved), or None."""
        i = self._index(role, engine, controller)
        return None if i is None else self.metrics[i]

    def steady_of(self, role: str, engine: str, controller: str) -> dict | None:
        """The run's ``steady_metrics.json`` content (chattering after the transient)."""
        i = self._index(role, engine, controller)
        return None if i is None else self.steady[i]

    def engines(self, role: str = "paper") -> list[str]:
        return _unique(s.engine_label for s in self.specs if s.role == role)

    def controllers(self, role: str = "paper") -> list[str]:
        return _unique(s.controller for s in self.specs if s.role == role)

    def first_engine(self, role: str = "paper") -> str | None:
        """The engine the single-engine figures use: MuJoCo Table 1 if run, else the first."""
        engines = self.engines(role)
        for name in ("mujoco", "analytic"):
            if name in engines:
                return name
        return engines[0] if engines else None

    @classmethod
    def load(cls, directory, specs: list[RunSpec], settings: dict | None = None) -> Study:
        """Read each run's trajectory, ``metadata.json``, ``metrics.json`` and
        ``steady_metrics.json`` (as written by :meth:`save_run`)."""
        d = Path(directory)
        return cls(specs=list(specs), results=[Result.load(d / s.label) for s in specs],
                   settings=dict(settings or {}),
                   metrics=[_read_json(d / s.label / "metrics.json") for s in specs],
                   steady=[_read_json(d / s.label / STEADY_FILE) for s in specs])


# The fields a study sets per case: a value given for the whole study would turn each
# baseline into that case (the planar runs into 6-DOF ones, still water into a current,
# the paper's sign(s) into the boundary-layer run) and each verdict into a comparison of
# a run with itself.
PER_CASE_FIELDS = {
    "vehicle": "the 6-DOF study runs its cases on the 'free' vehicle (dof=6) and their "
               "baselines on the 'planar' one (dof=3)",
    "thrust_offset": "the 6-DOF study sets the thrust line per case",
    "current": "the 6-DOF study runs one case in a current against a baseline in the same "
               "current, and the others in still water",
    "switching": "the paper's runs use sign(s) and the boundary-layer run sat(s/phi)",
}


def check_study_options(base: RunConfig | dict, configs: Iterable[RunConfig],
                        source: str = "options") -> None:
    """Refuse what a study's ``base`` options (a RunConfig, or the simulate() keywords
    of the command line and a TOML file) set that the study sets per case
    (:data:`PER_CASE_FIELDS`), and any option that acts on none of the study's runs
    (``configs``): one ConfigError naming the field (as ``source: name``), before any
    run starts."""
    from auv_mujoco.runconfig import given_options

    given = given_options(base.simulate_kwargs() if isinstance(base, RunConfig) else base)
    for name, value in (*given["scenario"], *given["gains"]):
        if name in PER_CASE_FIELDS:
            raise ConfigError(f"{source}: {name}", value,
                              f"no value for the whole study: {PER_CASE_FIELDS[name]} "
                              "(to run one configuration, use simulate() or a sweep)")
    configs = list(configs)
    for field in ("gains", "vehicle", "perturbation", "scenario", "engine_options"):
        used = {name for c in configs for name, _ in getattr(c, field)}
        for name, value in given[field]:
            if name not in used:
                raise ConfigError(f"{source}: {name}", value,
                                  "an option that acts on at least one run of the study "
                                  "(it has no effect on any of them)")
    if given["seed"] != 0 and all(c.seed == 0 for c in configs):
        raise ConfigError(f"{source}: seed", given["seed"], "a seed of a study with a "
                          "random run (every run here has noise_std=0 and no random current)")


def save_run(directory, spec: RunSpec, result: Result, format: str = "parquet") -> Path:
    """Write one run under ``directory/spec.label``: the Result files (the trajectory in
    ``format``, see :data:`auv_mujoco.result.FORMATS`) plus ``steady_metrics.json`` and
    ``spec.json``, all as one unit (:meth:`Result.save`'s ``extra`` files)."""
    return result.save(Path(directory) / spec.label, format=format,
                       extra={STEADY_FILE: steady_metrics(result), "spec.json": spec.as_dict()})


def _read_json(path: Path) -> dict:
    return json.loads(Path(path).read_text(encoding="utf-8"))


def _unique(items: Iterable[str]) -> list[str]:
    return list(dict.fromkeys(items))
