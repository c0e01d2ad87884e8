"""Damped Newtonian dynamics of discs in a barostatted periodic box (model §3).

Contract
--------
:func:`run_chunk` (damped dynamics) and :func:`run_chunk_fire` (FIRE relaxation, the same
pieces and a FIRE update after each step) advance a :class:`Particles` bundle by up to
``nsteps`` velocity-Verlet steps entirely in compiled code, with the constants of one
:class:`Consts` tuple built once from the frozen parameters, rebuilding the neighbour list
when the Verlet criterion asks for it and carrying the tangential history across rebuilds. Per step:

1. half kick  v <- v + dt/2 (F/m - gamma_g v)       (x, y and the rotation w alike)
2. drift      r <- r + v dt, then affine rescaling r <- r e^(edot dt), L <- L e^(edot dt)
3. forces at the new positions, the Mindlin increment using the half-step velocities, so the
   stored history is exactly the one of the stored positions (no step lag);
4. half kick  v <- (v + dt/2 F/m) / (1 + gamma_g dt/2)   (semi-implicit drag); fused with
   steps 1-2 of the next step in one pass over the particles (the same operations in the
   same order, so bit-identical to separate passes)
5. barostat   edot <- clip(gain * ln(p / p_target), -rate, rate), p = sum f_n r / (2 L^2),
   with gain = (2/3) delta_p / tau_p: near the target a relative pressure error eps needs a
   strain of about (2/3) delta_p eps (Hertz, p ~ delta^(3/2)), so the error relaxes on the
   time tau_p whatever the pressure. The logarithm saturates at the rate cap when p -> 0
   (the fluid is compressed at the largest rate) and grows only slowly above the target.
6. dashpots   with pairwise contact dashpots (Consts.dash_n, dash_t > 0) only: after the
   closing kick (then not fused), :func:`dashpot_sweep` relaxes each touching pair's
   relative normal and tangential velocity exactly over dt, pair by pair in list order (a
   Lie splitting of the dissipation from the rest of the step, first order in dt; stable
   for any damping, so dt is c_dt tau_c whatever the dashpots). The Mindlin history sees the
   relative motion of the half-step velocities that move the discs, as before. The sweep is
   serial in list order in both layouts, so it has the same bits for any number of threads.

Velocities are peculiar (relative to the affine flow edot * r); the drag acts on them, as
model §2 requires. For isotropic rescaling the affine flow has no tangential component, so it
enters only the normal dashpot. The barostat is first order and rate-limited: the box strain
rate never exceeds ``rate`` and falls to zero at the target, and its gain is scaled with the
overlap so that one step never strains the box by more than a small fraction of delta_p
(a gain fixed in strain rate makes the box oscillate every step at low p).

With ``threads`` an integer (None: the serial passes) the particle pass, the pair forces
and most of a neighbour rebuild (the list's rows, the layout's copies, the domains) run on
numba's threads (``numba.set_num_threads``), every reduction in a fixed order (maxima
exact, each disc's forces summed in pair order, the virial in pair order on one thread): the
state after any number of steps is the same to the bit for every number of threads
(tests/test_pack.py, tests/test_contacts.py).
``threads`` is None or an integer so that numba prunes the other branch before typing: the
serial kernel never compiles the threaded passes (a cold compile of 47 s instead of 80 here).

Units: as in :mod:`fricjam.packer.contacts`; gamma_g and rate in 1/time (already divided by tau_c).
"""
from __future__ import annotations

from collections import namedtuple

import numba

import fricjam.kernel_cache  # noqa: F401  (before any kernel: numba's cache folder)
import numpy as np

from fricjam.packer.contacts import (dashpot_impulse, minimum_image, pair_forces, pair_forces_threaded,
                              pair_reff, touching)
from fricjam.packer.neighbors import (build_pairs, build_pairs_threaded, domain_history, domains,
                               strips, transfer_history, verlet_exceeded)

# The smallest normal float64, 2^-1022. A velocity below it in magnitude is set to zero (see
# :func:`_flush`): a rattler's velocity decays under the drag into the subnormal range and
# sticks there (5e-324 (1 - h gamma) / (1 + h gamma) rounds back to 5e-324), and every
# operation on it costs a microcode assist (the step at N = 1000 ran up to 1.7x slower
# after 20 000 steps, benchmarks/RESULTS.md §21.1).
TINY = 2.2250738585072014e-308

