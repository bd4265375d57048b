"""One progress line for a long loop: percentage, counts, an optional note and the ETA.

On a terminal the line is rewritten in place ('\\r'); elsewhere (a log file, a pipe) a full
line is written every `step` percent (default 10), so a log holds about ten lines.
"""

from __future__ import annotations

import time
from collections.abc import Callable


def format_eta(seconds: float | None) -> str:
    """'ETA 1m05s' (or 'ETA 42s', 'ETA 1h02m'); 'ETA ?' when unknown."""
    if seconds is None or not seconds >= 0 or seconds == float("inf"):
        return "ETA ?"
    s = int(round(seconds))
    if s < 60:
        return f"ETA {s}s"
    if s < 3600:
        return f"ETA {s // 60}m{s % 60:02d}s"
    return f"ETA {s // 3600}h{s % 3600 // 60:02d}m"


class ProgressLine:
    """`update(done)` of `total` units; `write(text)` receives the raw text (with its '\\r'
    or '\\n'); `tty`: rewrite in place. `clock` (s) is injectable for tests."""

    def __init__(self, label: str, total: int, write: Callable[[str], None], tty: bool,
                 step: float = 10.0, clock: Callable[[], float] = time.perf_counter,
                 start: int = 0):
        if total <= 0:
            raise ValueError(f"progress total must be positive, got {total}")
        self.label, self.total, self.write, self.tty = label, int(total), write, tty
        self.step, self.clock = float(step), clock
        self.t0, self.start = clock(), int(start)
        self.note = ""
        self.shown = -1.0  # last percentage written (lines) or drawn (tty, to 0.1 %)
        self.open = False  # a tty line is drawn without its newline

    def text(self, done: int) -> str:
        """The line for `done` units at this moment (no '\\r' or '\\n')."""
        pct = 100.0 * min(done, self.total) / self.total
        elapsed = self.clock() - self.t0
        moved = done - self.start  # the rate is only trusted after 1 % of the total
        rate = moved / elapsed if elapsed > 0 and moved >= max(1, self.total // 100) else None
        eta = (self.total - done) / rate if rate else None
        note = f", {self.note}" if self.note else ""
        return f"{self.label}: {pct:5.1f}% ({done:,}/{self.total:,}){note}, {format_eta(eta)}"

    def update(self, done: int, note: str | None = None) -> None:
        """Show `done` if the percentage moved enough (tty: 0.1 %; else `step` %)."""
        if note is not None:
            self.note = note
        pct = 100.0 * min(done, self.total) / self.total
        if self.tty:
            if note is None and round(pct, 1) == self.shown:
                return
            self.shown = round(pct, 1)
            self.write("\r" + self.text(done) + "\x1b[K")
            self.open = True
            return
        bucket = int(pct // self.step) * self.step
        if bucket > self.shown:
            self.shown = bucket
            self.write(self.text(done) + "\n")

    def close(self) -> None:
        """End a tty line (a later message starts on its own line)."""
        if self.open:
            self.write("\n")
            self.open = False
