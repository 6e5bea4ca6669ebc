"""The job behind ``python -m auv_mujoco.run``: check, simulate, draw, film, report.

Phases: (1) every option, the output and video directories and the GL backend are
checked before the first simulation; (2) the runs (processes in parallel); (3) figures;
(4) videos; (5) the report and ``study.json``. Each long phase shows a progress bar;
the wall time of each is measured and printed.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import time
from pathlib import Path

from tqdm import tqdm

from auv_mujoco.errors import AUVError, ConfigError
from auv_mujoco.figures import FIGURES, make_figures
from auv_mujoco.io import write_json
from auv_mujoco.outputs import (
    DirectoryLock,
    check_writable,
    claim_directory,
    new_default_directory,
)
from auv_mujoco.render import (
    RenderSettings,
    VideoRenderer,
    ffmpeg_exe,
    frame_times,
    select_backend,
)
from auv_mujoco.report import AuditThresholds, audit, write_report
from auv_mujoco.run.cli import OPTION_OF_FIELD, render_settings, studied_vehicles
from auv_mujoco.run.execute import run_specs
from auv_mujoco.run.plan import plan_study
from auv_mujoco.run.summary import summary_lines
from auv_mujoco.runconfig import RunConfig
from auv_mujoco.scenario import Scenario
from auv_mujoco.studies.six_dof import SIX_DOF_CONTROLLERS, case_of_role, in_six_dof_study
from auv_mujoco.study import RunSpec, Study, check_study_options
from auv_mujoco.vehicles import PLANAR

__all__ = ["Job", "config_error_line", "prepare", "run_job"]


@dataclasses.dataclass
class Job:
    """A checked job: the plan, the simulation keywords and where everything goes."""

    specs: list[RunSpec]
    configs: list[RunConfig]
    out: Path
    videos: Path | None
    render: RenderSettings | None
    workers: int
    figures: bool
    video_each: bool
    quiet: bool
    format: str = "parquet"
    figure_formats: tuple[str, ...] = ("png",)
    six_dof_format: str = "none"
    dof: int | None = None  # 3: the planar study only, 6: the 6-DOF study only, None: both
    lock: DirectoryLock | None = None
    timings: dict = dataclasses.field(default_factory=dict)


def _six_dof_controllers(args) -> tuple[str, ...]:
    """The 6-DOF study's controllers: ``--six-dof-controller``, else for ``--dof 6`` the
    default ones; with no ``--dof`` (both studies) the default ones among ``--controller``,
    when ``--engine`` has MuJoCo (a job narrowed to other runs stays as narrow)."""
    if args.six_dof_controller is not None:
        return tuple(args.six_dof_controller)
    if PLANAR not in studied_vehicles(args.dof):  # the free vehicle's study alone
        return SIX_DOF_CONTROLLERS
    if "mujoco" not in args.engine:
        return ()
    return tuple(c for c in SIX_DOF_CONTROLLERS if c in args.controller)


def _sim_kwargs(args: argparse.Namespace) -> dict:
    """simulate() keywords: the config file's (if any), overridden by explicit options."""
    kwargs = dataclasses.asdict(Scenario())
    if args.config is not None:
        from auv_mujoco.config import load_config  # the TOML file

        kwargs = load_config(args.config).simulate_kwargs()
    for option, field in (("duration", "duration"), ("dt", "dt"), ("seed", "seed"),
                          ("noise", "noise_std")):
        if getattr(args, option) is not None:
            kwargs[field] = getattr(args, option)
    if args.actuators is not None:
        if args.actuators == "ideal" and kwargs.get("thruster_faults"):
            raise ConfigError("--actuators", args.actuators,
                              f"'thrusters' with the thruster_faults of {args.config} (ideal "
                              "forces have no thrusters)")
        kwargs["actuators"] = args.actuators
    if args.thruster_fault:
        kwargs["thruster_faults"] = [fault for _, fault in args.thruster_fault]
    scenario_fields = {k: v for k, v in kwargs.items() if k in Scenario.field_names()}
    checked_faults(args, scenario_fields)  # on each studied vehicle, named as the option
    if args.thruster_fault:
        scenario_fields.pop("thruster_faults")
    Scenario(**scenario_fields)  # validate now: a bad value fails before any run
    return kwargs