Particles = namedtuple("Particles", "x y th vx vy w fx fy tau R inv_m inv_I")
Particles.__doc__ = """The particle state, each field (N,) float64: positions, angle, peculiar
velocities, angular velocity, force and torque (of the current state), radius, 1/m, 1/I."""

Consts = namedtuple("Consts", "law gamma_g dt p_target rate gain skin dash_n dash_t")
Consts.__doc__ = """The integrator's constants: law (fricjam.packer.contacts.Law), drag gamma_g
[1/time], time step dt (FIRE: its first dt), target pressure, barostat rate cap [1/time]
(0: fixed box) and gain (2/3) delta_p / tau_p, Verlet skin [mean diameters], and the
contact dashpots of the pairwise substep dash_n, dash_t [force / velocity] (0, 0: none; the
law's own gamma_n, gamma_t are then the explicit ones, if any)."""


@numba.njit(cache=True, error_model="numpy", inline="always")
def wrap(xk, L):
    """xk - L floor(xk / L), with the division only when xk is more than one box away."""
    if xk >= L:
        xk -= L
        if xk >= L:
            return xk - L * np.floor(xk / L)
    elif xk < 0.0:
        xk += L
        if xk < 0.0:
            return xk - L * np.floor(xk / L)
    return xk


@numba.njit(cache=True, error_model="numpy", inline="always")
def _kick(v, a, gamma, h):
    """Half kick with explicit drag, v + dt/2 (a - gamma v) (step 1)."""
    return v + h * (a - gamma * v)


@numba.njit(cache=True, error_model="numpy", inline="always")
def _close(v, f, inv_m, h, c):
    """Closing half kick with semi-implicit drag, (v + dt/2 f/m) / (1 + gamma dt/2) (step 4)."""
    return (v + h * f * inv_m) * c


@numba.njit(cache=True, error_model="numpy", inline="always")
def _flush(v):
    """v, or a zero of its sign if |v| < TINY (subnormal); NaN is kept. Positions keep their
    bits: x + v dt == x for such v whenever |x| > 2e-292."""
    z = np.copysign(0.0, v)  # both sides first: a select, which LLVM vectorizes
    return z if abs(v) < TINY else v


@numba.njit(cache=True, error_model="numpy", inline="always")
def _wrap_once(u, L):
    """The first stage of :func:`wrap`: u - L if u >= L, u + L if u < 0, else u."""
    return u - L if u >= L else (u + L if u < 0.0 else u)


@numba.njit(cache=True, error_model="numpy")
def _kick_drift(x, y, th, vx, vy, w, fx, fy, tau, inv_m, inv_I, ref_x, ref_y, step, fused):
    """Steps 1-2 for every particle (fused: step 4 of the last step first): the kicks, then
    drift, affine rescaling and wrap; returns the largest squared non-affine displacement
    from (ref_x, ref_y) rescaled by s_ref since the last neighbour build. step = (gamma,
    h = dt/2, c = 1/(1 + h gamma), dt, s, L, s_ref).

    Each particle gets the operations of one scalar pass (_flush, wrap, minimum_image; the
    reference in tests/test_integrate.py), in loops LLVM vectorizes: the kicks, then the
    drift with the common case of wrap and minimum_image only, every particle that needs
    more (a coordinate still outside [0, L) after one shift, a displacement beyond L/2)
    flagged and redone exactly afterwards, then the maximum in particle order. The same bits,
    2.1x faster at N = 1000 (benchmarks/RESULTS.md §22.2). (Arrays as arguments: unpacked from
    the Particles bundle in the loop's own function, the pass ran 12 % slower.)"""
    gamma, h, c, dt, s, L, s_ref = step
    n = x.shape[0]
    if fused:  # loops with a constant `fused`: no branch inside
        for k in range(n):
            vx[k] = _flush(_kick(_close(vx[k], fx[k], inv_m[k], h, c), fx[k] * inv_m[k], gamma, h))
            vy[k] = _flush(_kick(_close(vy[k], fy[k], inv_m[k], h, c), fy[k] * inv_m[k], gamma, h))
        for k in range(n):
            w[k] = _flush(_kick(_close(w[k], tau[k], inv_I[k], h, c), tau[k] * inv_I[k], gamma, h))
            th[k] += w[k] * dt
    else:
        for k in range(n):
            vx[k] = _flush(_kick(vx[k], fx[k] * inv_m[k], gamma, h))
            vy[k] = _flush(_kick(vy[k], fy[k] * inv_m[k], gamma, h))
        for k in range(n):
            w[k] = _flush(_kick(w[k], tau[k] * inv_I[k], gamma, h))
            th[k] += w[k] * dt
    d2 = np.empty(n)
    redo = np.empty(n, np.uint8)  # bit 1: x, bit 2: y needs the rest of wrap; any: redo d2
    hl = 0.5 * L
    flagged = 0
    for k in range(n):
        ux = (x[k] + vx[k] * dt) * s
        uy = (y[k] + vy[k] * dt) * s
        xk, yk = _wrap_once(ux, L), _wrap_once(uy, L)
        dx, dy = xk - ref_x[k] * s_ref, yk - ref_y[k] * s_ref
        bx = ((ux >= L) & (xk >= L)) | ((ux < 0.0) & (xk < 0.0))  # wrap's second stage
        by = ((uy >= L) & (yk >= L)) | ((uy < 0.0) & (yk < 0.0))
        far = (dx > hl) | (dx < -hl) | (dy > hl) | (dy < -hl)  # minimum_image's division
        x[k], y[k] = xk, yk
        d2[k] = dx * dx + dy * dy
        redo[k] = np.uint8(bx) | np.uint8(2 * by) | np.uint8(4 * far)
        flagged += bx | by | far
    if flagged:
        _redo(x, y, ref_x, ref_y, L, s_ref, d2, redo)
    dmax2 = 0.0
    for k in range(n):
        dmax2 = max(dmax2, d2[k])
    return dmax2


