"""INDIVIDUAL_TIMESTEPS: power-of-two time bins.

A two-phase flow whose light phase has 8 times the sound speed of the dense one puts the two
phases in different bins. The tests check: where every particle falls in one bin the binned
build takes the global step exactly (bitwise the build without the flag); momentum is exchanged
in pairs across bins, so it is conserved to round-off at every synchronisation; the binned answer
differs from the global-step answer by a time-integration error that falls as dt^2 (second
order, as the global leapfrog), at C = 0.25 no more than a 3 % change of the Courant factor
moves the global answer; a roll-back (a particle whose step must shrink inside a cycle) is taken
and the run still conserves momentum; threads give the same bits; two ranks agree with one; and
a run stopped and resumed ends bitwise where the uninterrupted one ends."""

import json
import os
import re

import numpy as np
import pytest

from tests.cbuild import mpirun
from tests.engine_run import binary, read_sorted, run_case, set_param
from tests.test_engine_ranks import PHASES, disordered_flow

# dense phase 0 (inside r < 0.25) and a light phase 1 with 8x its sound speed (density ratio 100)
FAST_GAS = [(1.0, 10.0, 7.0, 0.01), (0.01, 80.0, 1.0, 1e-4)]
TMAX = 0.02  # about 140 global steps at N = 32 and C = 0.25


def fast_gas_flow(n_side=32):
    """The disordered two-phase flow of tests/test_engine_ranks.py with the light phase: violent at
    its start, where the light phase at the interface accelerates."""
    pos, vel, mass, phase, H = disordered_flow(n_side=n_side)
    mass = np.where(phase == 0, 1.0, 0.01) / n_side**2
    return pos, vel, mass, phase, H


def band_flow(n_side=32):
    """A band of the dense phase (|y - 0.5| < 0.25 + 0.03 sin 2 pi x) in the light one on a square
    lattice, sheared (u_x = 0.1 sin 2 pi y) with a small cross flow (u_y = 0.01 sin 2 pi x)."""
    dx = 1.0 / n_side
    g = (np.arange(n_side) + 0.5) * dx
    X, Y = np.meshgrid(g, g, indexing="ij")
    n = n_side * n_side
    pos = np.zeros((n, 3))
    pos[:, 0], pos[:, 1] = X.ravel(), Y.ravel()
    vel = np.zeros((n, 3))
    vel[:, 0] = 0.1 * np.sin(2 * np.pi * pos[:, 1])
    vel[:, 1] = 0.01 * np.sin(2 * np.pi * pos[:, 0])
    phase = (np.abs(pos[:, 1] - 0.5) >= 0.25 + 0.03 * np.sin(2 * np.pi * pos[:, 0])).astype(np.int32)
    mass = np.where(phase == 0, 1.0, 0.01) * dx * dx
    return pos, vel, mass, phase, np.full(n, 2.171 * 1.5 * dx)


def one_phase_flow(n_side=32):
    """The disordered flow in one phase: every particle's step within a few per cent of the smallest."""
    pos, vel, mass, phase, H = disordered_flow(n_side=n_side)
    return pos, vel, np.full_like(mass, 1.0 / n_side**2), np.zeros_like(phase), H


def run(tmp, config, nranks=1, scene=band_flow, phases=FAST_GAS, threads=None, **extra):
    """Run the scene to TMAX; return (stdout, final snapshot sorted by ID, conservation rows, summary)."""
    if threads:
        os.environ["OMP_NUM_THREADS"] = str(threads)
    try:
        proc, out = run_case(tmp, config, *scene(), nranks=nranks, tmax=TMAX, dt_snap=TMAX / 2, phases=phases,
                             BackgroundPressure=10.0, **extra)
    finally:
        os.environ.pop("OMP_NUM_THREADS", None)
    assert proc.returncode == 0, proc.stderr + proc.stdout
    summary = json.loads((out / "run_summary.json").read_text())
    return proc.stdout, read_sorted(out / "snapshot_002.hdf5"), np.loadtxt(out / "conservation.txt"), summary


def bins_line(stdout):
    """(cycles, rolled back, update fraction) from the binned run's last line."""
    m = re.search(r"individual time steps: (\d+) cycles, (\d+) rolled back, ([0-9.e+-]+) of the", stdout)
    assert m, stdout
    return int(m.group(1)), int(m.group(2)), float(m.group(3))


def vel_difference(a, b):
    """Largest velocity difference relative to the largest speed."""
    return float(np.abs(a["Velocities"] - b["Velocities"]).max() / np.abs(a["Velocities"]).max())


def rms_difference(a, b):
    """RMS velocity difference relative to the largest speed."""
    return float(np.sqrt(np.mean((a["Velocities"] - b["Velocities"]) ** 2)) / np.abs(a["Velocities"]).max())


def momentum_drift(cons):
    """Largest change of the momentum over the run, relative to the largest sum m|u|."""
    return float(np.abs(cons[:, 4:6] - cons[0, 4:6]).max() / cons[:, 8].max())


@pytest.mark.parametrize("method", ["mfm2d", "sph2d"])
def test_one_bin_is_the_global_step_bitwise(tmp_path, method):
    """Steps within a factor 2 of each other (MaxSizeTimestep caps them below twice the smallest
    acoustic step of the run, 7.1e-4 at its start): one bin, so every cycle is one global step
    of the same size, computed with the same operations."""
    ref = run(tmp_path / "global", method, scene=one_phase_flow, phases=PHASES, MaxSizeTimestep=1.3e-3)
    binned = run(tmp_path / "binned", method + "_tb", scene=one_phase_flow, phases=PHASES, MaxSizeTimestep=1.3e-3)
    cycles, rolled, fraction = bins_line(binned[0])
    assert rolled == 0 and fraction == 1.0 and cycles == binned[3]["steps"]
    for key in ref[1]:
        assert np.array_equal(ref[1][key], binned[1][key]), key
    assert np.array_equal(ref[2], binned[2])  # conservation.txt too


