"""The live progress line of benchmarks.progress, read from a run's log as it grows."""

import io
import sys

import pytest

from benchmarks.launch import run_logged
from benchmarks.progress import (ProgressDisplay, ProgressTracker, format_duration, format_progress,
                                 parse_progress)

STARTUP = "read 4096 particles from ic.hdf5 (IC time 0); run from t = 0 to 0.0001\n"
"""The engine's start-up line (src/setup.c) with the end time."""


def engine_line(step, t, dt, percent, eta):
    """A progress line exactly as src/log.c log_progress prints it."""
    return "step %8ld  t = %.6e  dt = %.4e  %5.1f%%  ETA %.0f s\n" % (step, t, dt, percent, eta)


class FakeClock:
    """A wall clock the test moves by hand."""

    def __init__(self):
        self.now = 100.0

    def __call__(self):
        return self.now


def test_parse_reads_the_engines_line_and_ignores_others():
    sample = parse_progress(engine_line(120, 3.75e-5, 3.125e-7, 37.5, 65))
    assert sample == {"step": 120, "t": 3.75e-5, "dt": 3.125e-7, "percent": 37.5, "eta": 65.0}
    assert parse_progress(STARTUP) is None
    assert parse_progress("error: step 12: non-finite density") is None


def test_tracker_fraction_time_rate_and_eta_from_a_growing_log():
    """Lines arrive in pieces (a line split across reads is kept until complete); the rate is
    steps per wall second between the first and the latest line."""
    clock = FakeClock()
    tracker = ProgressTracker(clock=clock)
    assert not tracker.feed(STARTUP) and tracker.t_end == 1e-4
    assert tracker.line() == "starting ..."
    first = engine_line(10, 1e-5, 1e-7, 10.0, 90)
    assert tracker.feed(first[:20]) is False  # half a line: nothing yet
    assert tracker.feed(first[20:]) is True
    assert tracker.steps_per_second() is None  # one sample gives no rate
    clock.now += 2.0
    tracker.feed(engine_line(410, 5e-5, 1e-7, 50.0, 8))
    assert tracker.steps_per_second() == pytest.approx(200.0)  # 400 steps in 2 s
    assert tracker.line() == " 50.0%  t = 5e-05 of 0.0001  200 steps/s  ETA 8 s  (step 410)"


def test_format_without_end_time_and_durations():
    line = format_progress({"step": 3, "t": 0.5, "dt": 0.1, "percent": 12.5, "eta": 3725}, None, None)
    assert line == " 12.5%  t = 0.5  - steps/s  ETA 1 h 02 min  (step 3)"
    assert (format_duration(42), format_duration(185), format_duration(None)) == ("42 s", "3 min 05 s", "?")


class Terminal(io.StringIO):
    """A stream that says it is a terminal."""

    def isatty(self):
        return True


def test_display_rewrites_on_a_terminal_and_adds_lines_elsewhere():
    clock = FakeClock()
    tracker = ProgressTracker(clock=clock)
    tracker.feed(STARTUP + engine_line(10, 1e-5, 1e-7, 10.0, 90))
    tty = Terminal()
    shown = ProgressDisplay(tty, prefix="", clock=clock)
    shown.show(tracker)
    shown.show(tracker)
    assert tty.getvalue().count("\r") == 2 and "\n" not in tty.getvalue()
    pipe = io.StringIO()
    quiet = ProgressDisplay(pipe, prefix="", every_pipe=30.0, clock=clock)
    quiet.show(tracker)
    assert pipe.getvalue() == ""  # off a terminal: not before every_pipe seconds
    clock.now += 31.0
    quiet.show(tracker)
    quiet.show(tracker)
    assert pipe.getvalue().count("\n") == 1 and "10.0%" in pipe.getvalue()
    quiet.finish(tracker, 31.0)
    assert pipe.getvalue().splitlines()[-1].endswith("[31 s wall]")


def test_run_logged_prints_the_log_path_and_the_last_progress(tmp_path):
    """A fake engine writing progress lines: the log has them all, the stream its path and the
    final line (rate from the whole run when the lines came too fast to time)."""
    script = ("import sys, time\n"
              f"print({STARTUP.strip()!r}, flush=True)\n"
              "for k in range(1, 5):\n"
              "    print('step %8ld  t = %.6e  dt = %.4e  %5.1f%%  ETA %.0f s' % (10 * k, 2.5e-5 * k, 1e-7, 25.0 * k, 0),"
              " flush=True)\n"
              "    time.sleep(0.1)\n")
    log = tmp_path / "run.log"
    out = io.StringIO()
    run_logged([sys.executable, "-c", script], str(log), stream=out, poll=0.05)
    assert log.read_text().count("step ") == 4
    text = out.getvalue()
    assert f"log: {log}" in text
    assert "100.0%  t = 0.0001 of 0.0001" in text.splitlines()[-1] and "(step 40)" in text
    with pytest.raises(RuntimeError, match="exit 3"):
        run_logged([sys.executable, "-c", "import sys; sys.exit(3)"], str(log), stream=io.StringIO())
