"""Ctrl-C and SIGTERM as requests to stop at the next point where the run can be saved.

A signal can arrive anywhere, also between two updates of the run's state
that belong together; a checkpoint written there would not resume bit for
bit.  So while ``StopRequests`` is active, SIGINT and SIGTERM (a SLURM time
limit, ``scancel``) only record the request; the run loop checks it at its
checkpoint boundaries (at most CHUNK_STEPS_MAX steps apart), writes a
checkpoint and raises ``Interrupted``.  A second signal stops at once,
without one.  Signal handlers can only be set in the main thread; elsewhere
this does nothing and the signals keep their defaults.
"""

from __future__ import annotations

import signal
import threading

from .errors import Interrupted

SIGNALS = (signal.SIGINT, signal.SIGTERM)


class StopRequests:
    """Context manager: ``.signum`` is the first signal received (None while there is none)."""

    def __init__(self):
        self.signum = None
        self._old = {}

    def _handle(self, signum, frame):
        if self.signum is not None:
            raise Interrupted(signum, f"{signal.Signals(signum).name} again: stopped without a checkpoint")
        self.signum = signum

    def __enter__(self):
        if threading.current_thread() is threading.main_thread():
            for s in SIGNALS:
                self._old[s] = signal.signal(s, self._handle)
        return self

    def __exit__(self, *exc):
        for s, old in self._old.items():
            signal.signal(s, old)
        self._old = {}
        return False

    def check(self, message: str) -> None:
        """Raise ``Interrupted`` (with ``message``) if a stop was requested."""
        if self.signum is not None:
            raise Interrupted(self.signum, f"{signal.Signals(self.signum).name}: {message}")
