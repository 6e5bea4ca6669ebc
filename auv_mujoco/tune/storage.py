"""Where a study lives: an Optuna storage, shared by every worker and every rerun.

- :func:`open_storage` opens any Optuna RDB URL (``sqlite:///runs/tune/study.db``,
  ``postgresql://user@host/db``, ``mysql+pymysql://...``) with Optuna's heartbeat: a
  running trial records a heartbeat every :data:`HEARTBEAT_S`; one silent for
  :data:`GRACE_S` (its process was killed) is failed by the next worker that asks for a
  trial and re-queued with the same parameters (Optuna's
  ``RetryHeartbeatStaleTrialCallback``), so a killed trial is computed again, never lost.
  A SQLite file is opened in WAL mode (readers never wait for the writer; commits
  without a disk flush each), with a 60 s busy timeout for workers that write at once.
  An unreachable or malformed URL is a ConfigError naming ``--storage``.
- ``journal:PATH`` (or a path ending ``.journal``) is an Optuna ``JournalStorage`` on a
  local append-only file, for the processes of one machine (:mod:`.journal`).
- :func:`default_storage`: the storage of a study given none, the journal file
  ``OUT/study.journal``; an ``OUT`` holding a ``study.db`` (the SQLite default of
  earlier versions) and no journal keeps that file, so its study resumes.
- :func:`counted` is the study's progress toward its total: trials complete, failed
  with a reason (a measured failure), running or waiting; a trial failed without a
  reason (interrupted, stale) does not count, its re-queued copy does.
- :class:`ClaimLock` makes "count, then ask for a trial" one step across the processes
  of one machine (an ``flock`` beside the SQLite or journal file, else in the output
  directory), so the study stops at its total exactly.

A storage file is never written before it is identified (:func:`check_storage_file`): a
``sqlite:///`` URL must name a SQLite database that is empty or Optuna's and passes
SQLite's own ``quick_check``; ``journal:PATH`` must name an Optuna journal (JSON lines,
each ``{"op_code": ...}``). Anything else (the other kind, an unrelated or damaged file)
is a ConfigError naming ``--storage`` and what the file is, before anything runs. A
storage that fails while the study runs (a full disk, a damaged file, a lost server)
is a :class:`StorageError` (:func:`storage_errors`); the trials finished before it stay.
"""

from __future__ import annotations

import contextlib
import sqlite3
import time
import warnings
from pathlib import Path

from auv_mujoco.errors import AUVError, ConfigError
from auv_mujoco.tune.journal import JOURNAL_START, journal_path, open_journal
from auv_mujoco.tune.masking import masked, scrubbed

__all__ = ["DEFAULT_FILE", "EARLIER_DEFAULT_FILE", "FAILURE_ATTR", "GRACE_S", "HEARTBEAT_S",
           "StorageError", "check_storage_file", "counted", "default_storage",
           "fail_and_requeue", "finished", "may_ask", "open_storage", "sqlite_path",
           "storage_errors"]

HEARTBEAT_S = 1
GRACE_S = 4
FAILURE_ATTR = "failure"
BUSY_TIMEOUT_S = 60.0
SQLITE_HEADER = b"SQLite format 3\x00"
OPTUNA_TABLES = ("studies", "trials")  # in every Optuna RDB schema
DEFAULT_FILE = "study.journal"  # in --out: the storage given no --storage
EARLIER_DEFAULT_FILE = "study.db"  # in --out: the SQLite default of earlier versions


class StorageError(AUVError, RuntimeError):
    """The study's storage failed while the study ran (a full disk, a damaged file, a
    lost server): the trials finished before it are kept."""


def _reason(exc: BaseException) -> str:
    """The root cause of a storage failure, on one line."""
    while exc.__cause__ is not None:
        exc = exc.__cause__
    text = " ".join(str(exc).split("\n")[0].split())[:160]
    return f"{type(exc).__name__}: {text}" if text else type(exc).__name__


@contextlib.contextmanager
def storage_errors(url: str):
    """Turn a failure of the storage ``url`` (OSError of a journal file, SQLAlchemy's
    and Optuna's storage errors) into one :class:`StorageError` naming it."""
    import optuna

    try:
        from sqlalchemy.exc import SQLAlchemyError
    except ImportError:  # pragma: no cover - optuna requires it for RDB storages
        SQLAlchemyError = OSError  # noqa: N806
    kinds = (OSError, SQLAlchemyError, optuna.exceptions.StorageInternalError)
    try:
        yield
    except (*kinds, AssertionError) as exc:
        # Optuna's optimize, whose tell of a trial failed, fails its own assertion: the
        # storage's error is its context
        cause = exc
        while cause is not None and not isinstance(cause, kinds):
            cause = cause.__cause__ or cause.__context__
        if cause is None:
            raise
        raise StorageError(f"the storage {masked(url)} failed: "
                           f"{scrubbed(_reason(cause), url)}; the finished "
                           "trials are kept: fix the cause (e.g. free disk space) and rerun "
                           "the same command to continue") from None


