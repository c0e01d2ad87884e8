"""Contact law: Hertz against its analytic form and energy, Coulomb cap, stick/slide, rolling,
numba against NumPy."""
import numpy as np
import pytest

from fricjam.packer.contacts import Law, pair_forces, pair_forces_numpy
from fricjam.law.hertz_mindlin import energy as hertz_energy
from fricjam.store.contactset import build_contact_set, mobilization

KAPPA = 2.0 / 3.0


def two_discs(gap_overlap, Ri=0.5, Rj=0.4, L=10.0, angle=0.3):
    """Two discs whose overlap is gap_overlap, j placed at angle from i."""
    d = Ri + Rj - gap_overlap
    x = np.array([2.0, 2.0 + d * np.cos(angle)])
    y = np.array([3.0, 3.0 + d * np.sin(angle)])
    return x, y, np.array([Ri, Rj]), L, np.array([0]), np.array([1]), angle


def forces(x, y, R, L, pi, pj, ft, vx=None, vy=None, w=None, mu=0.5, dt=0.0, edot=0.0,
           gamma_n=0.0, gamma_t=0.0):
    z = np.zeros(x.size)
    vx = z if vx is None else vx
    vy = z if vy is None else vy
    w = z if w is None else w
    fx, fy, tau = np.zeros(x.size), np.zeros(x.size), np.zeros(x.size)
    vir, nc = pair_forces((x, y, vx, vy, w, R), L, edot, (pi, pj), ft,
                          Law(1.0, KAPPA, mu, gamma_n, gamma_t), dt, (fx, fy, tau), np.zeros(pi.size))
    return fx, fy, tau, vir, nc


@pytest.mark.parametrize("delta", [1e-6, 1e-4, 1e-2])
def test_hertz_force_and_stiffness_analytic(delta):
    x, y, R, L, pi, pj, ang = two_discs(delta)
    fx, fy, tau, vir, nc = forces(x, y, R, L, pi, pj, np.zeros(1))
    R_eff = R[0] * R[1] / R.sum()
    f_n = np.sqrt(R_eff) * delta**1.5
    n = np.array([np.cos(ang), np.sin(ang)])
    np.testing.assert_allclose([fx[1], fy[1]], f_n * n, rtol=1e-8)
    np.testing.assert_allclose([fx[0], fy[0]], -f_n * n, rtol=1e-8)
    assert nc == 1 and tau[0] == 0 and tau[1] == 0
    np.testing.assert_allclose(vir, f_n * (R.sum() - delta), rtol=1e-8)  # delta from a difference of O(1) numbers
    cs = build_contact_set(x, y, R, L, pi, pj, np.zeros(1), 0.5)
    np.testing.assert_allclose(cs.k_n, 1.5 * np.sqrt(R_eff * delta), rtol=1e-8)
    # force = -dE/dr and k_n = df_n/ddelta by central differences
    h = delta * 1e-4
    dE = (hertz_energy(delta + h, R_eff) - hertz_energy(delta - h, R_eff)) / (2 * h)
    np.testing.assert_allclose(dE, f_n, rtol=1e-7)
    dF = (np.sqrt(R_eff) * (delta + h) ** 1.5 - np.sqrt(R_eff) * (delta - h) ** 1.5) / (2 * h)
    np.testing.assert_allclose(dF, cs.k_n, rtol=1e-7)


def test_no_force_without_overlap_and_history_lost():
    x, y, R, L, pi, pj, _ = two_discs(-1e-3)
    ft = np.array([0.123])
    fx, fy, tau, vir, nc = forces(x, y, R, L, pi, pj, ft)
    assert nc == 0 and np.all(fx == 0) and ft[0] == 0.0


def test_minimum_image_across_boundary():
    L = 5.0
    x = np.array([0.1, L - 0.8])
    y = np.array([1.0, 1.0])
    R = np.array([0.5, 0.4])
    fx, *_ = forces(x, y, R, L, np.array([0]), np.array([1]), np.zeros(1))
    assert fx[1] < 0 < fx[0]  # j sits left of i through the boundary: pushed further left


