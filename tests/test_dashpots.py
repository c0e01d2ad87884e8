"""The pairwise exact dashpot update (model §3, fricjam.packer.integrate.dashpot_sweep): each pair's
relative velocity relaxes exactly, momentum is conserved, the kinetic energy never grows
whatever the damping, the sweep agrees with a plain NumPy version, a free two-disc collision
loses the energy of the exact solution, and a run with it keeps every file contract."""
import math

import numpy as np
import pytest

from fricjam.packer.contacts import Law, pair_forces
from fricjam.packer.integrate import Consts, Particles, dashpot_coefficients, dashpot_sweep, run_chunk
from fricjam.packer.neighbors import build_pairs
from fricjam.params import ContactParams, ProtocolParams


def _discs(x, y, R, vx, vy, w):
    x, y, R, vx, vy, w = (np.array(a, dtype=float) for a in (x, y, R, vx, vy, w))
    m = np.pi * R**2
    z = np.zeros(x.size)
    return Particles(x, y, z.copy(), vx, vy, w, z.copy(), z.copy(), z.copy(), R, 1 / m,
                     1 / (0.5 * m * R**2))


def _relative(S, i, j, L):
    """(u_n, u_t) of the pair (i, j): the velocities the dashpots act on (model §2)."""
    dx, dy = S.x[j] - S.x[i], S.y[j] - S.y[i]
    dx -= L * round(dx / L)
    dy -= L * round(dy / L)
    r = math.hypot(dx, dy)
    nx, ny = dx / r, dy / r
    dvx, dvy = S.vx[j] - S.vx[i], S.vy[j] - S.vy[i]
    return dvx * nx + dvy * ny, -dvx * ny + dvy * nx - (S.R[i] * S.w[i] + S.R[j] * S.w[j])


def _sweep(S, L, edot, a, b, gamma_n, gamma_t, dt):
    """One sweep over the pairs (a, b) with the dashpots gamma_n, gamma_t over dt."""
    cn, ct = dashpot_coefficients(S.inv_m, S.inv_I, S.R, a, b, gamma_n, gamma_t, dt)
    dashpot_sweep(S, L, edot, a, b, cn, ct)


def _momenta(S):
    m = 1 / S.inv_m
    return np.array([np.sum(m * S.vx), np.sum(m * S.vy)])


def _kinetic(S):
    return 0.5 * np.sum(S.vx**2 / S.inv_m + S.vy**2 / S.inv_m + S.w**2 / S.inv_I)


@pytest.mark.parametrize("gamma", [0.01, 1.0, 1e3])
def test_one_pair_relaxes_exactly_and_conserves_momentum(gamma):
    """One touching pair: after a sweep over dt, u_n and u_t are their starting values times
    exp(-gamma M^-1 dt) (M^-1 the inverse effective masses of model §3), to rounding; the
    momentum is unchanged and the kinetic energy falls, for weak and for huge damping."""
    S = _discs([1.0, 1.9], [1.0, 1.3], [0.5, 0.45], [0.3, -0.1], [0.05, 0.2], [0.7, -0.4])
    L, dt = 10.0, 0.3
    un0, ut0 = _relative(S, 0, 1, L)
    p0, k0 = _momenta(S), _kinetic(S)
    _sweep(S, L, 0.0, np.array([0]), np.array([1]), gamma, gamma, dt)
    un, ut = _relative(S, 0, 1, L)
    mn = S.inv_m[0] + S.inv_m[1]
    mt = mn + S.R[0] ** 2 * S.inv_I[0] + S.R[1] ** 2 * S.inv_I[1]
    assert un == pytest.approx(un0 * math.exp(-gamma * mn * dt), rel=1e-12, abs=1e-15)
    # the tangential update after the normal one: u_t is untouched by the normal impulse
    assert ut == pytest.approx(ut0 * math.exp(-gamma * mt * dt), rel=1e-12, abs=1e-15)
    assert np.allclose(_momenta(S), p0, rtol=0, atol=1e-15)
    assert _kinetic(S) < k0


