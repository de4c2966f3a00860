"""Sound-wave IC: the displaced lattice carries the intended density perturbation."""

import numpy as np
import pytest

from benchmarks.scenes import sound_wave


def row_density(x, mass_per_row_cell):
    """Return (midpoints, density) from the sorted, periodic x spacing of one lattice row."""
    x = np.sort(x)
    box = sound_wave.BOX_SIZE
    gaps = np.diff(np.append(x, x[0] + box))
    mids = np.mod(x + 0.5 * gaps, box)
    return mids, mass_per_row_cell / gaps


@pytest.mark.parametrize("dims, n", [(2, 64), (3, 24)])
def test_density_perturbation(dims, n):
    """rho from the local spacing is rho0 (1 + delta s sin(k x)) to relative 1e-6.

    s = sin(k dx / 2) / (k dx / 2) is the exact effect of sampling the displacement
    on a lattice of spacing dx (s = 0.99714 at N = 24, 0.99980 at N = 64).
    """
    p = sound_wave.make(n, dims, 1.5, 7)
    dx = sound_wave.BOX_SIZE / n
    row = np.all(np.isclose(p.pos[:, 1:dims], 0.5 * dx), axis=1)
    assert np.count_nonzero(row) == n
    mids, rho = row_density(p.pos[row, 0], p.mass[0] / dx ** (dims - 1))
    k = sound_wave.wavenumber()
    expected = sound_wave.DELTA * np.sin(k * dx / 2) / (k * dx / 2)
    drho = rho / sound_wave.RHO0 - 1
    amplitude = 2 * np.mean(drho * np.sin(k * mids))
    assert amplitude == pytest.approx(expected, rel=1e-6)
    assert amplitude == pytest.approx(sound_wave.DELTA, rel=5e-3)
    residual = drho - expected * np.sin(k * mids)
    assert np.max(np.abs(residual)) < 1e-3 * sound_wave.DELTA


def test_velocity_is_right_moving():
    """u_x = a delta sin(k x) at the displaced positions, so u_x / a = delta rho / rho0."""
    p = sound_wave.make(64, 2, 1.5, 7)
    k = sound_wave.wavenumber()
    expected = sound_wave.SOUND_SPEED * sound_wave.DELTA * np.sin(k * p.pos[:, 0])
    assert np.max(np.abs(p.vel[:, 0] - expected)) < 1e-20
    assert not p.vel[:, 1:].any()
