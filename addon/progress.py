"""The command line's progress report on stderr: on a terminal a bar redrawn in place a few times a
second; anywhere else (a log file, a farm's capture) a line at each tenth of the way or every 10 s,
whichever comes first, so a log holds a few lines, not thousands of carriage returns."""
from __future__ import annotations

import sys
import time


class Progress:
    TTY_INTERVAL_S = 0.25
    LOG_INTERVAL_S = 10.0

    def __init__(self, stream=None, quiet: bool = False, clock=time.perf_counter):
        self.stream = sys.stderr if stream is None else stream
        self.quiet = quiet
        self.clock = clock
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.start = clock()
        self.last_write = None
        self.last_tenth = -1
        self.drawn = False

    def __call__(self, stats: dict) -> None:
        if self.quiet:
            return
        now, frac = self.clock(), min(max(float(stats["progress"]), 0.0), 1.0)
        elapsed = now - self.start
        eta = f"{elapsed * (1 - frac) / frac:6.1f}s" if frac > 0 else "     ?"
        if self.tty:
            if self.last_write is not None and now - self.last_write < self.TTY_INTERVAL_S and frac < 1:
                return
            bar = "#" * int(30 * frac)
            self.stream.write(f"\r[{bar:<30}] {100 * frac:5.1f}%  {elapsed:6.1f}s  ETA {eta} ")
            self.drawn = True
        else:
            tenth = int(10 * frac)
            due = self.last_write is None or now - self.last_write >= self.LOG_INTERVAL_S
            if tenth <= self.last_tenth and not due:
                return
            self.last_tenth = max(tenth, self.last_tenth)
            self.stream.write(f"progress {100 * frac:5.1f}%  {elapsed:.1f}s elapsed  ETA {eta.strip()}\n")
        self.last_write = now
        self.stream.flush()

    def finish(self) -> None:
        """Ends the bar's line (a terminal only: a log's lines end themselves)."""
        if self.drawn:
            self.stream.write("\n")
            self.stream.flush()
            self.drawn = False
