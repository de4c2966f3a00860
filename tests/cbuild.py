"""Helpers for tests that build the C code: test configurations and unit tests."""

import os
import pathlib
import subprocess

REPO = pathlib.Path(__file__).resolve().parent.parent
CONFIG_DIR = REPO / "tests" / "configs"


def all_configs():
    """The Config.sh files under tests/configs, sorted."""
    return sorted(CONFIG_DIR.glob("*.sh"))


def build_dir(config):
    """The build folder `make` uses for this configuration (as the Makefile computes it)."""
    out = subprocess.run(["make", "-s", "-C", str(REPO), f"CONFIG={config}", "print-build"],
                         capture_output=True, text=True, check=True)
    return REPO / out.stdout.strip()


def build_exec(config, exe):
    """Build the binary of `config` at path `exe`; returns exe."""
    subprocess.run(["make", "-s", "-C", str(REPO), f"CONFIG={config}", f"EXEC={exe}", "-j2"],
                   check=True, capture_output=True, text=True)
    return exe


def build_unit_tests(config):
    """Build the unit tests of `config`; returns their executables."""
    proc = subprocess.run(["make", "-s", "-C", str(REPO), f"CONFIG={config}", "unit-tests", "-j2"],
                          capture_output=True, text=True)
    if proc.returncode != 0:
        raise RuntimeError(f"building unit tests of {config} failed:\n{proc.stdout}\n{proc.stderr}")
    listing = build_dir(config) / "unit_tests.list"
    return [str(REPO / line) for line in listing.read_text().split()]


def mpirun(nranks, *args, **kw):
    """Run a command under mpirun with nranks ranks (root-safe, oversubscribed)."""
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1")
    cmd = ["mpirun", "--oversubscribe", "--bind-to", "none", "-np", str(nranks), *map(str, args)]
    return subprocess.run(cmd, env=env, capture_output=True, text=True, **kw)
