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


def test_sizes_taken_on_trust_under_sanitizers(tmp_path):
    """Issue 17, class 2, under ASan/UBSan: header attributes longer than the reader's buffers,
    and 3D tiny smoothing lengths (a cell grid sized from box / H), report nothing and end
    with a message or a normal run, never a memory error."""
    import h5py
    from tests.test_engine_neighbours import random_particles
    exe3 = tmp_path / "mfmsph3d-asan"
    subprocess.run(["make", "-s", "-C", str(REPO), f"CONFIG={CONFIG_DIR / 'sph3d.sh'}", "SANITIZE=1", "-j2",
                    f"EXEC={exe3}"], capture_output=True, text=True, check=True)
    exe2 = tmp_path / "mfmsph-asan"
    make(f"EXEC={exe2}")
    cases = []
    for name, value in (("NumPart_Total", np.array([300] + [0] * 9, np.uint32)), ("BoxSize", np.ones(5)),
                        ("Time", np.zeros(4)), ("NumPart_Total_HighWord", np.zeros(16, np.uint32))):
        case = tmp_path / name
        case.mkdir()
        pos, vel, mass, phase, H = random_particles(300, 2, seed=2)
        write_ic(case / "ic.hdf5", pos, vel, mass, phase, H, box_size=1.0)
        with h5py.File(case / "ic.hdf5", "r+") as f:
            f["Header"].attrs[name] = value
        cases.append((exe2, case, 1, f"Header/{name} has"))
    case = tmp_path / "tinyH3d"
    case.mkdir()
    pos, vel, mass, phase, H = random_particles(300, 3, seed=4)
    write_ic(case / "ic.hdf5", pos, vel, mass, phase, np.full(300, 1e-6), box_size=1.0)
    cases.append((exe3, case, 0, ""))
    for exe, case, rc, words in cases:
        (case / "params.txt").write_text(params_text(case / "out", case / "ic.hdf5", 1e-9, 1e-9,
                                                     [(1.0, 10.0, 1.0, 0.01)]))
        proc = subprocess.run(["mpirun", "--oversubscribe", "-np", "2", str(exe), str(case / "params.txt")],
                              env=ENV, capture_output=True, text=True, timeout=600)
        assert proc.returncode == rc and words in proc.stderr, (case.name, proc.stderr[-3000:])
        assert "ERROR: AddressSanitizer" not in proc.stderr and "runtime error" not in proc.stderr, proc.stderr[-3000:]
