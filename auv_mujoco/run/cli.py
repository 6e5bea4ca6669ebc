"""The command line of ``python -m auv_mujoco.run``: options, their checks, their defaults.

Every bad value ends the program with one line naming the option (exit status 2),
before anything is simulated or written.
"""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

from auv_mujoco.actuation.dynamics import ACTUATORS
from auv_mujoco.clitools import CommandParser, comma_list, number
from auv_mujoco.controllers import CONTROLLERS
from auv_mujoco.engines import ENGINES
from auv_mujoco.errors import AUVError
from auv_mujoco.figures.style import DEFAULT_FORMATS
from auv_mujoco.figures.style import FORMATS as FIGURE_FORMATS
from auv_mujoco.processes import MAX_WORKERS
from auv_mujoco.render.settings import (
    CAMERAS,
    MAX_FPS,
    MAX_FRAME_SIDE,
    MAX_FRAMES,
    MAX_RENDER_WORKERS,
    RenderSettings,
)
from auv_mujoco.result import FORMATS
from auv_mujoco.run.plan import NOISE_CONTROLLERS
from auv_mujoco.studies.six_dof import SIX_DOF_CONTROLLERS
from auv_mujoco.vehicles import FREE, PLANAR, VEHICLES, Vehicle, vehicle_of_dof

__all__ = ["DESCRIPTION", "OPTION_OF_FIELD", "build_parser", "check_conflicts",
           "render_settings"]

DESCRIPTION = """\
Run the study: the paper's scenario (Section 6) for each controller on each engine, plus
the fluid variant (MuJoCo's own fluid model), the noise run (FSMC and hybrid at a larger
disturbance sigma, against sigma = 0: the Fig. 7 robustness study) and the hybrid with a
boundary layer; then the 6-DOF study: the hybrid on MuJoCo's vehicle free in six degrees
of freedom with the plane released, with the thrust line 0.1 m below the centre of
gravity and in a current, each against its planar run. Writes trajectories, metrics,
figures and a report (HTML + Markdown, with a claims audit and a verdict on the planar
model) under the output directory, a side-by-side FSMC | hybrid video and a video of a
6-DOF run, each seen from the camera --camera names.

With no arguments this is the main job (about 100 simulated seconds per run)."""

EPILOG = """\
examples:
  python -m auv_mujoco.run
  python -m auv_mujoco.run --engine analytic --controller hybrid --duration 100 --out runs/h
  python -m auv_mujoco.run --duration 20 --no-video --out runs/quick
  python -m auv_mujoco.run --dof 6 --six-dof-controller fsmc,hybrid --out runs/six
  python -m auv_mujoco.run --speed 20 --width 480 --height 360 --camera overview

exit status: 0 done; 1 a run failed or an output could not be written (one line names
it; the other runs are written); 2 bad input (nothing was run); 3 done and every file
written, but stdout or stderr failed (full, a closed pipe: one line on stderr names it);
130/143 interrupted (files written so far are complete)."""

# ConfigError fields raised by the dataclasses -> the option a user would fix.
OPTION_OF_FIELD = {
    "Scenario.duration": "--duration", "Scenario.dt": "--dt", "Scenario.seed": "--seed",
    "Scenario.noise_std": "--noise", "RenderSettings.width": "--width",
    "RenderSettings.height": "--height", "RenderSettings.fps": "--fps",
    "RenderSettings.speed": "--speed", "RenderSettings.camera": "--camera",
    "RenderSettings.workers": "--render-workers",
}


def _number(kind: str, minimum: float | None = None, strict: bool = True,
            maximum: float | None = None):
    return number(kind, minimum, strict=strict, maximum=maximum)


def _names(registry, *, allow_none: bool = False):
    choices = ", ".join(registry) + (", none" if allow_none else "")

    def parse(text: str) -> tuple[str, ...]:
        try:
            names = comma_list(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r}: expected a comma list of {choices}, "
                                             "each once") from None
        if allow_none and names == ("none",):
            return ()
        bad = [n for n in names if n not in registry]
        if bad:
            raise argparse.ArgumentTypeError(f"{text!r}: expected a comma list of {choices}")
        return names

    return parse


def thruster_fault(text: str) -> tuple[str, dict]:
    """``--thruster-fault THRUSTER@T:EFFICIENCY`` -> ``(text, {"thruster": name or index,
    "at": T, "efficiency": E})``; the thruster and the ranges are checked with the
    vehicle's layout (:func:`auv_mujoco.run.job.checked_faults`)."""
    thruster, at_sep, rest = text.partition("@")
    at, eff_sep, efficiency = rest.partition(":")
    try:
        if not (thruster and at_sep and eff_sep):
            raise ValueError
        fault = {"thruster": int(thruster) if thruster.isdigit() else thruster,
                 "at": float(at), "efficiency": float(efficiency)}
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"{text!r}: expected THRUSTER@T:EFFICIENCY, a thruster's name or index, a "
            "time [s] and a share of its force in [0, 1] (e.g. front_port@10:0.5)") from None
    return text, fault