def checked_faults(args: argparse.Namespace, scenario_fields: dict) -> None:
    """``--thruster-fault``: only with thrusters, and each one a thruster of every
    vehicle the job runs (``--dof 6`` runs the planar runs its cases are compared with),
    within the run; else one ConfigError naming the option and the value as given."""
    import re

    if not args.thruster_fault:
        return
    if scenario_fields.get("actuators", "ideal") != "thrusters":
        raise ConfigError("--thruster-fault", args.thruster_fault[0][0],
                          "a fault of a run with thrusters (add --actuators thrusters)")
    fields = {k: v for k, v in scenario_fields.items() if k not in ("vehicle", "dof")}

    def given(match: re.Match) -> str:
        return f"--thruster-fault {args.thruster_fault[int(match[1])][0]}"

    for vehicle in studied_vehicles(None if args.dof == 6 else args.dof):
        try:
            Scenario(**fields, vehicle=vehicle.name)
        except ConfigError as exc:
            index, _, part = exc.field.removeprefix("thruster_faults[").partition("]")
            if not (exc.field.startswith("thruster_faults[") and index.isdigit()):
                raise
            expected = re.sub(r"thruster_faults\[(\d+)\]", given, exc.expected)
            raise ConfigError("--thruster-fault", args.thruster_fault[int(index)][0],
                              f"{expected} ({part.lstrip('.') or 'the fault'}, on "
                              f"the {vehicle.name} vehicle)") from None


def prepare(args: argparse.Namespace) -> Job:
    """Check everything that can fail before the first simulation; returns the job.

    Pure checks first (options, their conflicts, the video's size, the memory the runs
    need), then the machine (GL backend, its off-screen limit, ffmpeg), then the output
    directories: a bad option leaves nothing behind.
    """
    from auv_mujoco.render.backend import check_mujoco_gl, offscreen_limit
    from auv_mujoco.render.settings import check_video
    from auv_mujoco.run.cli import check_conflicts
    from auv_mujoco.run.plan import check_memory

    sim_kwargs = _sim_kwargs(args)
    check_conflicts(args)
    render = None if args.no_video else render_settings(args)
    specs = plan_study(args.controller, args.engine, noise=sim_kwargs["noise_std"],
                       noise_run=10.0 if args.noise_run is None else args.noise_run,
                       fluid=args.fluid, sat=not args.no_sat,
                       dof=args.dof, six_dof=_six_dof_controllers(args))
    if args.six_dof_format != "none" and not any(in_six_dof_study(s.role) for s in specs):
        raise AUVError("--six-dof-format has no effect here: this job runs no 6-DOF study "
                       "(it runs with --dof 6, or with mujoco in --engine)")
    configs = [spec.config(sim_kwargs) for spec in specs]  # each run checked before the first
    check_study_options(sim_kwargs, configs, str(args.config) if args.config is not None
                        else "options")
    workers = args.workers or os.cpu_count() or 1
    scenario = Scenario(**{k: v for k, v in sim_kwargs.items()
                           if k in Scenario.field_names()})
    check_memory(specs, sim_kwargs, scenario.n_steps, workers)
    videos = None
    if render is not None:
        # The side-by-side FSMC | hybrid video has two panes, every other video one.
        panes = 2 if {"fsmc", "hybrid"} <= set(args.controller) \
            and PLANAR in studied_vehicles(args.dof) else 1
        t_end = scenario.n_steps * scenario.dt
        check_video(render, t_end, panes=panes)
        check_mujoco_gl()  # ConfigError naming MUJOCO_GL if MuJoCo refuses its value
        backend = select_backend()  # RenderError (one line, both backends) before any run
        check_video(render, t_end, panes=panes, max_side=offscreen_limit(backend))
        ffmpeg_exe()  # RenderError (one line) if the encoder is missing
        videos = args.videos or (args.out / "videos" if args.out is not None
                                 else Path("videos"))
    if args.out is not None:
        check_writable("--out", args.out)
    if videos is not None:
        check_writable("--videos", videos)
    # Last, once every check passed: a new default directory, or the given one locked
    # for this job (refused if another job writes there or it holds earlier results).
    out = args.out if args.out is not None else new_default_directory()
    lock = claim_directory(out, "--out", overwrite=args.overwrite)
    return Job(specs=specs, configs=configs, out=out, videos=videos, render=render,
               workers=workers, figures=not args.no_figures,
               figure_formats=args.figure_format,
               video_each=args.video_each, quiet=args.quiet, lock=lock,
               format=args.format, six_dof_format=args.six_dof_format, dof=args.dof)


def _bar(job: Job, total: int, desc: str, unit: str) -> tqdm:
    return tqdm(total=total, desc=f"{desc:9s}", unit=unit, disable=job.quiet,
                dynamic_ncols=True, mininterval=0.3, leave=True)


def _timed(job: Job, name: str):
    job.timings[name] = -time.perf_counter()

    def done():
        job.timings[name] += time.perf_counter()

    return done


# What the bar says while the workers compile the compiled loops (a new machine, or an
# edited law) or load them from numba's on-disk cache (every later job: about a second).
_PREPARING = ("preparing the compiled loops ({n} left): compiled once on a new "
              "machine (a minute or two), then loaded from the cache")


