"""A small progress bar with an ETA, on a text stream (stderr by the CLI)."""

from __future__ import annotations

import time
from typing import TextIO


def _clock(seconds: float) -> str:
    seconds = max(0, int(seconds))
    hours, rest = divmod(seconds, 3600)
    minutes, secs = divmod(rest, 60)
    return f"{hours}:{minutes:02d}:{secs:02d}" if hours else f"{minutes:02d}:{secs:02d}"


class Progress:
    """Counts finished runs; redraws in place on a terminal, prints every 10 % otherwise."""

    def __init__(self, total: int, stream: TextIO, label: str = "runs") -> None:
        self.total = total
        self.done = 0
        self.failed = 0
        self.stream = stream
        self.label = label
        self._start = time.monotonic()
        self._last_draw = 0.0
        self._last_decile = -1
        self._tty = stream.isatty()

    def line(self) -> str:
        """The current bar: count, percentage, elapsed time and ETA."""
        elapsed = time.monotonic() - self._start
        fraction = self.done / self.total if self.total else 1.0
        width = 24
        filled = int(width * fraction)
        eta = elapsed / self.done * (self.total - self.done) if self.done else 0.0
        eta_text = _clock(eta) if self.done else "--:--"
        return (f"{self.label} [{'#' * filled}{'.' * (width - filled)}] {self.done}/{self.total}"
                f" {fraction:4.0%} elapsed {_clock(elapsed)} ETA {eta_text}"
                f" ({self.failed} unsolved)")

    def advance(self, solved: bool = True) -> None:
        """One more run finished."""
        self.done += 1
        self.failed += 0 if solved else 1
        now = time.monotonic()
        if self._tty:
            if now - self._last_draw > 0.2 or self.done == self.total:
                self.stream.write("\r" + self.line())
                if self.done == self.total:
                    self.stream.write("\n")
                self.stream.flush()
                self._last_draw = now
            return
        decile = int(10 * self.done / self.total) if self.total else 10
        if decile != self._last_decile:
            self._last_decile = decile
            self.stream.write(self.line() + "\n")
            self.stream.flush()
