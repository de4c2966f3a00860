"""Right-moving linear sound wave on a displaced lattice (code units).

Lattice points x0 are moved to x = x0 + (delta / k) cos(k x0), so the number
density is rho0 (1 + delta sin(k x)) to first order in delta, and the velocity
is u_x = a delta sin(k x), the right-moving eigenvector of linear acoustics.
"""

import numpy as np

from .lattice import lattice

BOX_SIZE = 1.0
"""Box side L (length)."""
RHO0 = 1.0
"""Mean density (mass / length**dims)."""
SOUND_SPEED = 1.0
"""Sound speed a (length / time); with gamma = 1 it is the same at every density."""
DELTA = 1e-4
"""Relative density amplitude delta (dimensionless)."""
DEFAULT_N = 64
"""Default particles per side."""


def wavenumber():
    """Return k = 2 pi / L (1 / length)."""
    return 2.0 * np.pi / BOX_SIZE


def displaced_x(x0):
    """Return x0 + (delta / k) cos(k x0), wrapped into [0, L) (length)."""
    k = wavenumber()
    return np.mod(x0 + (DELTA / k) * np.cos(k * x0), BOX_SIZE)


def velocity_x(x, t=0.0):
    """Return the linear solution u_x = a delta sin(k (x - a t)) (length / time)."""
    return SOUND_SPEED * DELTA * np.sin(wavenumber() * (x - SOUND_SPEED * t))


def make(N, dims, hdx, kernel):
    """Return the sound-wave `Particles`: displaced N**dims lattice moving with the wave."""
    p = lattice(N, dims, BOX_SIZE, RHO0, hdx, kernel)
    p.pos[:, 0] = displaced_x(p.pos[:, 0])
    p.vel[:, 0] = velocity_x(p.pos[:, 0])
    return p
