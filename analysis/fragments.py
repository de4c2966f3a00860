"""Friends-of-friends clusters of particles in a periodic box, and the pair search it uses.

Two particles are friends when they are closer than the linking length b; a cluster is a
connected set of friends. On liquid particles this counts the fragments of a jet: with
b = 1.5 dx on a lattice of spacing dx, particles that touch along an edge or a diagonal
link, and a gap of one gas particle (2 dx) separates.

Command line: python -m analysis.fragments SNAPSHOT [--phase 0] [--link 1.5] [--min-size 10]
(prints JSON: count, sizes above min_size, solitary particles).
"""

import argparse
import json
import sys

import numpy as np

LINK_DX = 1.5
"""Default linking length in units of the mean particle spacing."""
MIN_DISPLAY_SIZE = 10
"""Clusters with fewer particles are left out of displays (as the paper does)."""
CHUNK_PAIRS = 4_000_000
"""Candidate pairs tested at once (bounds the pair search's memory)."""


def _cell_grid(pos, box_size, side):
    """Return (cells per side, integer cell coordinates (n, d)) for cells of side >= `side`."""
    ncell = max(1, int(np.floor(box_size / side)))
    coords = np.floor(np.mod(pos, box_size) / (box_size / ncell)).astype(np.int64)
    return ncell, np.minimum(coords, ncell - 1)


def _cell_offsets(dims, reach, cell, radius):
    """Return the cell offsets in [-reach, reach]^dims whose cells can hold a point within
    `radius` of a point in the centre cell (cells of side `cell`)."""
    axis = np.arange(-reach, reach + 1)
    offsets = np.stack(np.meshgrid(*([axis] * dims), indexing="ij"), -1).reshape(-1, dims)
    gap = np.maximum(np.abs(offsets) - 1, 0) * cell
    return offsets[np.sum(gap * gap, axis=1) < radius * radius]


def pairs_within(pos, box_size, radius, periodic=True):
    """Return (i, j, d) for all pairs i < j with |x_i - x_j| < radius (minimum image if periodic).

    pos: (n, dims) positions in [0, box_size); d: (m, dims) separations x_j - x_i.
    A cell list of side >= radius/2 (>= radius in boxes under 5 such cells across); each
    particle's candidates are the particles of the cells around its own that can hold a
    point within radius, tested in chunks of CHUNK_PAIRS candidates."""
    pos = np.asarray(pos, dtype=float)
    n, dims = pos.shape
    empty = (np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros((0, dims)))
    if n < 2:
        return empty
    reach = 2 if box_size / (0.5 * radius) >= 5 else 1
    ncell, coords = _cell_grid(pos, box_size, radius / reach)
    if ncell < 3:  # too few cells for distinct neighbours: test all pairs
        i, j = np.triu_indices(n, 1)
        d = pos[j] - pos[i]
        if periodic:
            d -= box_size * np.round(d / box_size)
        keep = np.einsum("ij,ij->i", d, d) < radius * radius
        return i[keep], j[keep], d[keep]
    strides = ncell ** np.arange(dims)
    cell_id = coords @ strides
    order = np.argsort(cell_id, kind="stable")
    counts = np.bincount(cell_id, minlength=ncell**dims)
    starts = np.concatenate(([0], np.cumsum(counts)[:-1]))
    offsets = _cell_offsets(dims, reach, box_size / ncell, radius)
    out_i, out_j, out_d = [], [], []
    for off in offsets:
        neighbour = coords + off
        if periodic:
            neighbour %= ncell
            valid = np.ones(n, bool)
        else:
            valid = np.all((neighbour >= 0) & (neighbour < ncell), axis=1)
            neighbour = np.clip(neighbour, 0, ncell - 1)
        nb_id = neighbour @ strides
        cnt = np.where(valid, counts[nb_id], 0)
        cum = np.cumsum(cnt)
        begin = 0
        while begin < n:  # chunks of particles with at most CHUNK_PAIRS candidates
            base = cum[begin - 1] if begin else 0
            end = int(np.searchsorted(cum, base + CHUNK_PAIRS, side="right"))
            end = min(max(end, begin + 1), n)
            idx = np.arange(begin, end)
            c = cnt[idx]
            ii = np.repeat(idx, c)
            first = np.repeat(starts[nb_id[idx]], c)
            within = np.arange(len(ii)) - np.repeat(np.cumsum(c) - c, c)
            jj = order[first + within]
            keep = ii < jj
            ii, jj = ii[keep], jj[keep]
            d = pos[jj] - pos[ii]
            if periodic:
                d -= box_size * np.round(d / box_size)
            close = np.einsum("ij,ij->i", d, d) < radius * radius
            out_i.append(ii[close])
            out_j.append(jj[close])
            out_d.append(d[close])
            begin = end
    i, j, d = np.concatenate(out_i), np.concatenate(out_j), np.concatenate(out_d)
    if ncell < 2 * reach + 1 and periodic:  # safeguard: offsets that wrap onto one cell repeat pairs
        key = i * n + j
        _, first = np.unique(key, return_index=True)
        i, j, d = i[first], j[first], d[first]
    return i, j, d


