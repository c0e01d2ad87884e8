"""Integrator: momentum conservation (undamped, with friction), energy conservation to the
integrator's accuracy (undamped, frictionless), second-order convergence in dt."""
import numpy as np

from fricjam.law.hertz_mindlin import energy as hertz_energy
from fricjam.packer.contacts import Law, pair_forces
from fricjam.packer.integrate import Consts, Particles, run_chunk
from fricjam.packer.neighbors import build_pairs

KAPPA = 2.0 / 3.0


def system(rng, n=40, phi=0.8):
    """A dense fluid: random discs with overlaps projected away, then random velocities."""
    from fricjam.packer.pack import remove_overlaps

    R = rng.uniform(0.4, 0.6, n)
    L = np.sqrt(np.sum(np.pi * R**2) / phi)
    x, y = rng.uniform(0, L, (2, n))
    assert remove_overlaps(x, y, R, L, 1e-3, 100000) <= 100000
    m = np.pi * R**2
    I = 0.5 * m * R**2
    return dict(x=x, y=y, R=R, L=L, m=m, I=I, vx=rng.normal(0, 0.02, n),
                vy=rng.normal(0, 0.02, n), w=rng.normal(0, 0.05, n))


def run(s, mu, dt, steps, gamma_g=0.0):
    x, y, vx, vy, w = (s[k].copy() for k in ("x", "y", "vx", "vy", "w"))
    n = x.size
    th, fx, fy, tau = (np.zeros(n) for _ in range(4))
    pi, pj = build_pairs(x, y, s["R"], s["L"], 0.3)
    ft = np.zeros(pi.size)
    box = np.array([s["L"], 0.0, s["L"]])
    P = Particles(x, y, th, vx, vy, w, fx, fy, tau, s["R"], 1 / s["m"], 1 / s["I"])
    law = Law(1.0, KAPPA, mu, 0.0, 0.0)
    # the kernel needs the forces of the state on entry
    pair_forces((x, y, vx, vy, w, s["R"]), s["L"], 0.0, (pi, pj), ft, law, 0.0, (fx, fy, tau),
                np.zeros(pi.size))
    K = Consts(law, gamma_g, dt, 1e-4, 0.0, 0.0, 0.3, 0.0, 0.0)
    _, _, _, stats = run_chunk(steps, P, box, (pi, pj), ft, (x.copy(), y.copy()), K, None)
    return x, y, vx, vy, w, box[0], stats


def energy(s, x, y, vx, vy, w, L):
    R = s["R"]
    i, j = np.triu_indices(x.size, 1)
    dx = x[j] - x[i]
    dy = y[j] - y[i]
    dx -= L * np.floor(dx / L + 0.5)
    dy -= L * np.floor(dy / L + 0.5)
    delta = R[i] + R[j] - np.hypot(dx, dy)
    pot = hertz_energy(delta, R[i] * R[j] / (R[i] + R[j])).sum()
    return 0.5 * np.sum(s["m"] * (vx**2 + vy**2) + s["I"] * w**2) + pot


def test_momentum_conserved_undamped_with_friction(rng):
    s = system(rng)
    p0 = np.array([np.sum(s["m"] * s["vx"]), np.sum(s["m"] * s["vy"])])
    x, y, vx, vy, w, L, stats = run(s, mu=0.5, dt=0.05, steps=4000)
    p1 = np.array([np.sum(s["m"] * vx), np.sum(s["m"] * vy)])
    assert stats[2] >= 1  # neighbour list was rebuilt along the way
    np.testing.assert_allclose(p1, p0, atol=1e-13)


def test_energy_conserved_frictionless_second_order(rng):
    s = system(rng)
    e0 = energy(s, s["x"], s["y"], s["vx"], s["vy"], s["w"], s["L"])
    drifts = []
    for dt in (0.08, 0.04):
        steps = int(round(160 / dt))
        out = run(s, mu=0.0, dt=dt, steps=steps)
        e = energy(s, *out[:6])
        drifts.append(abs(e - e0) / e0)
    assert drifts[1] < 1e-4
    # halving dt reduces the error by about 4 (velocity Verlet is second order)
    assert 2.0 < drifts[0] / drifts[1] < 8.0


def test_drag_dissipates(rng):
    s = system(rng)
    kin = lambda vx, vy, w: 0.5 * np.sum(s["m"] * (vx**2 + vy**2) + s["I"] * w**2)
    k0 = kin(s["vx"], s["vy"], s["w"])
    out = run(s, mu=0.3, dt=0.05, steps=2000, gamma_g=0.5)
    assert kin(*out[2:5]) < 1e-4 * k0


def test_flush_only_touches_subnormals():
    """_flush maps |v| < 2^-1022 to a zero of v's sign and leaves everything else (NaN too)."""
    from fricjam.packer.integrate import TINY, _flush

    assert TINY == np.finfo(float).tiny
    for v in (1.0, -3e-300, TINY, -TINY, 0.0, np.inf):
        assert _flush(v) == v
    for v in (5e-324, -5e-324, 0.5 * TINY):
        out = _flush(v)
        assert out == 0.0 and np.signbit(out) == np.signbit(v)
    assert np.isnan(_flush(np.nan))