def _describe(head: bytes) -> str:
    """What a file starting with ``head`` is, in words."""
    if head.startswith(SQLITE_HEADER):
        return "a SQLite database"
    if head.startswith(JOURNAL_START):
        return "an Optuna journal file"
    return "neither a SQLite database nor an Optuna journal file"


def check_storage_file(url: str, path: Path, kind: str) -> None:
    """Refuse (ConfigError naming ``--storage``) a file at ``path`` that is not a storage
    of ``kind`` ("sqlite" or "journal"): an empty or missing file is fine; nothing is
    written (see the module docstring)."""
    try:
        if path.is_dir():
            raise ConfigError("--storage", masked(url), f"a {kind} file ({path} is a directory)")
        if not path.exists() or path.stat().st_size == 0:
            return
        with open(path, "rb") as f:
            head = f.read(len(SQLITE_HEADER))
    except OSError as exc:
        raise ConfigError("--storage", masked(url), f"a readable {kind} file ({_reason(exc)})") \
            from None
    what = _describe(head)
    if kind == "journal":
        if what != "an Optuna journal file":
            hint = f": use sqlite:///{path}" if what == "a SQLite database" else ""
            raise ConfigError("--storage", masked(url), f"an Optuna journal file ({path} is {what}"
                              f"{hint})")
        return
    if what != "a SQLite database":
        hint = f": use journal:{path}" if what == "an Optuna journal file" else ""
        raise ConfigError("--storage", masked(url), f"a SQLite database ({path} is {what}{hint})")
    try:
        uri = "file:" + str(path.resolve()) + "?mode=ro"
        with contextlib.closing(sqlite3.connect(uri, uri=True, timeout=BUSY_TIMEOUT_S)) as c:
            tables = {row[0] for row in c.execute(
                "SELECT name FROM sqlite_master WHERE type = 'table'")}
            problems = [row[0] for row in c.execute("PRAGMA quick_check(3)")]
    except sqlite3.Error as exc:
        raise ConfigError("--storage", masked(url), f"an intact SQLite database ({path}: "
                          f"{_reason(exc)})") from None
    if problems != ["ok"]:
        raise ConfigError("--storage", masked(url), f"an intact SQLite database ({path} is "
                          f"damaged: {'; '.join(problems)})")
    if tables and not all(t in tables for t in OPTUNA_TABLES):
        raise ConfigError("--storage", masked(url), f"an Optuna study database ({path} is another "
                          f"program's SQLite database, with tables "
                          f"{', '.join(sorted(tables)[:5])})")


def default_storage(out: Path) -> str:
    """The storage URL of a study in ``out`` given no ``--storage``: the journal file
    ``journal:OUT/study.journal``, except that an ``out`` holding a non-empty
    ``study.db`` (the default of earlier versions) and no journal keeps that SQLite
    file, so the study in it resumes. Both files there is a ConfigError naming
    ``--storage``: which one holds the study is for the user to say."""
    out = Path(out)
    journal, earlier = out / DEFAULT_FILE, out / EARLIER_DEFAULT_FILE
    try:
        has_earlier = earlier.is_file() and earlier.stat().st_size > 0
        has_journal = journal.exists()
    except OSError:  # an unreadable --out: refused where it is opened
        has_earlier = has_journal = False
    if not has_earlier:
        return f"journal:{journal}"
    if has_journal:
        raise ConfigError("--storage", None, f"the storage to use: {out} holds both "
                          f"{EARLIER_DEFAULT_FILE} and {DEFAULT_FILE}; give --storage "
                          f"sqlite:///{earlier} or --storage journal:{journal}")
    return f"sqlite:///{earlier}"


def sqlite_path(url: str) -> Path | None:
    """The file of a ``sqlite:///PATH`` URL (None for another database or in-memory)."""
    if not url.startswith("sqlite:///"):
        return None
    path = url[len("sqlite:///"):].split("?", 1)[0]
    return None if path in ("", ":memory:") else Path(path)


def _sqlite_engine(path: Path) -> dict:
    def connect():
        connection = sqlite3.connect(str(path), timeout=BUSY_TIMEOUT_S,
                                     check_same_thread=False)
        connection.execute("PRAGMA journal_mode=WAL")
        connection.execute("PRAGMA synchronous=NORMAL")
        return connection

    return {"creator": connect}


def _rdb_class():
    """Optuna's RDBStorage whose heartbeat, written from its own thread, never raises: a
    heartbeat lost to a failing storage is harmless (the trial's own writes fail and
    say so), a traceback from that thread is not."""
    import optuna
    from optuna.storages import RDBStorage
    from sqlalchemy.exc import SQLAlchemyError

    class QuietHeartbeatStorage(RDBStorage):
        def record_heartbeat(self, trial_id: int) -> None:
            with contextlib.suppress(SQLAlchemyError, optuna.exceptions.StorageInternalError):
                super().record_heartbeat(trial_id)

    return QuietHeartbeatStorage


