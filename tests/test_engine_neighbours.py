"""The engine's neighbour search (cells, ghosts, periodic images, MPI domains)
against a brute-force all-pairs sum: the kernel-summed density of random periodic
particles with unequal smoothing lengths, on 1, 2 and 3 ranks, in 2D and 3D."""

import numpy as np
import pytest

from ics.kernels import support_over_h  # noqa: F401  (kernel table lives there)
from tests.engine_run import read_sorted, run_case

WC4_NORM = {2: 9.0 / np.pi, 3: 495.0 / (32.0 * np.pi)}


def wendland_c4(r, H, dims):
    """Wendland C4 W(r, H) with support H (the engine's KERNEL_FUNCTION=7)."""
    q = np.minimum(r / H, 1.0)
    return WC4_NORM[dims] / H**dims * (1 - q) ** 6 * (1 + 6 * q + 35.0 / 3.0 * q * q)


def brute_density(pos, mass, H, dims):
    """rho_i = m_i sum_j W(|x_i - x_j|, H_i) with minimum-image distances in the unit box."""
    d = pos[:, None, :dims] - pos[None, :, :dims]
    d -= np.round(d)
    r = np.sqrt((d * d).sum(axis=-1))
    return mass * wendland_c4(r, H[:, None], dims).sum(axis=1)


def random_particles(n, dims, seed):
    rng = np.random.default_rng(seed)
    pos = np.zeros((n, 3))
    pos[:, :dims] = rng.random((n, dims))
    vel = np.zeros((n, 3))
    mass = np.full(n, 1.0 / n)
    dx = n ** (-1.0 / dims)
    H = dx * (2.0 + 2.0 * rng.random(n))  # supports from 2 to 4 spacings
    return pos, vel, mass, np.zeros(n, dtype=np.int32), H


@pytest.mark.parametrize("dims,n", [(2, 900), (3, 1200)])
@pytest.mark.parametrize("nranks", [1, 2, 3])
def test_density_matches_brute_force(tmp_path, dims, n, nranks):
    pos, vel, mass, phase, H = random_particles(n, dims, seed=dims)
    proc, out = run_case(tmp_path, f"sph{dims}d", pos, vel, mass, phase, H, nranks=nranks)
    assert proc.returncode == 0, proc.stderr + proc.stdout
    snap = read_sorted(out / "snapshot_000.hdf5")
    ref = brute_density(pos, mass, H, dims)
    err = np.abs(snap["Density"] / ref - 1.0).max()
    print(f"{dims}D, {nranks} ranks: max relative density error {err:.2e}")
    assert err < 1e-12


def test_adaptive_smoothing_reaches_target_neighbour_number(tmp_path):
    """With DesNumNgb > 0 every particle ends with pi H^2 omega = DesNumNgb (2D)."""
    pos, vel, mass, phase, H = random_particles(900, 2, seed=5)
    H *= 0.6  # start far from the answer
    proc, out = run_case(tmp_path, "sph2d", pos, vel, mass, phase, H, nranks=2, DesNumNgb=33)
    assert proc.returncode == 0, proc.stderr + proc.stdout
    snap = read_sorted(out / "snapshot_000.hdf5")
    ngb = np.pi * snap["SmoothingLength"] ** 2 * snap["Density"] / snap["Masses"]
    print("neighbour numbers:", ngb.min(), ngb.max())
    assert np.abs(ngb / 33.0 - 1.0).max() < 2e-4
    # and the density is the brute-force sum with those smoothing lengths
    ref = brute_density(snap["Coordinates"], snap["Masses"], snap["SmoothingLength"], 2)
    assert np.abs(snap["Density"] / ref - 1.0).max() < 1e-12
