"""The pair loop of the contact law (model §2): forces and torques of every contact.

Contract
--------
The law is a fixed chain of small pure ``numba.njit`` kernels over scalars, evaluated per
pair in :func:`pair_forces`:

    geometry -> normal (the law's, fricjam.law) -> damping (dashpots) -> Coulomb limit ->
    tangential (the incremental spring with the law's k_t) -> force and torque.

The normal force and the two stiffnesses come from the law module named by ``Law.code``
(:mod:`fricjam.law`: Hertz–Mindlin, the default, or linear springs), compiled by
:mod:`fricjam.law.compiled`; this module writes no exponent of a law.

Conventions (model §2): for a pair (i, j), r_ij = r_j - r_i (minimum image), n = r_ij/|r_ij|,
t = (-n_y, n_x), delta = R_i + R_j - |r_ij|. Forces on j are +f_n n + f_t t, on i the
opposite; torques are -R_i f_t on i and -R_j f_t on j. Relative tangential velocity of the
contact point (j relative to i): v_t = (v_j - v_i).t - (R_i w_i + R_j w_j).

Units: lengths in mean diameters, forces in k_n0 (mean diameter)^2, time in
sqrt(density (mean diameter)^2 / k_n0). Arrays are float64, shapes given per function.

The static contact structure of a finished packing, used by classification and by the
dynamical matrix, is :class:`fricjam.store.contactset.ContactSet` (NumPy only, so the light stages
never import numba).
"""
from __future__ import annotations

from collections import namedtuple

import numba

import fricjam.kernel_cache  # noqa: F401  (before any kernel: numba's cache folder)
import numpy as np

from fricjam.store.contactset import separations
from fricjam.law import get as get_law
from fricjam.law.compiled import normal, tangential

# ---------------------------------------------------------------------------------------
# scalar kernels (each one equation of model §2)
# ---------------------------------------------------------------------------------------


@numba.njit(cache=True, error_model="numpy", inline="always")
def minimum_image(d, L):
    """Minimum-image component of a separation d in a periodic box of side L.

    Equal to d - L floor(d/L + 1/2) for every d; the division is done only for the few pairs
    that cross the boundary (|d| > L/2), which is where the pair loop spent its time.
    """
    if d > 0.5 * L or d < -0.5 * L:
        return d - L * np.floor(d / L + 0.5)
    return d


@numba.njit(cache=True, error_model="numpy", inline="always")
def geometry(dx, dy, Ri, Rj):
    """Centre distance r, unit normal n = r_ij/r (i -> j) and overlap delta = Ri + Rj - r."""
    r = np.sqrt(dx * dx + dy * dy)
    inv_r = 1.0 / r
    return r, dx * inv_r, dy * inv_r, Ri + Rj - r


@numba.njit(cache=True, error_model="numpy", inline="always")
def dashpot(gamma, v):
    """Linear dashpot force -gamma v on a relative velocity v (normal or tangential)."""
    return -gamma * v


@numba.njit(cache=True, error_model="numpy", inline="always")
def dashpot_impulse(gamma, u, inv_mass, dt):
    """The impulse J of a dashpot -gamma u over dt, integrated exactly (model §3, the pairwise
    update): a relative velocity u whose two ends have the inverse effective mass inv_mass
    (J changes u by J inv_mass) relaxes as u e^(-gamma inv_mass dt), so
    J = u (e^(-gamma inv_mass dt) - 1) / inv_mass; |J inv_mass| <= |u| for every dt."""
    return u * np.expm1(-gamma * inv_mass * dt) / inv_mass


@numba.njit(cache=True, error_model="numpy", inline="always")
def mindlin_increment(f_t, k_t, v_t, dt):
    """Incremental Mindlin spring, force-history form: f_t <- f_t - k_t v_t dt (model §2)."""
    return f_t - k_t * v_t * dt