def connected_labels(n, i, j):
    """Return a label per node 0..n-1 of the graph with edges (i, j): equal labels, same component.

    Labels are the smallest node index of each component (min-label propagation with
    pointer jumping)."""
    label = np.arange(n)
    if len(i) == 0:
        return label
    while True:
        low = np.minimum(label[i], label[j])
        new = label.copy()
        np.minimum.at(new, i, low)
        np.minimum.at(new, j, low)
        while True:  # pointer jumping: follow labels to their root
            jumped = new[new]
            if np.array_equal(jumped, new):
                break
            new = jumped
        if np.array_equal(new, label):
            return label
        label = new


def friends_of_friends(pos, box_size, link, periodic=True):
    """Return the cluster label of each particle (labels 0..K-1, largest cluster first).

    pos: (n, dims) positions; link: linking length (same units)."""
    n = len(pos)
    if n == 0:
        return np.zeros(0, np.int64)
    i, j, _ = pairs_within(pos, box_size, link, periodic)
    root = connected_labels(n, i, j)
    roots, inverse, sizes = np.unique(root, return_inverse=True, return_counts=True)
    rank = np.empty(len(roots), np.int64)
    rank[np.argsort(-sizes, kind="stable")] = np.arange(len(roots))
    return rank[inverse]


def cluster_sizes(labels):
    """Return the particle count of each cluster, largest first."""
    if len(labels) == 0:
        return np.zeros(0, np.int64)
    return np.sort(np.bincount(labels))[::-1]


def fragment_statistics(sizes, total, min_size=MIN_DISPLAY_SIZE):
    """Return a dict of fragment numbers from the cluster sizes (particle counts).

    count: all clusters; count_displayed: clusters of >= min_size particles; solitary:
    clusters of one particle; largest_fraction: share of the `total` particles in the
    largest cluster (the jet while it holds together); size_histogram: counts of
    clusters in the size bins [1, 2), [2, 4), [4, 8), ... (powers of two)."""
    sizes = np.asarray(sizes)
    if len(sizes) == 0:
        return {"count": 0, "count_displayed": 0, "solitary": 0, "largest_fraction": 0.0,
                "size_histogram_edges": [1, 2], "size_histogram": [0]}
    top = int(np.ceil(np.log2(sizes.max() + 1)))
    edges = 2 ** np.arange(top + 1)
    hist, _ = np.histogram(sizes, bins=edges)
    return {
        "count": int(len(sizes)),
        "count_displayed": int(np.sum(sizes >= min_size)),
        "solitary": int(np.sum(sizes == 1)),
        "largest_fraction": float(sizes[0] / total) if total else 0.0,
        "fragments_displayed_sizes": [int(s) for s in sizes[1:] if s >= min_size],
        "size_histogram_edges": [int(e) for e in edges],
        "size_histogram": [int(h) for h in hist],
    }


def snapshot_fragments(snap, dims, phase=0, link_dx=LINK_DX, min_size=MIN_DISPLAY_SIZE):
    """Return (labels, statistics) of the FoF clusters of `phase` in a snapshot.

    The linking length is link_dx times the mean spacing L / N**(1/d) of all particles."""
    box = snap["box_size"]
    spacing = box / len(snap["Masses"]) ** (1.0 / dims)
    sel = snap["CompositionType"] == phase
    labels = friends_of_friends(snap["Coordinates"][sel, :dims], box, link_dx * spacing)
    stats = fragment_statistics(cluster_sizes(labels), int(sel.sum()), min_size)
    stats["link_length"] = float(link_dx * spacing)
    return labels, stats


def main(argv=None):
    """Print the FoF fragment statistics of a snapshot as JSON."""
    from .snapshot import read_snapshot

    parser = argparse.ArgumentParser(prog="python -m analysis.fragments")
    parser.add_argument("snapshot")
    parser.add_argument("--phase", type=int, default=0, help="CompositionType to cluster")
    parser.add_argument("--link", type=float, default=LINK_DX, help="linking length / mean spacing")
    parser.add_argument("--min-size", type=int, default=MIN_DISPLAY_SIZE)
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    snap = read_snapshot(args.snapshot)
    dims = int(snap["header"].get("Spatial_Dimension", 3 if np.any(snap["Coordinates"][:, 2]) else 2))
    _, stats = snapshot_fragments(snap, dims, args.phase, args.link, args.min_size)
    print(json.dumps(stats, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
