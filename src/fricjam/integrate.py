"""Damped Newtonian dynamics of discs in a barostatted periodic box (model §3).

Contract
--------
:func:`run_chunk` advances the state by up to ``nsteps`` velocity-Verlet steps entirely in
compiled code, rebuilding the neighbour list when the Verlet criterion asks for it and
carrying the tangential history across rebuilds. Per step:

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

Velocities are peculiar (relative to the affine flow edot * r); the drag acts on them, as
model §2 requires. For isotropic rescaling the affine flow has no tangential component, so it
enters only the normal dashpot. The barostat is first order and rate-limited: the box strain
rate never exceeds ``rate`` and falls to zero at the target, and its gain is scaled with the
overlap so that one step never strains the box by more than a small fraction of delta_p
(a gain fixed in strain rate makes the box oscillate every step at low p).

Units: as in :mod:`fricjam.contacts`; gamma_g and rate in 1/time (already divided by tau_c).
"""
from __future__ import annotations

import numba

import fricjam.kernel_cache  # noqa: F401  (before any kernel: numba's cache folder)
import numpy as np

from fricjam.contacts import minimum_image, pair_forces, pair_reff
from fricjam.neighbors import build_pairs, transfer_history, verlet_exceeded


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
def _drift(x, y, th, k, vxk, vyk, wk, dt, s, L, ref_x, ref_y, s_ref):
    """Step 2 for particle k (drift, affine rescaling, wrap); returns its squared non-affine
    displacement since the last neighbour build."""
    x[k] = wrap((x[k] + vxk * dt) * s, L)
    y[k] = wrap((y[k] + vyk * dt) * s, L)
    th[k] += wk * dt
    ddx = minimum_image(x[k] - ref_x[k] * s_ref, L)
    ddy = minimum_image(y[k] - ref_y[k] * s_ref, L)
    return ddx * ddx + ddy * ddy


@numba.njit(cache=True, error_model="numpy")
def _kick_drift(x, y, th, vx, vy, w, fx, fy, tau, inv_m, inv_I, gamma, dt, s, L, ref_x, ref_y,
                s_ref):
    """Steps 1-2 for every particle in one pass; returns the largest squared non-affine
    displacement since the last neighbour build (reference rescaled by s_ref = L / L_ref)."""
    h = 0.5 * dt
    dmax2 = 0.0
    for k in range(x.shape[0]):
        vx[k] = _kick(vx[k], fx[k] * inv_m[k], gamma, h)
        vy[k] = _kick(vy[k], fy[k] * inv_m[k], gamma, h)
        w[k] = _kick(w[k], tau[k] * inv_I[k], gamma, h)
        dmax2 = max(dmax2, _drift(x, y, th, k, vx[k], vy[k], w[k], dt, s, L, ref_x, ref_y, s_ref))
    return dmax2


@numba.njit(cache=True, error_model="numpy")
def _closing_kick(vx, vy, w, fx, fy, tau, inv_m, inv_I, gamma, dt):
    """Step 4 (semi-implicit drag) for every particle in one pass."""
    h = 0.5 * dt
    c = 1.0 / (1.0 + h * gamma)
    for k in range(vx.shape[0]):
        vx[k] = _close(vx[k], fx[k], inv_m[k], h, c)
        vy[k] = _close(vy[k], fy[k], inv_m[k], h, c)
        w[k] = _close(w[k], tau[k], inv_I[k], h, c)


@numba.njit(cache=True, error_model="numpy")
def _close_kick_drift(x, y, th, vx, vy, w, fx, fy, tau, inv_m, inv_I, gamma, dt, s, L, ref_x,
                      ref_y, s_ref):
    """Step 4 of one step fused with steps 1-2 of the next, particle by particle (the same
    floating-point operations in the same order as the two passes)."""
    h = 0.5 * dt
    c = 1.0 / (1.0 + h * gamma)
    dmax2 = 0.0
    for k in range(x.shape[0]):
        vx[k] = vxk = _kick(_close(vx[k], fx[k], inv_m[k], h, c), fx[k] * inv_m[k], gamma, h)
        vy[k] = vyk = _kick(_close(vy[k], fy[k], inv_m[k], h, c), fy[k] * inv_m[k], gamma, h)
        w[k] = wk = _kick(_close(w[k], tau[k], inv_I[k], h, c), tau[k] * inv_I[k], gamma, h)
        dmax2 = max(dmax2, _drift(x, y, th, k, vxk, vyk, wk, dt, s, L, ref_x, ref_y, s_ref))
    return dmax2


FIRE_N_MIN, FIRE_F_INC, FIRE_F_DEC, FIRE_ALPHA0, FIRE_F_ALPHA = 5, 1.1, 0.5, 0.1, 0.99


