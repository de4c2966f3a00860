"""Viscous shear wave: u_x = U sin(2 pi y / L) on a uniform lattice (code units).

The wave decays as exp(-nu k**2 t), k = 2 pi / L, nu = mu / rho0.

In 2D the particles sit on a hexagonal lattice with rows along x (N per row): on a
square lattice at h/dx = 1.5 the paper's SPH viscosity (17) is 14.5 % weak whatever
N, a lattice-quadrature error of its r_x^2 r_y^2 moment (0.9976 of exact on the
hexagonal lattice). In 3D the lattice is Cartesian (8.8 % weak for SPH at h/dx 1.5).
Masses are calibrated so that the kernel-summed density is exactly rho0.
"""

import numpy as np

from .lattice import calibrate_masses, hexagonal_lattice, lattice

BOX_SIZE = 1.0
"""Box side L (length)."""
RHO0 = 1.0
"""Uniform density (mass / length**dims)."""
AMPLITUDE = 1e-3
"""Velocity amplitude U (length / time)."""
DEFAULT_N = 32
"""Default particles per side."""


def wavenumber():
    """Return k = 2 pi / L (1 / length)."""
    return 2.0 * np.pi / BOX_SIZE


def make(N, dims, hdx, kernel):
    """Return the shear-wave `Particles`: u_x = U sin(k y), one phase, at rest density rho0."""
    if dims == 2:
        p = hexagonal_lattice(N, BOX_SIZE, RHO0, hdx, kernel)
    else:
        p = calibrate_masses(lattice(N, dims, BOX_SIZE, RHO0, hdx, kernel), RHO0, kernel)
    p.vel[:, 0] = AMPLITUDE * np.sin(wavenumber() * p.pos[:, 1])
    return p
