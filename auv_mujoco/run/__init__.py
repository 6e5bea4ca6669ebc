"""``python -m auv_mujoco.run``: the study's main job and its command line.

``main(argv)`` returns the exit status: 0 on success, 2 for a bad option or an output
that cannot be written (one line on stderr naming it, nothing simulated), 1 for a run
that failed (e.g. diverged: the other runs still finish and are written), 3 for a job
that completed and wrote every file but whose stdout or stderr failed (a full disk, a
pipe whose reader has gone: see :mod:`auv_mujoco.streams`), 130 when
interrupted by Ctrl-C and 143 by SIGTERM (files already written are complete; nothing
is left half-written, and no worker process outlives the job).
"""

from __future__ import annotations

import importlib
import sys

from auv_mujoco.errors import AUVError, ConfigError
from auv_mujoco.processes import InterruptWatch
from auv_mujoco.run.execute import RunsFailed
from auv_mujoco.streams import guarded_command

__all__ = ["build_parser", "main"]


_LAZY = {"build_parser": "auv_mujoco.run.cli", "prepare": "auv_mujoco.run.job",
         "run_job": "auv_mujoco.run.job", "config_error_line": "auv_mujoco.run.job"}


def __getattr__(name: str):
    """The command line's and the job's functions, imported when first asked for: a
    simulation worker imports this package for :mod:`.execute` only, and those modules
    would bring in matplotlib and the renderer (about a CPU-second in each worker).
    Once imported they are this module's attributes (and can be replaced like any)."""
    if name not in _LAZY:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(_LAZY[name]), name)
    globals()[name] = value
    return value


@guarded_command
def main(argv: list[str] | None = None) -> int:
    """Run the job of ``argv`` (default ``sys.argv[1:]``); returns the exit status."""
    with InterruptWatch() as watch:
        status = _main(argv, watch)
    return status


def _interrupted(watch: InterruptWatch) -> int:
    print("interrupted: files written so far are complete, none is half-written",
          file=sys.stderr)
    return watch.status


def _failed(exc: BaseException, watch: InterruptWatch) -> int:
    """One line for a failure while running; 2 if it was bad input, else 1."""
    if watch.seen:
        return _interrupted(watch)
    first = exc.first if isinstance(exc, RunsFailed) else exc
    if isinstance(first, ConfigError):
        line = sys.modules[__name__].config_error_line(first)
        if isinstance(exc, RunsFailed):
            line = f"error: {exc}"
        print(line, file=sys.stderr)
        return 2
    print("error: " + " ".join(str(exc).split()), file=sys.stderr)
    return 1


def _main(argv, watch: InterruptWatch) -> int:
    this = sys.modules[__name__]  # the lazy attributes above, as replaced if they were
    try:
        args = this.build_parser().parse_args(argv)
    except SystemExit as exc:  # --help (0) or a bad option (2, one line already printed)
        return int(exc.code or 0)
    try:
        job = this.prepare(args)
    except ConfigError as exc:
        print(this.config_error_line(exc), file=sys.stderr)
        return 2
    except AUVError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return _interrupted(watch)
    try:
        this.run_job(job)
    except (AUVError, OSError) as exc:
        return _failed(exc, watch)
    except KeyboardInterrupt:
        return _interrupted(watch)
    finally:
        if job.lock is not None:
            job.lock.release()
    return 0
