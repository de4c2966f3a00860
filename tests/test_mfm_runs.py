"""MFM whole runs (2D unless noted): rank counts and OpenMP threads agree and conserve
momentum; Galilean invariance; a liquid drop in gas at density ratio 1000 (the paper's
oscillating-drop EOS constants, no surface tension) stays at rest when it starts at rest
and runs stably when it starts with the paper's velocity field; a 3D run.

The binaries are the test configurations tests/configs/mfm2d.sh and mfm3d.sh."""

import os
import shutil

import numpy as np
import pytest

from ics.gizmo_hdf5 import write_ic
from ics.lattice import kernel_sum
from tests.cbuild import build_exec, mpirun
from tests.engine_run import BUILD_ROOT, params_text, read_sorted, run_case
from tests.test_engine_ranks import PHASES, disordered_flow

pytestmark = pytest.mark.skipif(shutil.which("mpicc") is None, reason="mpicc not found")

DROP_PHASES = [(1.0, 30.0, 7.0, 0.05), (0.001, 359.0, 1.0, 0.0005)]
"""Liquid (phase 0) and gas (phase 1): (rho0, a, gamma, mu) of the paper's oscillating drop."""
P0 = 100.0
"""Background pressure of the drop runs."""
H_OVER_DX = 2.171 * 1.5
"""Kernel support over spacing: Wendland C4 at h/dx = 1.5."""


def conservation(out):
    """(momentum drift / sum m|u|, relative mass drift) of a run's conservation.txt."""
    cons = np.loadtxt(out / "conservation.txt")
    dmom = np.linalg.norm(cons[:, 4:7] - cons[0, 4:7], axis=1).max() / cons[:, 8].max()
    return dmom, np.abs(cons[:, 3] / cons[0, 3] - 1.0).max()


def last_snapshot(out):
    """The last snapshot of a run, sorted by ID."""
    return read_sorted(sorted(out.glob("snapshot_[0-9]*.hdf5"))[-1])


# ---------------------------------------------------------------- ranks and threads

def run_disordered(tmp, nranks, config="mfm2d", binary_path=None, steps=20, dt=1e-4):
    """The engine tests' disordered two-phase flow under MFM; returns OutputDir."""
    pos, vel, mass, phase, H = disordered_flow()
    if binary_path is None:
        proc, out = run_case(tmp, config, pos, vel, mass, phase, H, nranks=nranks, tmax=steps * dt,
                             phases=PHASES, MaxSizeTimestep=dt, BackgroundPressure=10.0)
    else:
        tmp.mkdir(parents=True)
        write_ic(tmp / "ic.hdf5", pos, vel, mass, phase, H, box_size=1.0)
        (tmp / "params.txt").write_text(params_text(tmp / "out", tmp / "ic.hdf5", steps * dt, steps * dt, PHASES,
                                                    BackgroundPressure=10.0, MaxSizeTimestep=dt))
        proc = mpirun(nranks, "--bind-to", "none", binary_path, tmp / "params.txt", timeout=600)
        out = tmp / "out"
    assert proc.returncode == 0, proc.stderr + proc.stdout
    return out


def test_rank_counts_agree_and_conserve_momentum(tmp_path):
    """1, 2 and 3 ranks agree to 1e-10 after 20 steps (ghost faces are computed from each
    side separately); momentum is conserved to round-off; a repeat is bitwise."""
    outs = {n: run_disordered(tmp_path / f"np{n}", n) for n in (1, 2, 3)}
    ref = last_snapshot(outs[1])
    vscale = np.abs(ref["Velocities"]).max()
    for n in (1, 2, 3):
        snap = last_snapshot(outs[n])
        dvel = np.abs(snap["Velocities"] - ref["Velocities"]).max() / vscale
        dmom, dmass = conservation(outs[n])
        print(f"{n} rank(s): velocities against 1 rank {dvel:.2e}, momentum drift {dmom:.2e}, mass {dmass:.2e}")
        assert dvel < 1e-10
        assert dmom < 1e-13 and dmass < 1e-14
    again = last_snapshot(run_disordered(tmp_path / "np2again", 2))
    first = last_snapshot(outs[2])
    for key in first:
        assert np.array_equal(first[key], again[key]), key


