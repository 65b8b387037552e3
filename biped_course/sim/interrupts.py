"""Interrupting a long run: Ctrl-C (SIGINT) and SIGTERM held while a result is recorded.

A walk records each step in a few statements (the samples, the step, the new state).  A
signal that arrived between two of them would leave a result whose parts disagree, or
escape the walk altogether and lose it.  :class:`Interrupts` keeps the signals' own
handlers (Ctrl-C still raises :class:`KeyboardInterrupt` at once, the command line's
SIGTERM handler still runs) but holds a signal that arrives inside :meth:`Interrupts.held`
until the block has ended.  Only signals whose handler is a Python function are touched,
and only in the main thread; elsewhere it does nothing.
"""
from __future__ import annotations

import signal
import threading
from contextlib import contextmanager

SIGNALS = (signal.SIGINT, signal.SIGTERM)


class Interrupts:
    """Hold SIGINT and SIGTERM inside :meth:`held` blocks, for the ``with`` block's life."""

    def __init__(self):
        self._previous = {}
        self._holding = False
        self._pending = []
        self.seen = False

    def __enter__(self):
        if threading.current_thread() is threading.main_thread():
            for s in SIGNALS:
                handler = signal.getsignal(s)
                if callable(handler):
                    self._previous[s] = handler
                    signal.signal(s, self._on_signal)
        return self

    def __exit__(self, *exc):
        for s, handler in self._previous.items():
            signal.signal(s, handler)
        self._previous.clear()
        return False

    def _on_signal(self, signum, frame):
        self.seen = True
        if self._holding:
            self._pending.append((signum, frame))
        else:
            self._previous[signum](signum, frame)

    @contextmanager
    def held(self, deliver=True):
        """Hold the signals for a block; then deliver one that came (or only note it).

        Parameters
        ----------
        deliver : bool, optional
            Run the held signal's handler when the block ends (it raises
            :class:`KeyboardInterrupt` there); False keeps it noted in :attr:`seen`,
            with the handler run but what it raises swallowed (the command line's
            SIGTERM handler still records the signal).

        Yields
        ------
        Interrupts
            This object.
        """
        self._holding = True
        try:
            yield self
        finally:
            self._holding = False
            pending, self._pending = self._pending[:1], []
            for signum, frame in pending:
                if deliver:
                    self._previous[signum](signum, frame)
                else:
                    try:
                        self._previous[signum](signum, frame)
                    except KeyboardInterrupt:
                        pass