@numba.njit(cache=True, error_model="numpy")
def _redo(x, y, ref_x, ref_y, L, s_ref, d2, redo):
    """The flagged particles of :func:`_kick_drift`: wrap's second stage where bit 1 (x) or
    2 (y) of redo is set, then d2 with minimum_image."""
    for k in range(x.shape[0]):
        if redo[k]:
            if redo[k] & 1:
                x[k] = x[k] - L * np.floor(x[k] / L)
            if redo[k] & 2:
                y[k] = y[k] - L * np.floor(y[k] / L)
            dx = minimum_image(x[k] - ref_x[k] * s_ref, L)
            dy = minimum_image(y[k] - ref_y[k] * s_ref, L)
            d2[k] = dx * dx + dy * dy


@numba.njit(cache=True, error_model="numpy", parallel=True)
def _kick_drift_threaded(x, y, th, vx, vy, w, fx, fy, tau, inv_m, inv_I, ref_x, ref_y, step,
                         fused, blocks):
    """:func:`_kick_drift` on numba's threads over slot-ordered arrays, block t =
    blocks[t]:blocks[t+1] the discs of thread t's strip (so a thread updates the discs whose
    forces it computes; particles are independent, the maximum is exact in any order).
    (Arrays, not the bundle: numba's parallel loops lose stores made through a tuple field.)"""
    dmax2 = 0.0
    for b in numba.prange(blocks.shape[0] - 1):
        s = slice(blocks[b], blocks[b + 1])  # the serial pass on the block's views
        d2 = _kick_drift(x[s], y[s], th[s], vx[s], vy[s], w[s], fx[s], fy[s], tau[s],
                         inv_m[s], inv_I[s], ref_x[s], ref_y[s], step, fused)
        dmax2 = max(dmax2, d2)
    return dmax2


@numba.njit(cache=True, error_model="numpy")
def _closing_kick(P, gamma, dt):
    """Step 4 (semi-implicit drag) for every particle in one pass."""
    h = 0.5 * dt
    _close_all(P.vx, P.vy, P.w, P.fx, P.fy, P.tau, P.inv_m, P.inv_I, h, 1.0 / (1.0 + h * gamma))


@numba.njit(cache=True, error_model="numpy")
def _close_all(vx, vy, w, fx, fy, tau, inv_m, inv_I, h, c):
    """The loop of :func:`_closing_kick` (arrays as arguments, as in :func:`_kick_drift`)."""
    for k in range(vx.shape[0]):
        vx[k] = _flush(_close(vx[k], fx[k], inv_m[k], h, c))
        vy[k] = _flush(_close(vy[k], fy[k], inv_m[k], h, c))
        w[k] = _flush(_close(w[k], tau[k], inv_I[k], h, c))