def slide(mu, total_disp, steps=400, delta=1e-3):
    """Drive disc j tangentially past i by total_disp (no rotation); return the f_t path."""
    x, y, R, L, pi, pj, ang = two_discs(delta, angle=0.0)
    ft = np.zeros(1)
    dt = 1.0
    v = total_disp / (steps * dt)
    vy = np.array([0.0, v])  # t = (0, 1) for n = (1, 0)
    path = []
    for _ in range(steps):
        forces(x, y, R, L, pi, pj, ft, vy=vy, mu=mu, dt=dt)
        path.append(ft[0])
    return np.array(path), R, delta


def test_stick_below_and_slide_above_coulomb():
    mu = 0.2
    R_eff = 0.5 * 0.4 / 0.9
    delta = 1e-3
    f_n = np.sqrt(R_eff) * delta**1.5
    k_t = KAPPA * 1.5 * np.sqrt(R_eff * delta)
    d_slip = mu * f_n / k_t
    path, *_ = slide(mu, 0.5 * d_slip)  # sticks: linear spring, f_t = -k_t u
    np.testing.assert_allclose(path[-1], -k_t * 0.5 * d_slip, rtol=1e-10)
    assert np.all(np.abs(path) < mu * f_n)
    path, *_ = slide(mu, 3.0 * d_slip)  # slides: capped at mu f_n, opposing the motion
    np.testing.assert_allclose(path[-1], -mu * f_n, rtol=1e-12)
    assert np.max(np.abs(path)) <= mu * f_n * (1 + 1e-12)
    assert mobilization(path[-1:], np.array([f_n]), mu)[0] == pytest.approx(1.0)


def test_rolling_without_sliding_carries_no_tangential_force():
    x, y, R, L, pi, pj, ang = two_discs(1e-3, angle=0.7)
    t = np.array([-np.sin(ang), np.cos(ang)])
    # j moves along t relative to i; spins chosen so v_t = (v_j - v_i).t - (Ri wi + Rj wj) = 0
    vj = 0.01 * t
    wi, wj = 0.004, (0.01 - R[0] * 0.004) / R[1]
    ft = np.zeros(1)
    for _ in range(200):
        forces(x, y, R, L, pi, pj, ft, vx=np.array([0, vj[0]]), vy=np.array([0, vj[1]]),
               w=np.array([wi, wj]), mu=0.5, dt=0.5)
    assert abs(ft[0]) < 1e-15


def test_torques_and_momentum_balance_of_a_pair():
    x, y, R, L, pi, pj, ang = two_discs(2e-3, angle=1.1)
    ft = np.array([1e-6])
    fx, fy, tau, *_ = forces(x, y, R, L, pi, pj, ft, mu=10.0)
    assert abs(fx.sum()) < 1e-20 and abs(fy.sum()) < 1e-20
    np.testing.assert_allclose(tau, [-R[0] * 1e-6, -R[1] * 1e-6], rtol=1e-12)


def random_dense(rng, n=60, phi=0.9):
    R = rng.uniform(0.4, 0.6, n)
    L = np.sqrt(np.sum(np.pi * R**2) / phi)
    x, y = rng.uniform(0, L, n), rng.uniform(0, L, n)
    pi, pj = np.triu_indices(n, 1)
    return x, y, R, L, pi.astype(np.int64), pj.astype(np.int64)


