"""``python -m auv_mujoco.sweep``: robustness sweeps on a local pool or a Dask cluster.

Every run is one simulate() call, stored as OUT/runs/<key>.json (key: a hash of the run's
full configuration). A rerun skips the runs already stored, so a killed sweep resumes
where it stopped; a truncated or corrupt file is recomputed. At the end OUT holds
summary.csv / summary.parquet (one row per run), success_by_noise and
success_by_param_error tables, and figures/*.png.

A run succeeds when it does not diverge and max(|e_x|, |e_y|) <= --tolerance for
t >= --t-from. Flags override a --config file, which overrides the defaults (a flag
replaces the file's whole table: --perturb replaces [sweep.perturb]).

Examples::

    python -m auv_mujoco.sweep --controllers fsmc,hybrid --seeds 0:8 --noise 0.1,1,10,100 \\
        --duration 20 --perturb mass=-0.2,0,0.2 --workers 2 --out sweeps/noise
    python -m auv_mujoco.sweep --random 200 --random-noise 0.1,100 \\
        --random-perturb mass=0.3 --random-perturb X_u=0.5 --dask tcp://127.0.0.1:8786
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from auv_mujoco.clitools import CommandParser
from auv_mujoco.errors import AUVError, ConfigError
from auv_mujoco.outputs import claim_directory
from auv_mujoco.processes import MAX_WORKERS, InterruptWatch, check_workers
from auv_mujoco.streams import guarded_command
from auv_mujoco.sweep.grid import SweepSpec
from auv_mujoco.sweep.parse import (
    SEEDS_RULE,
    number,
    parse_assignment,
    parse_floats,
    parse_names,
    parse_option,
    parse_seeds,
    path_text,
)
from auv_mujoco.sweep.runner import run_sweep
from auv_mujoco.sweep.spec_file import load_sweep_file
from auv_mujoco.sweep.store import RunStore
from auv_mujoco.sweep.summary import aggregate, summary_rows, write_summary

__all__ = ["build_parser", "main", "spec_from_args"]

DEFAULT_OUT = Path("runs/sweep")  # under runs/, which git ignores; resumed run by run
MAX_RUNS = 1_000_000  # runs in one sweep: more would fill memory before the first run

EPILOG = f"""\
checks: every option and the --config file are checked before the first run, and so
is every run as simulate() checks it (a controller that cannot drive the scenario, a
reference in depth on the planar vehicle; --dry-run too); a bad value is one line
naming it and the allowed range. Options that contradict each other
are refused, not silently chosen between: --random (its draws replace the seeds x
noise x perturb grid) with --seeds, --noise or --perturb; --dask with --workers; the
same field twice in --perturb, --gain or --random-perturb, or the same ENGINE:KEY twice
in --engine-option (give several values in one option: --perturb mass=-0.2,0,0.2).

limits: --workers at most {MAX_WORKERS} processes; at most {MAX_RUNS} runs in one sweep.

