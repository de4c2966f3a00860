"""Kelvin-Helmholtz liquid jet (paper IV, eqs. (22)-(27)), SI units.

A liquid jet of diameter d_l = 2 mm (phase 0) lies along x through the centre of a
periodic box of side L = 4 mm filled with gas (phase 1), on a Cartesian lattice of N
particles per side (the paper's N**d). The radial coordinate is r = |y - L/2| in 2D and
r = sqrt((y - L/2)**2 + (z - L/2)**2) in 3D (the paper writes r = |y| with the jet axis
at y = 0; here the jet sits at the box centre). Velocity, eqs. (22)-(24):
    u_x(r) = U_bulk(r) + u_lam(r)  for r < d_l/2,   U_bulk(r)  for r >= d_l/2,
    U_bulk(r) = (U_g + U_frame) tanh((r - d_l/2) / alpha),
    u_lam(r)  = 2 U_l (1 - 4 r**2 / d_l**2),
with U_frame = -U_g/2, so the gas moves at +U_g/2 and the liquid at about -U_g/2 in the
frame of the box. The perturbation is a transverse velocity u_y, eq. (25) in 2D,
    u_y(x, r) = sum_k A sin(2 pi x / lambda_k) exp(-(2 pi / lambda_k) |r - d_l/2|),
and eq. (26) in 3D, implemented exactly as printed:
    u_y(x, r, phi) = [sum_k sin(2 pi phi / lambda_k)] * [sum_k A sin(2 pi x / lambda_k) exp(...)],
phi = atan2(z - L/2, y - L/2) in radians and lambda_k in metres (the printed argument
2 pi phi / lambda_k is not dimensionless, so in SI it oscillates ~1e3 times per radian,
an effectively random azimuthal pattern on the lattice); `perturbation_3d="arc"` replaces
phi by the arc length (d_l/2) phi on the jet surface, a dimensionally consistent reading.
A = 0.01 U_g, lambda_k = 2**k L/4 for k = 0, 1, 2 (eq. (27)); u_z = 0.

Masses: m = rho0 dx**d / (omega dx**d), omega the kernel sum of the infinite lattice at
the reference h/dx = CALIBRATION_HDX (ics.lattice.lattice_kernel_sum), so the
number-density estimate gives each phase its rho0 (p = p0) on the lattice at h/dx = 1.5;
the masses do not depend on the run's h/dx, so ICs at other h/dx differ only in
SmoothingLength. In 3D the liquid starts at the density of its Laplace pressure
p0 + sigma / (d_l/2) (inverse Tait EOS); the flat 2D sheet has no Laplace jump.
"""

import numpy as np

from ics.gizmo_hdf5 import SI_UNITS
from ics.kernels import support_radius
from ics.lattice import lattice_kernel_sum, lattice_positions
from benchmarks import timestep
from ics.particles import Particles

UNITS = SI_UNITS
"""The scene's unit system: metres, kilograms, seconds."""
BOX_SIZE = 4e-3
"""Box side L (m)."""
JET_DIAMETER = 2e-3
"""Jet diameter d_l (m)."""
LIQUID_PHASE, GAS_PHASE = 0, 1
"""CompositionType of the liquid and of the gas."""
DENSITY = (1233.0, 13.25)
"""Reference densities rho0 of liquid and gas (kg/m^3)."""
VISCOSITY = (0.2, 18.61e-6)
"""Dynamic viscosities mu of liquid and gas (Pa s)."""
SOUND_SPEED = (150.0, 1450.9)
"""Artificial sound speeds a of liquid and gas (m/s)."""
POLYTROPIC_INDEX = (7.0, 1.0)
"""Tait exponents gamma of liquid and gas."""
BACKGROUND_PRESSURE = 275e3
"""p0 of the Tait EOS (Pa)."""
SIGMA = 0.0636
"""Surface tension coefficient (N/m)."""
U_GAS = 58.0
"""Mean gas velocity U_g (m/s)."""
U_LIQUID = 0.55
"""Liquid jet velocity U_l (m/s)."""
U_FRAME = -0.5 * U_GAS
"""Frame velocity U_frame (m/s), added to lower the Mach number."""
ALPHA = 5e-5
"""Thickness alpha of the tanh shear layer (m)."""
AMPLITUDE = 0.01 * U_GAS
"""Perturbation amplitude A (m/s)."""
WAVELENGTHS = tuple(2**k * BOX_SIZE / 4.0 for k in range(3))
"""Perturbation wavelengths lambda_k = 2**k L/4, k = 0, 1, 2 (m)."""
CALIBRATION_HDX = 1.5
"""h/dx of the lattice kernel sum the masses are calibrated with (the paper's h_1)."""
DEFAULT_N = 100
"""Default particles per side."""
OUTPUT_TIMES = (0.3e-3, 0.6e-3, 1.0e-3, 2.0e-3)
"""The paper's output times (s)."""
PERTURBATIONS_3D = ("printed", "arc")
"""Readings of eq. (26): phi in radians as printed, or the arc length (d_l/2) phi."""


def radial_coordinate(pos, dims):
    """Return r, the distance from the jet axis (the line y = z = L/2; in 2D y = L/2) (m)."""
    c = 0.5 * BOX_SIZE
    if dims == 2:
        return np.abs(pos[:, 1] - c)
    return np.hypot(pos[:, 1] - c, pos[:, 2] - c)


