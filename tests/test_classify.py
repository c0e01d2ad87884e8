"""Classification on hand-made networks with known answers, and hard cases."""
import numpy as np

from fricjam.classify import classify, eps_label, find_rattlers
from fricjam.contactset import build_contact_set


def test_rattler_removal_is_iterative():
    # 0-1-2-3 chain hanging off a triangle 4-5-6: 0 has one contact -> removed, then 1, then 2;
    # 3 keeps 3-4 and 3-5 (two contacts) and stays; the triangle stays.
    ci = np.array([0, 1, 2, 3, 3, 4, 5, 4])
    cj = np.array([1, 2, 3, 4, 5, 5, 6, 6])
    rat = find_rattlers(8, ci, cj, mu=0.5)
    np.testing.assert_array_equal(np.flatnonzero(rat), [0, 1, 2, 7])
    # frictionless: 3 contacts needed; 3 (2 contacts) goes, then 5 and 4 lose one each...
    rat0 = find_rattlers(8, ci, cj, mu=0.0)
    assert rat0.all()


def hand_network(f_t_over_cap, mu=0.1):
    """Square lattice 3x3 in a periodic box of side 3 (every disc has 4 contacts)."""
    n = 3
    L = 3.0
    x, y = np.meshgrid(np.arange(n) + 0.5, np.arange(n) + 0.5, indexing="ij")
    x, y = x.ravel(), y.ravel()
    R = np.full(9, 0.5 + 1e-4)
    ci, cj = [], []
    for a in range(n):
        for b in range(n):
            k = a * n + b
            ci += [k, k]
            cj += [((a + 1) % n) * n + b, a * n + (b + 1) % n]
    ci, cj = np.array(ci), np.array(cj)
    f_n = np.full(ci.size, np.sqrt(0.25) * (2e-4) ** 1.5)
    f_t = f_t_over_cap * mu * f_n
    return x, y, R, L, ci, cj, f_t, f_n, mu


def test_z_and_nm_on_hand_network():
    frac = np.zeros(18)
    frac[:9] = 1.0  # 9 contacts exactly at the cap
    frac[9] = 1 - 1e-9  # one contact within 1e-9 of the cap: fully mobilized for eps_m >= 1e-8
    x, y, R, L, ci, cj, f_t, f_n, mu = hand_network(frac)
    cs = build_contact_set(x, y, R, L, ci, cj, f_t, mu, f_n=f_n)
    c = classify(cs, 9, mu, eps_m=1e-6)
    assert c["n_nonrattlers"] == 9 and c["flag"] == ""
    assert c["z"] == 4.0
    assert c["n_m"] == 10 / 9  # 9 at the cap + the one within 1e-9 (eps_m = 1e-6)
    assert c["dz"] == 4.0 - 3.0 - 10 / 9
    assert c["n_m_eps"][1e-8] == 10 / 9
    assert eps_label(1e-8) == "1e-8"


def test_mu_near_cap_sensitivity():
    """mu = 1e-3 with every m within 1e-9 of 1: the thresholds separate them as they should."""
    frac = np.full(18, 1 - 1e-9)
    x, y, R, L, ci, cj, f_t, f_n, mu = hand_network(frac, mu=1e-3)
    cs = build_contact_set(x, y, R, L, ci, cj, f_t, mu, f_n=f_n)
    assert np.all(np.abs(cs.mobilization - (1 - 1e-9)) < 1e-15)
    c = classify(cs, 9, mu, eps_m=1e-10)
    assert c["n_m"] == 0.0  # 1 - m = 1e-9 > eps_m = 1e-10
    assert c["n_m_eps"][1e-8] == 2.0 and c["n_m_eps"][1e-2] == 2.0


def test_all_rattlers_flagged_not_crashing():
    cs = build_contact_set(np.array([0.5, 1.4, 3.0]), np.array([0.5, 0.5, 3.0]),
                           np.full(3, 0.5), 5.0, np.array([0]), np.array([1]), np.zeros(1), 0.3)
    c = classify(cs, 3, 0.3)
    assert c["flag"] == "all_rattlers" and np.isnan(c["z"]) and c["n_nonrattlers"] == 0
