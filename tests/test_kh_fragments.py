"""Friends-of-friends on a synthetic periodic set against a brute-force cluster count."""

import numpy as np
import pytest

from analysis.fragments import (cluster_sizes, connected_labels, fragment_statistics, friends_of_friends,
                                pairs_within)


def brute_force_labels(pos, box, link):
    """Components of the all-pairs minimum-image friendship graph, by breadth-first search."""
    n = len(pos)
    d = pos[:, None, :] - pos[None, :, :]
    d -= box * np.round(d / box)
    adj = np.einsum("ijk,ijk->ij", d, d) < link * link
    label = -np.ones(n, int)
    k = 0
    for start in range(n):
        if label[start] >= 0:
            continue
        stack = [start]
        label[start] = k
        while stack:
            i = stack.pop()
            for j in np.flatnonzero(adj[i] & (label < 0)):
                label[j] = k
                stack.append(j)
        k += 1
    return label


def same_partition(a, b):
    """True when two labelings group the particles identically."""
    pairs = set(zip(a.tolist(), b.tolist()))
    return len(pairs) == len(set(a.tolist())) == len(set(b.tolist()))


@pytest.mark.parametrize("dims,n,link", [(2, 400, 0.04), (2, 300, 0.07), (3, 500, 0.09), (3, 200, 0.2)])
def test_fof_matches_brute_force(dims, n, link):
    """Random points plus blobs straddling the periodic faces: FoF and the all-pairs search agree."""
    rng = np.random.default_rng(dims * 1000 + n)
    box = 1.0
    pos = rng.random((n, dims))
    blob = 0.98 + 0.03 * rng.random((40, dims))  # a cluster wrapped across the corner
    pos = np.mod(np.vstack([pos, blob]), box)
    labels = friends_of_friends(pos, box, link)
    ref = brute_force_labels(pos, box, link)
    assert same_partition(labels, ref)
    assert len(set(labels.tolist())) == len(set(ref.tolist()))
    sizes = cluster_sizes(labels)
    assert sizes.sum() == len(pos) and np.all(np.diff(sizes) <= 0)
    assert labels[np.argmax(np.bincount(labels)[labels])] == 0  # label 0 is the largest


def test_pairs_match_all_pairs():
    """The cell-list pair search finds exactly the all-pairs neighbours, including with 3 cells per side."""
    rng = np.random.default_rng(7)
    for radius in (0.05, 0.3):  # 20 cells per side, and 3 (where -1 and +1 wrap to one cell)
        pos = rng.random((300, 2))
        i, j, d = pairs_within(pos, 1.0, radius)
        got = set(zip(i.tolist(), j.tolist()))
        ii, jj = np.triu_indices(len(pos), 1)
        dd = pos[jj] - pos[ii]
        dd -= np.round(dd)
        want = {(a, b) for a, b, x in zip(ii, jj, np.hypot(dd[:, 0], dd[:, 1])) if x < radius}
        assert got == want
        assert np.allclose(np.hypot(d[:, 0], d[:, 1]) < radius, True)


def test_lattice_blocks_and_statistics():
    """Two lattice blocks two spacings apart stay separate at link 1.5 dx; singles are solitary."""
    dx = 0.01
    a = np.array([(0.1 + i * dx, 0.1 + j * dx) for i in range(5) for j in range(4)])  # 20 particles
    b = a + [0.05 + dx, 0.0]  # gap of two spacings from a's last column
    c = np.array([[0.6, 0.6], [0.8, 0.2], [0.8 + dx, 0.2]])  # one single, one pair
    pos = np.vstack([a, b, c])
    labels = friends_of_friends(pos, 1.0, 1.5 * dx)
    sizes = cluster_sizes(labels)
    assert sizes.tolist() == [20, 20, 2, 1]
    stats = fragment_statistics(sizes, len(pos), min_size=10)
    assert stats["count"] == 4 and stats["count_displayed"] == 2 and stats["solitary"] == 1
    assert stats["largest_fraction"] == pytest.approx(20 / 43)
    assert sum(stats["size_histogram"]) == 4


def test_connected_labels_chain():
    """A long chain converges to one component (label propagation with pointer jumping)."""
    n = 1000
    order = np.random.default_rng(1).permutation(n)
    labels = connected_labels(n, order[:-1], order[1:])
    assert np.all(labels == labels[0])