exit status: 0 every run done; 1 some run failed or the sweep failed while running (a
lost cluster, an output that could not be written); 2 bad input (nothing was run);
3 every run done and written, but stdout or stderr failed (full, a closed pipe: one
line on stderr names it); 130/143 interrupted (finished runs are kept: rerun the same
command to resume)."""


def build_parser() -> argparse.ArgumentParser:
    p = CommandParser("python -m auv_mujoco.sweep", __doc__, EPILOG)
    add = p.add_argument
    add("--config", metavar="FILE.toml", type=path_text, help="sweep file: [sweep], "
        "[vehicle], [controller], [scenario] tables (see auv_mujoco.sweep.spec_file)")
    add("--controllers", metavar="A,B", help="controllers, comma list (default: every "
        "registered one that can run the scenario)")
    add("--engines", metavar="A,B", help="engines, comma list (default analytic)")
    add("--seeds", metavar="LIST", help=f"disturbance seeds: {SEEDS_RULE} (default 0)")
    add("--noise", metavar="S1,S2", help="disturbance sigma [N, N, N m] (Eq. 33), comma list; "
        "robustness studies use 0.1 to 100 (default 0.1)")
    add("--perturb", metavar="FIELD=R1,R2", action="append", default=[],
        help="relative change of a Table 1 parameter in the plant only (Eq. 8), e.g. "
        "mass=-0.2,0,0.2; repeat with other fields for a product grid (each field once)")
    add("--gain", metavar="FIELD=V1,V2", action="append", default=[],
        help="ControllerGains field values, e.g. K_s=250,1000 or switching=sign,sat; a "
        "vector is written with '/', e.g. K_s=500/800; repeat with other fields for a "
        "product grid (each field once)")
    add("--engine-option", metavar="ENGINE:KEY=VALUE", action="append", default=[],
        help="an option of one engine, e.g. mujoco:hydrodynamics=fluid; one value, a "
        "*_path option (mujoco:model_path=models/scene.xml) taken as written; repeatable")
    add("--random", metavar="N", type=number("int", 1), help="N seeded random draws "
        "instead of the seeds x noise x perturb grid")
    add("--random-seed", metavar="S", type=number("int", 0),
        help="generator seed of the draws (0)")
    add("--random-noise", metavar="LO,HI", help="sigma range of the draws, log-uniform "
        "(0.1,100)")
    add("--random-perturb", metavar="FIELD=R", action="append", default=[],
        help="relative change uniform in [-R, R] for a field in the draws; repeatable")
    add("--duration", type=number("float", 0.0, strict=True),
        help="simulated time per run [s] (100)")
    add("--dt", type=number("float", 0.0, strict=True),
        help="control and physics step [s] (1e-3)")
    add("--t-from", type=number("float", 0.0), help="start of the steady-state metrics "
        "window [s] (default half the duration)")
    add("--tolerance", type=number("float", 0.0, strict=True),
        help="success bound on max |e_x|, |e_y| [m] (0.1)")
    add("--workers", type=number("int", 0), help=f"local worker processes, 0 to {MAX_WORKERS}; "
        f"0 runs in this process (default: CPU count, {os.cpu_count()})")
    add("--dask", metavar="ADDRESS", help="run on an existing Dask scheduler, e.g. "
        "tcp://127.0.0.1:8786 (instead of the local pool; not with --workers)")
    add("--out", type=path_text, help=f"sweep directory (default {DEFAULT_OUT})")
    add("--no-figures", action="store_true", help="write the tables only")
    add("--no-progress", action="store_true", help="hide the progress bar")
    add("--dry-run", action="store_true", help="validate and count runs, compute nothing")
    return p


def spec_from_args(args) -> tuple[SweepSpec, dict]:
    """The validated spec and the execution options (workers, dask, out)."""
    _check_conflicts(args)
    kwargs, execution = load_sweep_file(args.config) if args.config else ({}, {})
    flags = {"controllers": parse_names("--controllers", args.controllers),
             "engines": parse_names("--engines", args.engines),
             "seeds": parse_seeds("--seeds", args.seeds),
             "noise": parse_floats("--noise", args.noise),
             "duration": args.duration, "dt": args.dt, "t_from": args.t_from,
             "tolerance": args.tolerance}
    if args.perturb:
        kwargs["perturb"] = _assignments("--perturb", args.perturb, float)
    if args.gain:
        kwargs["gains"] = _assignments("--gain", args.gain, None)
    if args.engine_option:
        kwargs["engine_options"] = _engine_options(args.engine_option)
    kwargs.update({k: v for k, v in flags.items() if v is not None})
    random = _random_from_args(args, kwargs.get("random"))
    if random is not None:
        kwargs["random"] = random
    if args.dask is not None:
        execution.pop("workers", None)  # the flag's cluster replaces the file's pool
    if args.workers is not None:
        execution.pop("dask", None)
    for key, value in (("workers", args.workers), ("dask", args.dask), ("out", args.out)):
        if value is not None:
            execution[key] = Path(value) if key == "out" else value
    return SweepSpec(**kwargs), execution


def _check_conflicts(args) -> None:
    """Flags that contradict each other: refused, naming both."""
    if args.random is not None:
        for flag, value in (("--seeds", args.seeds), ("--noise", args.noise),
                            ("--perturb", args.perturb or None)):
            if value is not None:
                raise ConfigError(flag, value, f"no {flag} with --random (its draws replace "
                                  "the --seeds x --noise x --perturb grid: set them with "
                                  "--random-seed, --random-noise, --random-perturb)")
    if args.workers is not None:
        check_workers("--workers", args.workers, minimum=0)
    if args.dask is not None and args.workers is not None:
        raise ConfigError("--workers", args.workers, "no --workers with --dask (the Dask "
                          "cluster's workers run the sweep; --workers sizes a local pool)")


def _once(flag: str, name: str, text: str, seen: dict) -> None:
    """Refuse a FIELD (or ENGINE:KEY) given twice: which one is meant is unclear."""
    if name in seen:
        raise ConfigError(flag, text, f"each field once: {name} is already given by "
                          f"{flag} {seen[name]}; list several values in one option, e.g. "
                          f"{flag} {name}=V1,V2")
    seen[name] = text


def _assignments(flag: str, texts: list[str], kind, *, single: bool = False) -> dict:
    """``["mass=0.1,0.2", "X_u=0.5"]`` -> ``{"mass": [0.1, 0.2], "X_u": [0.5]}``."""
    out: dict = {}
    seen: dict[str, str] = {}
    for text in texts:
        field, values = parse_assignment(flag, text, kind, single=single)
        _once(flag, field, text, seen)
        out[field] = values
    return out


def _engine_options(texts: list[str]) -> dict:
    """``["mujoco:hydrodynamics=fluid", ...]`` -> ``{"mujoco": {"hydrodynamics": "fluid"}}``."""
    options: dict[str, dict] = {}
    seen: dict[str, str] = {}
    for text in texts:
        engine, sep, assignment = text.partition(":")
        if not sep or not engine.strip():
            raise ConfigError("--engine-option", text, "ENGINE:KEY=VALUE")
        key, value = parse_option(f"--engine-option {engine.strip()}", assignment)
        _once("--engine-option", f"{engine.strip()}:{key}", text, seen)
        options.setdefault(engine.strip(), {})[key] = value
    return options


def _random_from_args(args, base: dict | None) -> dict | None:
    random = dict(base) if isinstance(base, dict) else base
    if random is not None and not isinstance(random, dict):
        return random  # not a table: SweepSpec names it
    random = random or {}
    if args.random is not None:
        random["draws"] = args.random
    if args.random_seed is not None:
        random["seed"] = args.random_seed
    if args.random_noise is not None:
        random["noise"] = parse_floats("--random-noise", args.random_noise)
    if args.random_perturb:
        random["perturb"] = _assignments("--random-perturb", args.random_perturb, float,
                                         single=True)
    if not random:
        return None
    if "draws" not in random:
        for flag, value in (("--random-seed", args.random_seed),
                            ("--random-noise", args.random_noise),
                            ("--random-perturb", args.random_perturb or None)):
            if value is not None:
                raise ConfigError(flag, value, "--random N as well (the number of draws)")
    return random


def check_size(spec: SweepSpec) -> int:
    """The number of runs ``spec`` plans (before duplicates are merged), counted without
    expanding it; a ConfigError above :data:`MAX_RUNS`."""
    n = len(spec.engines) * len(spec.controllers)
    for _, values in spec.gains:
        n *= len(values)
    if spec.random is not None:
        n *= spec.random.draws
    else:
        n *= len(spec.noise) * len(spec.seeds)
        for _, values in spec.perturb:
            n *= len(values)
    if n > MAX_RUNS:
        raise ConfigError("sweep", f"{n} runs", f"at most {MAX_RUNS} runs in one sweep "
                          "(fewer seeds, draws or grid values; or split it into sweeps)")
    return n


def _report_line(rows) -> str:
    parts = []
    for entry in aggregate(rows, ("controller",)):
        parts.append(f"{entry['controller']} {entry['successes']}/{entry['n']}")
    return "success: " + ", ".join(parts)


@guarded_command
def main(argv: list[str] | None = None) -> int:
    """Run the sweep of ``argv`` (default ``sys.argv[1:]``); returns the exit status."""
    try:
        args = build_parser().parse_args(argv)
    except SystemExit as exc:  # --help (0) or a bad option (2, its one line printed)
        return int(exc.code or 0)
    with InterruptWatch() as watch:  # Ctrl-C and SIGTERM alike: 130 / 143
        try:
            return _sweep(args)
        except KeyboardInterrupt:
            print("interrupted: finished runs are kept; rerun the same command to resume",
                  file=sys.stderr)
            return watch.status


def _error(exc: BaseException, status: int) -> int:
    print("error: " + " ".join(str(exc).split()), file=sys.stderr)
    return status


def _sweep(args) -> int:
    try:  # input: all of it checked before the first run
        spec, execution = spec_from_args(args)
        out = Path(execution.get("out", DEFAULT_OUT))
        check_size(spec)
        runs = spec.runs()
        if args.dry_run:
            done = len(runs) - len(RunStore(out).missing(runs))
            print(f"{len(runs)} runs, {done} already in {out}")
            return 0
        RunStore(out).check_writable("--out")
        # One sweep at a time per directory (a sweep resumes into its own results).
        lock = claim_directory(out, "--out", reuse=True)
    except (AUVError, OSError) as exc:
        return _error(exc, 2)
    try:
        report = run_sweep(spec, out, workers=execution.get("workers", os.cpu_count() or 1),
                           dask=execution.get("dask"), progress=not args.no_progress)
        write_summary(report.summary_records, out, spec.tolerance,
                      figures=not args.no_figures)
    except ConfigError as exc:  # input found when the executor opens (a Dask address)
        return _error(exc, 2)
    except (AUVError, OSError) as exc:  # while running: a lost cluster, a failed write
        return _error(exc, 1)
    finally:
        lock.release()
    print(f"{report.total} runs: {report.skipped} already done, {report.computed} computed, "
          f"{len(report.failed)} failed ({report.wall_s:.1f} s) -> {out}")
    print(_report_line(summary_rows(report.summary_records, spec.tolerance)))
    for key, message in report.failed[:5]:
        print(f"failed {key}: {message}", file=sys.stderr)
    return 1 if report.failed else 0
