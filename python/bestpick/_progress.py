"""A terminal progress bar for the long steps of the core and of the Python modules (which report to the same
handler, so that every step looks alike): drawn only once a step has run for more than a second, and only on a
terminal (elsewhere a slow step ends with one line saying how long it took)."""

import math
import os
import sys
import time

#: The environment variable that overrides the default delay [s] before a step shows anything (the tests set 0).
DELAY_VARIABLE = "BESTPICK_PROGRESS_DELAY"


def default_delay():
    """The delay of a new bar: $BESTPICK_PROGRESS_DELAY seconds when it is a number >= 0, else 1 s."""
    try:
        delay = float(os.environ.get(DELAY_VARIABLE, ""))
    except ValueError:
        return 1.0
    return delay if math.isfinite(delay) and delay >= 0 else 1.0


def _duration(seconds):
    """The time left, as rough as an estimate is: '4 s', '3 min', '1.5 h'."""
    if seconds < 60:
        return f"{math.ceil(seconds):.0f} s"
    if seconds < 3600:
        return f"{seconds / 60:.0f} min"
    return f"{seconds / 3600:.1f} h"


class ProgressBar:
    """A handler for ``bestpick.set_progress_handler``: one bar per stage on stderr, with the time left once some
    of a known total is done. A stage reported while another runs (a core step inside a Python loop) keeps its own
    clock, so the outer stage's time and estimate survive it. `delay` defaults to :func:`default_delay`; `clock`
    (seconds, default time.monotonic) is for tests."""

    def __init__(self, stream=None, delay=None, width=30, interactive=None, clock=None):
        self.stream = stream if stream is not None else sys.stderr
        if interactive is None:
            interactive = hasattr(self.stream, "isatty") and self.stream.isatty()
        self.interactive = interactive
        self.delay = default_delay() if delay is None else delay
        self.width = width
        self.clock = clock or time.monotonic
        self._starts = {}  # stage -> when its step began, until it finishes
        self._line = None  # the stage whose bar is on the current line
        self._length = 0  # characters of that bar, so that a shorter one overwrites all of it

    def __call__(self, stage, done, total):
        now = self.clock()
        if done <= 0 or stage not in self._starts:  # a report of 0 starts a step (the core's first report)
            self._starts[stage] = now
        elapsed = now - self._starts[stage]
        finished = total > 0 and done >= total
        if finished:
            del self._starts[stage]
        if elapsed < self.delay and self._line != stage:
            return  # short steps show nothing
        if not self.interactive:
            if finished:
                self.stream.write(f"{stage}: done in {elapsed:.1f} s\n")
                self.stream.flush()
            return
        if self._line != stage:
            self.close()
        fraction = min(done / total, 1.0) if total > 0 else 0.0
        filled = int(round(self.width * fraction))
        bar = "#" * filled + "-" * (self.width - filled)
        text = f"{stage}: [{bar}] {100 * fraction:5.1f}%  {elapsed:6.1f} s"
        if not finished and total > 0 and done > 0:
            text += f", ~{_duration(elapsed * (total - done) / done)} left"
        self.stream.write("\r" + text + " " * max(0, self._length - len(text)))
        self.stream.flush()
        self._line, self._length = stage, len(text)
        if finished:
            self.close()

    def close(self):
        """Ends the line of a bar left drawn (a step cut short), so that what follows starts on a line of its own."""
        if self._line is not None:
            self.stream.write("\n")
            self.stream.flush()
            self._line, self._length = None, 0