def binned_against_global(tmp, config, courants=(0.25, 0.125), **extra):
    """Run the band flow with and without bins at each Courant factor; per C the binned run's
    (cycles, rolled back, update fraction), momentum drift and RMS velocity difference from the
    global run."""
    out = {}
    for C in courants:
        g = run(tmp / f"g{C}", config, CourantFac=C, **extra)
        b = run(tmp / f"b{C}", config + "_tb", CourantFac=C, **extra)
        out[C] = bins_line(b[0]), momentum_drift(b[2]), rms_difference(g[1], b[1]), b
        print(f"{config} C = {C}: {out[C][0]} (cycles, rolled back, update fraction); momentum drift "
              f"{out[C][1]:.2e} (global {momentum_drift(g[2]):.2e}); binned vs global velocities rms "
              f"{out[C][2]:.2e}, max {vel_difference(g[1], b[1]):.2e}")
    return out


@pytest.mark.parametrize("method", ["mfm2d", "sph2d"])
def test_bins_conserve_momentum_and_converge_at_second_order(tmp_path, method):
    """The dense band steps 4x the light phase's step (its sound speed is 8x less, and the bins
    keep 3 % headroom); the binned answer approaches the global
    one as dt^2 (measured 2D MFM: rms ratios 3.2, 4.4, 3.5 for C = 0.25 .. 0.03125)."""
    out = binned_against_global(tmp_path, method)
    for C, ((cycles, rolled, fraction), drift, err, b) in out.items():
        assert fraction < 0.75 and cycles < b[3]["steps"] / 3  # the bins were used (the dense one's: 4x)
        assert drift < 1e-14
        assert np.abs(b[2][:, 3] / b[2][0, 3] - 1.0).max() < 1e-14  # mass (summed in particle order)
    assert out[0.125][2] < out[0.25][2] / 2.8  # second order: 4x for dt / 2, 2.8 leaves room
    assert out[0.125][2] < 1e-3


def test_rollbacks_keep_momentum(tmp_path):
    """The flow's start is violent enough (the light phase accelerates at the interface) that
    particles ask for shorter steps inside a cycle: those cycles are rolled back and run again,
    and the momentum is still exchanged in pairs."""
    stdout, snap, cons, summary = run(tmp_path / "b", "mfm2d_tb", scene=fast_gas_flow)
    cycles, rolled, fraction = bins_line(stdout)
    assert rolled > 0
    assert momentum_drift(cons) < 1e-14
    assert cons[-1, 1] == pytest.approx(TMAX, rel=1e-12)


def test_threads_repeat_bitwise(tmp_path):
    one = run(tmp_path / "t1", "sph2d_tb_omp", threads=1)
    two = run(tmp_path / "t2", "sph2d_tb_omp", threads=2)
    assert bins_line(two[0])[2] < 0.95
    for key in one[1]:
        assert np.array_equal(one[1][key], two[1][key]), key


def test_two_ranks_agree_with_one(tmp_path):
    one = run(tmp_path / "np1", "mfm2d_tb")
    two = run(tmp_path / "np2", "mfm2d_tb", nranks=2)
    assert momentum_drift(two[2]) < 1e-14
    dv = vel_difference(one[1], two[1])
    print(f"2 ranks against 1: velocities {dv:.2e}")
    assert dv < 1e-8


@pytest.mark.parametrize("config", ["mfm2d_tb", "sph2d_tb"])
def test_stopped_and_resumed_run_ends_bitwise(tmp_path, config):
    """SIGTERM-free stop: TimeLimitCPU ends the first part with a restart at a synchronisation
    (a limit of 1e-6 s: after its first cycle, whatever the machine's load; a fraction of the
    reference's wall time could come after the end on a loaded machine); the resumed part, the
    limit lifted, ends where the uninterrupted run ends, to the bit."""
    ref = run(tmp_path / "ref", config)
    part = run_case(tmp_path / "part", config, *band_flow(), tmax=TMAX, dt_snap=TMAX / 2, phases=FAST_GAS,
                    BackgroundPressure=10.0, TimeLimitCPU=1e-6)[0]
    assert part.returncode == 0, part.stderr
    assert "stopped at step" in part.stdout
    par = tmp_path / "part" / "params.txt"
    set_param(par, "TimeLimitCPU", 0)
    part = mpirun(1, binary(config), par, 1, timeout=600)
    assert part.returncode == 0 and "resumed" in part.stdout and "stopped at step" not in part.stdout, \
        part.stderr + part.stdout
    final = read_sorted(tmp_path / "part" / "out" / "snapshot_002.hdf5")
    for key in ref[1]:
        assert np.array_equal(ref[1][key], final[key]), key


def test_surface_tension_converges_across_bins(tmp_path):
    """With surface tension (its force per particle: momentum is no test here) the binned answer
    approaches the global one as the step falls."""
    out = binned_against_global(tmp_path, "st_mfm2d", courants=(0.25, 0.125, 0.0625), SurfaceTensionCoeff=0.01)
    assert out[0.25][0][2] < 0.75
    assert out[0.0625][2] < out[0.25][2] / 8.0  # order 1.5 or more over two halvings (2 for dt^2)
    assert out[0.0625][2] < 3e-4
