"""Where a result comes from: the git revision and the machine (every command records both)."""

import os
import platform
import subprocess
import sys

from .paths import REPO_ROOT


def _output(cmd, cwd=None, strip=True):
    """Return the stdout of cmd (stripped unless strip is False), or "" if it fails."""
    try:
        out = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=30).stdout
    except (OSError, subprocess.SubprocessError):
        return ""
    return out.strip() if strip else out


def git_info(root=REPO_ROOT):
    """Return the git revision, whether the tree is dirty, and the changed paths."""
    status = _output(["git", "status", "--porcelain"], cwd=root, strip=False)  # "XY path": X may be a space
    changed = [line[3:] for line in status.splitlines() if line.strip()]
    return {"revision": _output(["git", "rev-parse", "HEAD"], cwd=root) or "unknown",
            "describe": _output(["git", "describe", "--always", "--dirty"], cwd=root),
            "dirty": bool(changed), "changed": changed}


def git_revision(root=REPO_ROOT):
    """The repository's HEAD revision, or 'unknown'."""
    return _output(["git", "rev-parse", "HEAD"], cwd=root) or "unknown"


def _cpu_model(path="/proc/cpuinfo"):
    """Return the CPU model name from /proc/cpuinfo with its family and model numbers (a VM may name
    only the vendor's line, "AMD EPYC", for CPUs that differ 2x in speed), or platform.processor()."""
    fields = {}
    try:
        with open(path) as f:
            for line in f:
                if not line.strip():
                    break  # the first processor's block is enough
                key, _, value = line.partition(":")
                fields.setdefault(key.strip(), value.strip())
    except OSError:
        pass
    name = fields.get("model name")
    if not name:
        return platform.processor() or "unknown CPU"
    numbers = [f"{label} {fields[key]}" for key, label in (("cpu family", "family"), ("model", "model"))
               if key in fields]
    return f"{name} ({', '.join(numbers)})" if numbers else name


def _memory_gib():
    """Return MemTotal in GiB (None if unknown)."""
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemTotal"):
                    return round(int(line.split()[1]) / 2**20, 1)
    except OSError:
        pass
    return None


def load_average():
    """The 1, 5 and 15 minute load averages, or None where the system does not say."""
    try:
        return list(os.getloadavg())
    except (OSError, AttributeError):
        return None


def machine():
    """A short record of the machine: CPU model, core count, platform (perf, tradeoff, stability)."""
    return {"cpu": _cpu_model(), "cores": os.cpu_count(), "platform": platform.platform()}


def machine_info():
    """Return the host, OS, CPU, core count, memory, load, MPI, compiler and Python versions."""
    return {"host": platform.node(), "os": platform.platform(), "cpu": _cpu_model(),
            "cores": os.cpu_count(), "memory_gib": _memory_gib(), "load_average": load_average(),
            "mpirun": (_output(["mpirun", "--version"]).splitlines() or [""])[0],
            "mpicc": (_output(["mpicc", "--version"]).splitlines() or [""])[0],
            "python": sys.version.split()[0]}