@numba.njit(cache=True, error_model="numpy")
def fire_mix(vx, vy, w, fx, fy, tau, m, I, state):
    """One FIRE update (Bitzek et al. 2006) in mass-weighted coordinates, after a full step.

    P = sum F.v + tau w. If P > 0, mix v <- (1 - alpha) v + alpha |v|_M M^-1 F / |F|_M^-1 and,
    after FIRE_N_MIN such steps, grow dt (<= dt_max) and shrink alpha; else stop every
    particle, halve dt and reset alpha. state: float64 (4,) = [dt, alpha, n_pos, dt_max].
    """
    P = 0.0
    v2 = 0.0
    f2 = 0.0
    for k in range(vx.shape[0]):
        P += fx[k] * vx[k] + fy[k] * vy[k] + tau[k] * w[k]
        v2 += m[k] * (vx[k] * vx[k] + vy[k] * vy[k]) + I[k] * w[k] * w[k]
        f2 += (fx[k] * fx[k] + fy[k] * fy[k]) / m[k] + tau[k] * tau[k] / I[k]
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


@numba.njit(cache=True, error_model="numpy")
def run_chunk(nsteps, x, y, th, vx, vy, w, fx, fy, tau, R, inv_m, inv_I, box, pairs, ft, ref,
              kn0, kappa, mu, gamma_n, gamma_t, gamma_g, dt, p_target, rate, gain, skin,
              fire_state):
    """Advance up to nsteps steps in place. Returns (pi, pj, ft, ref_x, ref_y, stats).

    Per-particle arrays (N,): x, y, th, vx, vy, w, fx, fy, tau, R, inv_m, inv_I; fx, fy, tau
    must hold the forces of the current state on entry.
    box : float64 (3,) = [L, edot, L_ref] (L_ref: box side at the last neighbour build).
    pairs : (pi, pj) neighbour list; ft : its tangential history; ref : (ref_x, ref_y).
    rate = 0 switches the barostat off (fixed box); gain = (2/3) delta_p / tau_p. stats: float64 (5,) =
    [steps done, pressure, neighbour rebuilds, 1 if a non-finite force stopped the run,
    largest pressure of any step].
    fire_state : float64 (4,) [dt, alpha, n_pos, dt_max] switches on FIRE (gamma_g should be 0;
    dt is then adaptive, at most dt_max) or an empty array for plain damped dynamics.
    """
    pi, pj = pairs
    ref_x, ref_y = ref
    L, edot, L_ref = box[0], box[1], box[2]
    R_max = R.max()
    stats = np.zeros(5)
    no_fn = np.empty(0)  # the integrator does not keep f_n per pair (pair_forces skips it)
    reff = pair_reff(R, pi, pj)
    p = 0.0
    fire = fire_state.shape[0] == 4
    m = 1.0 / inv_m
    I = 1.0 / inv_I
    dmax2 = 0.0
    for step in range(nsteps):
        if fire:
            dt = fire_state[0]
        if fire or step == 0:
            s = np.exp(edot * dt)
            L = L * s
            dmax2 = _kick_drift(x, y, th, vx, vy, w, fx, fy, tau, inv_m, inv_I, gamma_g, dt, s,
                                L, ref_x, ref_y, L / L_ref)
        if verlet_exceeded(dmax2, L, L_ref, R_max, skin):
            npi, npj = build_pairs(x, y, R, L, skin)
            ft = transfer_history(pi, pj, ft, npi, npj, x.shape[0])
            pi, pj = npi, npj
            ref_x, ref_y, L_ref = x.copy(), y.copy(), L
            reff = pair_reff(R, pi, pj)
            stats[2] += 1
        virial, _ = pair_forces(x, y, vx, vy, w, R, L, edot, pi, pj, ft, kn0, kappa, mu,
                                gamma_n, gamma_t, dt, fx, fy, tau, no_fn, reff)
        p = virial / (2.0 * L * L)
        stats[0] = step + 1
        if p > stats[4]:
            stats[4] = p
        if not np.isfinite(virial):
            _closing_kick(vx, vy, w, fx, fy, tau, inv_m, inv_I, gamma_g, dt)
            stats[3] = 1.0
            break
        if rate > 0.0:
            err = np.log(p / p_target) if p > 0.0 else -np.inf
            edot = min(rate, max(-rate, gain * err))
        if fire:
            _closing_kick(vx, vy, w, fx, fy, tau, inv_m, inv_I, gamma_g, dt)
            fire_mix(vx, vy, w, fx, fy, tau, m, I, fire_state)
        elif step == nsteps - 1:
            _closing_kick(vx, vy, w, fx, fy, tau, inv_m, inv_I, gamma_g, dt)
        else:
            s = np.exp(edot * dt)
            L = L * s
            dmax2 = _close_kick_drift(x, y, th, vx, vy, w, fx, fy, tau, inv_m, inv_I, gamma_g,
                                      dt, s, L, ref_x, ref_y, L / L_ref)
    box[0], box[1], box[2] = L, edot, L_ref
    stats[1] = p
    return pi, pj, ft, ref_x, ref_y, stats