def test_the_affine_flow_enters_the_normal_velocity():
    """Under a box strain rate edot the normal dashpot damps (v_j - v_i).n + edot r: a pair at
    rest in the peculiar frame of a compressing box gets pushed apart, as the explicit law."""
    S = _discs([1.0, 1.9], [1.0, 1.0], [0.5, 0.5], [0.0, 0.0], [0.0, 0.0], [0.0, 0.0])
    _sweep(S, 10.0, -1e-3, np.array([0]), np.array([1]), 1.0, 0.0, 0.5)
    assert S.vx[1] > 0 > S.vx[0] and S.vx[1] == -S.vx[0]


def _sweep_numpy(x, y, vx, vy, w, R, m, I, pi, pj, L, edot, gn, gt, dt):
    """The sweep in plain Python and NumPy, pair by pair (the reference)."""
    vx, vy, w = vx.copy(), vy.copy(), w.copy()
    for i, j in zip(pi, pj):
        d = np.array([x[j] - x[i], y[j] - y[i]])
        d -= L * np.floor(d / L + 0.5)
        r = np.linalg.norm(d)
        if r >= R[i] + R[j]:
            continue
        n = d / r
        t = np.array([-n[1], n[0]])
        mn = 1 / m[i] + 1 / m[j]
        un = (vx[j] - vx[i]) * n[0] + (vy[j] - vy[i]) * n[1] + edot * r
        J = un * np.expm1(-gn * mn * dt) / mn
        vx[j], vy[j] = vx[j] + J * n[0] / m[j], vy[j] + J * n[1] / m[j]
        vx[i], vy[i] = vx[i] - J * n[0] / m[i], vy[i] - J * n[1] / m[i]
        mt = mn + R[i] ** 2 / I[i] + R[j] ** 2 / I[j]
        ut = (vx[j] - vx[i]) * t[0] + (vy[j] - vy[i]) * t[1] - (R[i] * w[i] + R[j] * w[j])
        J = ut * np.expm1(-gt * mt * dt) / mt
        vx[j], vy[j] = vx[j] + J * t[0] / m[j], vy[j] + J * t[1] / m[j]
        vx[i], vy[i] = vx[i] - J * t[0] / m[i], vy[i] - J * t[1] / m[i]
        w[i] -= R[i] * J / I[i]
        w[j] -= R[j] * J / I[j]
    return vx, vy, w


def test_the_sweep_equals_a_numpy_reference_on_a_dense_fluid(rng):
    """40 discs at phi = 0.85 (many touching pairs, pairs across the boundary): the compiled
    sweep equals the reference to rounding; momentum conserved, kinetic energy lowered."""
    from fricjam.packer.pack import remove_overlaps

    n = 40
    R = rng.uniform(0.4, 0.6, n)
    L = float(np.sqrt(np.sum(np.pi * R**2) / 0.85))
    x, y = rng.uniform(0, L, (2, n))
    remove_overlaps(x, y, R, L, 0.05, 1000)
    S = _discs(x, y, R, *rng.normal(0, 0.1, (3, n)))
    pi, pj = build_pairs(S.x, S.y, S.R, L, 0.3)
    m, I = 1 / S.inv_m, 1 / S.inv_I
    ref = _sweep_numpy(S.x, S.y, S.vx, S.vy, S.w, S.R, m, I, pi, pj, L, 2e-3, 0.7, 0.4, 0.5)
    p0, k0 = _momenta(S), _kinetic(S)
    _sweep(S, L, 2e-3, pi, pj, 0.7, 0.4, 0.5)
    for got, want in zip((S.vx, S.vy, S.w), ref):
        assert np.allclose(got, want, rtol=1e-12, atol=1e-14)
    assert np.allclose(_momenta(S), p0, rtol=0, atol=1e-13)
    assert _kinetic(S) < k0