@numba.njit(cache=True, error_model="numpy")
def kick_drift(P, gamma, dt, s, L, ref, s_ref, fused, blocks, threads):
    """Steps 1-2 for every particle (:func:`_kick_drift`), threaded unless threads is None
    (blocks: the threads' blocks of slots); the reference positions ref = (ref_x, ref_y)
    rescaled by s_ref = L / L_ref."""
    x, y, th, vx, vy, w, fx, fy, tau, _, inv_m, inv_I = P
    h = 0.5 * dt
    step = (gamma, h, 1.0 / (1.0 + h * gamma), dt, s, L, s_ref)
    if threads is not None:
        return _kick_drift_threaded(x, y, th, vx, vy, w, fx, fy, tau, inv_m, inv_I, ref[0],
                                    ref[1], step, fused, blocks)
    return _kick_drift(x, y, th, vx, vy, w, fx, fy, tau, inv_m, inv_I, ref[0], ref[1], step,
                       fused)


# ---------------------------------------------------------------------------------------
# neighbours and forces: the pieces both step functions share
# ---------------------------------------------------------------------------------------
# The serial passes work on the Particles bundle P itself. The threaded ones work on S, a
# copy of its arrays in slot order (:func:`fricjam.packer.neighbors.strips`: each thread's discs in
# one contiguous block, so the threads share no cache line they write), made at the start of
# a chunk and at every neighbour rebuild and copied back at a rebuild and at the chunk's end;
# the arithmetic and the order of every sum are those of the serial passes.


@numba.njit(cache=True, error_model="numpy", parallel=True)
def _take(a, o):
    """a[o] on numba's threads (a gather: every entry written once, so the same array).

    Indices are made unsigned here and in every threaded loop: numba fixes up a negative
    signed index on each array access, and a loop from a block's start (not from 0) over
    signed indices ran 3.5x slower than over unsigned ones (benchmarks/RESULTS.md §22.1)."""
    b = np.empty(o.shape[0], a.dtype)
    for s in numba.prange(o.shape[0]):
        b[s] = a[np.uint64(o[s])]
    return b


@numba.njit(cache=True, error_model="numpy")
def _layout(P, L, ref, threads):
    """(S, lay, ref_s): for threads None P itself, an empty layout and ref; else the
    slot-ordered copies of P's arrays and of ref for the strips lay of the positions."""
    if threads is None:
        e = np.empty(0, np.int64)
        return P, (e, e, e, e), ref
    lay = strips(P.x, L, threads)
    o = lay[1]
    S = Particles(_take(P.x, o), _take(P.y, o), _take(P.th, o), _take(P.vx, o), _take(P.vy, o),
                  _take(P.w, o), _take(P.fx, o), _take(P.fy, o), _take(P.tau, o), _take(P.R, o),
                  _take(P.inv_m, o), _take(P.inv_I, o))
    return S, lay, (_take(ref[0], o), _take(ref[1], o))


@numba.njit(cache=True, error_model="numpy", parallel=True)
def _scatter(x, y, th, vx, vy, w, fx, fy, tau, sx, sy, sth, svx, svy, sw, sfx, sfy, stau, own):
    """The loop of :func:`_restore` on numba's threads (arrays, not the bundles: numba's
    parallel loops lose stores made through a tuple field)."""
    for s in numba.prange(own.shape[0]):
        k = np.uint64(own[s])
        x[k], y[k], th[k] = sx[s], sy[s], sth[s]
        vx[k], vy[k], w[k] = svx[s], svy[s], sw[s]
        fx[k], fy[k], tau[k] = sfx[s], sfy[s], stau[s]


@numba.njit(cache=True, error_model="numpy")
def _restore(S, lay, P, threads):
    """The state of S back into P's arrays (label order); nothing for threads None."""
    if threads is None:
        return
    _scatter(P.x, P.y, P.th, P.vx, P.vy, P.w, P.fx, P.fy, P.tau,
             S.x, S.y, S.th, S.vx, S.vy, S.w, S.fx, S.fy, S.tau, lay[1])