@numba.njit(cache=True, error_model="numpy", inline="always")
def coulomb_limit(f_t, mu, f_n):
    """Coulomb cap |f_t| <= mu f_n on the elastic tangential force; returns (f_t, sliding)."""
    cap = mu * f_n
    if f_t > cap:
        return cap, True
    if f_t < -cap:
        return -cap, True
    return f_t, False


# ---------------------------------------------------------------------------------------
# the pair loop
# ---------------------------------------------------------------------------------------


Law = namedtuple("Law", "kn0 kappa mu gamma_n gamma_t code", defaults=(0,))
Law.__doc__ = """The contact law's constants (model §2): kn0 (the law's prefactor: Hertz's,
or the linear spring constant), kappa = k_t/k_n, mu, the dashpots gamma_n, gamma_t (force per
velocity, already scaled), and code, the law's ``CODE`` (0: hertz_mindlin, the default;
fricjam.law); a plain tuple that compiled code unpacks once."""


@numba.njit(cache=True, error_model="numpy", inline="always")
def touching(dx, dy, Ri, Rj):
    """Contact test r^2 < (R_i + R_j)^2 on the minimum-image separation (dx, dy)."""
    s = Ri + Rj
    return dx * dx + dy * dy < s * s


@numba.njit(cache=True, error_model="numpy", inline="always")
def pair_contact(dx, dy, Ri, Rj, dvx, dvy, wi, wj, f_t, R_eff, law, edot, dt):
    """The law for one touching pair (model §2, eqs. 1-4), the one place that evaluates it,
    on scalars (the passes test :func:`touching` first and load velocities only then).

    dx, dy : minimum-image r_j - r_i; Ri, Rj radii; dvx, dvy = v_j - v_i; wi, wj angular
    velocities; f_t its elastic tangential history; R_eff = R_i R_j / (R_i + R_j), or a
    negative number to compute it here. Returns (f_n, f_el, ft_tot, gx, gy, f_n r): f_el is
    the new elastic history (the Mindlin increment with the half-step velocities, capped at
    mu f_n), ft_tot = f_el plus the tangential dashpot, (gx, gy) the force on j (minus it on
    i). (Scalars: arrays passed to a helper inside a loop cost numba a reference count per
    call.)
    """
    kn0, kappa, mu, gamma_n, gamma_t, code = law
    r, nx, ny, delta = geometry(dx, dy, Ri, Rj)
    tx = -ny
    ty = nx
    if R_eff < 0.0:
        R_eff = Ri * Rj / (Ri + Rj)
    f_n, k_n = normal(code, delta, R_eff, kn0)
    v_t = dvx * tx + dvy * ty - (Ri * wi + Rj * wj)
    f_el, _ = coulomb_limit(mindlin_increment(f_t, tangential(code, k_n, kappa), v_t, dt), mu, f_n)
    fn_tot = f_n
    if gamma_n != 0.0:  # f_n + (-0 v_n) is f_n to the bit (f_n > 0): skip the dashpot
        fn_tot = f_n + dashpot(gamma_n, dvx * nx + dvy * ny + edot * r)
    ft_tot = f_el + dashpot(gamma_t, v_t)
    gx = fn_tot * nx + ft_tot * tx
    gy = fn_tot * ny + ft_tot * ty
    return f_n, f_el, ft_tot, gx, gy, f_n * r