def test_openmp_threads_match_serial(tmp_path):
    """An OPENMP build on 2 threads gives the serial answer to round-off, and 1 and 2
    threads the same bits (the engine's cell colouring; MFM's counters are atomic)."""
    folder = BUILD_ROOT / "mfm2d_omp"  # a fixed path: make keys its build folder on it
    folder.mkdir(parents=True, exist_ok=True)
    config = folder / "Config.sh"
    text = "HYDRO_MESHLESS_FINITE_MASS\nBOX_SPATIAL_DIMENSION=2\nBOX_PERIODIC\nKERNEL_FUNCTION=7\nVISCOSITY\nOPENMP\n"
    if not config.exists() or config.read_text() != text:
        config.write_text(text)
    exe = build_exec(config, folder / "mfmsph")
    serial = last_snapshot(run_disordered(tmp_path / "serial", 1))
    runs = {}
    for threads in (1, 2):
        os.environ["OMP_NUM_THREADS"] = str(threads)
        try:
            runs[threads] = last_snapshot(run_disordered(tmp_path / f"t{threads}", 1, binary_path=exe))
        finally:
            del os.environ["OMP_NUM_THREADS"]
    dv = np.abs(runs[2]["Velocities"] - serial["Velocities"]).max() / np.abs(serial["Velocities"]).max()
    print(f"2 threads against the serial build: velocities {dv:.2e}")
    assert dv < 1e-10
    for key in runs[1]:
        assert np.array_equal(runs[1][key], runs[2][key]), key


# ---------------------------------------------------------------- Galilean invariance

def test_galilean_invariance(tmp_path):
    """A bulk velocity V = (0.4, 0.3) a added to a disordered viscous flow changes the
    velocity relative to V by round-off-level amounts after 60 steps (the same fixed step in
    both runs: the acoustic limit depends on |u|), although every particle crosses cells and
    the periodic boundary differently."""
    rng = np.random.default_rng(7)
    n_side = 32
    dx = 1.0 / n_side
    g = (np.arange(n_side) + 0.5) * dx
    X, Y = np.meshgrid(g, g, indexing="ij")
    n = n_side * n_side
    pos = np.zeros((n, 3))
    pos[:, 0] = (X.ravel() + 0.15 * dx * rng.standard_normal(n)) % 1.0
    pos[:, 1] = (Y.ravel() + 0.15 * dx * rng.standard_normal(n)) % 1.0
    vel = np.zeros((n, 3))
    vel[:, 0] = 0.02 * np.sin(2 * np.pi * pos[:, 1]) + 0.002 * rng.standard_normal(n)
    vel[:, 1] = 0.02 * np.cos(4 * np.pi * pos[:, 0]) + 0.002 * rng.standard_normal(n)
    mass = np.full(n, dx * dx)
    phase = np.zeros(n, dtype=np.int32)
    H = np.full(n, H_OVER_DX * dx)
    bulk = np.array([0.4, 0.3, 0.0])
    dt, steps = 4e-3, 60
    snaps = {}
    for tag, v in (("rest", vel), ("moving", vel + bulk)):
        proc, out = run_case(tmp_path / tag, "mfm2d", pos, v, mass, phase, H, tmax=steps * dt,
                             phases=[(1.0, 1.0, 1.0, 0.002)], BackgroundPressure=1.0, MaxSizeTimestep=dt)
        assert proc.returncode == 0, proc.stderr
        steps_done = np.loadtxt(out / "conservation.txt")[-1, 0]
        assert steps_done == steps
        snaps[tag] = last_snapshot(out)
    rel_rest = snaps["rest"]["Velocities"]
    rel_moving = snaps["moving"]["Velocities"] - bulk
    change = np.abs(rel_rest - vel).max()
    diff = np.abs(rel_moving - rel_rest).max()
    print(f"velocity change over the run {change:.3e}; difference with a bulk velocity {diff:.3e} "
          f"({diff / change:.2e} of the change)")
    assert change > 1e-3
    assert diff < 1e-10 * change / 1e-3


# ---------------------------------------------------------------- density ratio 1000

def drop_ic(n_side, velocity):
    """Liquid drop R = 0.2 in gas on a Cartesian lattice, masses m = rho0 / omega_lattice per
    phase (so each phase starts exactly at rho0, p = p0); with `velocity` the paper's field
    (19)-(20), U0 = 1, r0 = 0.05, inside the drop."""
    dx = 1.0 / n_side
    g = (np.arange(n_side) + 0.5) * dx
    X, Y = np.meshgrid(g, g, indexing="ij")
    n = n_side * n_side
    pos = np.zeros((n, 3))
    pos[:, 0], pos[:, 1] = X.ravel(), Y.ravel()
    H = np.full(n, H_OVER_DX * dx)
    omega = kernel_sum(pos, 0, H[0], 1.0, 2, 7)
    x, y = pos[:, 0] - 0.5, pos[:, 1] - 0.5
    r = np.hypot(x, y)
    phase = (r > 0.2).astype(np.int32)
    mass = np.array([DROP_PHASES[k][0] for k in phase]) / omega
    vel = np.zeros((n, 3))
    if velocity:
        U0, r0 = 1.0, 0.05
        rs = np.maximum(r, 1e-12)
        e = np.exp(-r / r0)
        inside = phase == 0
        vel[inside, 0] = (U0 * x / r0 * (1 - y * y / (r0 * rs)) * e)[inside]
        vel[inside, 1] = (-U0 * y / r0 * (1 - x * x / (r0 * rs)) * e)[inside]
    return pos, vel, mass, phase, H