def test_numba_kernel_matches_numpy(rng):
    x, y, R, L, pi, pj = random_dense(rng)
    n = x.size
    vx, vy, w = rng.normal(0, 1e-3, (3, n))
    ft0 = rng.normal(0, 1e-3, pi.size)
    for mu, gn, gt in [(0.3, 0.0, 0.0), (0.05, 0.2, 0.1), (1e3, 0.0, 0.3)]:
        ft = ft0.copy()
        fx, fy, tau = np.zeros(n), np.zeros(n), np.zeros(n)
        fn_pair = np.zeros(pi.size)
        vir, nc = pair_forces((x, y, vx, vy, w, R), L, -1e-4, (pi, pj), ft,
                              Law(1.0, KAPPA, mu, gn, gt), 0.1, (fx, fy, tau), fn_pair)
        rfx, rfy, rtau, rft, rvir, rnc = pair_forces_numpy(x, y, vx, vy, w, R, L, -1e-4, pi, pj,
                                                           ft0, 1.0, KAPPA, mu, gn, gt, 0.1)
        assert nc == rnc and nc > n  # dense: many contacts
        scale = np.abs(rfx).max()
        np.testing.assert_allclose(fx, rfx, atol=1e-12 * scale)
        np.testing.assert_allclose(fy, rfy, atol=1e-12 * scale)
        np.testing.assert_allclose(tau, rtau, atol=1e-12 * scale)
        np.testing.assert_allclose(ft, rft, atol=1e-15)
        np.testing.assert_allclose(vir, rvir, rtol=1e-12)
        assert np.count_nonzero(fn_pair) == nc


def test_tangential_force_never_exceeds_coulomb(rng):
    x, y, R, L, pi, pj = random_dense(rng, n=40)
    n = x.size
    ft = np.zeros(pi.size)
    mu = 0.25
    for _ in range(50):
        vx, vy, w = rng.normal(0, 1e-2, (3, n))
        fx, fy, tau = np.zeros(n), np.zeros(n), np.zeros(n)
        fn_pair = np.zeros(pi.size)
        pair_forces((x, y, vx, vy, w, R), L, 0.0, (pi, pj), ft, Law(1.0, KAPPA, mu, 0.0, 0.0),
                    1.0, (fx, fy, tau), fn_pair)
        cs = build_contact_set(x, y, R, L, pi, pj, ft, mu, f_n=fn_pair)
        on = cs.delta > 0
        assert np.all(np.abs(ft[on]) <= mu * cs.f_n[on])  # exactly, with the kernel's own f_n
        assert np.any(cs.mobilization[on] > 0.999)  # the cap is actually reached


@pytest.mark.parametrize("strips_n", [1, 2, 3, 5])
def test_threaded_forces_equal_serial_to_the_bit(rng, strips_n):
    """The threaded pass (one strip of the box per thread, pairs across strips evaluated in
    both) gives the serial pass's forces, torques, history and virial to the last bit, for
    any number of strips (the thread count only sets the strips)."""
    import numba

    from fricjam.packer.contacts import pair_forces_threaded, pair_reff
    from fricjam.packer.neighbors import domain_history, domains, strips

    x, y, R, L, pi, pj = random_dense(rng, n=120)
    n = x.size
    vx, vy, w = rng.normal(0, 1e-3, (3, n))
    ft0 = rng.normal(0, 1e-3, pi.size)
    law = Law(1.0, KAPPA, 0.2, 0.1, 0.05)
    reff = pair_reff(R, pi, pj)
    q = (x, y, vx, vy, w, R)
    a = tuple(np.zeros(n) for _ in range(3))
    ft_a = ft0.copy()
    vir_a, nc_a = pair_forces(q, L, -1e-4, (pi, pj), ft_a, law, 0.1, a, np.empty(0), reff)
    numba.set_num_threads(min(2, numba.config.NUMBA_NUM_THREADS))
    lay = strips(x, L, strips_n)
    own_start, own, slot, _ = lay
    assert np.array_equal(own[slot], np.arange(n)) and own_start[-1] == n
    doms = domains(lay, pi, pj, ft0, reff)
    assert doms[0][-1] >= pi.size and (strips_n == 1) == (doms[0][-1] == pi.size)
    q_s = tuple(v[own] for v in q)  # the kernel's slot-ordered copies
    b_s = tuple(np.full(n, np.nan) for _ in range(3))
    vir_b, nc_b = pair_forces_threaded(q_s, L, -1e-4, law, 0.1, b_s, own_start, doms)
    b = tuple(v[slot] for v in b_s)  # back to label order
    ft_b = domain_history(doms, np.full(pi.size, np.nan))
    assert (vir_a, nc_a) == (vir_b, nc_b) and nc_a > n
    for u, v in zip(a, b):
        assert np.array_equal(u, v)
    assert np.array_equal(ft_a, ft_b)
