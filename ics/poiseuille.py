"""Body-force-driven plane Poiseuille flow from rest (2D, code units; BOX_BND_PARTICLES, GRAVITY_UNIFORM).

A channel of width L between two resting walls, periodic along x, driven by the body force g along
x. The fluid starts at rest; the velocity is (Morris, Fox & Zhu 1997, eq. 22)

    u(y, t) = g/(2 nu) y (L - y) - sum_{n odd} 4 g L^2 / (nu pi^3 n^3) sin(n pi y / L) exp(-n^2 pi^2 nu t / L^2),

with y from the lower wall surface; at steady state u_max = g L^2 / (8 nu) on the axis.
N is the number of particle rows across the channel.
"""

import numpy as np

from .walls import lattice_particles, walled_hex_box

WIDTH = 1.0
"""Channel width L (length)."""
RHO0 = 1.0
"""Density (mass / length**2)."""
NU = 0.1
"""Kinematic viscosity nu = mu / rho0 (length**2 / time)."""
U_MAX = 0.1
"""Steady centre-line speed g L^2 / (8 nu) (length / time)."""
DEFAULT_N = 32
"""Default particle rows across the channel."""


def body_force():
    """Return g (length / time**2) that drives the channel to U_MAX."""
    return 8.0 * NU * U_MAX / WIDTH**2


def velocity(y, t, g=None, nu=NU, L=WIDTH, terms=200):
    """Return the transient Poiseuille u(y, t) (y from the lower wall surface; 0 outside [0, L])."""
    g = body_force() if g is None else g
    y = np.asarray(y, dtype=float)
    u = g / (2.0 * nu) * y * (L - y)
    n = np.arange(1, 2 * terms, 2)[:, None]
    u = u - (4.0 * g * L**2 / (nu * np.pi**3 * n**3) * np.sin(n * np.pi * y / L)
             * np.exp(-(n**2) * np.pi**2 * nu * t / L**2)).sum(axis=0)
    return np.where((y >= 0) & (y <= L), u, 0.0)


def make(N, dims, hdx, kernel):
    """Return the channel `Particles`: N fluid rows at rest between wall rows of one support each."""
    if dims != 2:
        raise ValueError("poiseuille: the channel is 2D (dims = 2)")
    pos, wall, geom = walled_hex_box(N, None, WIDTH, hdx, kernel)
    p = lattice_particles(pos, wall, geom, RHO0, kernel)
    p.geometry = geom
    return p


def channel_geometry(N, hdx, kernel):
    """Return the geometry dict of make(N, ...) (box_size, y_lo, y_hi, ...)."""
    return walled_hex_box(N, None, WIDTH, hdx, kernel)[2]