def run_drop(tmp, velocity, tmax, n_side=40):
    pos, vel, mass, phase, H = drop_ic(n_side, velocity)
    proc, out = run_case(tmp, "mfm2d", pos, vel, mass, phase, H, tmax=tmax, dt_snap=tmax / 2,
                         phases=DROP_PHASES, BackgroundPressure=P0)
    assert proc.returncode == 0, proc.stderr + proc.stdout[-3000:]
    return out, vel


def test_drop_at_rest_stays_at_rest(tmp_path):
    """Liquid | gas at 1000:1 in pressure equilibrium: no spurious interface currents
    (pressure is continuous and each side's density comes from its own EOS)."""
    out, _ = run_drop(tmp_path, velocity=False, tmax=3e-3)
    snap = last_snapshot(out)
    umax = np.abs(snap["Velocities"]).max()
    dp = np.abs(snap["Pressure"] - P0).max()
    steps = np.loadtxt(out / "conservation.txt")[-1, 0]
    print(f"{steps:.0f} steps: max |u| {umax:.2e}, max |p - p0| {dp:.2e}")
    assert umax < 1e-10 and dp < 1e-9


def test_oscillating_drop_velocity_field_runs_stably(tmp_path):
    """The paper's initial drop velocity (U0 = 1) at density ratio 1000: the run completes,
    conserves momentum to round-off, and neither phase develops spurious speeds (the gas
    next to the interface is the classic failure) or pressure spikes."""
    out, vel0 = run_drop(tmp_path, velocity=True, tmax=0.02)
    snap = last_snapshot(out)
    gas = snap["CompositionType"] == 1
    speed = np.linalg.norm(snap["Velocities"], axis=1)
    dmom, dmass = conservation(out)
    dp = np.abs(snap["Pressure"] - P0).max()
    steps = np.loadtxt(out / "conservation.txt")[-1, 0]
    print(f"{steps:.0f} steps: liquid max |u| {speed[~gas].max():.3f} (initially "
          f"{np.linalg.norm(vel0, axis=1).max():.3f}), gas max |u| {speed[gas].max():.3f}, max |p - p0| {dp:.3f}, "
          f"momentum drift {dmom:.2e}")
    assert dmom < 1e-12 and dmass < 1e-14
    assert speed[~gas].max() < 1.5 * np.linalg.norm(vel0, axis=1).max()
    assert speed[gas].max() < 2.0
    assert dp < 10.0


# ---------------------------------------------------------------- 3D

def test_3d_sound_wave_runs_and_conserves(tmp_path):
    """A 3D MFM run (12^3 particles, 152 neighbours): completes, conserves momentum to
    round-off and keeps the sound wave's amplitude within 10 % after a quarter period."""
    n_side = 12
    dx = 1.0 / n_side
    g = (np.arange(n_side) + 0.5) * dx
    X, Y, Z = np.meshgrid(g, g, g, indexing="ij")
    k, delta = 2 * np.pi, 1e-3
    x0 = X.ravel()
    pos = np.stack([(x0 + delta / k * np.cos(k * x0)) % 1.0, Y.ravel(), Z.ravel()], axis=1)
    n = len(pos)
    vel = np.zeros((n, 3))
    vel[:, 0] = delta * np.sin(k * pos[:, 0])
    H = np.full(n, 2.208 * 1.5 * dx)
    omega = kernel_sum(np.stack([x0, Y.ravel(), Z.ravel()], axis=1), 0, H[0], 1.0, 3, 7)
    mass = np.full(n, 1.0 / omega)
    proc, out = run_case(tmp_path, "mfm3d", pos, vel, mass, np.zeros(n, dtype=np.int32), H, tmax=0.25,
                         phases=[(1.0, 1.0, 1.0, 0.0)], BackgroundPressure=1.0)
    assert proc.returncode == 0, proc.stderr
    snap = last_snapshot(out)
    exact = delta * np.sin(k * (snap["Coordinates"][:, 0] - 0.25))
    amp = 2 * np.mean(snap["Velocities"][:, 0] * np.sin(k * (snap["Coordinates"][:, 0] - 0.25)))
    dmom, dmass = conservation(out)
    err = np.abs(snap["Velocities"][:, 0] - exact).mean() / delta
    print(f"3D: amplitude {amp / delta:.4f} of the initial, L1 error {err:.3e}, momentum drift {dmom:.2e}")
    assert dmom < 1e-12 and dmass < 1e-14
    assert abs(amp / delta - 1) < 0.1