def _collide(gamma_n, dt, update, v0=0.02):
    """Two discs of radius 0.5 meeting head on at relative speed v0 in a fixed box, no drag,
    no friction; returns their relative normal speed after they separate."""
    S = _discs([2.0, 3.0], [2.0, 2.0], [0.5, 0.5], [0.5 * v0, -0.5 * v0], [0, 0], [0, 0])
    L = 20.0
    in_force = gamma_n if update == "explicit" else 0.0
    law = Law(1.0, 2 / 3, 0.0, in_force, 0.0)
    pi, pj = build_pairs(S.x, S.y, S.R, L, 0.3)
    ft = np.zeros(pi.size)
    pair_forces((S.x, S.y, S.vx, S.vy, S.w, S.R), L, 0.0, (pi, pj), ft, law, 0.0,
                (S.fx, S.fy, S.tau), np.zeros(pi.size))
    sub = gamma_n if update == "pairwise" else 0.0
    K = Consts(law, 0.0, dt, 1.0, 0.0, 0.0, 0.3, sub, 0.0)
    box = np.array([L, 0.0, L])
    ref = (S.x.copy(), S.y.copy())
    steps = int(round(200.0 / dt))  # the contact lasts about 6 time units at v0 = 0.02
    pairs, ft, ref, _ = run_chunk(steps, S, box, (pi, pj), ft, ref, K, None)
    assert S.x[1] - S.x[0] > 1.0  # separated
    return S.vx[1] - S.vx[0]


def _exact(gamma_n, v0=0.02):
    """The collision's exact outgoing speed: m* d'' = -sqrt(R_eff) d^(3/2) - gamma d' from
    d = 0, d' = v0 until d = 0 again (scipy, rtol 1e-11)."""
    from scipy.integrate import solve_ivp

    m = np.pi * 0.25
    mstar, reff = m / 2, 0.25

    def f(t, s):
        d, v = s
        return [v, (-math.sqrt(reff) * max(d, 0.0) ** 1.5 - gamma_n * v) / mstar]

    out = lambda t, s: s[0] + 0.0 if t > 1e-6 else 1.0  # noqa: E731
    out.terminal, out.direction = True, -1
    sol = solve_ivp(f, (0, 1e4), [0.0, v0], events=out, rtol=1e-11, atol=1e-14)
    return -sol.y_events[0][0][1]


@pytest.mark.parametrize("gamma_n", [0.02, 0.05])
def test_a_free_collision_loses_the_exact_energy(gamma_n):
    """Head-on Hertz collision with a normal dashpot (restitution 0.83 and 0.62; the contact
    lasts about 6 time units, its tau_c about 2): the pairwise update gives the exact outgoing
    speed to 1 % at dt = 0.1 and converges with dt (8x smaller dt: more than 2x smaller
    error; first order, the splitting's order, and the end of the contact, where the dashpot
    holds the discs, is resolved to dt); the explicit update integrates the same equation."""
    v_exact = _exact(gamma_n)
    assert 0.5 < v_exact / 0.02 < 0.9  # a real loss
    err = {dt: abs(_collide(gamma_n, dt, "pairwise") - v_exact) / v_exact for dt in (0.2, 0.1, 0.025)}
    assert err[0.1] < 0.01 and err[0.025] < err[0.2] / 2
    assert abs(_collide(gamma_n, 0.025, "explicit") - v_exact) / v_exact < 0.01


def test_pairwise_needs_no_dt_cap_and_fire_refuses_it():
    from fricjam.packer.pack import Setup
    from fricjam.params import contact_time

    su = Setup.of(16, 0, ContactParams(mu=0.3), 1e-4, ProtocolParams(gamma_n=10.0, gamma_t=10.0))
    assert su.dt == 0.5 * contact_time(1e-4) and su.consts.dash_n == su.gamma_n > 0
    with pytest.raises(ValueError, match="'dashpot_update'"):
        ProtocolParams(integrator="fire", gamma_n=0.1)
    ProtocolParams(integrator="fire", gamma_n=0.1, dashpot_update="explicit")
    with pytest.raises(ValueError, match="'dashpot_update' = 'implicit'"):
        ProtocolParams(dashpot_update="implicit")


