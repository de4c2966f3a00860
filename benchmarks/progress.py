"""A live progress line for an engine run, read from its log file while it runs.

The engine prints to stdout (which benchmarks.launch sends to the run's run.log), once
at start-up
    read 4096 particles from ic.hdf5 (IC time 0); run from t = 0 to 0.0001
and then a few times a second (src/log.c, log_progress)
    step      120  t = 3.750000e-05  dt = 3.1250e-07   37.5%  ETA 65 s
ProgressTracker turns those lines into the fraction done, the simulated time against the
end time, steps per wall second (measured here, over the lines seen) and the engine's
ETA; format_progress writes them as one line, e.g.
    37.5%  t = 3.75e-05 of 0.0001  412 steps/s  ETA 1 min 05 s  (step 120)
"""

import re
import time

PROGRESS_LINE = re.compile(r"^step\s+(\d+)\s+t = (\S+)\s+dt = (\S+)\s+([-\d.]+)%\s+ETA (\S+) s\s*$")
"""The engine's progress line: step, t, dt, percent done, ETA in seconds."""
RUN_RANGE = re.compile(r"run from t = (\S+) to (\S+)")
"""The engine's start-up line giving the start and end time."""


def parse_progress(line):
    """Return {step, t, dt, percent, eta} of an engine progress line, or None for other lines."""
    match = PROGRESS_LINE.match(line.strip())
    if not match:
        return None
    try:
        step, t, dt, percent, eta = (int(match.group(1)), *(float(match.group(k)) for k in range(2, 6)))
    except ValueError:
        return None
    return {"step": step, "t": t, "dt": dt, "percent": percent, "eta": eta}


def format_duration(seconds):
    """Return seconds as '42 s', '3 min 05 s' or '2 h 07 min'."""
    if seconds is None or seconds != seconds or seconds < 0:
        return "?"
    seconds = int(round(seconds))
    if seconds < 60:
        return f"{seconds} s"
    if seconds < 3600:
        return f"{seconds // 60} min {seconds % 60:02d} s"
    return f"{seconds // 3600} h {(seconds % 3600) // 60:02d} min"


class ProgressTracker:
    """Follow a run's log text as it grows: the latest progress sample and the step rate."""

    def __init__(self, clock=time.monotonic):
        """clock: wall-clock seconds (a function; tests pass a fake one)."""
        self.clock = clock
        self.pending = ""      # an incomplete last line, kept until its newline arrives
        self.t_end = None      # end time of the run (from the start-up line)
        self.first = None      # (wall, step) of the first progress line seen
        self.last = None       # the latest progress sample
        self.last_wall = None  # wall time at which it was seen

    def feed(self, text):
        """Read more log text; return True when a new progress sample arrived."""
        lines = (self.pending + text).split("\n")
        self.pending = lines.pop()
        updated = False
        now = self.clock()
        for line in lines:
            run_range = RUN_RANGE.search(line)
            if run_range:
                try:
                    self.t_end = float(run_range.group(2))
                except ValueError:
                    pass
            sample = parse_progress(line)
            if sample:
                if self.first is None:
                    self.first = (now, sample["step"])
                self.last, self.last_wall, updated = sample, now, True
        return updated

    def steps_per_second(self):
        """Steps per wall second since the first progress line (None before two samples)."""
        if self.first is None or self.last is None:
            return None
        wall = self.last_wall - self.first[0]
        steps = self.last["step"] - self.first[1]
        return steps / wall if wall > 0 and steps > 0 else None

    def line(self):
        """The progress line of the latest sample ('starting' before the first)."""
        if self.last is None:
            return "starting ..."
        return format_progress(self.last, self.steps_per_second(), self.t_end)


def format_progress(sample, steps_per_second=None, t_end=None):
    """One line: percent done, simulated time (of t_end), steps per second, ETA, step."""
    t_text = f"t = {sample['t']:.4g}" + (f" of {t_end:.4g}" if t_end is not None else "")
    rate = f"{steps_per_second:.3g} steps/s" if steps_per_second else "- steps/s"
    return (f"{sample['percent']:5.1f}%  {t_text}  {rate}  ETA {format_duration(sample['eta'])}"
            f"  (step {sample['step']})")


class ProgressDisplay:
    """Show a tracker's line on a stream: rewritten in place on a terminal, otherwise a new
    line now and then (a log file or a pipe does not fill with carriage returns)."""

    def __init__(self, stream, prefix="      ", every_pipe=60.0, clock=time.monotonic):
        """stream: where to write; prefix: indentation; every_pipe: seconds between lines off a terminal."""
        self.stream, self.prefix, self.every_pipe, self.clock = stream, prefix, every_pipe, clock
        self.tty = bool(getattr(stream, "isatty", lambda: False)())
        self.started = clock()
        self.last_print = None
        self.width = 0

    def show(self, tracker):
        """Show the tracker's current line (on a terminal every call; elsewhere every every_pipe s)."""
        text = self.prefix + tracker.line()
        if self.tty:
            self.stream.write("\r" + text.ljust(self.width))
            self.width = len(text)
            self.stream.flush()
            return
        now = self.clock()
        if tracker.last is not None and (self.last_print or self.started) + self.every_pipe <= now:
            self.stream.write(text + "\n")
            self.stream.flush()
            self.last_print = now

    def finish(self, tracker, seconds):
        """End the line: the last sample and the run's wall seconds."""
        if tracker.last is not None and not tracker.steps_per_second() and seconds > 0:
            text = format_progress(tracker.last, tracker.last["step"] / seconds or None, tracker.t_end)
        else:
            text = tracker.line()
        text = f"{self.prefix}{text}  [{format_duration(seconds)} wall]"
        if tracker.last is None and not self.tty:
            return
        self.stream.write(("\r" + text.ljust(self.width) if self.tty else text) + "\n")
        self.stream.flush()
