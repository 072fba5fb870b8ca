"""A small progress bar for long work, drawn on stderr only when it is a terminal.

A command opens its bars with ``with Progress(label) as bar:`` so that each is closed (its
line ended) however the work ends: the error that stops it goes on a line of its own.
"""

from __future__ import annotations

import sys
import time
from types import TracebackType
from typing import TextIO


class Progress:
    """Progress bar with a label; silent when ``stream`` is not a TTY or ``enabled`` is False.

    Used as a context manager, it is closed on leaving the block: finished (at 100 %) when
    the block ends normally, left where it stood when it raises (the exception propagates).

    Parameters
    ----------
    label : str
        What is being done, shown before the bar.
    stream : file-like, optional
        Where to draw (default ``sys.stderr``).
    enabled : bool, optional
        Force on or off; by default on exactly when ``stream`` is a terminal.
    """

    def __init__(self, label: str, stream: TextIO | None = None, enabled: bool | None = None):
        self.label = label
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = self.stream.isatty() if enabled is None else enabled
        self._last = 0.0
        self._shown = False
        self._done = False

    def __call__(self, done: float, total: float) -> None:
        """Report that ``done`` of ``total`` units are finished."""
        if not self.enabled:
            return
        now = time.monotonic()
        if done < total and now - self._last < 0.05:
            return
        self._last = now
        frac = 0.0 if total <= 0 else min(max(done / total, 0.0), 1.0)
        self._done = frac >= 1.0
        width = 30
        bar = "#" * int(frac * width) + "-" * (width - int(frac * width))
        self.stream.write(f"\r{self.label:<12} [{bar}] {100 * frac:5.1f}%")
        self.stream.flush()
        self._shown = True

    def close(self, finished: bool = True) -> None:
        """Finish the line (only if something was drawn), showing 100 % for work that ended
        early (a robot reaching its goal before its time limit); ``finished`` False (the work
        failed) leaves the bar where it stood."""
        if self._shown and not self._done and finished:
            self._last = 0.0
            self(1.0, 1.0)
        if self._shown:
            self.stream.write("\n")
            self.stream.flush()
            self._shown = False

    def __enter__(self) -> Progress:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close(finished=exc_type is None)
