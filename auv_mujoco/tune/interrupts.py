"""Ctrl-C and SIGTERM in a tuning worker: a trial is interrupted only where Optuna can
end it.

Optuna's ``study.optimize`` ends a trial failed when KeyboardInterrupt reaches it inside
the objective, but one arriving while Optuna creates or tells a trial leaves the trial
running, or breaks Optuna's own bookkeeping (an error that is not an interruption).
:class:`TrialInterrupts` therefore raises KeyboardInterrupt at once only inside the
objective (:meth:`TrialInterrupts.live`); a signal that comes elsewhere is kept and
raised at the next safe point (:meth:`TrialInterrupts.check`: after a trial is told, or
as the next objective starts). On leaving, a signal that came is handed on to the
handler that was there before (the command's, which sets the exit status; a worker
process's, which ends the process), so the interruption still reads as one.
"""

from __future__ import annotations

import contextlib
import signal
import threading

__all__ = ["TrialInterrupts"]

SIGNALS = (signal.SIGINT, signal.SIGTERM)


class TrialInterrupts:
    """SIGINT and SIGTERM in the main thread of a worker (see the module docstring);
    ``signum`` is the signal that came (None if none). Elsewhere than the main thread
    it changes nothing."""

    def __init__(self):
        self.signum: int | None = None
        self._live = False
        self._previous: dict[int, object] = {}

    def _handler(self, signum, frame) -> None:
        self.signum = signum
        if self._live:
            self._live = False  # once: Optuna's handling of it must not be interrupted
            raise KeyboardInterrupt

    def check(self) -> None:
        """Raise KeyboardInterrupt if a signal came meanwhile."""
        if self.signum is not None:
            raise KeyboardInterrupt

    @contextlib.contextmanager
    def live(self):
        """Inside a trial's objective: a signal interrupts at once."""
        self.check()
        self._live = True
        try:
            yield
        finally:
            self._live = False

    def __enter__(self) -> TrialInterrupts:
        if threading.current_thread() is threading.main_thread():
            for signum in SIGNALS:
                self._previous[signum] = signal.signal(signum, self._handler)
        return self

    def __exit__(self, *exc) -> bool:
        for signum, previous in self._previous.items():
            signal.signal(signum, previous)
        installed, self._previous = bool(self._previous), {}
        if installed and self.signum is not None:
            signal.raise_signal(self.signum)  # the previous handler's turn
            if exc[0] is None:  # that handler ignored it
                raise KeyboardInterrupt
        return False
