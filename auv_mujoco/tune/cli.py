"""``python -m auv_mujoco.tune``: which gains are best? A multi-objective study on Optuna.

Each trial draws the gains of one controller family, simulates the scenario(s) and
measures three objectives, all minimised: tracking (RMS |e| after the transient [m]),
chattering (RMS of tau above 5 Hz [N]) and effort (RMS tau [N]). The study lives in an
Optuna storage (by default the journal file OUT/study.journal, the fastest for the
processes of one machine; a SQLite file or another Optuna RDB URL with --storage):
--trials is the study's total, so rerunning with the same --out continues a stopped or
killed study to exactly that many finished trials, recomputing nothing (without --out
each job makes a new runs/tune-<timestamp>). --workers processes share the storage;
several machines can run the same command against one server database (--storage
postgresql://..., each machine with its own --seed). At the
end OUT holds the Pareto set (pareto.csv, pareto.parquet), every trial (trials.csv,
trials.parquet), figures/, report.md and report.html (section "Which gains?": the
verdict on the paper's gains and the best chattering-free hybrid re-run on MuJoCo) and
summary.json.

Examples::

    python -m auv_mujoco.tune --trials 1000 --workers 2 --out runs/tune
    python -m auv_mujoco.tune --family fsmc --range K_s=100:3000 --fix mu=1.5
    python -m auv_mujoco.tune --seeds 0:5 --noise 0.1,10 --aggregate worst --trials 300
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import sys
import textwrap
import time
from pathlib import Path

from auv_mujoco.clitools import CommandParser, parse_float, read_toml
from auv_mujoco.errors import AUVError, ConfigError
from auv_mujoco.processes import InterruptWatch
from auv_mujoco.streams import guarded_command
from auv_mujoco.sweep.parse import (
    SEEDS_RULE,
    number,
    parse_assignment,
    parse_floats,
    parse_names,
    parse_seeds,
    parse_value,
    path_text,
)
from auv_mujoco.tune.objectives import AGGREGATES, OBJECTIVES
from auv_mujoco.tune.space import FAMILIES, PARAMETERS
from auv_mujoco.tune.spec import SAMPLERS, TuneSpec
from auv_mujoco.validation import MAX_NESTING, check_nesting, closest_name

__all__ = ["build_parser", "main", "spec_from_args"]

D = TuneSpec()
FILE_KEYS = frozenset(TuneSpec.__dataclass_fields__)  # what a [tune] table may hold
TABLE_KEYS = ("ranges", "fixed", "perturb")  # each a sub-table
SCALAR_KEYS = FILE_KEYS - {*TABLE_KEYS, "confirm"}
CONFIG_TEXT = textwrap.fill(
    f"config file: a [tune] table with the keys {', '.join(sorted(SCALAR_KEYS))} (each "
    "the long option of that name, underscores for dashes; objectives and noise lists, "
    "seeds a list or a string like --seeds), confirm = true|false (false: as "
    "--no-confirm), and the sub-tables [tune.ranges] (as --range: name = [low, high] or "
    '[low, high, "log"|"linear"]), [tune.fixed] (as --fix: name = value) and '
    "[tune.perturb] (as --perturb: field = relative change); --config, --report-only and "
    "--no-progress are command-line options only. Options given on the command line "
    "override the file.", width=86, break_on_hyphens=False)
EPILOG = f"""\
search space (defaults; each holds the paper's value):
  {"; ".join(f"{n} {p.text()}" for n, p in PARAMETERS.items())}
  families: {"; ".join(f"{f}: {', '.join(n)}" for f, n in FAMILIES.items())}

{CONFIG_TEXT}

exit status: 0 the study holds its total; 1 it failed while running (storage lost,
a worker died, an output could not be written); 2 bad input (nothing was run);
3 done, but stdout or stderr failed (full, a closed pipe: one line on stderr names it);
130/143 interrupted (finished trials are kept: rerun with the --out it names to
continue)."""


def build_parser() -> argparse.ArgumentParser:
    p = CommandParser("python -m auv_mujoco.tune", __doc__, EPILOG)
    add = p.add_argument
    add("--config", metavar="FILE.toml", type=path_text, help="a [tune] table (see below)")
    add("--family", help=f"controller family: {', '.join(FAMILIES)} (default {D.family})")
    add("--objectives", metavar="A,B", help=f"two or three of {', '.join(OBJECTIVES)} "
        f"(default {','.join(D.objectives)})")
    add("--range", metavar="NAME=LO:HI[:SCALE]", action="append", default=[],
        help="search NAME in [LO, HI], SCALE log or linear (default: the parameter's); "
        "repeatable, e.g. --range K_s=100:3000")
    add("--fix", metavar="NAME=VALUE", action="append", default=[],
        help="fix a searched parameter or set any ControllerGains field in every trial, "
        "e.g. --fix mu=1.5 --fix switching=sat; repeatable")
    add("--trials", type=number("int", 1), help=f"the study's total of finished trials "
        f"(default {D.trials})")
    add("--workers", type=number("int", 0), help="worker processes sharing the storage; 0 "
        f"runs in this process (default {D.workers}; this machine has {os.cpu_count()} CPUs)")
    add("--sampler", help=f"{', '.join(SAMPLERS)} (default {D.sampler})")
    add("--seed", type=number("int", 0), help=f"sampler seed (default {D.seed})")
    add("--population", type=number("int", 2),
        help=f"NSGA-II population size (default {D.population})")
    add("--storage", metavar="URL", help="journal:PATH (a local journal file, the "
        "fastest for the processes of one machine) or an Optuna RDB URL (sqlite:///FILE, "
        "a file any SQLite tool reads; postgresql://..., shared by several machines) "
        "(default journal:OUT/study.journal; an OUT holding a study.db from an earlier "
        "version and no journal goes on with that file)")
    add("--study", metavar="NAME", help="study name in the storage (default: the family)")
    add("--out", type=path_text, help="output directory, and its study.journal unless "
        "--storage is given (default: a new runs/tune-<timestamp>, like the main job's; give --out "
        "to continue a study)")
    add("--engine", help=f"analytic or mujoco (default {D.engine})")
    add("--duration", type=number("float", 0.0, strict=True),
        help=f"simulated time per run [s] (default {D.duration:g})")
    add("--dt", type=number("float", 0.0, strict=True), help=f"step [s] (default {D.dt:g})")
    add("--reference", help=f"reference path: paper or circle (default {D.reference})")
    add("--perturb", metavar="FIELD=R", action="append", default=[],
        help="relative change of a Table 1 parameter in the plant only (Eq. 8), e.g. "
        "mass=0.2; repeatable")
    add("--t-from", type=number("float", 0.0),
        help="start of the objectives' window [s] (default min(5, duration / 2))")
    add("--seeds", metavar="LIST", help=f"disturbance seeds: {SEEDS_RULE} (default 0)")
    add("--noise", metavar="S1,S2", help="disturbance sigma [N] per scenario (default 0.1)")
    add("--aggregate", help=f"robust objective over seeds x noise: {', '.join(AGGREGATES)} "
        f"(default {D.aggregate})")
    add("--no-confirm", action="store_true",
        help="skip re-running the best chattering-free hybrid on MuJoCo")
    add("--report-only", action="store_true",
        help="write the outputs of the stored study without running trials (nor "
        "writing to its storage; not with --trials, --workers, --sampler, --seed, "
        "--population)")
    add("--no-progress", action="store_true", help="hide the progress bar")
    return p


def _load_file(path: str) -> dict:
    data = read_toml(path)
    for table in data:
        if table != "tune":
            raise ConfigError(f"{path}: [{table}]", data[table], "only a [tune] table")
    tune = data.get("tune", {})
    out = {}
    for key, value in tune.items():
        check_nesting(f"{path}: [tune] {key}", value, MAX_NESTING)
        if key not in FILE_KEYS:
            close = closest_name(key, sorted(FILE_KEYS))
            raise ConfigError(f"{path}: [tune] {key}", value, "one of "
                              + ", ".join(sorted(FILE_KEYS))
                              + (f" (did you mean {close!r}?)" if close else ""))
        if key in TABLE_KEYS and not isinstance(value, dict):
            raise ConfigError(f"{path}: [tune.{key}]", value, "a table of name = value")
        if key == "seeds" and isinstance(value, str):
            value = parse_seeds(f"{path}: [tune] seeds", value)
        out[key] = value
    return out


def _ranges(texts: list[str]) -> dict:
    out = {}
    for text in texts:
        name, sep, value = text.partition("=")
        name = name.strip()
        if not sep or not name:
            raise ConfigError("--range", text, "NAME=LO:HI[:log|linear]")
        parts = [v.strip() for v in value.split(":")]
        try:
            bounds = [parse_float(parts[0]), parse_float(parts[1])] + parts[2:] \
                if len(parts) >= 2 else parts
        except ValueError:
            raise ConfigError(f"--range {name}", value, "LO:HI numbers, e.g. 100:5000") \
                from None
        if name in out:
            raise ConfigError(f"--range {name}", value, "each parameter once")
        out[name] = bounds
    return out


def _fixed(texts: list[str]) -> dict:
    out = {}
    for text in texts:
        name, sep, value = text.partition("=")
        name = name.strip()
        if not sep or not name or not value.strip():
            raise ConfigError("--fix", text, "NAME=VALUE")
        if name in out:
            raise ConfigError(f"--fix {name}", value, "each parameter once")
        out[name] = parse_value(value.strip())
    return out


def spec_from_args(args) -> tuple[TuneSpec, bool]:
    """The study of the parsed ``args`` (and their ``--config`` file), and whether its
    output directory was given (``--out`` or the file's ``out``): without it the
    spec's ``out`` is a placeholder, replaced by a new directory before the study
    runs (:func:`_with_new_out`)."""
    kwargs = _load_file(args.config) if args.config else {}
    flags = {"family": args.family, "objectives": parse_names("--objectives", args.objectives),
             "trials": args.trials, "workers": args.workers, "sampler": args.sampler,
             "seed": args.seed, "population": args.population, "storage": args.storage,
             "study": args.study, "out": args.out, "engine": args.engine,
             "duration": args.duration, "dt": args.dt, "reference": args.reference,
             "t_from": args.t_from, "seeds": parse_seeds("--seeds", args.seeds),
             "noise": parse_floats("--noise", args.noise), "aggregate": args.aggregate}
    kwargs.update({k: v for k, v in flags.items() if v is not None})
    if args.range:
        kwargs["ranges"] = _ranges(args.range)
    if args.fix:
        kwargs["fixed"] = _fixed(args.fix)
    if args.perturb:
        kwargs["perturb"] = dict(parse_assignment("--perturb", t, float, single=True)
                                 for t in args.perturb)
    if args.no_confirm:
        kwargs["confirm"] = False
    return TuneSpec(**kwargs), "out" in kwargs


# Options that only say how trials run: with --report-only (no trial runs) none acts.
RUN_ONLY = ("trials", "workers", "sampler", "seed", "population")


def _check_report_only(spec: TuneSpec, args, out_given: bool) -> None:
    """``--report-only`` needs the study to report: ``--out`` or ``--storage``; and it
    runs no trial, so an option that only says how trials run is refused (naming it)."""
    if not args.report_only:
        return
    given = [f"--{name}" for name in RUN_ONLY if getattr(args, name) is not None]
    if given:
        raise ConfigError("--report-only", True, f"no {', '.join(given)} with it (they say "
                          "how trials run, and --report-only runs none: it writes the "
                          "outputs of the stored study)")
    if spec.storage is None and not out_given:
        raise ConfigError("--report-only", True, "--out DIR (or --storage URL) naming the "
                          "study to report: without them the job makes a new, empty "
                          "directory")


def _with_new_out(spec: TuneSpec, out_given: bool) -> TuneSpec:
    """With no ``--out``, a new ``runs/tune-<timestamp>`` (made once every check has
    passed): a second study never replaces the first one's report."""
    if out_given:
        return spec
    from auv_mujoco.outputs import new_default_directory

    out = new_default_directory(Path("runs"), "tune-" + time.strftime("%Y%m%d-%H%M%S"))
    return dataclasses.replace(spec, out=out)


@guarded_command
def main(argv: list[str] | None = None) -> int:
    """Run the study of ``argv`` (default ``sys.argv[1:]``); returns the exit status."""
    try:
        args = build_parser().parse_args(argv)
    except SystemExit as exc:
        return int(exc.code or 0)
    with InterruptWatch() as watch:
        return _tune(args, watch)


def _interrupted(out: Path | None, watch: InterruptWatch) -> int:
    """One line for an interrupted job (its finished trials are kept)."""
    where = (f"rerun with --out {out} to continue the study" if out is not None
             else "nothing had started")
    print(f"interrupted: finished trials are kept; {where}", file=sys.stderr)
    return watch.status


def _error(exc: BaseException, status: int) -> int:
    print("error: " + " ".join(str(exc).split()), file=sys.stderr)
    return status


def _new_file_in_out(spec) -> bool:
    """Whether the storage is a local file inside an ``--out`` that does not exist yet."""
    from auv_mujoco.tune.journal import journal_path
    from auv_mujoco.tune.storage import sqlite_path

    local = journal_path(spec.storage_url) or sqlite_path(spec.storage_url)
    if local is None or spec.out.exists():
        return False
    out = spec.out.resolve()
    return local.resolve().parent == out or out in local.resolve().parents


def _tune(args, watch: InterruptWatch) -> int:
    from auv_mujoco.outputs import claim_directory
    from auv_mujoco.tune.driver import load_or_create, quiet_optuna, run_study, stored_study
    from auv_mujoco.tune.report import write_outputs
    from auv_mujoco.tune.storage import open_storage, storage_errors

    try:
        spec, out_given = spec_from_args(args)
        _check_report_only(spec, args, out_given)
        if spec.storage is not None and not _new_file_in_out(spec):
            # identified before --out is created (a file in the --out a new job creates
            # cannot exist yet: it is opened once --out is there)
            with quiet_optuna(), storage_errors(spec.storage_url):
                open_storage(spec.storage_url)
        spec = _with_new_out(spec, out_given)
        if args.report_only:  # the stored study, read before --out is created or locked
            with quiet_optuna(), storage_errors(spec.storage_url):
                study = stored_study(spec)
        lock = claim_directory(spec.out, "--out", reuse=True)
    except (AUVError, OSError) as exc:
        return _error(exc, 2)
    except KeyboardInterrupt:
        return _interrupted(None, watch)
    try:
        try:
            if not args.report_only:
                with quiet_optuna(), storage_errors(spec.storage_url):
                    load_or_create(spec, open_storage(spec.storage_url))
        except ConfigError as exc:
            return _error(exc, 2)
        run = None
        if not args.report_only:
            study, run = run_study(spec, progress=not args.no_progress)
        with quiet_optuna():
            summary = write_outputs(study, spec)
    except (AUVError, OSError, RuntimeError) as exc:
        return _error(exc, 1)
    except KeyboardInterrupt:
        return _interrupted(spec.out, watch)
    finally:
        lock.release()
    try:
        _print_summary(spec, summary, run)
    except KeyboardInterrupt:
        return _interrupted(spec.out, watch)
    return 0


def _print_summary(spec: TuneSpec, summary: dict, run) -> None:
    print(f"study {spec.study_name!r} ({spec.storage_shown}): {summary['finished']} finished "
          f"trials ({summary['failed']} failed), Pareto set {summary['front_size']}")
    if run is not None and run.run:
        print(f"this run: {run.run} trials in {run.wall_s:.1f} s on {spec.workers} "
              f"worker(s): {run.run / run.wall_s:.2f} trials/s, "
              f"{100 * run.sim_share:.0f} % of the workers' time inside simulation")
    print(f"paper's gains ({summary['paper']}): {summary['verdict_text']}")
    chosen, confirm = summary["chattering_free"], summary["mujoco_confirmation"]
    if chosen is not None:
        objectives = ", ".join(f"{n} {chosen[n]:.3g}" for n in spec.objectives)
        print(f"best chattering-free hybrid: trial {chosen['trial']} ({objectives})")
    if confirm is not None and "failure" not in confirm:
        objectives = ", ".join(f"{n} {confirm['mujoco'][n]:.3g}" for n in spec.objectives)
        print(f"  on MuJoCo: {objectives}")
    elif confirm is not None:
        print(f"  on MuJoCo: failed: {confirm['failure']}")
    print(f"report: {spec.out / 'report.html'}")
