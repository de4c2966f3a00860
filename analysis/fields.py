"""Fields from particles, for any scene: the kernel-smoothed (Shepard) average of a particle
quantity, the gridded volume fraction of one phase, and the length (2D) or area (3D) of that
fraction's 0.5 level (marching squares; the co-area integral of |grad f|). Periodic boxes;
lengths in the snapshot's units."""

import numpy as np

from ics.kernels import kernel_value

from .fragments import pairs_within

WENDLAND_C4 = 7
"""KERNEL_FUNCTION of the smoothing and the gridding unless a caller picks another."""
SCATTER_CHUNK = 4_000_000
"""Particle-node contributions gridded at once."""


def smoothed_at_particles(pos, values, volume, box_size, H, dims, kernel=WENDLAND_C4):
    """Return sum_j V_j W_ij f_j / sum_j V_j W_ij at every particle (self included).

    pos: (n, dims); values: (n,) or (n, k) f, every column smoothed with one pair search;
    volume: (n,) V; H: kernel support radius (length); kernel: KERNEL_FUNCTION number."""
    i, j, d = pairs_within(pos, box_size, H)
    w = kernel_value(kernel, dims, np.sqrt(np.einsum("ij,ij->i", d, d)), H)
    w0 = float(kernel_value(kernel, dims, 0.0, H))
    n = len(pos)
    den = volume * w0 + np.bincount(i, weights=volume[j] * w, minlength=n) \
        + np.bincount(j, weights=volume[i] * w, minlength=n)
    columns = values.reshape(n, -1)
    out = np.empty(columns.shape)
    for c in range(columns.shape[1]):
        f = columns[:, c]
        num = volume * w0 * f
        num += np.bincount(i, weights=volume[j] * w * f[j], minlength=n)
        num += np.bincount(j, weights=volume[i] * w * f[i], minlength=n)
        out[:, c] = num / den
    return out.reshape(values.shape)


def liquid_fraction_grid(pos, is_liquid, volume, box_size, nodes, H, dims, kernel=WENDLAND_C4):
    """Return the periodic grid (nodes**dims) of f = sum V_j c_j W / sum V_j W, c = 1 for liquid.

    Node k sits at (k + 0.5) box_size / nodes along each axis; W is the kernel `kernel` (KERNEL_FUNCTION
    number, Wendland C4 by default) with support H; is_liquid: 1 for the phase counted, 0 else."""
    g = box_size / nodes
    reach = int(np.ceil(H / g)) + 1
    axis = np.arange(-reach, reach + 1)
    stencil = np.stack(np.meshgrid(*([axis] * dims), indexing="ij"), -1).reshape(-1, dims)
    # a particle lies within half a node spacing per axis of its base node: keep the offsets
    # that can reach within H of it
    stencil = stencil[np.sqrt(np.sum(stencil**2, axis=1)) <= H / g + 0.5 * np.sqrt(dims)]
    base = np.round(pos / g - 0.5).astype(np.int64)
    strides = nodes ** np.arange(dims)
    num = np.zeros(nodes**dims)
    den = np.zeros(nodes**dims)
    chunk = max(1, SCATTER_CHUNK // len(stencil))
    for start in range(0, len(pos), chunk):
        sl = slice(start, start + chunk)
        node = base[sl, None, :] + stencil[None, :, :]
        d = (node + 0.5) * g - pos[sl, None, :]
        d -= box_size * np.round(d / box_size)
        w = kernel_value(kernel, dims, np.sqrt(np.sum(d * d, axis=2)), H) * volume[sl, None]
        flat = (np.mod(node, nodes) @ strides).ravel()
        den += np.bincount(flat, weights=w.ravel(), minlength=nodes**dims)
        num += np.bincount(flat, weights=(w * is_liquid[sl, None]).ravel(), minlength=nodes**dims)
    f = np.where(den > 0, num / np.where(den > 0, den, 1.0), 0.0)
    return f.reshape((nodes,) * dims, order="F")


def contour_length(f, spacing, level=0.5):
    """Return the length of the `level` contour of the periodic 2D grid f (marching squares).

    f[i, j] is the value at node (i, j), spacing the node distance (length). In each grid
    square the contour crosses an edge where the corner values straddle `level`, at the
    linear-interpolation point; two crossings make one segment, four (a saddle) make two,
    paired by the value at the square's centre."""
    a00 = f - level
    a10 = np.roll(f, -1, axis=0) - level
    a01 = np.roll(f, -1, axis=1) - level
    a11 = np.roll(np.roll(f, -1, axis=0), -1, axis=1) - level

    def cross(a, b):
        """Crossing fraction t along an edge from corner a to b, and whether it crosses."""
        hit = (a < 0) != (b < 0)
        t = np.where(hit, a / np.where(hit, a - b, 1.0), 0.0)
        return hit, t

    hb, tb = cross(a00, a10)  # bottom edge, point (tb, 0)
    hr, tr = cross(a10, a11)  # right edge, point (1, tr)
    ht, tt = cross(a01, a11)  # top edge, point (tt, 1)
    hl, tl = cross(a00, a01)  # left edge, point (0, tl)
    zeros, ones = np.zeros_like(f), np.ones_like(f)
    px = np.stack([tb, ones, tt, zeros])
    py = np.stack([zeros, tr, ones, tl])
    hits = np.stack([hb, hr, ht, hl])
    count = hits.sum(axis=0)

    def seg(e1, e2):
        """Length of the segment between the crossing points on edges e1 and e2 (grid units)."""
        return np.hypot(px[e1] - px[e2], py[e1] - py[e2])

    two = count == 2
    order = np.argsort(~hits, axis=0, kind="stable")[:2]  # the two crossed edges first
    p1x = np.take_along_axis(px, order[:1], 0)[0]
    p1y = np.take_along_axis(py, order[:1], 0)[0]
    p2x = np.take_along_axis(px, order[1:2], 0)[0]
    p2y = np.take_along_axis(py, order[1:2], 0)[0]
    length = np.sum(np.hypot(p1x - p2x, p1y - p2y)[two])
    four = count == 4
    if np.any(four):
        centre = 0.25 * (a00 + a10 + a01 + a11)
        joined = (centre < 0) == (a00 < 0)  # a00 and a11 connect through the centre
        cut_10_01 = seg(0, 1) + seg(3, 2)   # segments cutting off corners a10 and a01
        cut_00_11 = seg(0, 3) + seg(1, 2)   # segments cutting off corners a00 and a11
        length += np.sum(np.where(joined, cut_10_01, cut_00_11)[four])
    return float(length * spacing)


def coarea_measure(f, spacing):
    """Return sum |grad f| dV over a periodic grid (central differences): the area (3D) or
    length (2D) of the layer in which f changes by one (co-area formula)."""
    grad2 = np.zeros_like(f)
    for axis in range(f.ndim):
        df = (np.roll(f, -1, axis=axis) - np.roll(f, 1, axis=axis)) / (2.0 * spacing)
        grad2 += df * df
    return float(np.sum(np.sqrt(grad2)) * spacing**f.ndim)