@numba.njit(cache=True, error_model="numpy")
def pair_forces(q, L, edot, pairs, ft, law, dt, f, fn_pair, reff=None):
    """Forces and torques of all pairs, one pass in pair order; updates the history ft in place.

    q : (x, y, vx, vy, w, R), each (N,): positions, peculiar velocities, angular velocities,
    radii. L : box side; edot : box strain rate dlnL/dt (the affine velocity edot * r enters
    v_n). pairs : (pi, pj), (P,) candidate pairs (the neighbour list, sorted by (i, j));
    ft : (P,) elastic tangential force history. law : :class:`Law`. dt : time step of the
    Mindlin increment (0 evaluates forces without advancing history).
    f : (fx, fy, tau), (N,) outputs, overwritten; fn_pair : (P,) output, the elastic f_n of
    each pair (0 if not in contact): the very value the Coulomb cap used, so f_t and f_n of a
    stored contact are consistent to the last bit; pass an empty array to skip it (the
    integrator does: only the static state needs it).
    reff : optional (P,) effective radii R_i R_j / (R_i + R_j) of the pairs (:func:`pair_reff`,
    the same operations, so the same bits); the integrator passes them, which takes a
    division off the critical path of every contact (15 % of a step at N = 1000).
    Returns (virial sum_c f_n r, number of contacts). A pair with delta <= 0 loses its history.
    Each disc's force is summed over its contacts in pair order, starting from 0: the order
    :func:`pair_forces_threaded` reproduces, so both give the same bits.
    """
    x, y, vx, vy, w, R = q
    pi, pj = pairs
    fx, fy, tau = f
    fx[:] = 0.0
    fy[:] = 0.0
    tau[:] = 0.0
    virial = 0.0
    n_contacts = 0
    store = fn_pair.shape[0] > 0
    for c in range(pi.shape[0]):
        i = np.uint64(pi[c])  # unsigned: no negative-index fix-up on the particle accesses
        j = np.uint64(pj[c])
        dx = minimum_image(x[j] - x[i], L)
        dy = minimum_image(y[j] - y[i], L)
        if not touching(dx, dy, R[i], R[j]):
            ft[c] = 0.0
            if store:
                fn_pair[c] = 0.0
            continue
        f_n, f_el, ft_tot, gx, gy, vr = pair_contact(
            dx, dy, R[i], R[j], vx[j] - vx[i], vy[j] - vy[i], w[i], w[j], ft[c],
            -1.0 if reff is None else reff[c], law, edot, dt)
        ft[c] = f_el
        if store:
            fn_pair[c] = f_n
        fx[j] += gx
        fy[j] += gy
        fx[i] -= gx
        fy[i] -= gy
        tau[i] -= R[i] * ft_tot
        tau[j] -= R[j] * ft_tot
        virial += vr
        n_contacts += 1
    return virial, n_contacts


@numba.njit(cache=True, error_model="numpy", parallel=True)
def _domain_pass(q, L, edot, law, dt, f, own_start, domains):
    """The threaded force pass on slot-ordered arrays (:func:`fricjam.packer.neighbors.strips`):
    thread t owns the discs of its strip, one contiguous block of slots, and walks its own
    copy of every pair that touches one of them, in pair order
    (:func:`fricjam.packer.neighbors.domains`), adding the force to the ends it owns. A pair across
    two strips has a copy in both, evaluated by both threads from the same history with the
    same operations, so both copies stay equal to the bit; each entry's f_n r goes to vre[e]
    (0 if not in contact). No two threads write one cache line but at a block's ends."""
    x, y, vx, vy, w, R = q
    fx, fy, tau = f
    sub_start, dsi, dsj, down_i, down_j, dreff, dft, _, _, vre = domains
    for t in numba.prange(own_start.shape[0] - 1):
        # unsigned indices: no negative-index fix-up on the accesses (integrate._take)
        for k in range(np.uint64(own_start[t]), np.uint64(own_start[t + 1])):
            fx[k] = 0.0
            fy[k] = 0.0
            tau[k] = 0.0
        for e in range(np.uint64(sub_start[t]), np.uint64(sub_start[t + 1])):
            i = np.uint64(dsi[e])
            j = np.uint64(dsj[e])
            dx = minimum_image(x[j] - x[i], L)
            dy = minimum_image(y[j] - y[i], L)
            if not touching(dx, dy, R[i], R[j]):
                dft[e] = 0.0
                vre[e] = 0.0
                continue
            f_n, f_el, ft_tot, gx, gy, vrc = pair_contact(
                dx, dy, R[i], R[j], vx[j] - vx[i], vy[j] - vy[i], w[i], w[j], dft[e], dreff[e],
                law, edot, dt)
            dft[e] = f_el
            vre[e] = vrc
            if down_i[e]:  # this thread owns i
                fx[i] -= gx
                fy[i] -= gy
                tau[i] -= R[i] * ft_tot
            if down_j[e]:  # this thread owns j
                fx[j] += gx
                fy[j] += gy
                tau[j] -= R[j] * ft_tot