def _study_options(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("study")
    g.add_argument("--controller", type=_names(CONTROLLERS), default=("fsmc", "hybrid", "pd"),
                   metavar="NAME[,NAME...]", help="controllers (default fsmc,hybrid,pd)")
    g.add_argument("--engine", type=_names(ENGINES), default=("analytic", "mujoco"),
                   metavar="NAME[,NAME...]",
                   help="engines, Table 1 hydrodynamics (default analytic,mujoco)")
    g.add_argument("--duration", type=_number("float", 0.0), default=None, metavar="S",
                   help="simulated time per run [s] (default 100)")
    g.add_argument("--dt", type=_number("float", 0.0), default=None, metavar="S",
                   help="control and physics step [s] (default 0.001)")
    g.add_argument("--seed", type=_number("int", 0, strict=False), default=None, metavar="N",
                   help="disturbance seed (default 0)")
    g.add_argument("--noise", type=_number("float", 0.0, strict=False), default=None,
                   metavar="SIGMA", help="disturbance sigma of Eq. 33 [N, N, N m] (default 0.1)")
    g.add_argument("--noise-run", type=_number("float", 0.0, strict=False), default=None,
                   metavar="SIGMA", help="sigma of the noise run, FSMC and hybrid on the "
                   "analytic engine against sigma = 0 (default 10; 0 = no noise run)")
    g.add_argument("--fluid", type=_names(CONTROLLERS, allow_none=True), default=None,
                   metavar="NAME[,NAME...]|none", help="controllers also run on MuJoCo's "
                   "fluid model (default hybrid when --engine has mujoco)")
    g.add_argument("--no-sat", action="store_true",
                   help="skip the hybrid run with a boundary layer sat(s/phi)")
    g.add_argument("--dof", type=int, choices=(3, 6), default=None,
                   help="which study: 3 = only the planar study, 6 = only the 6-DOF study "
                   "(its cases and the planar MuJoCo runs they are compared with) "
                   "(default: both; the 6-DOF part then runs when --engine has mujoco, "
                   "for the hybrid if --controller has it)")
    g.add_argument("--six-dof-controller", type=_names(CONTROLLERS), default=None,
                   metavar="NAME[,NAME...]", help="controllers of the 6-DOF study "
                   "(default hybrid)")
    g.add_argument("--actuators", choices=ACTUATORS, default=None,
                   help="ideal body-frame forces, or the vehicle's thrusters with their "
                        "limits, dead band and lag (default: the config file's, else "
                        "ideal)")
    g.add_argument("--thruster-fault", type=thruster_fault, action="append", default=None,
                   metavar="THRUSTER@T:EFFICIENCY",
                   help="with --actuators thrusters: from T [s] on, the thruster (a name "
                        "or an index) gives EFFICIENCY in [0, 1] of its force; repeatable "
                        "(e.g. front_port@10:0.5)")
    g.add_argument("--config", type=Path, default=None, metavar="FILE.toml",
                   help="TOML file with [vehicle], [controller], [scenario]; the options "
                        "above override its scenario")
    g.add_argument("--workers", type=_number("int", 1, False, MAX_WORKERS), default=None,
                   metavar="N", help=f"simulation processes, 1 to {MAX_WORKERS} (default: one "
                   "per core)")


def _output_options(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("output")
    g.add_argument("--out", type=Path, default=None, metavar="DIR",
                   help="output directory (default: a new runs/<timestamp>); refused while "
                        "another job writes there or if it holds earlier results")
    g.add_argument("--overwrite", action="store_true",
                   help="replace the earlier results in --out (default: refuse them)")
    g.add_argument("--videos", type=Path, default=None, metavar="DIR",
                   help="video directory (default videos/, or DIR/videos with --out)")
    g.add_argument("--no-video", action="store_true", help="render no video")
    g.add_argument("--video-each", action="store_true",
                   help="also render one video per run of the paper scenario")
    g.add_argument("--no-figures", action="store_true", help="draw no figures")
    g.add_argument("--figure-format", type=_names(FIGURE_FORMATS), default=DEFAULT_FORMATS,
                   metavar="FORMAT[,FORMAT...]",
                   help="the figures' files: png, svg or png,svg (default png; the report "
                        "shows the PNG, and the SVG costs as much again to draw)")
    g.add_argument("--format", choices=FORMATS, default="parquet",
                   help="each run's trajectory: parquet (trajectory.parquet, compact and "
                        "lossless), csv (trajectory.csv) or none (metrics only; the study's "
                        "figures and report are still made) (default parquet)")
    g.add_argument("--six-dof-format", choices=FORMATS, default="none",
                   help="the 6-DOF runs' trajectories, as --format (default none: their "
                   "metrics only, about 9 MB less per run as Parquet; the figures, video "
                   "and report are still made)")
    g.add_argument("--quiet", action="store_true", help="no progress bars")


def _video_options(p: argparse.ArgumentParser) -> None:
    d = RenderSettings()
    g = p.add_argument_group("video")
    side = MAX_FRAME_SIDE
    g.add_argument("--width", type=_number("int", 16, False, side), default=d.width,
                   metavar="PX", help=f"pane width [px], even, 16 to {side}; the panes side "
                   f"by side at most {side} px in all (default {d.width})")
    g.add_argument("--height", type=_number("int", 16, False, side), default=d.height,
                   metavar="PX", help=f"pane height [px], even, 16 to {side} (default "
                   f"{d.height})")
    g.add_argument("--fps", type=_number("int", 1, False, MAX_FPS), default=d.fps,
                   help=f"video frames per second, 1 to {MAX_FPS} (default {d.fps})")
    g.add_argument("--speed", type=_number("float", 0.0), default=d.speed, metavar="X",
                   help=f"playback speed, simulated seconds per video second (default "
                        f"{d.speed:g}: a time-lapse; the reference's period is 628 s); a "
                        f"video has at most {MAX_FRAMES} frames (duration / speed x fps)")
    g.add_argument("--camera", choices=CAMERAS, default=d.camera,
                   help=f"tracking camera or a camera of the scene, for every video, the 6-DOF one "
                        f"included (default {d.camera})")
    g.add_argument("--render-workers", type=_number("int", 1, False, MAX_RENDER_WORKERS),
                   default=None, metavar="N",
                   help=f"render processes, 1 to {MAX_RENDER_WORKERS} (default: one per core)")


def build_parser() -> argparse.ArgumentParser:
    p = CommandParser("python -m auv_mujoco.run", DESCRIPTION, EPILOG)
    _study_options(p)
    _output_options(p)
    _video_options(p)
    return p


def studied_vehicles(dof: int | None) -> tuple[Vehicle, ...]:
    """The vehicles whose study a job of ``--dof`` runs: that vehicle's alone (3: the
    planar study, 6: the free vehicle's), or every one (None)."""
    return tuple(VEHICLES.values()) if dof is None else (vehicle_of_dof(dof),)


def _six_dof_study_runs(args: argparse.Namespace) -> bool:
    """Whether the job runs the 6-DOF study (as :func:`auv_mujoco.run.plan.plan_study`
    plans it): with ``--dof 6``, or with both studies when ``--engine`` has MuJoCo and a
    6-DOF controller is given or among ``--controller``."""
    studied = studied_vehicles(args.dof)
    if FREE not in studied:
        return False
    if PLANAR not in studied:
        return True
    return "mujoco" in args.engine and (args.six_dof_controller is not None or any(
        c in args.controller for c in SIX_DOF_CONTROLLERS))


def check_conflicts(args: argparse.Namespace) -> None:
    """An AUVError (one line naming both options) for options that contradict each
    other: one would be silently ignored, or would add runs the other excludes."""
    if args.no_video:
        d = RenderSettings()
        for option, given in (("--video-each", args.video_each),
                              ("--videos", args.videos is not None),
                              ("--width", args.width != d.width),
                              ("--height", args.height != d.height),
                              ("--fps", args.fps != d.fps), ("--speed", args.speed != d.speed),
                              ("--camera", args.camera != d.camera),
                              ("--render-workers", args.render_workers is not None)):
            if given:
                raise AUVError(f"{option} conflicts with --no-video (which renders no video)")
    if args.actuators == "thrusters" and _six_dof_study_runs(args):
        raise AUVError("--actuators thrusters conflicts with the 6-DOF study (its cases move "
                       "the thrust line off the centre of gravity, which thrusters, each at "
                       "its own position, do not have): add --dof 3")
    if args.no_figures and args.figure_format != DEFAULT_FORMATS:
        raise AUVError("--figure-format conflicts with --no-figures (which draws no figures)")
    if args.overwrite and args.out is None:
        raise AUVError("--overwrite needs --out (a new default directory has no earlier "
                       "results to replace)")
    # --no-sat and --noise-run 0 only ask not to run something: always satisfied.
    # The noise and fluid runs belong to the planar vehicle's study, --six-dof-controller
    # to the free vehicle's: each conflicts with a --dof whose vehicle is another.
    studied = studied_vehicles(args.dof)
    if args.noise_run and (PLANAR not in studied
                           or not set(args.controller) & set(NOISE_CONTROLLERS)):
        raise AUVError("--noise-run has no effect here: the noise run is the planar study's "
                       f"FSMC and hybrid (--dof {FREE.dof}, or neither in --controller, has "
                       "none)")
    if FREE not in studied and args.six_dof_controller is not None:
        raise AUVError(f"--six-dof-controller conflicts with --dof {args.dof} (which runs no "
                       "6-DOF study)")
    if PLANAR not in studied and args.fluid is not None:
        raise AUVError(f"--fluid conflicts with --dof {args.dof} (which runs no planar fluid "
                       "run)")
    if args.fluid and "mujoco" not in args.engine:
        raise AUVError(f"--fluid {','.join(args.fluid)} conflicts with --engine "
                       f"{','.join(args.engine)}: the fluid runs are on MuJoCo (add mujoco "
                       "to --engine, or give --fluid none)")


def render_settings(args: argparse.Namespace) -> RenderSettings:
    """The video settings the options ask for (validated by :class:`RenderSettings`)."""
    return dataclasses.replace(RenderSettings(), width=args.width, height=args.height,
                               fps=args.fps, speed=args.speed, camera=args.camera,
                               workers=args.render_workers)
