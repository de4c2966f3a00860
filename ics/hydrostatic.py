"""Hydrostatic tank: liquid under gas at rest in a closed tank with gravity (2D, code units;
BOX_BND_PARTICLES, GRAVITY_UNIFORM).

The tank is FLUID_HEIGHT high inside its walls, the liquid LIQUID_DEPTH deep. Each phase follows
its Tait EOS p = p0 + B [(rho/rho0)^gamma - 1] (src/eos.h) and the exact hydrostatic balance
dp/dy = -rho(p) g, integrated from p = p0 at the top of the gas and continuous across the liquid
surface (`pressure`); the particles start in that state (masses m = rho(y) / omega). N is the
number of particle rows between the bottom and the top wall.
"""

import numpy as np

from .walls import lattice_particles, walled_hex_box

FLUID_HEIGHT = 1.0
"""Height of the fluid column, bottom wall surface to top wall surface (length)."""
LIQUID_DEPTH = 0.5
"""Depth of the liquid (length)."""
GRAVITY = 1.0
"""g, pointing down (-y) (length / time**2)."""
RHO = (1.0, 0.1)
"""Reference densities rho0 of liquid (phase 0) and gas (phase 1) (mass / length**2)."""
SOUND_SPEED = (10.0, 10.0)
"""Artificial sound speeds a of liquid and gas (length / time): 10 sqrt(g H)."""
GAMMA = (7.0, 1.0)
"""Polytropic exponents of liquid and gas."""
P0 = 1.0
"""Background pressure p0: the pressure at the top of the gas (pressure)."""
DEFAULT_N = 32
"""Default particle rows from the bottom to the top wall."""


def shifted(phase, p):
    """Return P = p - p0 + B = B (rho/rho0)^gamma of `phase` at pressure p."""
    B = RHO[phase] * SOUND_SPEED[phase] ** 2 / GAMMA[phase]
    return p - P0 + B


def density(phase, p):
    """Return rho(p) of the Tait EOS of `phase`."""
    B = RHO[phase] * SOUND_SPEED[phase] ** 2 / GAMMA[phase]
    return RHO[phase] * (shifted(phase, p) / B) ** (1.0 / GAMMA[phase])


def _column(phase, p_top, depth):
    """Pressure at `depth` below a point of pressure p_top in one phase: dP/dz = g rho0 (P/B)^(1/gamma)."""
    rho0, gamma = RHO[phase], GAMMA[phase]
    B = rho0 * SOUND_SPEED[phase] ** 2 / gamma
    P_top = shifted(phase, p_top)
    if gamma == 1.0:
        P = P_top * np.exp(GRAVITY * rho0 * depth / B)
    else:
        e = 1.0 - 1.0 / gamma
        P = (P_top**e + e * GRAVITY * rho0 * B ** (-1.0 / gamma) * depth) ** (1.0 / e)
    return P - B + P0


def pressure(h):
    """Return the exact hydrostatic pressure at height h above the bottom wall surface (array)."""
    h = np.asarray(h, dtype=float)
    p_surface = _column(1, P0, FLUID_HEIGHT - LIQUID_DEPTH)
    gas = _column(1, P0, np.clip(FLUID_HEIGHT - h, 0.0, None))
    liquid = _column(0, p_surface, np.clip(LIQUID_DEPTH - h, 0.0, None))
    return np.where(h >= LIQUID_DEPTH, gas, liquid)


def tank_geometry(N, hdx, kernel):
    """Return (pos, wall, geometry) of the tank's lattice."""
    return walled_hex_box(N, None, FLUID_HEIGHT, hdx, kernel, wall_x=True)


def make(N, dims, hdx, kernel):
    """Return the tank `Particles`: liquid rows under gas rows, in hydrostatic balance, at rest."""
    if dims != 2:
        raise ValueError("hydrostatic: the tank is 2D (dims = 2)")
    if int(round(N * LIQUID_DEPTH / FLUID_HEIGHT)) != N * LIQUID_DEPTH / FLUID_HEIGHT:
        raise ValueError(f"hydrostatic: N = {N} rows do not put the liquid surface between two rows; use an even N")
    pos, wall, geom = tank_geometry(N, hdx, kernel)
    p = lattice_particles(pos, wall, geom, 1.0, kernel)  # masses 1 / omega: then times rho(y)
    fluid = wall == 0
    h = pos[:, 1] - geom["y_lo"]
    p.phase[fluid & (h > LIQUID_DEPTH)] = 1
    rho = np.where(p.phase == 0, density(0, pressure(h)), density(1, pressure(h)))
    p.mass[fluid] *= rho[fluid]
    p.mass[~fluid] *= RHO[0]
    p.geometry = geom
    return p