def open_storage(url: str, *, heartbeat: bool = True, check: bool = True):
    """An ``optuna.storages.RDBStorage`` for ``url`` (see the module docstring);
    ``check``: identify the storage file first (:func:`check_storage_file`)."""
    import optuna
    from optuna.storages import RetryHeartbeatStaleTrialCallback

    journal = journal_path(url)
    if journal is not None:
        if check:
            check_storage_file(url, journal, "journal")
        return open_journal(url, journal)
    if not isinstance(url, str) or "://" not in url:
        raise ConfigError("--storage", masked(url), "an Optuna RDB URL or a journal file, e.g. "
                          "sqlite:///runs/tune/study.db, journal:runs/tune/study.journal "
                          "or postgresql://user@host/db")
    path = sqlite_path(url)
    kwargs = {}
    if path is not None:
        if not path.parent.is_dir():
            raise ConfigError("--storage", masked(url), f"a SQLite file in an existing directory "
                              f"({path.parent} does not exist)")
        if check:
            check_storage_file(url, path, "sqlite")
        kwargs["engine_kwargs"] = _sqlite_engine(path)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
            if heartbeat:
                kwargs.update(heartbeat_interval=HEARTBEAT_S, grace_period=GRACE_S,
                              heartbeat_stale_trial_callback=RetryHeartbeatStaleTrialCallback())
            return _created(url, kwargs)
    except ImportError as exc:
        raise ConfigError("--storage", masked(url), "a URL whose database driver is "
                          f"installed ({scrubbed(str(exc.name or exc), url)})") from None
    except Exception as exc:  # SQLAlchemy: malformed URL, refused connection, bad file
        reason = scrubbed(" ".join(str(exc).split("\n")[0].split())[:160], url)
        raise ConfigError("--storage", masked(url), f"a reachable Optuna RDB URL "
                          f"({type(exc).__name__}: {reason})") from None


def _created(url: str, kwargs: dict, attempts: int = 5):
    """The RDB storage of ``url``. Machines that start together on a new database race
    to create Optuna's tables: the losers' ``CREATE`` fails on the winner's tables
    (PostgreSQL: a unique violation in its catalogue), so they open it again once it
    is there."""
    from sqlalchemy.exc import IntegrityError, ProgrammingError

    for attempt in range(attempts):
        try:
            return _rdb_class()(url, **kwargs)
        except (IntegrityError, ProgrammingError):
            if attempt == attempts - 1 or sqlite_path(url) is not None:
                raise
            time.sleep(0.2 * (attempt + 1))
    raise AssertionError("unreachable")


def fail_and_requeue(study, trial_id: int) -> bool:
    """Fail the trial ``trial_id`` if it is still running, and re-queue a copy with the
    same parameters (Optuna's ``RetryHeartbeatStaleTrialCallback``) if it ended failed
    without a reason and no copy exists yet: what an interrupted or orphaned trial
    becomes (it does not count toward the total; its copy does, see :func:`counted`).
    Returns whether a copy was queued."""
    import optuna
    from optuna.storages import RetryHeartbeatStaleTrialCallback
    from optuna.trial import TrialState

    storage = study._storage
    trial = storage.get_trial(trial_id)
    if trial.state == TrialState.RUNNING:
        try:
            storage.set_trial_state_values(trial_id, TrialState.FAIL)
        except optuna.exceptions.UpdateFinishedTrialError:
            pass  # finished meanwhile, elsewhere
        trial = storage.get_trial(trial_id)
    if trial.state != TrialState.FAIL or FAILURE_ATTR in trial.user_attrs:
        return False
    if any(t.system_attrs.get("retry_history", [None])[-1] == trial.number
           for t in study.get_trials(deepcopy=False)):
        return False
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
        RetryHeartbeatStaleTrialCallback()(study, trial)
    return True


def _state_names(trial) -> str:
    return trial.state.name


def counted(trials) -> int:
    """Trials that count toward the study's total (see the module docstring)."""
    n = 0
    for t in trials:
        state = _state_names(t)
        if state in ("COMPLETE", "RUNNING", "WAITING") or (
                state == "FAIL" and FAILURE_ATTR in t.user_attrs):
            n += 1
    return n


def may_ask(trials, total: int) -> bool:
    """Whether a worker may ask for a trial: the count is below ``total``, or a queued
    (re-queued) trial waits, which Optuna's ask hands out first without adding one."""
    return counted(trials) < total or any(_state_names(t) == "WAITING" for t in trials)


def finished(trials) -> int:
    """Trials done: complete, or failed with a reason."""
    return sum(1 for t in trials if _state_names(t) == "COMPLETE" or (
        _state_names(t) == "FAIL" and FAILURE_ATTR in t.user_attrs))