@numba.njit(cache=True, error_model="numpy")
def _finish(S, lay, P, ref_s, threads):
    """At a chunk's end: the state back into P; returns the reference positions in label
    order."""
    _restore(S, lay, P, threads)
    if threads is None:
        return ref_s
    slot = lay[2]
    return ref_s[0][slot], ref_s[1][slot]


@numba.njit(cache=True, error_model="numpy")
def _list_data(R, pairs, ft, lay, threads):
    """Per-list data of the force pass: (reff (P,), domains); for threads None the domains
    are empty. R: the radii in label order. domains: each thread's copies of the pairs that
    touch its strip, with their history and the pass's scratch
    (:func:`fricjam.packer.neighbors.domains`)."""
    reff = pair_reff(R, pairs[0], pairs[1])
    if threads is not None:
        return reff, domains(lay, pairs[0], pairs[1], ft, reff)
    e, z, o = np.empty(0, np.int64), np.empty(0), np.empty(0, np.bool_)
    return reff, (e, e, e, o, o, z, z, e, e, z)


@numba.njit(cache=True, error_model="numpy")
def _history(ft, lists, threads):
    """The current tangential history (P,): ft itself, or gathered from the domains' copies."""
    if threads is not None:
        return domain_history(lists[1], ft)
    return ft


@numba.njit(cache=True, error_model="numpy")
def _forces(S, L, edot, pairs, ft, law, dt, lists, lay, threads):
    """Forces and torques into S (fx, fy, tau); returns the virial sum_c f_n r. The history
    advances in ft (serial) or in the domains' copies (threaded; see :func:`_history`)."""
    reff, doms = lists
    q = (S.x, S.y, S.vx, S.vy, S.w, S.R)
    f = (S.fx, S.fy, S.tau)
    if threads is not None:
        virial, _ = pair_forces_threaded(q, L, edot, law, dt, f, lay[0], doms)
    else:
        virial, _ = pair_forces(q, L, edot, pairs, ft, law, dt, f, np.empty(0), reff)
    return virial


@numba.njit(cache=True, error_model="numpy")
def _barostat(p, edot, K):
    """Step 5: edot <- clip(gain ln(p / p_target), -rate, rate); unchanged if rate == 0."""
    if K.rate > 0.0:
        err = np.log(p / K.p_target) if p > 0.0 else -np.inf
        return min(K.rate, max(-K.rate, K.gain * err))
    return edot


@numba.njit(cache=True, error_model="numpy")
def _rebuild(P, S, lay, box, pairs, ft, ref_s, lists, K, threads):
    """A neighbour rebuild (history carried over by pair), in label order on P, then the new
    layout. Returns (S, lay, pairs, ft, ref_s, lists)."""
    L = box[0]
    _restore(S, lay, P, threads)
    if threads is None:
        npi, npj = build_pairs(P.x, P.y, P.R, L, K.skin)
    else:
        npi, npj = build_pairs_threaded(P.x, P.y, P.R, L, K.skin, threads)
    ft = transfer_history(pairs[0], pairs[1], _history(ft, lists, threads), npi, npj,
                          P.x.shape[0])
    pairs = (npi, npj)
    box[2] = L
    S, lay, ref_s = _layout(P, L, (P.x, P.y), threads)  # threaded: ref_s are new arrays
    if threads is None:
        ref_s = (P.x.copy(), P.y.copy())
    return S, lay, pairs, ft, ref_s, _list_data(P.R, pairs, ft, lay, threads)


@numba.njit(cache=True, error_model="numpy")
def _force_step(P, S, lay, box, pairs, ft, ref_s, lists, K, dt, dmax2, R_max, stats, step,
                threads):
    """Steps 3 and 5, shared by both step functions: rebuild the list if the Verlet test
    asks, the forces, then the barostat; after a non-finite force the closing kick instead,
    with stats[3] = 1 (the caller stops). Records the step in stats. Returns
    (S, lay, pairs, ft, ref_s, lists)."""
    L, edot = box[0], box[1]
    if verlet_exceeded(dmax2, L, box[2], R_max, K.skin):
        S, lay, pairs, ft, ref_s, lists = _rebuild(P, S, lay, box, pairs, ft, ref_s, lists, K,
                                                   threads)
        stats[2] += 1
    virial = _forces(S, L, edot, pairs, ft, K.law, dt, lists, lay, threads)
    p = virial / (2.0 * L * L)
    stats[0] = step + 1
    if p > stats[4]:
        stats[4] = p
    stats[1] = p
    if not np.isfinite(virial):
        _closing_kick(S, K.gamma_g, dt)
        stats[3] = 1.0
    else:
        box[1] = _barostat(stats[1], box[1], K)
    return S, lay, pairs, ft, ref_s, lists


