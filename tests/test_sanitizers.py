"""The engine under AddressSanitizer and UndefinedBehaviorSanitizer: the C unit tests
and a short two-rank run with ghosts, periodic images and migration report nothing."""

import os
import subprocess

import numpy as np

from tests.cbuild import CONFIG_DIR, REPO
from tests.engine_run import params_text
from tests.test_engine_ranks import PHASES, disordered_flow
from ics.gizmo_hdf5 import write_ic

CONFIG = CONFIG_DIR / "sph2d.sh"
# Open MPI's own allocations are not ours to chase; UBSan findings stop the program.
ENV = dict(os.environ, ASAN_OPTIONS="detect_leaks=0:abort_on_error=0", UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1",
           OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")


def make(*args):
    return subprocess.run(["make", "-s", "-C", str(REPO), f"CONFIG={CONFIG}", "SANITIZE=1", "-j2", *args],
                          capture_output=True, text=True, check=True)


def test_unit_tests_under_sanitizers():
    make("unit-tests")
    build = make("print-build").stdout.strip()
    for exe in (REPO / build / "unit_tests.list").read_text().split():
        proc = subprocess.run([str(REPO / exe)], env=ENV, capture_output=True, text=True, timeout=300)
        assert proc.returncode == 0 and "runtime error" not in proc.stderr, proc.stdout + proc.stderr


def test_two_rank_run_under_sanitizers(tmp_path):
    exe = tmp_path / "mfmsph-asan"
    make(f"EXEC={exe}")
    pos, vel, mass, phase, H = disordered_flow(n_side=24)
    write_ic(tmp_path / "ic.hdf5", pos, vel, mass, phase, H, box_size=1.0)
    (tmp_path / "params.txt").write_text(params_text(tmp_path / "out", tmp_path / "ic.hdf5", 0.01, 0.005, PHASES,
                                                     BackgroundPressure=10.0))
    proc = subprocess.run(["mpirun", "--oversubscribe", "-np", "2", str(exe), str(tmp_path / "params.txt")],
                          env=ENV, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert "ERROR: AddressSanitizer" not in proc.stderr and "runtime error" not in proc.stderr, proc.stderr[-3000:]
    assert np.loadtxt(tmp_path / "out" / "conservation.txt").shape[0] > 5
