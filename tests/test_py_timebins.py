"""The individual-time-step evaluation (benchmarks/timebins.py): bins, the neighbour
limiter, the ideal speed-up and the periodic pair search, against hand-made answers."""

import numpy as np

from benchmarks.timebins import bins, ideal_speedup, neighbour_pairs


def test_two_populations_give_the_textbook_bound():
    """Half the particles allow 8x the step of the others and meet none of them: the
    updates fall to 1/2 + 1/16, an ideal speed-up of 16/9."""
    dt = np.r_[np.full(50, 1.0), np.full(50, 0.125)]
    k, k_max = bins(dt)
    assert k_max == 3 and np.all(k[:50] == 0) and np.all(k[50:] == 3)
    assert ideal_speedup(k, k_max) == 100 / (50 / 8 + 50)


def test_limiter_keeps_neighbours_within_one_bin():
    """A slow particle next to a fast one is pulled to within one bin of it, and the pull
    spreads along a chain of neighbours."""
    dt = np.array([1.0, 1.0, 1.0, 1.0 / 16])
    chain = (np.array([0, 1, 2, 1, 2, 3]), np.array([1, 2, 3, 0, 1, 2]))
    k, k_max = bins(dt, [chain])
    assert k_max == 4
    assert k.tolist() == [1, 2, 3, 4]
    assert ideal_speedup(k, k_max) < ideal_speedup(*bins(dt))


def test_periodic_pairs_match_brute_force():
    """The cell search finds exactly the pairs within max(H_i, H_j), across the periodic boundary."""
    rng = np.random.default_rng(3)
    pos = np.zeros((300, 3))
    pos[:, :2] = rng.random((300, 2))
    H = rng.uniform(0.05, 0.12, 300)
    found = set()
    for i, j in neighbour_pairs(pos, H, 1.0, 2):
        found.update(zip(i.tolist(), j.tolist()))
    d = pos[:, None, :2] - pos[None, :, :2]
    d -= np.round(d)
    r2 = np.sum(d * d, axis=2)
    reach = np.maximum(H[:, None], H[None, :])
    ii, jj = np.nonzero((r2 < reach**2) & ~np.eye(300, dtype=bool))
    assert found == set(zip(ii.tolist(), jj.tolist()))
