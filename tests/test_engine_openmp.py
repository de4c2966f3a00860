"""OPENMP: threads inside a rank give the serial build's answer to round-off, and
the cell colouring makes a threaded run bit-for-bit repeatable at any thread count."""

import os

import numpy as np

from ics.gizmo_hdf5 import write_ic
from tests.cbuild import mpirun
from tests.engine_run import binary, params_text, read_sorted
from tests.test_engine_ranks import PHASES, disordered_flow


def run(tmp, config, threads, nranks=1):
    pos, vel, mass, phase, H = disordered_flow(n_side=48)
    tmp.mkdir(parents=True)
    write_ic(tmp / "ic.hdf5", pos, vel, mass, phase, H, box_size=1.0)
    (tmp / "params.txt").write_text(params_text(tmp / "out", tmp / "ic.hdf5", 2e-3, 2e-3, PHASES,
                                                BackgroundPressure=10.0, MaxSizeTimestep=1e-4))
    os.environ["OMP_NUM_THREADS"] = str(threads)
    try:
        proc = mpirun(nranks, "--bind-to", "none", binary(config), tmp / "params.txt", timeout=600)
    finally:
        del os.environ["OMP_NUM_THREADS"]
    assert proc.returncode == 0, proc.stderr
    return read_sorted(tmp / "out" / "snapshot_001.hdf5")


def test_threads_match_serial_and_repeat(tmp_path):
    serial = run(tmp_path / "serial", "sph2d", 1)
    two = run(tmp_path / "t2", "sph2d_omp", 2)
    one = run(tmp_path / "t1", "sph2d_omp", 1)
    vscale = np.abs(serial["Velocities"]).max()
    dv = np.abs(two["Velocities"] - serial["Velocities"]).max() / vscale
    print(f"2 threads against the serial build: velocities {dv:.2e}")
    assert dv < 1e-10
    for key in one:  # the same sums in the same order whatever the thread count
        assert np.array_equal(one[key], two[key]), key
