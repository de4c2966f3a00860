"""benchmarks.rank_pairs: the pair work of one and of two ranks against counts made by hand on a
square lattice (r < 1.5 dx: the 4 nearest and the 4 diagonal neighbours)."""

import numpy as np

from benchmarks.rank_pairs import first_cut, pair_work


def lattice(n):
    g = (np.arange(n) + 0.5) / n
    x, y = np.meshgrid(g, g, indexing="ij")
    return np.c_[x.ravel(), y.ravel()], np.full(n * n, 1.5 / n)


def test_periodic_lattice_counts():
    """Periodic n x n: 4 n^2 pairs; 6n - 2 of them across an edge (3n a side, the 2 corner diagonals
    across both), which one rank computes twice; the cut in the middle adds the 3n - 2 pairs across
    it that do not cross the y edge as well, shared evenly by symmetry."""
    n = 8
    pos, H = lattice(n)
    w = pair_work(pos, H, box=1.0)
    assert w["pairs"] == 4 * n * n
    assert w["work_1_rank"] == 4 * n * n + 6 * n - 2
    assert w["work_2_ranks"] == [(w["work_1_rank"] + 3 * n - 2) / 2] * 2
    assert abs(w["speedup_bound_2_ranks"] - 302 / 162) < 1e-12


def test_open_lattice_counts():
    """Open n x n: 2 n (n - 1) edge pairs and 2 (n - 1)^2 diagonals, all local on one rank; the cut
    makes the n + 2 (n - 1) pairs across it count on both ranks."""
    n = 8
    pos, H = lattice(n)
    w = pair_work(pos, H)
    p = 2 * n * (n - 1) + 2 * (n - 1) ** 2
    assert w["pairs"] == p and w["work_1_rank"] == p
    assert w["work_2_ranks"] == [(p + n + 2 * (n - 1)) / 2] * 2


def test_cut_is_along_the_longest_extent_through_the_middle():
    pos, _ = lattice(8)
    pos[:, 1] *= 2.0
    axis, cut = first_cut(pos)
    assert axis == 1 and np.sum(pos[:, 1] < cut) == 32