def _simulate(job: Job) -> Study:
    done = _timed(job, "simulate")
    with _bar(job, len(job.specs), "simulate", "run") as bar:
        results = run_specs(job.specs, job.configs, job.out, workers=job.workers,
                            progress=lambda spec: (bar.set_postfix_str(spec.label),
                                                   bar.update(1)),
                            preparing=lambda n: bar.set_postfix_str(
                                _PREPARING.format(n=n) if n else ""),
                            format=[job.six_dof_format if in_six_dof_study(s.role)
                                    else job.format
                                    for s in job.specs])
    done()
    return Study(job.specs, results)


def _figures(job: Job, study: Study) -> dict[str, list[Path]]:
    if not job.figures:
        return {}
    done = _timed(job, "figures")
    with _bar(job, len(FIGURES), "figures", "fig") as bar:
        figures = make_figures(study, job.out / "figures", progress=lambda n: bar.update(1),
                               formats=job.figure_formats)
    done()
    return figures


# The 6-DOF video: this case, seen from the job's camera (--camera), as the planar ones.
SIX_DOF_VIDEO_ROLE = "6dof-offset"


def _video_plan(job: Job, study: Study) -> list[tuple[list, list[str], Path, str, object]]:
    """(results, titles, path, caption, settings or None) of each video to render."""
    engine = study.first_engine()
    stem = job.out.name
    plan = _planar_video_plan(job, study, engine, stem) if engine is not None else []
    six = next(((s, r) for s, r in study if s.role == SIX_DOF_VIDEO_ROLE), None)
    six = six or next(((s, r) for s, r in study if case_of_role(s.role)), None)
    if six is not None and job.render is not None:
        spec, r = six
        case = case_of_role(spec.role)
        plan.append(([r], [f"{spec.controller} | 6-DOF"], job.videos / f"{stem}_{spec.label}.mp4",
                     f"{spec.label}: {case.description}, {job.render.camera} camera", None))
    return plan


def _planar_video_plan(job: Job, study: Study, engine: str, stem: str) -> list:
    if PLANAR not in studied_vehicles(job.dof):
        return []  # the free vehicle's study alone: its planar runs are references, not filmed
    plan = []
    pair = [(c, study.get("paper", engine, c)) for c in ("fsmc", "hybrid")]
    if all(r is not None for _, r in pair):
        plan.append(([r for _, r in pair], [f"FSMC | {engine}", f"hybrid | {engine}"],
                     job.videos / f"{stem}_fsmc_vs_hybrid_{engine}.mp4",
                     f"FSMC | hybrid side by side ({engine} engine)", None))
    for spec, r in study:
        if spec.role == "paper" and (job.video_each or not plan):
            plan.append(([r], [f"{spec.controller} | {spec.engine_label}"],
                         job.videos / f"{stem}_{spec.label}.mp4", f"{spec.label}", None))
    return plan


def _videos(job: Job, study: Study) -> list[tuple[Path, str]]:
    if job.render is None:
        return []
    done = _timed(job, "videos")
    plan = _video_plan(job, study)
    total = sum(_n_frames(results, s or job.render) for results, _, _, _, s in plan)
    written = []
    with _bar(job, total, "videos", "frame") as bar, VideoRenderer(job.render) as renderer:
        for results, titles, path, caption, settings in plan:
            bar.set_postfix_str(path.name)
            written.append((renderer.write(results, path, titles=titles, progress=bar.update,
                                           settings=settings), caption))
    done()
    return written


def _n_frames(results, settings: RenderSettings) -> int:
    return int(frame_times(min(float(r.t[-1]) for r in results), settings).shape[0])


def run_job(job: Job) -> tuple[Study, dict[str, Path]]:
    """Run the checked job; returns the study and the report's paths."""
    start = time.perf_counter()
    study = _simulate(job)
    figures = _figures(job, study)
    videos = _videos(job, study)
    done = _timed(job, "report")
    thresholds = AuditThresholds()
    paths = write_report(study, job.out, figures=figures, videos=videos, thresholds=thresholds,
                         timings={k: v for k, v in job.timings.items() if v >= 0})
    done()
    job.timings["total"] = time.perf_counter() - start
    write_json(job.out / "study.json", {
        "runs": [s.as_dict() for s in job.specs],
        "figures": {k: [str(p) for p in v] for k, v in figures.items()},
        "videos": [str(p) for p, _ in videos],
        "claims": [dataclasses.asdict(v) for v in audit(study, thresholds)],
        "timings_s": job.timings,
    })
    for line in summary_lines(study, job, paths, videos):
        print(line)
    return study, paths


def config_error_line(exc: ConfigError) -> str:
    """One line for a ConfigError, naming the command-line option when there is one."""
    option = OPTION_OF_FIELD.get(exc.field)
    if option is None:
        return f"error: {exc}"
    return f"error: {option}={exc.value!r} is invalid: expected {exc.expected}"