def test_free_disc_decays_to_zero_not_to_a_subnormal():
    """Two far-apart discs under drag: without the flush a velocity decays to 5e-324 and stays
    there (each later step pays microcode assists); with it the velocity ends at an exact
    zero, and the positions are those of the unflushed decay (x + v dt == x for such v)."""
    x, y = np.array([1.0, 6.0]), np.array([1.0, 6.0])
    R = np.array([0.5, 0.5])
    s = dict(x=x, y=y, R=R, L=12.0, m=np.pi * R**2, I=0.5 * np.pi * R**4,
             vx=np.array([1e-3, -2e-3]), vy=np.array([3e-3, 0.0]), w=np.array([0.1, -0.2]))
    gamma, dt, steps = 0.5, 0.1, 20000
    xs, ys, vx, vy, w, _, _ = run(s, mu=0.3, dt=dt, steps=steps, gamma_g=gamma)
    assert np.all(vx == 0.0) and np.all(vy == 0.0) and np.all(w == 0.0)
    # the same decay in plain NumPy, without a flush: the kick/drift/close of integrate.py
    h, c = 0.5 * dt, 1.0 / (1.0 + 0.5 * dt * gamma)
    px, pvx = s["x"].copy(), s["vx"].copy()
    for _ in range(steps):
        pvx = pvx + h * (0.0 - gamma * pvx)
        px = px + pvx * dt
        pvx = (pvx + h * 0.0) * c
    assert np.any((pvx != 0.0) & (np.abs(pvx) < np.finfo(float).tiny))  # stuck subnormal
    np.testing.assert_array_equal(xs, px)


def _kick_drift_scalar():
    """The particle pass as one scalar loop per particle (wrap, minimum_image and _flush on
    each), compiled here: the reference for the vectorized integrate._kick_drift."""
    import numba

    from fricjam.packer.contacts import minimum_image
    from fricjam.packer.integrate import _close, _flush, _kick, wrap

    @numba.njit(error_model="numpy")
    def ref(x, y, th, vx, vy, w, fx, fy, tau, inv_m, inv_I, rx, ry, step, fused):
        gamma, h, c, dt, s, L, s_ref = step
        dmax2 = 0.0
        for k in range(x.shape[0]):
            if fused:
                a = _kick(_close(vx[k], fx[k], inv_m[k], h, c), fx[k] * inv_m[k], gamma, h)
                b = _kick(_close(vy[k], fy[k], inv_m[k], h, c), fy[k] * inv_m[k], gamma, h)
                e = _kick(_close(w[k], tau[k], inv_I[k], h, c), tau[k] * inv_I[k], gamma, h)
            else:
                a = _kick(vx[k], fx[k] * inv_m[k], gamma, h)
                b = _kick(vy[k], fy[k] * inv_m[k], gamma, h)
                e = _kick(w[k], tau[k] * inv_I[k], gamma, h)
            vx[k], vy[k], w[k] = _flush(a), _flush(b), _flush(e)
            x[k] = wrap((x[k] + vx[k] * dt) * s, L)
            y[k] = wrap((y[k] + vy[k] * dt) * s, L)
            th[k] += w[k] * dt
            ddx = minimum_image(x[k] - rx[k] * s_ref, L)
            ddy = minimum_image(y[k] - ry[k] * s_ref, L)
            dmax2 = max(dmax2, ddx * ddx + ddy * ddy)
        return dmax2

    return ref


def test_particle_pass_equals_scalar_reference(rng):
    """integrate._kick_drift (vectorized loops, the rare cases redone after) gives the scalar
    pass's bits on every array and the same maximum: positions on and beyond the box's edges
    (-0.0, -1e-17, L, 2.5 L, values that round onto L), subnormal, signed-zero, NaN and
    infinite velocities, reference positions half a box away, fused or not, box rescaled
    up, down or not at all."""
    from fricjam.packer.integrate import _kick_drift

    ref = _kick_drift_scalar()
    n, L = 2000, 31.7
    for fused in (True, False):
        for s in (1.0, 1.0000001, 0.9999999):
            x, y = rng.uniform(0, L, (2, n))
            x[:8] = [L - 1e-17, -1e-17, 0.0, -0.0, L, 2.5 * L, -1.5 * L, np.nextafter(L, 0)]
            y[:4] = [3 * L, -2.5 * L, np.nextafter(L, 0), -5e-324]
            th, vx, vy, w = rng.normal(size=n), *(1e-3 * rng.normal(size=(3, n)))
            vx[8:12] = [1e-310, -1e-310, 0.0, -0.0]
            vy[8], w[9] = np.nan, np.inf
            fx, fy, tau = 1e-4 * rng.normal(size=(3, n))
            fx[10] = 1e-320
            inv_m, inv_I = rng.uniform(1, 3, n), rng.uniform(3, 9, n)
            rx, ry = (x + 0.05 * rng.normal(size=n)) % L, (y + 0.05 * rng.normal(size=n)) % L
            rx[12:20] = (x[12:20] + 0.5 * L) % L
            a = [x, y, th, vx, vy, w, fx, fy, tau, inv_m, inv_I, rx, ry]
            b = [v.copy() for v in a]
            step = (0.3, 0.01, 1.0 / (1.0 + 0.01 * 0.3), 0.02, s, L, 1.00001)
            da, db = ref(*a, step, fused), _kick_drift(*b, step, fused)
            assert da == db or (np.isnan(da) and np.isnan(db))
            for u, v in zip(a, b):
                np.testing.assert_array_equal(u.view(np.int64), v.view(np.int64))
