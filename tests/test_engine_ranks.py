"""MPI: runs on 1, 2 and 3 ranks agree to 1e-10 after 20 steps, a repeated run is
bit-for-bit the same, and momentum is conserved to round-off on every rank count."""

import numpy as np
import pytest

from benchmarks.rank_pairs import pair_work
from tests.engine_run import read_sorted, run_case

STEPS = 20
DT = 1e-4


def disordered_flow(n_side=32, seed=3):
    """A perturbed lattice with a random smooth velocity field and two phases (2D)."""
    rng = np.random.default_rng(seed)
    dx = 1.0 / n_side
    g = (np.arange(n_side) + 0.5) * dx
    X, Y = np.meshgrid(g, g, indexing="ij")
    n = n_side * n_side
    pos = np.zeros((n, 3))
    pos[:, 0] = (X.ravel() + 0.1 * dx * rng.standard_normal(n)) % 1.0
    pos[:, 1] = (Y.ravel() + 0.1 * dx * rng.standard_normal(n)) % 1.0
    vel = np.zeros((n, 3))
    vel[:, 0] = 0.1 * np.sin(2 * np.pi * pos[:, 1]) + 0.01 * rng.standard_normal(n)
    vel[:, 1] = 0.1 * np.cos(2 * np.pi * pos[:, 0])
    r = np.hypot(pos[:, 0] - 0.5, pos[:, 1] - 0.5)
    phase = (r > 0.25).astype(np.int32)
    rho0 = np.where(phase == 0, 1.0, 0.5)
    mass = rho0 * dx * dx
    H = np.full(n, 2.171 * 1.5 * dx)
    return pos, vel, mass, phase, H


PHASES = [(1.0, 10.0, 7.0, 0.01), (0.5, 14.0, 1.0, 0.005)]


def run_ranks(tmp_path, nranks, tag=""):
    pos, vel, mass, phase, H = disordered_flow()
    proc, out = run_case(tmp_path / f"np{nranks}{tag}", "sph2d", pos, vel, mass, phase, H, nranks=nranks,
                         tmax=STEPS * DT, phases=PHASES, MaxSizeTimestep=DT, BackgroundPressure=10.0)
    assert proc.returncode == 0, proc.stderr + proc.stdout
    return out


def test_rank_counts_agree_and_repeat_bitwise(tmp_path):
    outs = {n: run_ranks(tmp_path, n) for n in (1, 2, 3)}
    ref = read_sorted(outs[1] / "snapshot_001.hdf5")
    vscale = np.abs(ref["Velocities"]).max()
    for n in (2, 3):
        snap = read_sorted(outs[n] / "snapshot_001.hdf5")
        dpos = np.abs(snap["Coordinates"] - ref["Coordinates"]).max()
        dvel = np.abs(snap["Velocities"] - ref["Velocities"]).max() / vscale
        print(f"{n} ranks against 1: positions {dpos:.2e}, velocities {dvel:.2e}")
        assert dpos < 1e-10 and dvel < 1e-10
    steps = np.loadtxt(outs[1] / "conservation.txt")[:, 0]
    assert steps[-1] == STEPS
    again = read_sorted(run_ranks(tmp_path, 2, tag="again") / "snapshot_001.hdf5")
    first = read_sorted(outs[2] / "snapshot_001.hdf5")
    for key in first:
        assert np.array_equal(first[key], again[key]), key


@pytest.mark.parametrize("nranks", [1, 3])
def test_momentum_conserved_to_roundoff(tmp_path, nranks):
    out = run_ranks(tmp_path, nranks)
    cons = np.loadtxt(out / "conservation.txt")
    dmom = np.linalg.norm(cons[:, 4:7] - cons[0, 4:7], axis=1).max() / cons[0, 8]
    dmass = np.abs(cons[:, 3] / cons[0, 3] - 1.0).max()
    print(f"{nranks} ranks: momentum drift {dmom:.2e}, mass drift {dmass:.2e}")
    assert dmom < 1e-12
    assert dmass < 1e-14


def test_decomposition_balances_the_measured_work(tmp_path):
    """The left half's particles have twice the support, four times the neighbours (2D): cut by
    particle counts, as the first decomposition is, the left rank heads most of the pairs. The
    engine measures each particle's work (its own and the pairs it heads) in the density pass and
    cuts again by it, so that after the first step the busiest rank's work stays within the 2 %
    re-balancing threshold of the mean (the run summary's record), where the count cut leaves it
    near the ratio computed here from the IC."""
    import json

    pos, vel, mass, phase, H = disordered_flow()
    H = np.where(pos[:, 0] < 0.5, 2.0 * H, H)
    proc, out = run_case(tmp_path / "np2", "sph2d", pos, vel, mass, phase, H, nranks=2, tmax=STEPS * DT,
                         phases=PHASES, MaxSizeTimestep=DT, BackgroundPressure=10.0)
    assert proc.returncode == 0, proc.stderr + proc.stdout
    summary = json.loads((out / "run_summary.json").read_text())
    imb = summary["work_imbalance"]
    # the count cut's imbalance from the IC: per particle its own 3 (SIM_PARTICLE_WORK) and the pairs
    # it heads, by brute force at the engine's first cut (benchmarks.rank_pairs, tested by hand counts)
    two = pair_work(pos[:, :2], H, box=1.0)["work_2_ranks"]
    own = 3.0 * len(pos) / 2
    expected_first = (max(two) + own) / (0.5 * (sum(two) + 2 * own))
    print(f"count cut's imbalance from the IC {expected_first:.3f}; measured {imb}, "
          f"{summary['decompositions']} decompositions")
    assert expected_first > 1.3
    assert imb["steps"] == STEPS
    assert abs(imb["max"] - expected_first) < 0.01 * expected_first  # the first step's, before any re-cut
    assert summary["decompositions"] >= 2
    assert imb["last"] <= 1.02 + 1e-9
    assert (imb["mean"] * STEPS - imb["max"]) / (STEPS - 1) < 1.02
