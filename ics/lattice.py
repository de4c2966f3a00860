"""Cartesian and hexagonal lattices of particles in a periodic box, and the masses that put the
kernel-summed density of a lattice at its reference value."""

import numpy as np

from .kernels import NORMALISATION, kernel_value, shape, support_over_h, support_radius
from .particles import Particles


def lattice_positions(n, dims, box_size):
    """Return (n**dims, 3) positions at (i + 0.5) dx, dx = box_size / n (z = 0 in 2D)."""
    if dims not in (2, 3):
        raise ValueError(f"dims must be 2 or 3, got {dims!r}")
    if int(n) != n or n < 1:
        raise ValueError(f"lattice size N must be a positive integer, got {n!r}")
    dx = box_size / n
    axis = (np.arange(n) + 0.5) * dx
    grids = np.meshgrid(*([axis] * dims), indexing="ij")
    pos = np.zeros((n**dims, 3))
    for d, grid in enumerate(grids):
        pos[:, d] = grid.ravel()
    return pos


def lattice(n, dims, box_size, rho, hdx, kernel):
    """Return a resting, single-phase lattice as `Particles`.

    n: particles per side; box_size: side L (length); rho: density (mass/length**dims);
    hdx: h/dx (Dehnen & Aly h); kernel: KERNEL_FUNCTION number. Each particle has
    mass rho * dx**dims and support radius H = gamma_K * hdx * dx.
    """
    dx = box_size / n
    pos = lattice_positions(n, dims, box_size)
    count = len(pos)
    return Particles(
        pos=pos,
        vel=np.zeros((count, 3)),
        mass=np.full(count, rho * dx**dims),
        phase=np.zeros(count, dtype=np.int32),
        H=np.full(count, support_radius(kernel, dims, hdx, dx)),
        box_size=float(box_size),
        dims=dims,
    )


def hexagonal_positions(n, box_size):
    """Return 2D positions on a hexagonal (triangular) lattice in a periodic square box.

    n particles per row along x, and the even number of rows closest to n * 2/sqrt(3)
    along y, so the cells are equilateral to within the rounding of the row count; odd
    rows are shifted by half a spacing. Hexagonal lattices are far better quadratures
    of SPH's second-derivative sums than square ones (physics note in README).
    """
    if int(n) != n or n < 2:
        raise ValueError(f"lattice size N must be an integer >= 2, got {n!r}")
    rows = max(2, 2 * int(round(n / np.sqrt(3.0))))
    dxc, dyr = box_size / n, box_size / rows
    i, j = np.meshgrid(np.arange(n), np.arange(rows), indexing="ij")
    pos = np.zeros((n * rows, 3))
    pos[:, 0] = ((i + 0.5 * (j % 2) + 0.25) * dxc).ravel()
    pos[:, 1] = ((j + 0.5) * dyr).ravel()
    return pos


def kernel_sum(pos, index, H, box_size, dims, kernel):
    """omega = sum_j W(|x_i - x_j|, H) at particle `index`, minimum-image periodic (1/length**dims)."""
    d = pos[:, :dims] - pos[index, :dims]
    d -= box_size * np.round(d / box_size)
    r = np.sqrt((d * d).sum(axis=1))
    return float(kernel_value(kernel, dims, r, H).sum())


def calibrate_masses(p, rho0, kernel):
    """Scale the masses of a perfect lattice so the kernel-summed density m omega is rho0.

    Every site of a Bravais lattice has the same omega, so one sum serves all; this puts
    the discrete density, and with it the Tait pressure, exactly at its reference value.
    """
    omega = kernel_sum(p.pos, 0, p.H[0], p.box_size, p.dims, kernel)
    p.mass[:] = rho0 / omega
    return p


def hexagonal_lattice(n, box_size, rho, hdx, kernel):
    """Resting single-phase 2D hexagonal lattice as `Particles`, masses calibrated to rho."""
    pos = hexagonal_positions(n, box_size)
    count = len(pos)
    dx = box_size / np.sqrt(count)  # mean spacing
    p = Particles(pos=pos, vel=np.zeros((count, 3)), mass=np.zeros(count), phase=np.zeros(count, dtype=np.int32),
                  H=np.full(count, support_radius(kernel, 2, hdx, dx)), box_size=float(box_size), dims=2)
    return calibrate_masses(p, rho, kernel)


def lattice_kernel_sum(dims, hdx, kernel):
    """Return omega dx**dims = dx**dims sum_j W(x_j, H) over an infinite Cartesian lattice.

    The sum includes the self term; H = gamma_K hdx dx. Dimensionless, 1 + O(eps).
    """
    H = support_over_h(kernel, dims) * hdx  # in units of dx
    n = int(np.ceil(H))
    axis = np.arange(-n, n + 1, dtype=float)
    grids = np.meshgrid(*([axis] * dims), indexing="ij")
    r = np.sqrt(sum(g**2 for g in grids))
    return float(NORMALISATION[kernel][dims] / H**dims * np.sum(shape(kernel, r / H)))


def phase_masses(phase, rho0, dx, dims, hdx, kernel, calibrate=True):
    """Return per-particle masses rho0[phase] * dx**dims, divided by the lattice kernel sum if calibrate.

    With m = rho0 / omega_lattice (omega the kernel sum of the infinite lattice, self included)
    the number-density estimate rho = m omega of both methods gives exactly rho0, and the
    pressure p0, on the initial lattice. With m = rho0 dx**d instead, SPH's zeroth-order error
    (omega dx**d = 1 + eps) would start every phase off rho0 by eps; with equal B and gamma that
    only shifts p, but with the oscillating drop's gamma = 7 / 1 it puts a spurious
    (gamma_d - gamma_o) B eps jump across the interface."""
    factor = lattice_kernel_sum(dims, hdx, kernel) if calibrate else 1.0
    return np.asarray(rho0, dtype=float)[phase] * dx**dims / factor
