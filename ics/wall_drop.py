"""A drop resting on a wall at the neutral contact angle (2D, code units; BOX_BND_PARTICLES,
SURFACE_TENSION).

The channel of ics.poiseuille (walls below and above, periodic in x, N rows across the width L),
with a half disc of radius RADIUS of phase 0 sitting on the lower wall surface in phase 1 of the
same density. Walls mirror the fluid's colour (docs/walls.md), which makes 90 degrees the equilibrium
contact angle, so the half disc is the equilibrium shape: a drop of curvature 1/R and Laplace jump
sigma / R (2D).
"""

import numpy as np

from .walls import lattice_particles, walled_hex_box

WIDTH = 1.0
"""Channel width L, wall surface to wall surface (length)."""
RADIUS = 0.3
"""Radius R of the half disc (length)."""
RHO0 = 1.0
"""Density of both phases (mass / length**2)."""
DEFAULT_N = 32
"""Default particle rows across the channel."""


def make(N, dims, hdx, kernel):
    """Return the `Particles`: the half-disc drop (phase 0) on the lower wall in phase 1, at rest."""
    if dims != 2:
        raise ValueError("wall_drop: the scene is 2D (dims = 2)")
    pos, wall, geom = walled_hex_box(N, None, WIDTH, hdx, kernel)
    p = lattice_particles(pos, wall, geom, RHO0, kernel)
    centre = np.array([0.5 * geom["box_size"], geom["y_lo"]])
    r = np.hypot(pos[:, 0] - centre[0], pos[:, 1] - centre[1])
    p.phase[(wall == 0) & (r >= RADIUS)] = 1
    p.geometry = geom
    return p


def geometry(N, hdx, kernel):
    """Return the geometry dict of make(N, ...)."""
    return walled_hex_box(N, None, WIDTH, hdx, kernel)[2]
