"""Oscillating drop (paper III-B): a circular (2D) or spherical (3D) drop set oscillating (code units).

A drop of radius R = 0.2 (phase 0, rho_d = 1) in a periodic box L = 1 of a light fluid
(phase 1, rho_o = 0.001), on a Cartesian lattice of N particles per side, with the
paper's initial velocity inside the drop, eqs. (19)-(20), x, y relative to the drop centre,
r = |x| (in 3D the same in-plane field with r the 3D distance and u_z = 0, which excites
the n = 2 mode in the x-y plane):
    u_x =  U0 (x / r0) (1 - y**2 / (r0 r)) exp(-r / r0)
    u_y = -U0 (y / r0) (1 - x**2 / (r0 r)) exp(-r / r0)
with U0 = 1, r0 = 0.05.

Masses (see ics.square_droplet): m = rho dx**d / omega_lattice per phase, so the kernel sum
gives rho exactly on the lattice. The drop starts at the density of its Laplace pressure,
rho_d(p0 + (d-1) sigma / R) from the inverse Tait EOS, the outer fluid at rho_o (p0), so the
drop does not first ring with the compression that the Laplace jump would otherwise impose.
"""

import numpy as np

from .kernels import support_radius
from .lattice import lattice_positions
from .particles import Particles
from .square_droplet import phase_masses

BOX_SIZE = 1.0
"""Box side L (length)."""
RADIUS = 0.2
"""Drop radius R (length)."""
DENSITY = (1.0, 0.001)
"""Reference densities rho0 of the drop and the outer fluid (mass / length**dims)."""
SOUND_SPEED = (30.0, 359.0)
"""Artificial sound speeds a (length / time): equal B = rho0 a**2 / gamma, impedance matching."""
POLYTROPIC_INDEX = (7.0, 1.0)
"""Tait exponents gamma of the drop and the outer fluid."""
VISCOSITY = (0.05, 0.0005)
"""Dynamic viscosities mu (mass / (length time)): ratio 100."""
DROP_KINEMATIC_VISCOSITY = VISCOSITY[0] / DENSITY[0]
"""nu of the drop (length^2 / time): what damps its modes."""
BACKGROUND_PRESSURE = 100.0
"""p0 of the Tait EOS (pressure)."""
U0 = 1.0
"""Velocity scale of eqs. (19)-(20) (length / time)."""
R0 = 0.05
"""Length scale r0 of eqs. (19)-(20)."""
DROP_PHASE, OUTER_PHASE = 0, 1
"""CompositionType of the drop and of the fluid around it."""
DEFAULT_N = 120
"""Default particles per side: the paper's 14400 particles in 2D."""


def initial_velocity(x, y, r):
    """Return (u_x, u_y) of eqs. (19)-(20) at offsets x, y from the drop centre, distance r > 0."""
    r = np.maximum(r, 1e-300)
    e = np.exp(-r / R0)
    ux = U0 * (x / R0) * (1.0 - y**2 / (R0 * r)) * e
    uy = -U0 * (y / R0) * (1.0 - x**2 / (R0 * r)) * e
    return ux, uy


def tait_density(p, phase):
    """Return the density of `phase` at pressure p (inverse of eq. (8))."""
    rho0, a, gamma = DENSITY[phase], SOUND_SPEED[phase], POLYTROPIC_INDEX[phase]
    B = rho0 * a**2 / gamma
    return rho0 * (1.0 + (p - BACKGROUND_PRESSURE) / B) ** (1.0 / gamma)


def make(N, dims, hdx, kernel, sigma=1.0, calibrate=True, laplace_start=True):
    """Return the oscillating-drop `Particles`.

    sigma sets the drop's initial Laplace pressure (when laplace_start); calibrate divides
    the masses by the lattice kernel sum (see the module docstring)."""
    dx = BOX_SIZE / N
    pos = lattice_positions(N, dims, BOX_SIZE)
    rel = pos[:, :dims] - 0.5 * BOX_SIZE
    r = np.sqrt(np.sum(rel**2, axis=1))
    drop = r < RADIUS
    phase = np.where(drop, DROP_PHASE, OUTER_PHASE).astype(np.int32)
    p_drop = BACKGROUND_PRESSURE + ((dims - 1) * sigma / RADIUS if laplace_start else 0.0)
    rho = [tait_density(p_drop, DROP_PHASE), DENSITY[OUTER_PHASE]]
    vel = np.zeros((len(pos), 3))
    ux, uy = initial_velocity(rel[:, 0], rel[:, 1], r)
    vel[drop, 0] = ux[drop]
    vel[drop, 1] = uy[drop]
    return Particles(
        pos=pos,
        vel=vel,
        mass=phase_masses(phase, rho, dx, dims, hdx, kernel, calibrate),
        phase=phase,
        H=np.full(len(pos), support_radius(kernel, dims, hdx, dx)),
        box_size=BOX_SIZE,
        dims=dims,
    )


def area_radius(N, dims):
    """Return the radius of the circle (sphere) with the lattice drop's area (volume), N per side."""
    dx = BOX_SIZE / N
    pos = lattice_positions(N, dims, BOX_SIZE)
    count = np.sum(np.sqrt(np.sum((pos[:, :dims] - 0.5 * BOX_SIZE) ** 2, axis=1)) < RADIUS)
    return float(np.sqrt(count * dx**2 / np.pi) if dims == 2 else (3.0 * count * dx**3 / (4.0 * np.pi)) ** (1 / 3))