@numba.njit(cache=True, error_model="numpy")
def pair_forces_threaded(q, L, edot, law, dt, f, own_start, domains):
    """:func:`pair_forces` on numba's threads, to the bit, on slot-ordered copies of the
    particle arrays (q, f; :func:`fricjam.packer.neighbors.strips`, own_start its blocks); the
    history lives in the domains' copies (:func:`fricjam.packer.neighbors.domains`, back to one
    array with :func:`fricjam.packer.neighbors.domain_history`).

    Each disc sums its contacts in pair order from 0, as in the serial pass (no atomic
    adds); the virial is then summed in pair order on one thread: every result is
    independent of the number of threads. Returns (virial, contacts).
    """
    _domain_pass(q, L, edot, law, dt, f, own_start, domains)
    ecode, vre = domains[8], domains[9]
    virial = 0.0
    n_contacts = 0
    for c in range(ecode.shape[0]):  # + 0 (a pair not in contact) leaves the sum's bits
        v = vre[np.uint64(ecode[c])]
        virial += v
        n_contacts += v != 0.0  # f_n r > 0 for a pair in contact
    return virial, n_contacts


@numba.njit(cache=True, error_model="numpy")
def pair_reff(R, pi, pj):
    """Effective radius R_i R_j / (R_i + R_j) of every pair (P,), as pair_forces computes it."""
    out = np.empty(pi.shape[0])
    for c in range(pi.shape[0]):
        Ri = R[pi[c]]
        Rj = R[pj[c]]
        out[c] = Ri * Rj / (Ri + Rj)
    return out


def pair_forces_numpy(x, y, vx, vy, w, R, L, edot, pi, pj, ft, kn0, kappa, mu, gamma_n, gamma_t,
                      dt, law=None):
    """Plain NumPy evaluation of :func:`pair_forces` (reference for tests), with the law
    module's NumPy twins (law: a name of fricjam.law.LAWS, None the default).

    Returns (fx, fy, tau, ft_new, virial, n_contacts); inputs are not modified.
    """
    model = get_law(law)
    dx, dy, r = separations(x, y, pi, pj, L)
    s = R[pi] + R[pj]
    on = r < s
    delta = np.where(on, s - r, 0.0)
    nx, ny = dx / r, dy / r
    tx, ty = -ny, nx
    R_eff = R[pi] * R[pj] / s
    f_n, k_n = model.normal_numpy(delta, R_eff, kn0)
    dvx, dvy = vx[pj] - vx[pi], vy[pj] - vy[pi]
    v_n = dvx * nx + dvy * ny + edot * r
    v_t = dvx * tx + dvy * ty - (R[pi] * w[pi] + R[pj] * w[pj])
    f_el = np.clip(ft - model.tangential(k_n, kappa) * v_t * dt, -mu * f_n, mu * f_n)
    f_el = np.where(on, f_el, 0.0)
    fn_tot = np.where(on, f_n - gamma_n * v_n, 0.0)
    ft_tot = np.where(on, f_el - gamma_t * v_t, 0.0)
    gx, gy = fn_tot * nx + ft_tot * tx, fn_tot * ny + ft_tot * ty
    N = x.shape[0]
    fx = np.bincount(pj, gx, N) - np.bincount(pi, gx, N)
    fy = np.bincount(pj, gy, N) - np.bincount(pi, gy, N)
    tau = -np.bincount(pi, R[pi] * ft_tot, N) - np.bincount(pj, R[pj] * ft_tot, N)
    return fx, fy, tau, f_el, float(np.sum(f_n * r)), int(on.sum())