def test_the_key_is_recorded_and_hashed_only_with_dashpots():
    """Without dashpots dashpot_update changes nothing: not an attribute, not in a tree's name,
    not in pack's version; an explicit dashpot tree keeps the name it had before the key."""
    from fricjam.params import PROTOCOL_DEFAULTS, PROTOCOL_PRESETS
    from fricjam.store.paths import tree_root
    from fricjam.versions import pack_version

    assert "dashpot_update" not in ProtocolParams().as_attrs()
    assert ProtocolParams(gamma_n=0.1).as_attrs()["dashpot_update"] == "pairwise"
    root = lambda **kw: tree_root({**PROTOCOL_DEFAULTS, **kw}, PROTOCOL_DEFAULTS, PROTOCOL_PRESETS)  # noqa: E731
    assert root(gamma_g=0.2) == root(gamma_g=0.2, dashpot_update="explicit")
    assert root(gamma_n=0.1, dashpot_update="explicit") != root(gamma_n=0.1)
    assert pack_version(dict(gamma_n=0.0, dashpot_update="explicit")) == pack_version({})
    assert pack_version(dict(gamma_n=0.1)) != pack_version(dict(gamma_n=0.1, dashpot_update="explicit"))


def test_old_trees_keep_their_names():
    """The hash of a protocol without the key, as trees were named before it (json of the
    sorted values), is the name now: no packing of an earlier study reruns."""
    import hashlib
    import json

    from fricjam.params import PROTOCOL_DEFAULTS, PROTOCOL_PRESETS
    from fricjam.store.paths import tree_root

    for extra in (dict(gamma_g=0.2), dict(gamma_n=0.5, gamma_t=0.5, dashpot_update="explicit")):
        full = {**PROTOCOL_DEFAULTS, **extra}
        old = {k: v for k, v in sorted(full.items())
               if k != "dashpot_update" and not (k == "barostat_time_ref_n" and v is None)}
        h = hashlib.sha256(json.dumps(old, sort_keys=True, default=str).encode()).hexdigest()[:12]
        assert tree_root(full, PROTOCOL_DEFAULTS, PROTOCOL_PRESETS) == f"results/protocol-{h}"


def test_the_two_updates_prepare_the_same_packings_statistically():
    """Faithfulness at N = 64 (the study's test at N = 256 is benchmarks/RESULTS.md §31):
    gamma_n = gamma_t = 0.05 at mu = 0.3, p = 1e-4, 12 seeds: z and n_m of the pairwise and
    the explicit update agree within 3 combined standard errors, and the pairwise one took
    the full step (the explicit one, capped, many more steps)."""
    from fricjam.spectrum.classify import classify
    from fricjam.store.contactset import from_packing
    from fricjam.packer.pack import prepare

    out = {}
    for update in ("explicit", "pairwise"):
        pr = ProtocolParams(gamma_n=0.05, gamma_t=0.05, dashpot_update=update)
        rows = []
        for seed in range(12):
            pk = prepare(64, seed, ContactParams(mu=0.3), 1e-4, pr, progress=None)
            assert pk.attrs["converged"] == 1
            c = classify(from_packing(pk), 64, 0.3, eps_f=1e-5)
            rows.append((c["z"], c["n_m"], pk.attrs["steps"]))
        out[update] = np.array(rows)
    for k in (0, 1):
        a, b = out["explicit"][:, k], out["pairwise"][:, k]
        se = math.hypot(a.std(ddof=1), b.std(ddof=1)) / math.sqrt(12)
        assert abs(a.mean() - b.mean()) <= 3 * max(se, 1e-3), (k, a.mean(), b.mean(), se)
    assert np.median(out["explicit"][:, 2]) > 2 * np.median(out["pairwise"][:, 2])