def azimuth(pos):
    """Return phi = atan2(z - L/2, y - L/2), the angle about the jet axis (radians, (-pi, pi])."""
    c = 0.5 * BOX_SIZE
    return np.arctan2(pos[:, 2] - c, pos[:, 1] - c)


def bulk_velocity(r):
    """U_bulk(r) of eq. (23) (m/s)."""
    return (U_GAS + U_FRAME) * np.tanh((np.asarray(r) - 0.5 * JET_DIAMETER) / ALPHA)


def laminar_velocity(r):
    """u_lam(r) of eq. (24) (m/s)."""
    return 2.0 * U_LIQUID * (1.0 - 4.0 * np.asarray(r) ** 2 / JET_DIAMETER**2)


def axial_velocity(r):
    """u_x(r) of eq. (22): U_bulk + u_lam inside the jet, U_bulk outside (m/s)."""
    r = np.asarray(r, dtype=float)
    inside = r < 0.5 * JET_DIAMETER
    return bulk_velocity(r) + np.where(inside, laminar_velocity(r), 0.0)


def wave_sum(x, r):
    """sum_k A sin(2 pi x / lambda_k) exp(-(2 pi / lambda_k) |r - d_l/2|), eq. (25) (m/s)."""
    x, r = np.asarray(x, dtype=float), np.asarray(r, dtype=float)
    total = np.zeros(np.broadcast(x, r).shape)
    for lam in WAVELENGTHS:
        k = 2.0 * np.pi / lam
        total += AMPLITUDE * np.sin(k * x) * np.exp(-k * np.abs(r - 0.5 * JET_DIAMETER))
    return total


def perturbation_2d(x, r):
    """u_y of eq. (25) (m/s)."""
    return wave_sum(x, r)


def azimuthal_factor(phi, reading="printed"):
    """sum_k sin(2 pi s / lambda_k), the first factor of eq. (26).

    reading "printed": s = phi (radians, with lambda_k in metres, as the paper prints it);
    "arc": s = (d_l/2) phi, the arc length along the jet surface (m)."""
    if reading not in PERTURBATIONS_3D:
        raise ValueError(f"unknown reading {reading!r} of eq. (26); known: {', '.join(PERTURBATIONS_3D)}")
    s = np.asarray(phi, dtype=float) * (0.5 * JET_DIAMETER if reading == "arc" else 1.0)
    return sum(np.sin(2.0 * np.pi * s / lam) for lam in WAVELENGTHS)


def perturbation_3d(x, r, phi, reading="printed"):
    """u_y of eq. (26) (m/s): azimuthal factor times the sum of eq. (25)."""
    return azimuthal_factor(phi, reading) * wave_sum(x, r)


def tait_density(p, phase):
    """Return the density of `phase` at pressure p (inverse of eq. (8)) (kg/m^3)."""
    return timestep.tait_density(p, DENSITY[phase], SOUND_SPEED[phase], POLYTROPIC_INDEX[phase], BACKGROUND_PRESSURE)


def phase_densities(dims, sigma=SIGMA):
    """Return (rho_liquid, rho_gas) at the start: the liquid at p0 + (d - 2) sigma / (d_l/2)."""
    laplace = (dims - 2) * sigma / (0.5 * JET_DIAMETER)
    return tait_density(BACKGROUND_PRESSURE + laplace, LIQUID_PHASE), DENSITY[GAS_PHASE]


def make(N, dims, hdx, kernel, sigma=SIGMA, perturbation_3d_reading="printed"):
    """Return the kh_jet `Particles` on the N**dims lattice, H = gamma_K hdx dx.

    sigma only sets the 3D jet's initial Laplace pressure; perturbation_3d_reading picks
    the reading of eq. (26) (PERTURBATIONS_3D)."""
    dx = BOX_SIZE / N
    pos = lattice_positions(N, dims, BOX_SIZE)
    r = radial_coordinate(pos, dims)
    phase = np.where(r < 0.5 * JET_DIAMETER, LIQUID_PHASE, GAS_PHASE).astype(np.int32)
    vel = np.zeros_like(pos)
    vel[:, 0] = axial_velocity(r)
    if dims == 2:
        vel[:, 1] = perturbation_2d(pos[:, 0], r)
    else:
        vel[:, 1] = perturbation_3d(pos[:, 0], r, azimuth(pos), perturbation_3d_reading)
    rho = np.array(phase_densities(dims, sigma))
    mass = rho[phase] * dx**dims / lattice_kernel_sum(dims, CALIBRATION_HDX, kernel)
    return Particles(
        pos=pos,
        vel=vel,
        mass=mass,
        phase=phase,
        H=np.full(len(pos), support_radius(kernel, dims, hdx, dx)),
        box_size=BOX_SIZE,
        dims=dims,
        units=UNITS,
    )


def liquid_fraction_exact(dims):
    """Return the liquid's share of the box, pi d_l**2 / (4 L**2) in 3D, d_l / L in 2D."""
    return JET_DIAMETER / BOX_SIZE if dims == 2 else np.pi * JET_DIAMETER**2 / (4.0 * BOX_SIZE**2)
