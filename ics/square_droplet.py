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

Masses: each phase's particles carry m = rho0 / omega_lattice, with omega_lattice the
kernel sum sum_j W(x_i - x_j, H) of the infinite lattice (self included), so that the
number-density estimate rho = m omega of both methods gives exactly rho0, and the
pressure p0, on the initial lattice. With m = rho0 dx**d instead, SPH's zeroth-order
error (omega dx**d = 1 + eps) would start both phases off rho0 by eps; with equal B
and gamma that only shifts p, but with the oscillating drop's gamma = 7 / 1 it puts a
spurious (gamma_d - gamma_o) B eps jump across the interface. `calibrate=False`
gives the plain rho0 dx**d.
"""

import numpy as np

from .kernels import support_over_h, support_radius
from .lattice import lattice_positions
from .particles import Particles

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

_KERNEL_NORM = {
    3: {2: 40.0 / (7.0 * np.pi), 3: 8.0 / np.pi},
    6: {2: 7.0 / np.pi, 3: 21.0 / (2.0 * np.pi)},
    7: {2: 9.0 / np.pi, 3: 495.0 / (32.0 * np.pi)},
    9: {2: 78.0 / (7.0 * np.pi), 3: 1365.0 / (64.0 * np.pi)},
}
"""Normalisation C_d of W = C_d / H**d w(r/H), per kernel and dimension (docs/physics.md)."""


def kernel_shape(kernel, q):
    """Return the dimensionless kernel shape w(q), q = r/H (zero for q >= 1)."""
    q = np.asarray(q, dtype=float)
    u = np.clip(1.0 - q, 0.0, None)
    if kernel == 3:
        return np.where(q < 0.5, 1.0 - 6.0 * q**2 + 6.0 * q**3, 2.0 * u**3)
    if kernel == 6:
        return u**4 * (1.0 + 4.0 * q)
    if kernel == 7:
        return u**6 * (1.0 + 6.0 * q + 35.0 / 3.0 * q**2)
    if kernel == 9:
        return u**8 * (1.0 + 8.0 * q + 25.0 * q**2 + 32.0 * q**3)
    support_over_h(kernel, 2)  # raises the error naming the known kernels
    raise ValueError(f"no shape for kernel {kernel!r}")


def lattice_kernel_sum(dims, hdx, kernel):
    """Return omega dx**dims = dx**dims sum_j W(x_j, H) over an infinite Cartesian lattice.

    The sum includes the self term; H = gamma_K hdx dx. Dimensionless, 1 + O(eps).
    """
    H = support_over_h(kernel, dims) * hdx  # in units of dx
    n = int(np.ceil(H))
    axis = np.arange(-n, n + 1, dtype=float)
    grids = np.meshgrid(*([axis] * dims), indexing="ij")
    r = np.sqrt(sum(g**2 for g in grids))
    return float(_KERNEL_NORM[kernel][dims] / H**dims * np.sum(kernel_shape(kernel, r / H)))


def phase_masses(phase, rho0, dx, dims, hdx, kernel, calibrate=True):
    """Return per-particle masses rho0[phase] * dx**dims, divided by the lattice kernel sum if calibrate."""
    factor = lattice_kernel_sum(dims, hdx, kernel) if calibrate else 1.0
    return np.asarray(rho0, dtype=float)[phase] * dx**dims / factor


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
