"""Neighbour list against brute force; history transfer; the Verlet criterion."""
import numpy as np

import pytest

from fricjam.packer.neighbors import build_pairs, build_pairs_threaded, transfer_history, verlet_exceeded


def brute(x, y, R, L, skin):
    out = set()
    for i in range(x.size):
        for j in range(i + 1, x.size):
            dx = x[j] - x[i]
            dy = y[j] - y[i]
            dx -= L * np.round(dx / L)
            dy -= L * np.round(dy / L)
            if np.hypot(dx, dy) < R[i] + R[j] + skin:
                out.add((i, j))
    return out


def test_cell_list_equals_brute_force(rng):
    for n, L in [(300, 16.0), (20, 4.0)]:  # cell list, and the all-pairs fallback
        x, y = rng.uniform(0, L, (2, n))
        R = rng.uniform(0.4, 0.6, n)
        pi, pj = build_pairs(x, y, R, L, 0.3)
        assert set(zip(pi.tolist(), pj.tolist())) == brute(x, y, R, L, 0.3)
        key = pi * n + pj
        assert np.all(np.diff(key) > 0)  # sorted by (i, j), no duplicates


@pytest.mark.parametrize("blocks", [1, 2, 3, 7])
def test_threaded_build_equals_serial(rng, blocks):
    """build_pairs_threaded gives build_pairs' arrays for any number of blocks: a loose and
    a dense box, the all-pairs fallback, and a crowded box whose blocks outgrow their
    regions (more than 8 pairs per disc: the serial pass takes over)."""
    for n, L, skin in [(500, 30.0, 0.3), (2000, 42.0, 0.3), (20, 4.0, 0.3), (400, 12.0, 1.5)]:
        x, y = rng.uniform(0, L, (2, n))
        R = rng.uniform(0.4, 0.6, n)
        want = build_pairs(x, y, R, L, skin)
        got = build_pairs_threaded(x, y, R, L, skin, blocks)
        for a, b in zip(want, got):
            assert a.dtype == b.dtype
            np.testing.assert_array_equal(a, b)
    assert want[0].size > 8 * n  # the last box did outgrow the regions


def test_history_transfer_by_pair():
    old_i, old_j = np.array([0, 0, 1, 3]), np.array([1, 4, 2, 5])
    old_ft = np.array([1.0, 2.0, 3.0, 4.0])
    new_i, new_j = np.array([0, 1, 2, 3]), np.array([4, 2, 3, 5])
    ft = transfer_history(old_i, old_j, old_ft, new_i, new_j, 6)
    np.testing.assert_array_equal(ft, [2.0, 3.0, 0.0, 4.0])


def test_verlet_criterion_counts_affine_shrink():
    # skin 0.3, largest cutoff 2 R_max + skin = 1.5
    assert not verlet_exceeded(0.0, 10.0, 10.0, 0.6, 0.3)
    assert not verlet_exceeded(0.14**2, 10.0, 10.0, 0.6, 0.3)  # 2 x 0.14 < 0.3
    assert verlet_exceeded(0.16**2, 10.0, 10.0, 0.6, 0.3)  # 2 x 0.16 > 0.3
    # pure affine compression by 25 %: no non-affine motion, but pairs at the cutoff came
    # closer by 0.25 x 1.5 = 0.375 > skin
    assert verlet_exceeded(0.0, 7.5, 10.0, 0.6, 0.3)
    assert not verlet_exceeded(0.0, 9.9, 10.0, 0.6, 0.3)
    assert not verlet_exceeded(0.0, 12.0, 10.0, 0.6, 0.3)  # expansion never brings pairs closer
