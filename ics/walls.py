"""Wall particles for BOX_BND_PARTICLES builds (docs/walls.md): a 2D hexagonal lattice that fills the
periodic box, fluid inside a rectangle and wall particles around it.

Walls are lattice particles like the fluid's, marked by Particles.wall = 1 (PartType0/WallFlag). The
periodic box is kept: the wall layers on either side of a walled direction meet through the periodic
boundary, so the fluid never sees its own image and every wall particle has a full kernel support
(a wall band of 2 n_w rows between the fluid and its image, n_w rows at least one support H).
The wall surface lies half a row (column) spacing beyond the last fluid row (column), where the
no-slip velocity u_w is reached by the mirrored wall velocity 2 u_w - u~ (Adami et al. 2012).
"""

import math

import numpy as np

from .kernels import support_radius
from .lattice import kernel_sum
from .particles import Particles


def wall_layers(H, spacing):
    """Return the number of wall layers of `spacing` that span at least one support radius H."""
    return int(math.ceil(H / spacing - 1e-9))


def walled_hex_box(n_rows, n_wall_rows, height, hdx, kernel, n_fluid_cols=None, wall_x=False):
    """Return (pos, wall, geometry) of a hexagonal lattice with fluid rows between wall rows.

    n_rows: fluid rows across the walled y direction, spanning `height` (row spacing
    dy = height / n_rows); n_wall_rows: wall rows below and above the fluid (None: one support H,
    from hdx and kernel); wall_x: walls left and right too (a closed tank), with n_fluid_cols
    fluid columns (None: as many as keep the cells closest to equilateral). The box side is the row count times dy (a square periodic box); the number of
    columns makes the cells as close to equilateral as whole numbers allow.
    geometry: dict with box_size, dx (column spacing), dy, H, y_lo, y_hi (wall surfaces), and
    x_lo, x_hi for walls in x.
    """
    dy = height / n_rows
    dx_guess = dy * 2.0 / math.sqrt(3.0)
    H = support_radius(kernel, 2, hdx, math.sqrt(dx_guess * dy))
    nw = wall_layers(H, dy) if n_wall_rows is None else n_wall_rows
    nw_top = nw + (n_rows + 2 * nw) % 2  # an even row count keeps the hexagonal shift periodic
    rows = n_rows + nw + nw_top
    box = rows * dy
    if wall_x:
        nwx = wall_layers(H, dx_guess)
        if n_fluid_cols is None:  # the closest to equilateral cells
            n_fluid_cols = max(2, int(round(box / dx_guess)) - 2 * nwx)
        cols = n_fluid_cols + 2 * nwx
        dx = box / cols
        if abs(dx / dx_guess - 1.0) > 0.15:
            raise ValueError(f"walled_hex_box: {n_fluid_cols} fluid columns give cells {dx / dx_guess:.2f} times "
                             f"the equilateral width; choose about {round(box / dx_guess) - 2 * nwx}")
    else:
        cols = max(2, int(round(box / dx_guess)))
        dx = box / cols
    i, j = np.meshgrid(np.arange(cols), np.arange(rows), indexing="ij")
    pos = np.zeros((cols * rows, 3))
    pos[:, 0] = ((i + 0.5 * (j % 2) + 0.25) * dx).ravel()
    pos[:, 1] = ((j + 0.5) * dy).ravel()
    y_lo, y_hi = nw * dy, (nw + n_rows) * dy
    wall = (pos[:, 1] < y_lo) | (pos[:, 1] > y_hi)
    geom = {"box_size": box, "dx": dx, "dy": dy, "H": support_radius(kernel, 2, hdx, math.sqrt(dx * dy)),
            "y_lo": y_lo, "y_hi": y_hi, "wall_rows": nw}
    if wall_x:
        # the wall columns: whole columns of lattice sites, the shifted rows' sites included
        x_lo = nwx * dx + 0.25 * dx
        x_hi = x_lo + n_fluid_cols * dx
        wall |= (pos[:, 0] < x_lo) | (pos[:, 0] >= x_hi)
        geom.update(x_lo=x_lo, x_hi=x_hi, wall_cols=nwx)
    return pos, wall.astype(np.int32), geom


def lattice_particles(pos, wall, geom, rho, kernel, dims=2):
    """Return resting one-phase `Particles` on the lattice, masses calibrated so that m omega = rho.

    Every site of the lattice, wall or fluid, has the same kernel sum omega (the walls complete
    the fluid's support), so one sum serves all and the fluid starts exactly at rho.
    """
    n = len(pos)
    H = np.full(n, geom["H"])
    omega = kernel_sum(pos, 0, H[0], geom["box_size"], dims, kernel)
    return Particles(pos=pos, vel=np.zeros((n, 3)), mass=np.full(n, rho / omega), phase=np.zeros(n, dtype=np.int32),
                     H=H, box_size=float(geom["box_size"]), dims=dims, wall=wall)
