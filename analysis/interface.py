"""A drop's shape in a snapshot: the drop is the particles of one phase (CompositionType
DROP_PHASE) inside another, in a periodic box; its centre, the interface radius per direction,
the roundness, the pressure jump across the interface and its equal-area (volume) radius.
Lengths, pressures and speeds in the snapshot's units."""

import numpy as np

DROP_PHASE = 0
"""CompositionType of the drop."""
PRESSURE_MARGIN = 1.5
"""The pressure jump compares particles more than this many kernel supports H inside
and outside the interface, beyond the colour-gradient band and the pressure's smoothing."""


def drop_frame(snap, dims):
    """Return (x, r): positions relative to the drop's centre of mass (minimum image) and |x|.

    x is (N, dims); the centre is found from the drop phase about the box centre, so a
    drop that sits anywhere in the periodic box away from the box faces is handled.
    """
    box = snap["box_size"]
    pos = snap["Coordinates"][:, :dims]
    drop = snap["CompositionType"] == DROP_PHASE
    m = snap["Masses"]
    # a first centre from the circular mean of the drop (periodic-safe), then the mass centre
    angle = 2.0 * np.pi * pos[drop] / box
    c0 = np.mod(np.arctan2(np.sin(angle).mean(0), np.cos(angle).mean(0)) * box / (2.0 * np.pi), box)
    rel = pos - c0
    rel -= box * np.round(rel / box)
    centre = c0 + np.sum(m[drop, None] * rel[drop], axis=0) / np.sum(m[drop])
    x = pos - centre
    x -= box * np.round(x / box)
    return x, np.sqrt(np.sum(x**2, axis=1))


def angular_bins(x, dims, nbins):
    """Return the bin index of each direction x (N, dims): nbins angles in 2D, about nbins equal-area cells in 3D."""
    if dims == 2:
        theta = np.arctan2(x[:, 1], x[:, 0])
        return np.minimum(((theta + np.pi) / (2.0 * np.pi) * nbins).astype(int), nbins - 1)
    n_mu = max(int(round(np.sqrt(nbins / 2.0))), 1)
    n_phi = 2 * n_mu
    r = np.maximum(np.sqrt(np.sum(x**2, axis=1)), 1e-300)
    mu = np.clip(x[:, 2] / r, -1.0, 1.0)
    phi = np.arctan2(x[:, 1], x[:, 0])
    i_mu = np.minimum(((mu + 1.0) / 2.0 * n_mu).astype(int), n_mu - 1)
    i_phi = np.minimum(((phi + np.pi) / (2.0 * np.pi) * n_phi).astype(int), n_phi - 1)
    return i_mu * n_phi + i_phi


def interface_radii(snap, dims, nbins=None):
    """Return the interface radius in each angular bin: midway between the outermost drop
    particle and the innermost outside particle of the bin (length). Bins without both are dropped."""
    x, r = drop_frame(snap, dims)
    drop = snap["CompositionType"] == DROP_PHASE
    if nbins is None:  # about two particle spacings of interface per bin
        volumes = snap["Masses"] / snap["Density"]
        dx = float(np.mean(volumes)) ** (1.0 / dims)
        unit = np.pi if dims == 2 else 4.0 * np.pi / 3.0
        r_eq = (np.sum(volumes[drop]) / unit) ** (1.0 / dims)
        nbins = max(8, int(np.pi * r_eq / dx)) if dims == 2 else max(16, int(np.pi * r_eq**2 / dx**2))
    bins = angular_bins(x, dims, nbins)
    nb = int(bins.max()) + 1
    r_in = np.full(nb, -np.inf)
    r_out = np.full(nb, np.inf)
    np.maximum.at(r_in, bins[drop], r[drop])
    np.minimum.at(r_out, bins[~drop], r[~drop])
    ok = np.isfinite(r_in) & np.isfinite(r_out)
    return 0.5 * (r_in[ok] + r_out[ok])


def radius_spread(snap, dims):
    """Return std/mean of the interface radii (0 for a circle or sphere)."""
    radii = interface_radii(snap, dims)
    return float(np.std(radii) / np.mean(radii))


def pressure_jump(snap, dims, radius, margin=PRESSURE_MARGIN, min_inside=8):
    """Return (p_in - p_out, n_in, n_out, margin_used): mean pressures of drop particles with
    r < R - margin H and of outside particles with r > R + margin H (H the median kernel support).

    Where fewer than `min_inside` drop particles lie that deep (coarse runs), the margin is
    lowered in steps of 0.25 H down to 0.5 H, and the margin used is returned."""
    x, r = drop_frame(snap, dims)
    drop = snap["CompositionType"] == DROP_PHASE
    H = float(np.median(snap["SmoothingLength"]))
    p = snap["Pressure"]
    for m in np.arange(margin, 0.49, -0.25):
        inner = drop & (r < radius - m * H)
        outer = ~drop & (r > radius + m * H)
        if inner.sum() >= min_inside and outer.any():
            return float(p[inner].mean() - p[outer].mean()), int(inner.sum()), int(outer.sum()), float(m)
    raise ValueError(f"fewer than {min_inside} drop particles more than 0.5 H = {0.5 * H:.4g} inside the "
                     f"interface (R = {radius:.4g}): raise the resolution")


def max_speed(snap, dims):
    """Return the largest particle speed |u| (length/time)."""
    return float(np.max(np.sqrt(np.sum(snap["Velocities"][:, :dims] ** 2, axis=1))))


def equal_area_radius_of(snap, dims):
    """Return the radius of the circle (sphere) with the drop's share of the box (length).

    The drop's area (volume) is BoxSize**d sum_drop V / sum_all V, V = m / rho: the fraction of
    the box that its particles fill, which on the initial lattice is its particle count over
    all (l**d when l/dx is whole), free of the kernel sum's lattice error in V itself."""
    drop = snap["CompositionType"] == DROP_PHASE
    V = snap["Masses"] / snap["Density"]
    volume = float(snap["box_size"] ** dims * np.sum(V[drop]) / np.sum(V))
    return float(np.sqrt(volume / np.pi) if dims == 2 else (3.0 * volume / (4.0 * np.pi)) ** (1.0 / 3.0))
