"""Square droplet (paper III-A): a square (2D) or cube (3D) of phase 0 in phase 1 (code units).

Edge l = 0.6 in a periodic box L = 2 (3D: L = 1.2), both phases rho0 = 1, on a Cartesian
lattice of N particles per side. Surface tension pulls it into a circle (sphere) of equal
area (volume), whose Laplace jump is sigma/R (2D) or 2 sigma/R (3D). The 3D box is smaller
than the paper's 2D one so that the sphere is resolved on this machine: at N = 32 it has
R/dx = 9.9 (the paper's 2D resolution is R/dx = 10.2) with 32768 particles, where L = 2 would
need 150000; its surface is still 0.23 from its periodic images' (2 kernel supports).

The square sits on the lattice so that its edges fall midway between particle rows: at the
box centre, or half a spacing off it where the parities of N and l/dx ask for it; l/dx is
rounded to a whole number of spacings.

Masses: each phase's particles carry m = rho0 / omega_lattice (ics.lattice.phase_masses), so
that the kernel-summed density gives exactly rho0, and the pressure p0, on the initial lattice;
`calibrate=False` gives the plain rho0 dx**d.
"""

import numpy as np

from ics.kernels import support_radius
from ics.lattice import lattice_positions, phase_masses
from ics.particles import Particles

BOX_SIZE = 2.0
"""Box side L in 2D (length)."""
BOX_SIZE_3D = 1.2
"""Box side L in 3D (length)."""
EDGE = 0.6
"""Edge l of the initial square / cube (length)."""
RHO0 = 1.0
"""Reference density of both phases (mass / length**dims)."""
DROP_PHASE, AMBIENT_PHASE = 0, 1
"""CompositionType of the drop and of the fluid around it."""
DEFAULT_N = 60
"""Default particles per side: the paper's 3600 particles in 2D."""


def box_size(dims):
    """Return the box side L of the `dims`-dimensional scene (length)."""
    return BOX_SIZE if dims == 2 else BOX_SIZE_3D


def make(N, dims, hdx, kernel, calibrate=True):
    """Return the square-droplet `Particles`: N**dims lattice at rest, phase 0 in the central square/cube."""
    L = box_size(dims)
    dx = L / N
    pos = lattice_positions(N, dims, L)
    n_edge = int(round(EDGE / dx))
    # L/2 lies between rows for even N and on a row for odd N; the centre must lie between rows
    # for an even n_edge and on one for an odd n_edge
    centre = 0.5 * L + (0.5 * dx if (N + n_edge) % 2 else 0.0)
    # particles sit at whole or half-whole spacings from the centre; the edge at n_edge/2 spacings
    inside = np.all(np.abs(pos[:, :dims] - centre) < 0.5 * n_edge * dx - 0.25 * dx, axis=1)
    phase = np.where(inside, DROP_PHASE, AMBIENT_PHASE).astype(np.int32)
    count = len(pos)
    return Particles(
        pos=pos,
        vel=np.zeros((count, 3)),
        mass=phase_masses(phase, [RHO0, RHO0], dx, dims, hdx, kernel, calibrate),
        phase=phase,
        H=np.full(count, support_radius(kernel, dims, hdx, dx)),
        box_size=L,
        dims=dims,
    )


def equal_area_radius(dims):
    """Return R of the circle (sphere) with the square's area (cube's volume): l/sqrt(pi), (3/(4 pi))**(1/3) l."""
    return EDGE / np.sqrt(np.pi) if dims == 2 else (3.0 / (4.0 * np.pi)) ** (1.0 / 3.0) * EDGE


def laplace_jump(sigma, dims):
    """Return the Laplace pressure jump (d - 1) sigma / R of the equilibrium drop (pressure)."""
    return (dims - 1) * sigma / equal_area_radius(dims)
