"""What a run folder holds of an earlier run, and the refusals that keep it (benchmarks.runner):
an earlier run is kept unless the tools are told --reuse or --force, and a run folder in use by
another command (its running.lock names a live process) is not run a second time."""

import contextlib
import os
import socket
import time

from analysis.snapshot import read_summary

from .params import params_differences


def read_text(path):
    """The text of a file, or None when it cannot be read."""
    try:
        with open(path) as f:
            return f.read()
    except OSError:
        return None


def summary_status(output_dir):
    """run_summary.json's status in output_dir, or None when there is none."""
    try:
        return read_summary(output_dir).get("status")
    except (OSError, ValueError):
        return None


def earlier_run(run_dir):
    """What of an earlier run the run folder holds: a non-empty output/, params.txt, metrics.json, run.log."""
    output = os.path.join(run_dir, "output")
    held = ["output/"] if os.path.isdir(output) and os.listdir(output) else []
    return held + [n for n in ("params.txt", "metrics.json", "run.log") if os.path.exists(os.path.join(run_dir, n))]


def refuse_earlier_run(run_dir):
    """Raise RuntimeError when run_dir holds an earlier run (the tools' --reuse or --force decide)."""
    held = earlier_run(run_dir)
    if held:
        raise RuntimeError(f"run folder {run_dir} holds an earlier run ({', '.join(held)}); pass --reuse to keep "
                           "or resume it, or --force to replace it")


def refuse_other_run(spec, params):
    """Under --reuse, raise RuntimeError when the run folder holds an earlier run of other
    parameters: reuse keeps runs, it never replaces one (that is --force), least of all a long
    run cut short whose restart files a changed parameter would otherwise throw away. The same
    run's folder (failed, or cut short without restart files) is not refused: it runs again."""
    held = earlier_run(spec.run_dir)
    if not held:
        return
    folder = spec.run_dir
    started = read_text(os.path.join(folder, "params.started")) or read_text(os.path.join(folder, "params.txt"))
    differs = params_differences(started, params)
    if started is not None and not differs:
        return  # this very run, failed or cut short without restart files: it runs again
    raise RuntimeError(f"run folder {folder} holds an earlier run ({', '.join(held)}) of other parameters "
                       f"({'; '.join(differs[:4]) or 'no parameter file'}); --reuse keeps it and does not run "
                       "this one: run with the parameters it started with to resume it, or pass --force "
                       "(without --reuse) to replace it")


LOCK_NAME = "running.lock"
"""The file a runner holds in a run folder while it runs or analyses that run: "pid host start"."""


def _alive(pid):
    """Whether process pid exists on this host."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's
        pass
    return True


def _take(path):
    """Create the lock file for this process; False when it exists."""
    try:
        fd = os.open(path, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
    except FileExistsError:
        return False
    with os.fdopen(fd, "w") as f:
        f.write(f"{os.getpid()} {socket.gethostname()} {time.strftime('%Y-%m-%d %H:%M:%S')}\n")
    return True


def _release(path):
    """Remove the lock file if this process holds it."""
    if (read_text(path) or "").split()[:1] == [str(os.getpid())]:
        os.remove(path)


def lock_run_folder(run_dir):
    """Take run_dir's running.lock for this process; return a function that releases it. Raise
    RuntimeError naming the folder and the holder when another live process holds it (two commands
    with --reuse on one work folder would otherwise run one run twice, into the same files). A lock
    whose process is gone on this host is stale and taken over; one of another host is not judged."""
    os.makedirs(run_dir, exist_ok=True)
    path = os.path.join(run_dir, LOCK_NAME)
    for _ in range(2):  # the second try after a stale lock was removed
        if _take(path):
            return lambda: _release(path)
        held = read_text(path) or ""
        words = held.split()
        pid = int(words[0]) if words and words[0].isdigit() else None
        host = words[1] if len(words) > 1 else "?"
        since = " ".join(words[2:]) or "?"
        if pid is not None and pid != os.getpid() and (host != socket.gethostname() or _alive(pid)):
            where = "" if host == socket.gethostname() else f" on host {host} (if it no longer runs there, remove {path})"
            raise RuntimeError(f"run folder {run_dir} is in use: process {pid}{where} has held it since {since} "
                               f"({LOCK_NAME}); wait for that command to finish or stop it")
        if read_text(path) == held:  # stale (its process is gone): taken over
            with contextlib.suppress(FileNotFoundError):
                os.remove(path)
    raise RuntimeError(f"run folder {run_dir}: could not take {LOCK_NAME}")
