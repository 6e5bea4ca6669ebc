"""Progress and log streams that fail without failing the job.

A command's stdout (its summary) and stderr (progress bars, messages) can fail while
the job runs: a full disk (``> /dev/full``), a pipe whose reader has gone
(``| head -c 10``), a closed descriptor (``>&-``). The results matter more than the
chatter, so every command line of the package runs inside :func:`guarded_command`:

- stdout and stderr are wrapped (:class:`GuardedStream`): a write or flush that fails
  turns that stream off (nothing more is written to it) instead of raising, and the job
  goes on to write every output file;
- at the end the command exits with :data:`STREAM_FAILED` (3) and one line on stderr
  (when stderr still works) naming the stream that failed; a status the job already
  had (1 a run failed, 2 bad input, 130/143 interrupted) is kept;
- a failed stream of the process itself is pointed at the null device afterwards, so
  the interpreter's last flush at exit finds nothing to fail on (no "Exception ignored
  ... BrokenPipeError");
- a standard descriptor (0, 1, 2) that was closed when the command started is opened on
  the null device first, so that no file the job opens (its ``--out`` lock, a result)
  takes that number and receives what worker processes print.
"""

from __future__ import annotations

import contextlib
import functools
import io
import os
import sys

__all__ = ["STREAM_FAILED", "GuardedStream", "OutputGuard", "guarded_command"]

STREAM_FAILED = 3  # exit status: the job completed, but its stdout or stderr failed


class GuardedStream(io.TextIOBase):
    """A text stream that stops writing (and never raises) once a write to ``stream``
    fails; ``error`` then says why (``stream`` None: the descriptor was closed)."""

    def __init__(self, name: str, stream):
        super().__init__()
        self.name = name
        self.wrapped = stream
        self.error: str | None = None

    def _fail(self, exc: BaseException | None) -> None:
        if self.error is None:
            if exc is None:
                self.error = "it is closed"
            else:
                self.error = getattr(exc, "strerror", None) or str(exc) or type(exc).__name__

    def write(self, text: str) -> int:
        if self.error is None:
            if self.wrapped is None:
                self._fail(None)
            else:
                try:
                    self.wrapped.write(text)
                except (OSError, ValueError) as exc:  # ValueError: a closed file object
                    self._fail(exc)
        return len(text)

    def flush(self) -> None:
        if self.error is None and self.wrapped is not None:
            try:
                self.wrapped.flush()
            except (OSError, ValueError) as exc:
                self._fail(exc)

    def writable(self) -> bool:
        return True

    def isatty(self) -> bool:
        try:
            return self.error is None and bool(self.wrapped.isatty())
        except (AttributeError, OSError, ValueError):
            return False

    def fileno(self) -> int:
        if self.wrapped is None:
            raise io.UnsupportedOperation("the stream is closed")
        return self.wrapped.fileno()

    @property
    def encoding(self):
        return getattr(self.wrapped, "encoding", "utf-8")

    @property
    def errors(self):
        return getattr(self.wrapped, "errors", "strict")


def _open_closed_descriptors() -> None:
    """Open the null device on each of 0, 1, 2 that is closed."""
    for fd in (0, 1, 2):
        try:
            os.fstat(fd)
        except OSError:
            null = os.open(os.devnull, os.O_RDWR)
            if null != fd:
                os.dup2(null, fd)
                os.close(null)


def _silence(stream) -> None:
    """Point the descriptor of the process's own ``stream`` at the null device."""
    with contextlib.suppress(OSError, ValueError, AttributeError):
        fd = stream.fileno()
        null = os.open(os.devnull, os.O_WRONLY)
        os.dup2(null, fd)
        os.close(null)


class OutputGuard:
    """``sys.stdout`` and ``sys.stderr`` wrapped in :class:`GuardedStream` while it is
    entered; :meth:`status` gives a command's final exit status."""

    def __enter__(self) -> OutputGuard:
        _open_closed_descriptors()
        self._saved = sys.stdout, sys.stderr
        self.stdout = GuardedStream("stdout", sys.stdout)
        self.stderr = GuardedStream("stderr", sys.stderr)
        sys.stdout, sys.stderr = self.stdout, self.stderr
        return self

    def failed(self) -> list[GuardedStream]:
        """The streams that failed (both flushed first)."""
        for stream in (self.stdout, self.stderr):
            stream.flush()
        return [s for s in (self.stdout, self.stderr) if s.error is not None]

    def status(self, status: int) -> int:
        """``status``, or :data:`STREAM_FAILED` if it is 0 and a stream failed; one line
        on stderr (if it works) names the failed stream."""
        failed = self.failed()
        if not failed:
            return status
        what = " and ".join(f"{s.name} ({s.error})" for s in failed)
        self.stderr.write(f"error: could not write to {what}; output to it stopped "
                          f"there, the job itself went on to its end\n")
        self.stderr.flush()
        return status or STREAM_FAILED

    def __exit__(self, *exc) -> None:
        sys.stdout, sys.stderr = self._saved
        for stream in (self.stdout, self.stderr):
            if stream.error is not None and stream.wrapped is not None and \
                    stream.wrapped in (sys.__stdout__, sys.__stderr__):
                _silence(stream.wrapped)


def guarded_command(main):
    """Decorate a command's ``main(argv) -> status`` to run inside an
    :class:`OutputGuard`."""

    @functools.wraps(main)
    def guarded(argv: list[str] | None = None) -> int:
        with OutputGuard() as guard:
            return guard.status(main(argv))

    return guarded
