"""Classification on hand-made networks with known answers, and hard cases."""
import dataclasses
from pathlib import Path

import numpy as np

from fricjam.spectrum.classify import (EPS_F_LIST, RATTLER_RULES, carries_force, classify, eps_label,
                              find_rattlers, scan)
from fricjam.store.contactset import build_contact_set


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


def barely_touching(mu=0.3):
    """Triangle a-b-c of touching discs (overlap 2e-3) and a disc d below it, pressed onto a
    (overlap 2e-3) and barely touching b (overlap 2e-11: f_n ~ 1e-12 <f_n>)."""
    R = np.array([0.5005, 0.5005, 0.5005, 0.5])
    a, b = np.array([4.0, 4.0]), np.array([4.0 + 1.001 - 2e-3, 4.0])
    c = np.array([a[0] + 0.5 * (b[0] - a[0]), a[1] + np.sqrt(3) / 2 * (b[0] - a[0])])
    ra, rb = R[0] + R[3] - 2e-3, R[1] + R[3] - 2e-11  # centre distances d-a and d-b
    L_ab = b[0] - a[0]
    xd = (ra**2 - rb**2 + L_ab**2) / (2 * L_ab)
    d = np.array([a[0] + xd, a[1] - np.sqrt(ra**2 - xd**2)])  # below the a-b bond
    pos = np.array([a, b, c, d])
    ci, cj = np.array([0, 1, 2, 0, 1]), np.array([1, 2, 0, 3, 3])
    return build_contact_set(pos[:, 0], pos[:, 1], R, 10.0, ci, cj, np.zeros(5), mu)


def test_contact_below_eps_f_is_no_contact_and_its_disc_a_rattler():
    cs = barely_touching()
    ratio = cs.f_n / cs.f_n.mean()
    assert 1e-13 < ratio[4] < 1e-11 and ratio[:4].min() > 0.5  # the hand-made contact is tiny
    keep = classify(cs, 4, 0.3, eps_f=0.0)
    assert keep["n_dropped"] == 0 and not keep["rattler"].any()
    assert keep["z"] == 2 * 5 / 4 and keep["n_contacts_backbone"] == 5
    drop = classify(cs, 4, 0.3, eps_f=1e-6)
    assert drop["n_dropped"] == 1 and not drop["carries_force"][4]
    np.testing.assert_array_equal(drop["rattler"], [False, False, False, True])  # d held by it
    np.testing.assert_array_equal(drop["backbone"], [True, True, True, False, False])
    assert drop["z"] == 2.0 and drop["n_nonrattlers"] == 3
    np.testing.assert_array_equal(carries_force(cs.f_n, 1e-6), drop["carries_force"])


def test_stability_rule_counts_constraints():
    """A sliding contact constrains 1 dof, a sticking one 2; a disc needs 3."""
    cs = barely_touching()
    m = cs.mobilization.copy()
    # d with two sticking contacts: 4 constraints, kept by both rules
    c = classify(cs, 4, 0.3, rattler_rule="stability")
    assert not c["rattler"].any()
    # both of d's contacts at the Coulomb cap: 2 constraints < 3, a rattler by stability only
    f_t = np.where(np.arange(5) >= 3, 0.3 * cs.f_n, 0.0)
    cs2 = dataclasses.replace(cs, f_t=f_t, mobilization=np.where(np.arange(5) >= 3, 1.0, m))
    assert not classify(cs2, 4, 0.3, rattler_rule="degree")["rattler"].any()
    np.testing.assert_array_equal(classify(cs2, 4, 0.3, rattler_rule="stability")["rattler"],
                                  [False, False, False, True])
    # at mu = 0 every contact slides and the rules agree (3 contacts needed)
    cs0 = barely_touching(mu=0.0)
    for rule in RATTLER_RULES:
        assert classify(cs0, 4, 0.0, rattler_rule=rule)["rattler"].all()


def test_scan_matches_classify_at_every_setting():
    cs = barely_touching()
    s = scan(cs, 4, 0.3)
    for r, rule in enumerate(RATTLER_RULES):
        for f, eps_f in enumerate(EPS_F_LIST):
            c = classify(cs, 4, 0.3, eps_f=eps_f, rattler_rule=rule)
            assert s["z"][r, f] == c["z"] and s["n_dropped"][r, f] == c["n_dropped"]


def test_eps_f_zero_reproduces_the_stored_classes_file_bit_for_bit(tmp_path):
    """tests/data/classes_*_v1.nc was written by `fricjam classify` before the force rule
    (commit 755b9ff) from the stored packing beside it; eps_f = 0 gives every variable and
    attribute of it again, bit for bit (the new file only adds the rule's own)."""
    from fricjam.cli import main
    from fricjam.store.ncio import open_checked

    data = Path(__file__).parent / "data"
    out = tmp_path / "c.nc"
    assert main(["classify", str(data / "packing_N64_mu0.1_p1e-4_seed1.nc"), "--eps-f", "0",
                 "--out", str(out)]) == 0
    old = open_checked(str(data / "classes_N64_mu0.1_p1e-4_seed1_v1.nc"), "classes")
    new = open_checked(str(out), "classes")
    for k, v in old.variables.items():
        assert new[k].values.dtype == v.values.dtype and np.array_equal(new[k].values, v.values), k
        assert new[k].attrs["units"] == v.attrs["units"], k
    for k, v in old.attrs.items():
        if k not in ("fricjam_version", "source"):
            assert new.attrs[k] == v, k
    assert new.attrs["eps_f"] == 0 and new.attrs["n_dropped"] == 0
    # that packing has 2 contacts with f_n < 1e-7 <f_n>: eps_f = 1e-6 drops them
    assert new["n_dropped_eps_f"].values[0, list(EPS_F_LIST).index(1e-6)] == 2
