"""Lattice ICs: density, spacing and support radius."""

import numpy as np
import pytest

from benchmarks.scenes import shear_wave
from ics.kernels import support_over_h
from ics.lattice import lattice


@pytest.mark.parametrize("dims, n", [(2, 16), (3, 8)])
def test_lattice_density(dims, n):
    """Total mass over box volume equals rho0, with N**dims particles at (i + 0.5) dx."""
    p = lattice(n, dims, 2.0, 3.0, 1.5, 7)
    assert p.n == n**dims
    assert np.sum(p.mass) / 2.0**dims == pytest.approx(3.0, rel=1e-14)
    assert np.min(p.pos[:, :dims]) == pytest.approx(0.5 * 2.0 / n, rel=1e-14)
    assert np.max(p.pos[:, :dims]) == pytest.approx(2.0 - 0.5 * 2.0 / n, rel=1e-14)
    if dims == 2:
        assert not p.pos[:, 2].any()


@pytest.mark.parametrize("kernel, dims, gamma", [(7, 2, 2.171), (7, 3, 2.208), (3, 2, 1.778),
                                                 (6, 3, 1.936), (9, 2, 2.415)])
def test_support_radius(kernel, dims, gamma):
    """H = gamma_K * (h/dx) * dx from the table of docs/physics.md, section 1."""
    assert support_over_h(kernel, dims) == gamma
    p = lattice(10, dims, 1.0, 1.0, 2.0, kernel)
    assert p.H[0] == pytest.approx(gamma * 2.0 * 0.1, rel=1e-14)


def test_unknown_kernel():
    """An unknown kernel number is an error naming the known ones."""
    with pytest.raises(ValueError, match="known KERNEL_FUNCTION values: 3, 6, 7, 9"):
        support_over_h(5, 2)


def test_shear_wave_ic_velocity():
    """u_x = U sin(2 pi y / L), other components zero; the projected amplitude is U."""
    p = shear_wave.make(32, 2, 1.5, 7)
    k = 2 * np.pi / shear_wave.BOX_SIZE
    assert np.max(np.abs(p.vel[:, 0] - 1e-3 * np.sin(k * p.pos[:, 1]))) == 0.0
    assert not p.vel[:, 1:].any()
    amp = 2 * np.sum(p.mass * p.vel[:, 0] * np.sin(k * p.pos[:, 1])) / np.sum(p.mass)
    assert amp == pytest.approx(1e-3, rel=1e-12)


def test_hexagonal_lattice_is_uniform_and_calibrated():
    """Every site of the hexagonal lattice has the same kernel sum, m omega = rho0 there,
    and its nearest neighbours are equidistant to the rounding of the row count."""
    import numpy as np

    from ics.lattice import hexagonal_lattice, kernel_sum

    p = hexagonal_lattice(24, 1.0, 2.5, 1.5, 7)
    assert p.n == 24 * 28
    omegas = np.array([kernel_sum(p.pos, i, p.H[i], 1.0, 2, 7) for i in range(0, p.n, 37)])
    assert np.abs(omegas / omegas[0] - 1.0).max() < 1e-12
    assert abs(p.mass[0] * omegas[0] / 2.5 - 1.0) < 1e-12
    d = p.pos[:, :2] - p.pos[0, :2]
    d -= np.round(d)
    r = np.sort(np.hypot(d[:, 0], d[:, 1]))[1:7]
    assert r.max() / r.min() - 1.0 < 0.015
