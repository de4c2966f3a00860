"""The dam break's constants (the experiment's points, the fluids, the tank) and its IC
(benchmarks.scenes.dam_break: the scene, its reference and its choices)."""

import math

import numpy as np

from ics.gizmo_hdf5 import SI_UNITS
from ics.kernels import support_radius
from ics.walls import lattice_particles, wall_layers, walled_hex_box

from ... import timestep

# ---- the experiment --------------------------------------------------------------------------
A = 0.05715
"""Column width a (m): 2.25 in, Martin & Moyce's n^2 = 2 case (height 2a)."""
GRAVITY = 9.81
"""g (m/s^2), pointing down (-y)."""
FRONT_T = (0.41, 0.84, 1.19, 1.43, 1.63, 1.83, 1.98, 2.20, 2.32, 2.51, 2.65, 2.83, 2.98, 3.11, 3.33)
"""Martin & Moyce Table 2, n^2 = 2: dimensionless time T = t sqrt(2 g / a) of the front points."""
FRONT_Z = (1.11, 1.22, 1.44, 1.67, 1.89, 2.11, 2.33, 2.56, 2.78, 3.00, 3.22, 3.44, 3.67, 3.89, 4.11)
"""Surge front Z = x_front / a at FRONT_T (x from the wall behind the column)."""
HEIGHT_TAU = (0.56, 0.77, 0.93, 1.08, 1.28, 1.46, 1.66, 1.84, 2.00, 2.21, 2.45, 2.70, 3.06, 3.44, 4.20, 5.25,
              7.40)
"""Martin & Moyce Table 6, n^2 = 2: dimensionless time tau = t sqrt(g / a) of the height points."""
HEIGHT_H = (0.94, 0.89, 0.83, 0.78, 0.72, 0.67, 0.61, 0.56, 0.50, 0.44, 0.39, 0.33, 0.28, 0.22, 0.17, 0.11, 0.06)
"""Residual column height at the wall H = height / (2 a) at HEIGHT_TAU."""
FRONT_T_MAX = 3.0
"""front_position_error covers the front points with T <= FRONT_T_MAX (the issue's range)."""
HEIGHT_TAU_MAX = 3.1
"""height_error covers the height points with tau <= HEIGHT_TAU_MAX (to 3.06)."""

# ---- the fluids (SI) -------------------------------------------------------------------------
WATER, AIR = 0, 1
"""CompositionType of water and air."""
RHO = (1000.0, 1.2)
"""Reference densities rho0 (kg/m^3): density ratio 833."""
SOUND_SPEED = (20.0, 60.0)
"""Artificial sound speeds (m/s): water 13 sqrt(2 g 2a); the air's stiffness above the column's head."""
GAMMA = (7.0, 1.4)
"""Tait exponents of water and air."""
MU = (1.0e-3, 1.8e-5)
"""Dynamic viscosities (Pa s) of water and air at 20 C."""
SIGMA = 0.0728
"""Water-air surface tension (N/m)."""
P0 = RHO[AIR] * SOUND_SPEED[AIR] ** 2 / GAMMA[AIR]
"""Background pressure (Pa): the air's Tait stiffness B, so that the air's pressure is p0 (rho/rho0)^1.4."""

# ---- the tank --------------------------------------------------------------------------------
BOX_OVER_A = 3
"""Box side over 2a: the box is 6a square (tank length 6a less the two wall bands, >= 5a)."""
DEFAULT_N = 20
"""Default particles across the column width a."""
T_END = 3.5
"""Default end time in T = t sqrt(2 g / a)."""
SNAPSHOT_DT = 0.1
"""Snapshot interval in T."""
PROBE_Y = 0.25
"""Height of the wall pressure probe above the floor, in a: on the wall behind the column, where
the water stays longest (the front does not reach the far wall by T = 3.5)."""
PROBE_RADIUS = 2.0
"""The probe's reach in column spacings dx = a / N: the fluid particles within it enter its fit."""
UNITS = SI_UNITS
"""Metres, kilograms, seconds."""
COURANT = 0.25
"""Acoustic Courant factor."""
MIN_STEP_FRACTION = 1e-2
"""MinSizeTimestep as a fraction of the acoustic step at rest: a run whose step collapses stops."""