@numba.njit(cache=True, error_model="numpy")
def _drift_step(S, box, K, dt, ref_s, fused, lay, threads):
    """Steps 1-2 with the box: L <- L e^(edot dt), then :func:`kick_drift` in the rescaled
    box; returns the largest squared non-affine displacement since the last build."""
    s = np.exp(box[1] * dt)
    box[0] *= s
    return kick_drift(S, K.gamma_g, dt, s, box[0], ref_s, box[0] / box[2], fused, lay[0],
                      threads)


@numba.njit(cache=True, error_model="numpy")
def dashpot_coefficients(inv_m, inv_I, R, a, b, gamma_n, gamma_t, dt):
    """Per pair of the list, the factors of :func:`fricjam.packer.contacts.dashpot_impulse` that
    depend on the pair alone: (cn, ct), (P,) each, J = u c; computed once per list, so the
    sweep evaluates no exponential. Indices a, b into the arrays (as in :func:`dashpot_sweep`)."""
    cn = np.empty(a.shape[0])
    ct = np.empty(a.shape[0])
    for c in range(a.shape[0]):
        i = np.uint64(a[c])
        j = np.uint64(b[c])
        mn = inv_m[i] + inv_m[j]
        mt = mn + R[i] * R[i] * inv_I[i] + R[j] * R[j] * inv_I[j]
        cn[c] = dashpot_impulse(gamma_n, 1.0, mn, dt)
        ct[c] = dashpot_impulse(gamma_t, 1.0, mt, dt)
    return cn, ct


@numba.njit(cache=True, error_model="numpy")
def dashpot_sweep(S, L, edot, a, b, cn, ct):
    """Step 6, the pairwise dashpot substep (model §3): for each touching pair c, in list
    order, the relative normal velocity u_n = (v_b - v_a).n + edot r and then the relative
    tangential velocity of the contact point u_t = (v_b - v_a).t - (R_a w_a + R_b w_b) relax
    exactly under their dashpots for a time dt (:func:`fricjam.packer.contacts.dashpot_impulse`,
    inverse effective masses 1/m_a + 1/m_b and 1/m_a + 1/m_b + R_a^2/I_a + R_b^2/I_b), the
    impulse applied to both discs' velocities and spins. Conserves linear momentum; every
    pair update lowers the kinetic energy, so the sweep is stable for any damping and dt.

    S : :class:`Particles` (any layout); a, b : (P,) the list's pairs as indices into S's
    arrays (the label pairs, or their slots under threads: the same pairs in the same order,
    so the same bits); cn, ct : (P,) their factors (:func:`dashpot_coefficients`, 0 for no
    dashpot); edot the box strain rate. The positions, the forces and the tangential history
    are not touched."""
    x, y, vx, vy, w, R, inv_m, inv_I = S.x, S.y, S.vx, S.vy, S.w, S.R, S.inv_m, S.inv_I
    for c in range(a.shape[0]):
        i = np.uint64(a[c])
        j = np.uint64(b[c])
        dx = minimum_image(x[j] - x[i], L)
        dy = minimum_image(y[j] - y[i], L)
        if not touching(dx, dy, R[i], R[j]):
            continue
        r = np.sqrt(dx * dx + dy * dy)
        inv_r = 1.0 / r
        nx, ny = dx * inv_r, dy * inv_r
        if cn[c] != 0.0:
            J = ((vx[j] - vx[i]) * nx + (vy[j] - vy[i]) * ny + edot * r) * cn[c]
            vx[j] += J * inv_m[j] * nx
            vy[j] += J * inv_m[j] * ny
            vx[i] -= J * inv_m[i] * nx
            vy[i] -= J * inv_m[i] * ny
        if ct[c] != 0.0:  # t = (-n_y, n_x)
            u = -(vx[j] - vx[i]) * ny + (vy[j] - vy[i]) * nx - (R[i] * w[i] + R[j] * w[j])
            J = u * ct[c]
            vx[j] -= J * inv_m[j] * ny
            vy[j] += J * inv_m[j] * nx
            vx[i] += J * inv_m[i] * ny
            vy[i] -= J * inv_m[i] * nx
            w[i] -= R[i] * J * inv_I[i]
            w[j] -= R[j] * J * inv_I[j]


