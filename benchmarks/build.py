"""Build mfmsph for a Config.sh text, one binary per distinct text.

The binary lives in build/bench/<sha1 of the text>/mfmsph, so runs with the same
flags share it, and make alone decides whether it is out of date.
"""

import fcntl
import hashlib
import os
import re
import shutil
import subprocess
import time

from .launch import log_tail
from .paths import REPO_ROOT


MAKE_JOBS = min(os.cpu_count() or 1, 8)
"""Parallel compile jobs of a build: the objects are independent, and a benchmark or test run
builds while nothing else runs (on the 2-core machines a build takes ~12 s instead of ~18 s)."""


def config_text(flags):
    """Return the Config.sh text: one flag per line."""
    return "".join(f"{flag}\n" for flag in flags)


def build_dir(text, root=REPO_ROOT, march=None):
    """Return root/build/bench/<sha1(text)>, the folder of this config's binary (with march, the
    key includes it: objects of another instruction set are not reused)."""
    key = hashlib.sha1((text if march is None else f"{text}\nMARCH={march}").encode()).hexdigest()
    return os.path.join(root, "build", "bench", key)


def _write_if_changed(path, text):
    """Write `text` to `path` unless it already holds exactly that (keeps make's mtimes)."""
    if os.path.exists(path):
        with open(path) as f:
            if f.read() == text:
                return
    with open(path, "w") as f:
        f.write(text)


def build(text, root=REPO_ROOT, march=None):
    """Run `make -C root CONFIG=<dir>/Config.sh EXEC=<dir>/mfmsph`; return the binary path.
    With march, for that instruction set (`OPT="-O3 -march=<march>"`, which every revision's
    Makefile takes) instead of the Makefile's default.

    A lock file serialises concurrent builds of the same config. Raises
    RuntimeError with the tail of <dir>/make.log if make fails.
    """
    folder = build_dir(text, root, march)
    os.makedirs(folder, exist_ok=True)
    config, exe, log = (os.path.join(folder, n) for n in ("Config.sh", "mfmsph", "make.log"))
    with open(os.path.join(folder, ".lock"), "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        _write_if_changed(config, text)
        cmd = ["make", "-C", root, f"-j{MAKE_JOBS}", f"CONFIG={config}", f"EXEC={exe}"]
        if march is not None:
            cmd.append(f"OPT=-O3 -march={march}")
        with open(log, "w") as out:
            rc = subprocess.call(cmd, stdout=out, stderr=subprocess.STDOUT)
    if rc != 0 or not os.access(exe, os.X_OK):
        raise RuntimeError(f"build failed (exit {rc}): {' '.join(cmd)}\n"
                           f"--- tail of {log} ---\n{log_tail(log)}")
    return exe


def instruction_set(exe):
    """The -march= a binary was compiled for, read from its debug information (the compiler's
    command line in DW_AT_producer; the Makefile builds with -g), or None where it does not say.
    Speed ratios between two builds depend on it as much as on the code."""
    try:
        out = subprocess.run(["readelf", "--debug-dump=info", "--dwarf-depth=1", exe], capture_output=True,
                             text=True, timeout=60).stdout
    except (OSError, subprocess.SubprocessError):
        return None
    found = re.search(r"DW_AT_producer.*?-march=(\S+)", out)
    return found.group(1) if found else None


def sha256_file(path):
    """Return the hex SHA-256 of a file."""
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            digest.update(chunk)
    return digest.hexdigest()


def build_pinned(text, exe, keep=False):
    """Build the binary of a Config.sh text and copy it to `exe`, so that every run of a command
    uses this very binary even if the shared build is redone meanwhile (keep: use the copy
    already at `exe`). Returns the build record: config text, make command (paths relative to
    the repository), binary, its sha256, seconds, reused."""
    folder = build_dir(text)
    started = time.time()
    built = os.path.join(folder, "mfmsph")
    reused = keep and os.access(exe, os.X_OK)
    if not reused:
        built = build(text)
        os.makedirs(os.path.dirname(exe), exist_ok=True)
        shutil.copy2(built, exe + ".tmp")
        os.replace(exe + ".tmp", exe)
    return {"config_text": text, "executable": exe, "built": built, "sha256": sha256_file(exe),
            "command": f"make -C {REPO_ROOT} CONFIG={folder}/Config.sh EXEC={built}",
            "seconds": time.time() - started, "reused": reused}