def time_scale():
    """Return sqrt(a / (2 g)) (s): t = T time_scale()."""
    return math.sqrt(A / (2.0 * GRAVITY))


DEFAULT_TMAX = T_END * time_scale()
"""Default end time (s): T = 3.5."""


# ---- initial conditions ------------------------------------------------------------------------
def water_rows(N):
    """Return the (even) number of lattice rows in the column's height 2a: close to equilateral cells."""
    return 2 * int(round(2.0 * N / math.sqrt(3.0)))


def geometry(N, hdx, kernel):
    """Return (pos, wall, geom) of the tank: a hexagonal lattice of column spacing a / N and row
    spacing 2a / water_rows(N), in a square box of side 6a; geom adds a, N and the water's rows."""
    n_w = water_rows(N)
    dy = 2.0 * A / n_w
    rows = BOX_OVER_A * n_w
    dx_guess = dy * 2.0 / math.sqrt(3.0)
    H = support_radius(kernel, 2, hdx, math.sqrt(dx_guess * dy))  # as walled_hex_box computes it
    nw, nwx = wall_layers(H, dy), wall_layers(H, dx_guess)
    cols = 2 * BOX_OVER_A * N
    pos, wall, geom = walled_hex_box(rows - 2 * nw, nw, (rows - 2 * nw) * dy, hdx, kernel,
                                     n_fluid_cols=cols - 2 * nwx, wall_x=True)
    assert abs(geom["dx"] * N / A - 1.0) < 1e-12 and abs(geom["box_size"] / (2 * BOX_OVER_A * A) - 1.0) < 1e-12
    geom.update(a=A, N=N, water_rows=n_w)
    return pos, wall, geom


def tait_column(phase, p_top, depth):
    """Return the pressure at `depth` (m, array) below a point of pressure p_top in one phase, exact
    for the Tait EOS (benchmarks.timestep.tait_column)."""
    return timestep.tait_column(p_top, depth, RHO[phase], SOUND_SPEED[phase], GAMMA[phase], P0, GRAVITY)


def tait_density(phase, p):
    """Return rho(p) of the phase's Tait EOS."""
    return timestep.tait_density(np.asarray(p, float), RHO[phase], SOUND_SPEED[phase], GAMMA[phase], P0)


def make(N, dims, hdx, kernel):
    """Return the tank `Particles`: the water column (phase 0) at the left wall, air (phase 1)
    elsewhere, at rest in hydrostatic balance (p = p0 at the tank's top)."""
    if dims != 2:
        raise ValueError("dam_break: the scene is 2D (dims = 2)")
    pos, wall, geom = geometry(N, hdx, kernel)
    p = lattice_particles(pos, wall, geom, 1.0, kernel)  # masses 1 / omega, then times rho
    fluid = wall == 0
    x = pos[:, 0] - geom["x_lo"]
    h = pos[:, 1] - geom["y_lo"]
    water = fluid & (x < A - 0.1 * geom["dx"]) & (h < 2.0 * A - 0.1 * geom["dy"])  # sites, not round-off
    p.phase[fluid & ~water] = AIR
    depth_air = geom["y_hi"] - pos[:, 1]
    p_air = tait_column(AIR, P0, np.clip(depth_air, 0.0, None))
    p_surface = tait_column(AIR, P0, geom["y_hi"] - geom["y_lo"] - 2.0 * A)
    p_water = tait_column(WATER, p_surface, np.clip(2.0 * A - h, 0.0, None))
    rho = np.where(water, tait_density(WATER, p_water), tait_density(AIR, p_air))
    p.mass[fluid] *= rho[fluid]
    p.mass[~fluid] *= RHO[WATER]
    p.units = UNITS
    p.geometry = geom
    return p