@numba.njit(cache=True, error_model="numpy")
def _sweep_pairs(S, pairs, lay, K, threads):
    """The sweep's list: the pairs as indices into S (the pairs themselves, or their slots
    lay[2]) and their coefficients (:func:`dashpot_coefficients`)."""
    if threads is None:
        a, b = pairs
    else:
        a, b = lay[2][pairs[0]], lay[2][pairs[1]]
    cn, ct = dashpot_coefficients(S.inv_m, S.inv_I, S.R, a, b, K.dash_n, K.dash_t, K.dt)
    return a, b, cn, ct


@numba.njit(cache=True, error_model="numpy")
def run_chunk(nsteps, P, box, pairs, ft, ref, K, threads):
    """Advance the damped dynamics up to nsteps steps in place. Returns (pairs, ft, ref, stats).

    P : :class:`Particles`, whose fx, fy, tau hold the forces of the current state on entry.
    box : float64 (3,) = [L, edot, L_ref], updated (L_ref: box side at the last neighbour
    build). pairs : (pi, pj) neighbour list; ft : its tangential history; ref : (ref_x, ref_y)
    positions at the last build. K : :class:`Consts`. threads : None for the serial passes, an
    integer for the threaded ones on numba's threads (the same bits). stats: float64 (5,) =
    [steps done, pressure, neighbour rebuilds, 1 if a non-finite force stopped the run,
    largest pressure of any step].
    """
    stats = np.zeros(5)
    S, lay, ref_s = _layout(P, box[0], ref, threads)
    lists = _list_data(P.R, pairs, ft, lay, threads)
    R_max = P.R.max()
    dt = K.dt
    dmax2 = 0.0
    pairwise = K.dash_n > 0.0 or K.dash_t > 0.0
    e = np.empty(0)
    sweep = _sweep_pairs(S, pairs, lay, K, threads) if pairwise else (pairs[0], pairs[1], e, e)
    for step in range(nsteps):
        if step == 0:
            dmax2 = _drift_step(S, box, K, dt, ref_s, False, lay, threads)
        rebuilds = stats[2]
        S, lay, pairs, ft, ref_s, lists = _force_step(P, S, lay, box, pairs, ft, ref_s, lists,
                                                      K, dt, dmax2, R_max, stats, step, threads)
        if stats[3]:
            break
        if pairwise:  # step 6 after the closing kick: the kicks are not fused
            _closing_kick(S, K.gamma_g, dt)
            if stats[2] != rebuilds:
                sweep = _sweep_pairs(S, pairs, lay, K, threads)
            dashpot_sweep(S, box[0], box[1], *sweep)
            if step < nsteps - 1:
                dmax2 = _drift_step(S, box, K, dt, ref_s, False, lay, threads)
        elif step == nsteps - 1:
            _closing_kick(S, K.gamma_g, dt)
        else:
            dmax2 = _drift_step(S, box, K, dt, ref_s, True, lay, threads)
    ref = _finish(S, lay, P, ref_s, threads)
    return pairs, _history(ft, lists, threads), ref, stats


@numba.njit(cache=True, error_model="numpy")
def run_chunk_fire(nsteps, P, box, pairs, ft, ref, K, fire_state, threads):
    """:func:`run_chunk` with FIRE: after each step (no drag: K.gamma_g should be 0) the FIRE
    update of :func:`fire_mix` on the velocities and the adaptive dt, at most dt_max.
    fire_state : float64 (4,) [dt, alpha, n_pos, dt_max], updated."""
    stats = np.zeros(5)
    S, lay, ref_s = _layout(P, box[0], ref, threads)
    lists = _list_data(P.R, pairs, ft, lay, threads)
    R_max = P.R.max()
    m = 1.0 / P.inv_m
    I = 1.0 / P.inv_I
    for step in range(nsteps):
        dt = fire_state[0]
        dmax2 = _drift_step(S, box, K, dt, ref_s, False, lay, threads)
        S, lay, pairs, ft, ref_s, lists = _force_step(P, S, lay, box, pairs, ft, ref_s, lists,
                                                      K, dt, dmax2, R_max, stats, step, threads)
        if stats[3]:
            break
        _closing_kick(S, K.gamma_g, dt)
        _fire_step_mix(S, m, I, fire_state, lay, threads)
    ref = _finish(S, lay, P, ref_s, threads)
    return pairs, _history(ft, lists, threads), ref, stats


