"""Oscillating drop (paper III-B): a circular (2D) or spherical (3D) drop set oscillating (code units).

A drop of radius R = 0.2 (phase 0, rho_d = 1) in a periodic box L = 1 of a light fluid
(phase 1, rho_o = 0.001), on a Cartesian lattice of N particles per side, with the
paper's initial velocity inside the drop, eqs. (19)-(20), x, y relative to the drop centre,
r = |x| (in 3D the same in-plane field with r the 3D distance and u_z = 0, which excites
the n = 2 mode in the x-y plane):
    u_x =  U0 (x / r0) (1 - y**2 / (r0 r)) exp(-r / r0)
    u_y = -U0 (y / r0) (1 - x**2 / (r0 r)) exp(-r / r0)
with U0 = 1, r0 = 0.05.

Masses (ics.lattice.phase_masses): m = rho dx**d / omega_lattice per phase, so the kernel sum
gives rho exactly on the lattice. The drop starts at the density of its Laplace pressure,
rho_d(p0 + (d-1) sigma / R) from the inverse Tait EOS, the outer fluid at rho_o (p0), so the
drop does not first ring with the compression that the Laplace jump would otherwise impose.
"""

from dataclasses import dataclass

import numpy as np

from ics.kernels import support_radius
from ics.lattice import lattice_positions, phase_masses
from benchmarks import timestep
from ics.particles import Particles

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


@dataclass(frozen=True)
class Constants:
    """Per-phase constants (phase 0 the drop, 1 the outer fluid): reference densities rho0
    (mass / length**dims), artificial sound speeds a at rho0 (length / time), Tait exponents
    gamma, dynamic viscosities mu. The defaults are the paper's III-B ones above."""

    density: tuple = DENSITY
    sound_speed: tuple = SOUND_SPEED
    gamma: tuple = POLYTROPIC_INDEX
    viscosity: tuple = VISCOSITY

    def stiffness(self, phase):
        """B = rho0 a**2 / gamma of `phase` (pressure)."""
        return self.density[phase] * self.sound_speed[phase] ** 2 / self.gamma[phase]

    @property
    def density_ratio(self):
        """rho0_d / rho0_o."""
        return self.density[0] / self.density[1]


DEFAULT_CONSTANTS = Constants()
"""The paper's constants (density ratio 1000)."""


def constants_for_ratio(ratio, outer_sound_speed=None, viscosity_ratio=None):
    """Return the Constants of the drop in an outer fluid of density rho0_d / ratio.

    The outer sound speed gives the outer fluid the drop's stiffness B (equal B,
    a_o = sqrt(gamma_o B_d / rho_o): 358.6 at ratio 1000, against the paper's rounded 359)
    unless outer_sound_speed is given; the outer viscosity is mu_d / viscosity_ratio, the paper's
    ratio 100 unless given. The drop's own constants are the paper's."""
    if not ratio > 0:
        raise ValueError(f"density ratio {ratio}: must be positive")
    rho_o = DENSITY[0] / ratio
    a_o = outer_sound_speed
    if a_o is None:
        a_o = float(np.sqrt(POLYTROPIC_INDEX[1] * DEFAULT_CONSTANTS.stiffness(0) / rho_o))
    if not a_o > 0:
        raise ValueError(f"outer sound speed {a_o}: must be positive")
    vr = VISCOSITY[0] / VISCOSITY[1] if viscosity_ratio is None else viscosity_ratio
    if not vr > 0:
        raise ValueError(f"viscosity ratio {vr}: must be positive")
    return Constants(density=(DENSITY[0], rho_o), sound_speed=(SOUND_SPEED[0], a_o),
                     gamma=POLYTROPIC_INDEX, viscosity=(VISCOSITY[0], VISCOSITY[0] / vr))


def initial_velocity(x, y, r):
    """Return (u_x, u_y) of eqs. (19)-(20) at offsets x, y from the drop centre, distance r > 0."""
    r = np.maximum(r, 1e-300)
    e = np.exp(-r / R0)
    ux = U0 * (x / R0) * (1.0 - y**2 / (R0 * r)) * e
    uy = -U0 * (y / R0) * (1.0 - x**2 / (R0 * r)) * e
    return ux, uy


