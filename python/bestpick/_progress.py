"""A terminal progress bar for the core's long steps: drawn only once a step has run for more than a second, and
only on a terminal (elsewhere a slow step ends with one line saying how long it took)."""

import sys
import time


class ProgressBar:
    """A handler for ``bestpick.set_progress_handler``: one bar per stage on stderr."""

    def __init__(self, stream=None, delay=1.0, width=30, interactive=None):
        self.stream = stream if stream is not None else sys.stderr
        if interactive is None:
            interactive = hasattr(self.stream, "isatty") and self.stream.isatty()
        self.interactive = interactive
        self.delay = delay
        self.width = width
        self._stage = None
        self._start = 0.0
        self._drawn = False

    def __call__(self, stage, done, total):
        now = time.monotonic()
        if stage != self._stage:
            self._end_line()
            self._stage, self._start, self._drawn = stage, now, False
        finished = total > 0 and done >= total
        if now - self._start < self.delay and not self._drawn:
            return  # short steps show nothing
        if not self.interactive:
            if finished:
                self.stream.write(f"{stage}: done in {now - self._start:.1f} s\n")
                self.stream.flush()
                self._stage = None
            return
        fraction = done / total if total > 0 else 0.0
        filled = int(round(self.width * fraction))
        bar = "#" * filled + "-" * (self.width - filled)
        self.stream.write(f"\r{stage}: [{bar}] {100 * fraction:5.1f}%  {now - self._start:6.1f} s")
        self.stream.flush()
        self._drawn = True
        if finished:
            self._end_line()
            self._stage = None

    def _end_line(self):
        if self._drawn:
            self.stream.write("\n")
            self.stream.flush()
            self._drawn = False
