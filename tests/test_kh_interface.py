"""Interface length of a circle and area of a sphere from particles; the jet metrics on an IC."""

import numpy as np
import pytest

from benchmarks.scenes.kh_jet import metrics
from ics.lattice import lattice_positions


def particle_snapshot(N, dims, inside):
    """A lattice in the kh_jet box (L = 4 mm), phase 0 where inside(pos), as a snapshot dict."""
    L = 4e-3
    pos = lattice_positions(N, dims, L)
    phase = np.where(inside(pos), 0, 1).astype(np.int32)
    dx = L / N
    return {"Coordinates": pos, "CompositionType": phase, "Masses": np.full(len(pos), dx**dims),
            "Density": np.ones(len(pos)), "Velocities": np.zeros_like(pos), "box_size": L,
            "time": 0.0}


def test_contour_length_of_a_smooth_circle():
    """Marching squares on a smooth periodic field gives 2 pi R to 1e-4."""
    n, R = 200, 0.3
    x = (np.arange(n) + 0.5) / n
    X, Y = np.meshgrid(x, x, indexing="ij")
    f = 0.5 * (1 - np.tanh((np.hypot(X - 0.5, Y - 0.5) - R) / 0.02))
    assert metrics.contour_length(f, 1.0 / n) == pytest.approx(2 * np.pi * R, rel=1e-4)
    # across the periodic faces: the same circle centred on a corner
    f = 0.5 * (1 - np.tanh((np.hypot(np.minimum(X, 1 - X), np.minimum(Y, 1 - Y)) - R) / 0.02))
    assert metrics.contour_length(f, 1.0 / n) == pytest.approx(2 * np.pi * R, rel=1e-3)


@pytest.mark.parametrize("R", [0.8e-3, 1.2e-3])
def test_interface_length_of_a_particle_circle(R):
    """Liquid lattice particles inside a circle of radius R: the gridded 0.5 contour is 2 pi R (2 %)."""
    N, c = 80, 2e-3
    snap = particle_snapshot(N, 2, lambda p: np.hypot(p[:, 0] - c, p[:, 1] - c) < R)
    assert metrics.interface_measure(snap, 2, N) == pytest.approx(2 * np.pi * R, rel=0.02)


def test_interface_of_the_flat_sheet():
    """The initial 2D jet: two flat interfaces, length 2 L."""
    N = 48
    snap = particle_snapshot(N, 2, lambda p: np.abs(p[:, 1] - 2e-3) < 1e-3)
    assert metrics.interface_measure(snap, 2, N) == pytest.approx(8e-3, rel=1e-6)


def test_interface_area_of_a_particle_sphere():
    """Liquid particles inside a sphere: the co-area integral gives 4 pi R^2 (5 %)."""
    N, c, R = 40, 2e-3, 1.2e-3
    snap = particle_snapshot(N, 3, lambda p: np.sqrt(np.sum((p - c) ** 2, axis=1)) < R)
    assert metrics.interface_measure(snap, 3, N) == pytest.approx(4 * np.pi * R**2, rel=0.05)


def test_dominant_wave_of_a_sinusoidal_sheet():
    """A sheet whose upper face is d/2 + a sin(2 pi x / lambda): amplitude a/2 averaged over both faces."""
    N, a = 100, 0.2e-3
    lam = 2e-3
    snap = particle_snapshot(N, 2, lambda p: (p[:, 1] > 1e-3) & (p[:, 1] < 3e-3 + a * np.sin(2 * np.pi * p[:, 0] / lam)))
    eta = metrics.equivalent_radius(snap, 2, N)
    amp, wavelength, modes = metrics.dominant_wave(eta, 4e-3)
    assert wavelength == pytest.approx(lam)
    assert amp == pytest.approx(a / 2, rel=0.1)  # the lower face stays flat
    assert modes["2mm"] == amp


def test_metrics_of_the_initial_jet():
    """On the kh_jet IC: one cluster, interface 2 L, the noise of the smooth seed is small."""
    from benchmarks.scenes.kh_jet import ic

    p = ic.make(48, 2, 1.5, 7)
    snap = {"Coordinates": p.pos, "Velocities": p.vel, "Masses": p.mass, "CompositionType": p.phase,
            "Density": np.where(p.phase == 0, 1233.0, 13.25), "box_size": p.box_size, "time": 0.0}
    row = metrics.snapshot_metrics(snap, 2, 48)
    assert row["fragments"] == 1 and row["largest_cluster_fraction"] == 1.0
    assert row["interface"] == pytest.approx(8e-3, rel=1e-6)
    assert row["uy_noise_gas"] < 0.25 * row["uy_rms_gas"]
    gas = p.phase == 1
    assert row["ke_gas"] == pytest.approx(0.5 * np.sum(p.mass[gas] * np.sum(p.vel[gas] ** 2, axis=1)))


def test_small_scale_energy_of_uniform_flow_and_of_a_checkerboard():
    """1/2 sum m |u - u~|^2: zero for a uniform flow (the Shepard average reproduces a
    constant exactly); for a lattice checkerboard of +-d on top of it, the kernel average of
    the checkerboard is nearly zero, so the energy is 1/2 sum m d^2 within a few per cent."""
    N, L = 32, 4e-3
    snap = particle_snapshot(N, 2, lambda pos: pos[:, 1] < 0.5 * L)
    snap["Velocities"][:, 0] = 7.0
    assert metrics.small_scale_kinetic_energy(snap, 2, N) < 1e-20
    ij = np.rint(snap["Coordinates"][:, :2] / (L / N) - 0.5).astype(int)
    d = 0.3 * np.where((ij[:, 0] + ij[:, 1]) % 2 == 0, 1.0, -1.0)
    snap["Velocities"][:, 1] = d
    expected = 0.5 * np.sum(snap["Masses"] * d * d)
    got = metrics.small_scale_kinetic_energy(snap, 2, N)
    print(f"checkerboard: {got:.4e} of {expected:.4e}")
    assert got == pytest.approx(expected, rel=0.05)