@numba.njit(cache=True, error_model="numpy")
def _fire_step_mix(S, m, I, fire_state, lay, threads):
    """:func:`fire_mix` on S: m, I (N,) in label order, permuted to S's slots when threaded."""
    if threads is None:
        _fire_mix(S.vx, S.vy, S.w, S.fx, S.fy, S.tau, m, I, fire_state, None)
    else:
        o = lay[1]
        _fire_mix(S.vx, S.vy, S.w, S.fx, S.fy, S.tau, m[o], I[o], fire_state, lay[2])


FIRE_N_MIN, FIRE_F_INC, FIRE_F_DEC, FIRE_ALPHA0, FIRE_F_ALPHA = 5, 1.1, 0.5, 0.1, 0.99


@numba.njit(cache=True, error_model="numpy")
def fire_mix(P, m, I, state):
    """One FIRE update (Bitzek et al. 2006) in mass-weighted coordinates, after a full step.

    P = sum F.v + tau w. If P > 0, mix v <- (1 - alpha) v + alpha |v|_M M^-1 F / |F|_M^-1 and,
    after FIRE_N_MIN such steps, grow dt (<= dt_max) and shrink alpha; else stop every
    particle, halve dt and reset alpha. state: float64 (4,) = [dt, alpha, n_pos, dt_max].
    """
    _fire_mix(P.vx, P.vy, P.w, P.fx, P.fy, P.tau, m, I, state, None)


@numba.njit(cache=True, error_model="numpy")
def _fire_sums(vx, vy, w, fx, fy, tau, m, I, at):
    """FIRE's sums (F.v, |v|_M^2, |F|_M^-1^2) in label order: disc k at at[k] (at None: at k),
    so that they have the same bits whatever the layout."""
    P = 0.0
    v2 = 0.0
    f2 = 0.0
    if at is None:
        for k in range(vx.shape[0]):
            P += fx[k] * vx[k] + fy[k] * vy[k] + tau[k] * w[k]
            v2 += m[k] * (vx[k] * vx[k] + vy[k] * vy[k]) + I[k] * w[k] * w[k]
            f2 += (fx[k] * fx[k] + fy[k] * fy[k]) / m[k] + tau[k] * tau[k] / I[k]
    else:
        for k in range(vx.shape[0]):
            s = at[k]
            P += fx[s] * vx[s] + fy[s] * vy[s] + tau[s] * w[s]
            v2 += m[s] * (vx[s] * vx[s] + vy[s] * vy[s]) + I[s] * w[s] * w[s]
            f2 += (fx[s] * fx[s] + fy[s] * fy[s]) / m[s] + tau[s] * tau[s] / I[s]
    return P, v2, f2


@numba.njit(cache=True, error_model="numpy")
def _fire_mix(vx, vy, w, fx, fy, tau, m, I, state, at):
    """The loops of :func:`fire_mix` (arrays as arguments, as in :func:`_kick_drift`); the
    sums by :func:`_fire_sums` (at: the slots of a threaded layout, or None)."""
    P, v2, f2 = _fire_sums(vx, vy, w, fx, fy, tau, m, I, at)
    if P > 0.0:
        a = state[1]
        c = a * np.sqrt(v2 / f2) if f2 > 0.0 else 0.0
        for k in range(vx.shape[0]):
            vx[k] = (1.0 - a) * vx[k] + c * fx[k] / m[k]
            vy[k] = (1.0 - a) * vy[k] + c * fy[k] / m[k]
            w[k] = (1.0 - a) * w[k] + c * tau[k] / I[k]
        state[2] += 1.0
        if state[2] > FIRE_N_MIN:
            state[0] = min(state[0] * FIRE_F_INC, state[3])
            state[1] = a * FIRE_F_ALPHA
    else:
        vx[:] = 0.0
        vy[:] = 0.0
        w[:] = 0.0
        state[0] = state[0] * FIRE_F_DEC
        state[1] = FIRE_ALPHA0
        state[2] = 0.0