def tait_density(p, phase, constants=DEFAULT_CONSTANTS):
    """Return the density of `phase` at pressure p (inverse of eq. (8))."""
    return timestep.tait_density(p, constants.density[phase], constants.sound_speed[phase], constants.gamma[phase],
                                 BACKGROUND_PRESSURE)


def initial_densities(sigma, dims, constants=DEFAULT_CONSTANTS, laplace_start=True):
    """Return [rho_d, rho_o]: the drop at its Laplace pressure p0 + (d-1) sigma / R (when
    laplace_start), the outer fluid at its reference density."""
    p_drop = BACKGROUND_PRESSURE + ((dims - 1) * sigma / RADIUS if laplace_start else 0.0)
    return [tait_density(p_drop, DROP_PHASE, constants), constants.density[OUTER_PHASE]]


def make(N, dims, hdx, kernel, sigma=1.0, calibrate=True, laplace_start=True, constants=DEFAULT_CONSTANTS,
         shape_amplitude=0.0):
    """Return the oscillating-drop `Particles`.

    sigma sets the drop's initial Laplace pressure (when laplace_start); calibrate divides
    the masses by the lattice kernel sum (see the module docstring); constants: the phases'
    (density ratio, sound speeds, viscosities; DEFAULT_CONSTANTS the paper's).
    shape_amplitude eps > 0 starts the drop at rest and deformed instead, r < R (1 + eps cos 2 phi)
    (phi the angle in the x-y plane): the n = 2 mode's shape with no flow in either fluid, where
    eqs. (19)-(20) set the drop moving inside a fluid at rest (a velocity jump at the interface
    that, at density ratios near 1, excites far more than the n = 2 mode)."""
    if not 0.0 <= shape_amplitude < 0.5:
        raise ValueError(f"shape_amplitude {shape_amplitude}: 0 (the paper's velocity start) up to 0.5")
    dx = BOX_SIZE / N
    pos = lattice_positions(N, dims, BOX_SIZE)
    rel = pos[:, :dims] - 0.5 * BOX_SIZE
    r = np.sqrt(np.sum(rel**2, axis=1))
    vel = np.zeros((len(pos), 3))
    if shape_amplitude > 0.0:
        cos2 = (rel[:, 0] ** 2 - rel[:, 1] ** 2) / np.maximum(np.sum(rel[:, :2] ** 2, axis=1), 1e-300)
        drop = r < RADIUS * (1.0 + shape_amplitude * cos2)
    else:
        drop = r < RADIUS
        ux, uy = initial_velocity(rel[:, 0], rel[:, 1], r)
        vel[drop, 0] = ux[drop]
        vel[drop, 1] = uy[drop]
    phase = np.where(drop, DROP_PHASE, OUTER_PHASE).astype(np.int32)
    rho = initial_densities(sigma, dims, constants, laplace_start)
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


def drop_measures(particles, rho):
    """Return (radius, mean density) of the drop of an IC: the radius of the circle (sphere)
    with the drop's share of the box, BoxSize**d sum_drop V / sum_all V with V = m / rho
    (rho: the phases' IC densities, [rho_d, rho_o]), and sum_drop m / sum_drop V.

    On the lattice V = dx**d / omega (omega the lattice kernel sum, 1.0016 at h/dx = 1.5), so
    the share is the particle count's and the radius area_radius's; the mean density is the one
    the kernel sum gives, rho_d (a mass per lattice area 0.16 % lower)."""
    d = particles.dims
    rho_p = np.asarray(rho, float)[particles.phase]
    V = particles.mass / rho_p
    drop = particles.phase == DROP_PHASE
    volume = particles.box_size**d * float(np.sum(V[drop]) / np.sum(V))
    radius = float(np.sqrt(volume / np.pi) if d == 2 else (3.0 * volume / (4.0 * np.pi)) ** (1.0 / 3.0))
    return radius, float(np.sum(particles.mass[drop]) / np.sum(V[drop]))
