"""Launch a command with its output in a log file, and fail loudly with the log's tail."""

import os
import subprocess
import sys
import time

from .progress import ProgressDisplay, ProgressTracker

MPI_ENV = {"OMPI_ALLOW_RUN_AS_ROOT": "1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1"}
"""Environment that lets Open MPI run as root (CI and containers run as root)."""


def log_tail(path, lines=40):
    """Return the last `lines` lines of the text file `path` ("" if it is missing)."""
    if not os.path.exists(path):
        return ""
    with open(path, errors="replace") as f:
        return "".join(f.readlines()[-lines:])


SINGLE_COPY_OFF = ["--mca", "btl_vader_single_copy_mechanism", "none"]
"""Open MPI's shared-memory transport without its single-copy path (CMA, process_vm_readv), for runs
of several ranks on one machine: on the 2-core VMs the KH jet N = 48 on 2 ranks ran 1.05x (MFM) and
1.09x (SPH) faster in wall time so (medians of 5 alternating runs, ghost phase 0.61 -> 0.42 s and
0.31 -> 0.23 s), the kernel's page pinning of each ~100 kB ghost message costing more than the
second copy it saves; no change on the 2D shear wave."""


def mpirun_command(executable, params_file, nranks, threads=1, resume=False):
    """Return the argv of `mpirun --oversubscribe --bind-to none [SINGLE_COPY_OFF] -np nranks executable
    params_file [1]` (1 resumes from restart files; SINGLE_COPY_OFF for more than one rank). `threads` is
    set by the caller's OMP_NUM_THREADS.

    --bind-to none: Open MPI binds a run of one or two ranks to cores 0 (and 1), so runs started
    side by side by separate mpiruns all landed on core 0 and shared it while core 1 idled.
    Unbound, the kernel spreads them."""
    del threads
    return ["mpirun", "--oversubscribe", "--bind-to", "none", *(SINGLE_COPY_OFF if nranks > 1 else []), "-np",
            str(nranks), executable, params_file, *(["1"] if resume else [])]


def run_watched(cmd, log_path, cwd=None, timeout=None, env=None, progress=True, stream=None, poll=0.5):
    """Run `cmd` with stdout and stderr to `log_path`; return its exit status (None: killed
    after `timeout` seconds). `env` is the whole environment (None: this process's).

    With `progress`, the log's path is printed first and the engine's progress lines in the
    log are shown live on `stream` (default stdout) as one line: fraction done, simulated
    time, steps per second, ETA (benchmarks.progress); `poll`: seconds between looks at the log.
    """
    stream = stream or sys.stdout
    tracker, display = ProgressTracker(), None
    if progress:
        stream.write(f"      log: {log_path}\n")
        stream.flush()
        display = ProgressDisplay(stream)
    started = time.monotonic()
    with open(log_path, "w") as log:
        proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, cwd=cwd, env=env)
        with open(log_path, errors="replace") as reader:
            while True:
                try:
                    rc = proc.wait(timeout=poll)
                    break
                except subprocess.TimeoutExpired:
                    pass
                if timeout is not None and time.monotonic() - started > timeout:
                    proc.kill()
                    proc.wait()
                    rc = None
                    break
                if display and tracker.feed(reader.read()):
                    display.show(tracker)
            tracker.feed(reader.read() + "\n")
    if display:
        display.finish(tracker, time.monotonic() - started)
    return rc


def run_logged(cmd, log_path, cwd=None, timeout=None, env=None, progress=True, stream=None, poll=0.5):
    """Run `cmd` with stdout and stderr to `log_path` (run_watched: live progress); raise
    RuntimeError on failure, naming the command, its exit status and the log's tail.
    `timeout` is in seconds (None: no limit); `env` adds variables.
    """
    env = dict(os.environ, **MPI_ENV, **(env or {}))
    rc = run_watched(cmd, log_path, cwd=cwd, timeout=timeout, env=env, progress=progress, stream=stream, poll=poll)
    if rc != 0:
        rc = f"timeout after {timeout} s" if rc is None else rc
        raise RuntimeError(f"command failed (exit {rc}): {' '.join(cmd)}\n"
                           f"--- tail of {log_path} ---\n{log_tail(log_path)}")
