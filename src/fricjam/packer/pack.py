"""Preparation of static frictional packings at fixed mu, p and damping (model §1-3).

Contract
--------
:func:`prepare` takes (N, seed, ContactParams, p, ProtocolParams) and returns a
:class:`fricjam.store.records.Packing`: positions, radii, box side, every contact with
delta > 0 (rattlers included) with its elastic f_n and f_t, and the run's diagnostics;
:func:`fricjam.store.records.packing_record` turns it into the packing file.

Protocol (the default is the "faithful" one, model §2, verified in benchmarks/):
1. radii ~ U[0.4, 0.6] and positions ~ U[0, L)^2 at packing fraction phi_init from
   ``numpy.random.default_rng(seed)`` (the only randomness);
2. overlaps removed by a deterministic projection (no dynamics, no history) until every
   overlap is below delta_p / 10, so the first step is stable;
3. damped Newtonian dynamics (:mod:`fricjam.packer.integrate`) with viscous drag gamma_g on
   translations and rotations, optional contact dashpots (by default a pairwise exact
   substep, no limit on dt), and the rate-limited first-order barostat,
   until the model §3 criteria hold on the non-rattlers:
   |p - p_t|/p_t <= tol_p; max|F_i| and max|tau_i|/R_i <= tol_f <f_n>;
   kinetic energy per non-rattler <= tol_k <f_n><delta>.
   ``integrator = "fire"`` replaces the drag by FIRE relaxation (Bitzek et al. 2006) in
   mass-weighted coordinates with adaptive dt <= 0.75 tau_c, under the same barostat (an option,
   measured against the default in benchmarks/RESULTS.md).
   (A weaker drag for the final relaxation was measured and dropped: it unloads contacts
   from the Coulomb cap, n_m 0.92 -> 0.39 at mu = 0.001, for 15-20 % fewer steps.)
A run stops unconverged, with its reason in ``stop_reason``, at max_steps, on a non-finite
force, or when the pressure exceeds P_BLOWUP p_t (a numerical blow-up, seen at N = 16000).
A damped run that blows up (or meets a non-finite force) is restarted from the same seed
with c_dt halved, at most MAX_DT_HALVINGS times: dt = 0.25 tau_c was shown faithful to
0.5 tau_c (benchmarks/RESULTS.md 10.3). The restart and the discarded steps are recorded
(``dt_halvings``, ``c_dt_used``, ``steps_discarded``, ``restart_reasons``; ``steps`` and
``wall_time_s`` count every attempt, the cost of the packing). FIRE runs are not
restarted: their dt adapts up to FIRE_DT_MAX whatever c_dt is.
The residual is evaluated from the stored configuration alone (zero velocities, no history
step), so the file passes the same test when re-read.

Units: mean diameter 1, k_n0 = 1, density 1; tau_c = sqrt(m_min / k_n(delta_p)).
"""
from __future__ import annotations

import math
import os
import sys
import time
from dataclasses import dataclass, replace

import numba

import fricjam.kernel_cache  # noqa: F401  (before any kernel: numba's cache folder)
import numpy as np

from fricjam.spectrum.classify import find_rattlers
from fricjam.packer.contacts import Law, minimum_image, pair_forces
from fricjam.store.contactset import separations
from fricjam.law import law_attrs
from fricjam.packer.integrate import Consts, Particles, run_chunk, run_chunk_fire
from fricjam.packer.neighbors import build_pairs
from fricjam.params import (R_MAX, R_MIN, SCALED_DAMPING, ContactParams, ProtocolParams, contact_time,
                            dashpot_unit, delta_scale)
from fricjam.store.records import Packing

FIRE_DT_MAX = 0.75  # FIRE's largest adaptive time step [tau_c]
# Stop as a blow-up when the pressure ever exceeds this multiple of the target: the barostat
# approaches p_t from below (p_max / p_t <= 1.003 in all 1487 damped packings of N = 256 ...
# 16000 run so far), and at c_dt = 0.5 the Verlet step is unstable for contacts stiffer than
# those at about 5 p_t (k_n ~ p^(1/3)); a run that crossed it was a numerical explosion.
P_BLOWUP = 10.0
LARGE_N = 20000  # from this N, pack says what it does before its first convergence check
N_MIN = 8  # fewest discs (config n_discs's minimum): a smaller box is under twice the contact range
# Restarts at half the time step after a blow-up (damped runs only); 1: 0.5 -> 0.25 tau_c.
MAX_DT_HALVINGS = 1
UNSTABLE = ("blow-up", "non-finite force")  # stop reasons that a smaller time step can cure
# Explicit contact dashpots (dashpot_update = "explicit") are stable only while lambda dt < 2 for
# every rate lambda of the damping matrix M^(-1/2) C M^(-1/2). Its Gershgorin bound, with at
# most Z_MAX contacts on a disc (6 touching discs of radius >= 0.4 around one of 0.4, one more
# overlapping) and per contact row sums <= (2 sqrt 2 gamma_n + 8 gamma_t) / m_min (the
# tangential dashpot acts on R w, and R^2 / I = 2 / m), caps dt at DASHPOT_LAMBDA_DT / bound.
Z_MAX = 7
DASHPOT_LAMBDA_DT = 1.0  # half the explicit limit 2
PRESSURE_CONVENTION = "p = sum_contacts f_n r_ij / (2 L^2) (2D virial, static, no kinetic part)"


OVERLAP_SKIN = 0.3  # Verlet skin of remove_overlaps [mean diameters]


@numba.njit(cache=True)
def _touching(x, y, R, L, pi, pj):
    """The pairs of a Verlet list with |r_ij| < R_i + R_j, in list order: the very test (and
    operations) of build_pairs(..., skin=0), so the same pairs in the same order."""
    keep = np.empty(pi.shape[0], np.bool_)
    for c in range(pi.shape[0]):
        i, j = np.uint64(pi[c]), np.uint64(pj[c])
        dx = minimum_image(x[j] - x[i], L)
        dy = minimum_image(y[j] - y[i], L)
        cut = R[i] + R[j] + 0.0
        keep[c] = dx * dx + dy * dy < cut * cut
    return pi[keep], pj[keep]


@numba.njit(cache=True)
def _moved(x, y, rx, ry, L):
    """Largest minimum-image displacement from (rx, ry)."""
    d2 = 0.0
    for k in range(x.shape[0]):
        dx = minimum_image(x[k] - rx[k], L)
        dy = minimum_image(y[k] - ry[k], L)
        d2 = max(d2, dx * dx + dy * dy)
    return np.sqrt(d2)


@numba.njit(cache=True, inline="always")
def _mod(v, L):
    """v % L (Python's float modulo) to the bit, without its fmod for 0 < v < L, where
    v % L == v (a push keeps most discs inside the box: the sweeps ran 20 % faster)."""
    if v > 0.0 and v < L:
        return v
    return v % L


@numba.njit(cache=True)
def remove_overlaps(x, y, R, L, target, max_sweeps):
    """Push overlapping discs apart (Gauss-Seidel projection) until max overlap <= target.

    Deterministic; returns the number of sweeps used (max_sweeps + 1 if it did not finish).
    Each sweep visits the pairs touching at its start in (i, j) order, taken from a Verlet
    list (skin OVERLAP_SKIN) rebuilt when a disc has moved by 0.45 skin: the pairs a fresh
    build_pairs(..., 0) would give, at a fraction of its cost.
    """
    vi, vj = build_pairs(x, y, R, L, OVERLAP_SKIN)
    rx, ry = x.copy(), y.copy()
    for sweep in range(max_sweeps):
        if _moved(x, y, rx, ry, L) > 0.45 * OVERLAP_SKIN:
            vi, vj = build_pairs(x, y, R, L, OVERLAP_SKIN)
            rx, ry = x.copy(), y.copy()
        pi, pj = _touching(x, y, R, L, vi, vj)
        worst = 0.0
        for c in range(pi.shape[0]):
            i, j = np.uint64(pi[c]), np.uint64(pj[c])  # unsigned: no negative-index fix-up
            dx = minimum_image(x[j] - x[i], L)
            dy = minimum_image(y[j] - y[i], L)
            r = np.sqrt(dx * dx + dy * dy)
            d = R[i] + R[j] - r
            if d > worst:
                worst = d
            if d > 0:
                push = 0.5 * 1.05 * d / max(r, 1e-12)
                x[i] = _mod(x[i] - push * dx, L)
                y[i] = _mod(y[i] - push * dy, L)
                x[j] = _mod(x[j] + push * dx, L)
                y[j] = _mod(y[j] + push * dy, L)
        if worst <= target:
            return sweep
    return max_sweeps + 1


PARTICLE_STEPS_PER_CALL = 5e6  # one kernel call at most (about 0.15 s at 0.03 us per particle-step)
OVERLAP_PAIRS_PER_CALL = 2e6  # disc-sweeps of the overlap removal per call (about 0.1 s)


def remove_overlaps_chunked(x, y, R, L, target, max_sweeps):
    """:func:`remove_overlaps` in calls of at most OVERLAP_PAIRS_PER_CALL disc-sweeps, so a large
    box (N = 1e6: 25 s of sweeps) answers a signal within a fraction of a second; the same
    sweeps to the bit (each sweep visits the touching pairs in (i, j) order, whichever Verlet
    list holds them). Returns the sweeps used, or max_sweeps + 1."""
    chunk = max(1, int(OVERLAP_PAIRS_PER_CALL // x.shape[0]))
    done = 0
    while done < max_sweeps:
        k = min(chunk, max_sweeps - done)
        used = remove_overlaps(x, y, R, L, target, k)
        if used < k:  # finished at sweep `used` of this call
            return done + used
        done += k
    return max_sweeps + 1


def dashpot_dt(gamma_n: float, gamma_t: float) -> float:
    """Largest time step at which the explicit contact dashpots (gamma_n, gamma_t in force per
    velocity) are stable with margin 2 (module constants Z_MAX, DASHPOT_LAMBDA_DT)."""
    m_min = math.pi * R_MIN**2
    bound = Z_MAX * (2.0 * math.sqrt(2.0) * gamma_n + 8.0 * gamma_t) / m_min
    return DASHPOT_LAMBDA_DT / bound if bound > 0 else math.inf


@dataclass(frozen=True)
class Setup:
    """What one preparation run holds fixed (model §3): the request (n, seed, contact, p,
    protocol, threads) and what follows from it once, in simulation units: the contact time
    tau_c and overlap scale delta_p at p, the time step dt, the drag gamma_g [1/time] (0 under
    FIRE), the dashpots gamma_n, gamma_t [force / velocity] and the kernel's constants
    (:class:`fricjam.packer.integrate.Consts`)."""

    n: int
    seed: int
    contact: ContactParams
    p: float
    protocol: ProtocolParams
    threads: int
    tau_c: float
    delta_p: float
    dt: float
    gamma_g: float
    gamma_n: float
    gamma_t: float
    consts: Consts

    @property
    def fire(self) -> bool:
        return self.protocol.integrator == "fire"

    @classmethod
    def of(cls, n: int, seed: int, contact: ContactParams, p: float, protocol: ProtocolParams,
           threads: int = 1) -> Setup:
        """The setup of a request: dt = c_dt tau_c, capped by :func:`dashpot_dt` for damped
        runs with explicit dashpots (pairwise ones go to the integrator's exact substep,
        Consts.dash_n and dash_t, instead of the force law); the drag in units of 1/tau_c and
        the dashpots in units of sqrt(m_min k_n(delta)) at the damping's pressure
        p_d = damping_p_ref (the target p when unset: the same operations, so the same bits),
        model §3."""
        law, kn0 = contact.law, contact.kn0
        tau_c, delta_p = contact_time(p, kn0, law), delta_scale(p, kn0, law)
        p_d = protocol.damping_pressure(p)
        tau_d = contact_time(p_d, kn0, law)
        damp = dashpot_unit(p_d, kn0, law)
        gamma_n, gamma_t = protocol.gamma_n * damp, protocol.gamma_t * damp
        fire = protocol.integrator == "fire"
        dt = protocol.c_dt * tau_c
        pairwise = protocol.pairwise_dashpots  # the substep: no cap, no dashpot in the forces
        if not fire and protocol.dashpots and not pairwise:
            dt = min(dt, dashpot_dt(gamma_n, gamma_t))
        gamma_g = 0.0 if fire else protocol.gamma_g / tau_d
        in_force = (0.0, 0.0) if pairwise else (gamma_n, gamma_t)
        law = Law(*map(float, (contact.kn0, contact.kappa, contact.mu, *in_force)),
                  contact.model.CODE)
        substep = (gamma_n, gamma_t) if pairwise else (0.0, 0.0)
        consts = Consts(law, *map(float, (
            gamma_g, dt, p, protocol.barostat_rate / tau_c,
            contact.model.overlap_per_log_pressure(p, kn0) / (protocol.pressure_time(n) * tau_c),
            protocol.skin, *substep)))
        return cls(n, seed, contact, p, protocol, threads, tau_c, delta_p, dt, gamma_g, gamma_n,
                   gamma_t, consts)


class Preparation:
    """One preparation run: its fixed :class:`Setup` (``setup``) and the state that evolves,
    in compiled-code layout: the particle arrays (N,), the box [L, edot, L_ref], the Verlet
    pairs (pi, pj) with their tangential history ft and reference positions ref, FIRE's
    state, and the counters steps, rebuilds and p_max."""

    def __init__(self, n: int, seed: int, contact: ContactParams, p: float,
                 protocol: ProtocolParams, threads: int = 1):
        self.setup = su = Setup.of(n, seed, contact, p, protocol, threads)
        rng = np.random.default_rng(seed)
        self.R = rng.uniform(R_MIN, R_MAX, n)
        L = math.sqrt(np.sum(math.pi * self.R**2) / protocol.phi_init)
        self.x, self.y = rng.uniform(0.0, L, n), rng.uniform(0.0, L, n)
        m = math.pi * self.R**2
        self.inv_m, self.inv_I = 1.0 / m, 1.0 / (0.5 * m * self.R**2)
        self.m, self.I = m, 0.5 * m * self.R**2
        sweeps = remove_overlaps_chunked(self.x, self.y, self.R, L, 0.1 * su.delta_p, 100000)
        if sweeps > 100000:
            raise RuntimeError("initial overlaps could not be removed; lower phi_init")
        z = np.zeros(n)
        self.th, self.vx, self.vy, self.w = z.copy(), z.copy(), z.copy(), z.copy()
        self.fx, self.fy, self.tau = z.copy(), z.copy(), z.copy()
        self.box = np.array([L, 0.0, L])
        self.pi, self.pj = build_pairs(self.x, self.y, self.R, L, protocol.skin)
        self.ft = np.zeros(self.pi.shape[0])
        self.ref = (self.x.copy(), self.y.copy())
        dt_max = FIRE_DT_MAX * su.tau_c  # as when FIRE was measured (3 x dt at c_dt = 0.25)
        self.fire_state = np.array([su.dt, 0.1, 0.0, max(dt_max, su.dt)]) if su.fire else np.zeros(0)
        self.steps, self.rebuilds = 0, 0
        self.p_max = 0.0
        self._trace_contacts = None  # trace_row's previous (contact keys, keys at the cap)

    @property
    def L(self) -> float:
        return float(self.box[0])

    def particles(self) -> Particles:
        """The state as the kernels take it (the very arrays of this object, no copy)."""
        return Particles(self.x, self.y, self.th, self.vx, self.vy, self.w, self.fx, self.fy,
                         self.tau, self.R, self.inv_m, self.inv_I)

    def advance(self, nsteps: int) -> bool:
        """Run nsteps steps; False if a non-finite force appeared. A large box runs them in calls
        of at most PARTICLE_STEPS_PER_CALL particle-steps (the same steps to the bit), so that
        Python sees a signal (Ctrl-C) within a fraction of a second at any N."""
        per_call = max(1, int(PARTICLE_STEPS_PER_CALL // self.x.shape[0]))
        while nsteps > per_call:
            if not self._advance(per_call):
                return False
            nsteps -= per_call
        return self._advance(nsteps)

    def _advance(self, nsteps: int) -> bool:
        su = self.setup
        args = (nsteps, self.particles(), self.box, (self.pi, self.pj), self.ft, self.ref,
                su.consts)
        threads = None if su.threads == 1 else su.threads  # None: the serial kernel
        if su.fire:
            pairs, self.ft, self.ref, stats = run_chunk_fire(*args, self.fire_state, threads)
        else:
            pairs, self.ft, self.ref, stats = run_chunk(*args, threads)
        self.pi, self.pj = pairs
        self.steps += int(stats[0])
        self.rebuilds += int(stats[2])
        self.p_max = max(self.p_max, float(stats[4]))
        return stats[3] == 0

    def static_state(self) -> dict:
        """Contacts and residuals of the stored configuration (zero velocities, no history step)."""
        z = np.zeros(self.x.shape[0])
        fx, fy, tau = z.copy(), z.copy(), z.copy()
        ft = self.ft.copy()
        fn_pair = np.empty(ft.shape[0])
        c = self.setup.contact
        static = Law(c.kn0, c.kappa, c.mu, 0.0, 0.0, c.model.CODE)
        virial, _ = pair_forces((self.x, self.y, z, z, z, self.R), self.L, 0.0, (self.pi, self.pj),
                                ft, static, 0.0, (fx, fy, tau), fn_pair)
        _, _, r = separations(self.x, self.y, self.pi, self.pj, self.L)
        delta = self.R[self.pi] + self.R[self.pj] - r
        on = fn_pair > 0  # the kernel's own contact test (r^2 < (R_i + R_j)^2)
        ci, cj = self.pi[on], self.pj[on]
        f_n = fn_pair[on]
        rat = find_rattlers(self.x.shape[0], ci, cj, c.mu)
        keep = ~rat
        back = ~(rat[ci] | rat[cj])
        mean_fn = float(f_n[back].mean()) if back.any() else 0.0
        mean_delta = float(delta[on][back].mean()) if back.any() else 0.0
        n_keep = int(keep.sum())
        ke = 0.5 * (self.m * (self.vx**2 + self.vy**2) + self.I * self.w**2)
        return dict(ci=ci, cj=cj, delta=delta[on], f_n=f_n, f_t=ft[on],
                    p=virial / (2 * self.L**2), rattler=rat, n_keep=n_keep, mean_fn=mean_fn,
                    mean_delta=mean_delta,
                    f_res=float(np.max(np.hypot(fx, fy)[keep])) if n_keep else np.inf,
                    t_res=float(np.max(np.abs(tau[keep]) / self.R[keep])) if n_keep else np.inf,
                    ke=float(ke[keep].sum() / n_keep) if n_keep else np.inf)

    def trace_row(self, s: dict, scaled: dict, wall: float) -> dict:
        """One diagnostic record of a static_state(): the scaled residuals, the box, z, n_m and
        the number of contacts at the Coulomb cap among the non-rattlers, and the contact events
        since the previous record among the non-rattlers' contacts (:func:`contact_events`:
        made, broken, onto_cap, off_cap, off_cap_broken; zeros at the first record; a contact
        also joins or leaves that set when one of its discs stops or starts being a rattler).
        Events between two records that undo each other are not seen: the counts are lower
        bounds, at the resolution of check_every (benchmarks/creep_events.py)."""
        mu, su = self.setup.contact.mu, self.setup
        back = ~(s["rattler"][s["ci"]] | s["rattler"][s["cj"]])
        at_cap = np.abs(s["f_t"][back]) >= (1.0 - 1e-6) * mu * s["f_n"][back]
        n_keep = max(s["n_keep"], 1)
        n = self.x.shape[0]
        ci, cj = s["ci"][back], s["cj"][back]
        keys = np.minimum(ci, cj).astype(np.int64) * n + np.maximum(ci, cj)
        now = (keys, keys[at_cap])
        prev, self._trace_contacts = self._trace_contacts, now
        events = contact_events(prev, now) if prev is not None else dict.fromkeys(EVENTS, 0)
        return dict(step=self.steps, wall_s=wall, p_ratio=s["p"] / su.p, f_res=scaled["f"],
                    t_res=scaled["t"], ke=scaled["k"], edot_tau_c=float(self.box[1]) * su.tau_c,
                    L=self.L, n_nonrattlers=s["n_keep"], n_contacts=int(back.sum()),
                    n_sliding=int(at_cap.sum()), z=2.0 * back.sum() / n_keep,
                    n_m=at_cap.sum() / n_keep, **events)

    def converged(self, s: dict) -> tuple[bool, dict]:
        """model §3 convergence test on a static_state(); returns (ok, scaled residuals)."""
        pr, p = self.setup.protocol, self.setup.p
        fn, dl = s["mean_fn"], s["mean_delta"]
        scaled = dict(dp=abs(s["p"] - p) / p,
                      f=s["f_res"] / fn if fn > 0 else np.inf,
                      t=s["t_res"] / fn if fn > 0 else np.inf,
                      k=s["ke"] / (fn * dl) if fn > 0 else np.inf)
        ok = (scaled["dp"] <= pr.tol_p and scaled["f"] <= pr.tol_f and scaled["t"] <= pr.tol_f
              and scaled["k"] <= pr.tol_k)
        return ok, scaled


EVENTS = ("made", "broken", "onto_cap", "off_cap", "off_cap_broken")


def contact_events(prev: tuple[np.ndarray, np.ndarray], now: tuple[np.ndarray, np.ndarray]) -> dict:
    """The contact events between two records of a preparation's trace. prev, now: (keys of the
    contacts, keys of those at the Coulomb cap |f_t| = mu f_n), a key naming a pair i < j as
    i N + j. Returns counts: made (in contact now, not before), broken (the reverse), onto_cap
    (at the cap now, not before, new contacts included), off_cap (at the cap before, in
    contact below it now) and off_cap_broken (at the cap before, broken now)."""
    (c0, m0), (c1, m1) = prev, now
    broken = np.setdiff1d(c0, c1)
    return dict(made=int(np.setdiff1d(c1, c0).size), broken=int(broken.size),
                onto_cap=int(np.setdiff1d(m1, m0).size),
                off_cap=int(np.intersect1d(np.setdiff1d(m0, m1), c1).size),
                off_cap_broken=int(np.intersect1d(m0, broken).size))


def prepare(n: int, seed: int, contact: ContactParams, p: float,
            protocol: ProtocolParams = ProtocolParams(), progress=sys.stderr,
            progress_seconds: float = 5.0, trace: list | None = None, threads: int = 1) -> Packing:
    """Prepare one packing (see module docstring). Progress lines go to ``progress``.

    threads: numba threads for the kernel (the packing is the same to the bit for any number;
    recorded as the attribute ``threads``, metadata like the wall time).

    trace: a diagnostic (off by default); when a list, one :meth:`Preparation.trace_row` is
    appended at every convergence check (it costs a classification per check).
    """
    validate_request(n, seed, p)
    use_threads(threads)
    t0 = time.perf_counter()
    if progress is not None and n >= LARGE_N:  # seconds before the first check: say what happens
        print(f"fricjam pack: N = {n}: placing the discs and removing their initial overlaps, then "
              f"relaxing, a convergence check every {protocol.check_every} steps ...", file=progress, flush=True)
    run, restarts, discarded = protocol, [], 0
    while True:
        st = Preparation(n, seed, contact, p, run, threads)
        reason, s, scaled = _relax(st, t0, progress, progress_seconds, trace)
        if not (reason.startswith(UNSTABLE) and run.integrator == "damped"
                and len(restarts) < MAX_DT_HALVINGS):
            break
        restarts.append(f"c_dt = {run.c_dt:g}: {reason}")
        discarded += st.steps
        run = replace(run, c_dt=0.5 * run.c_dt)
        if progress is not None:
            print(f"{reason}\nrestart from the seed at c_dt = {run.c_dt:g}", file=progress)
    wall, steps = time.perf_counter() - t0, st.steps + discarded
    attrs = dict(n_particles=n, mu=contact.mu, p_target=p, p_measured=float(s["p"]), seed=seed,
                 converged=int(reason == "converged"), stop_reason=reason,
                 steps=steps, wall_time_s=wall, max_force_residual=float(scaled["f"]),
                 max_torque_residual=float(scaled["t"]), kinetic_energy=float(scaled["k"]),
                 residual_units="force and torque residuals in <f_n>; kinetic energy per "
                                "non-rattler in <f_n><delta>",
                 neighbor_rebuilds=st.rebuilds,
                 p_max_over_target=st.p_max / p,
                 dt=st.setup.dt, tau_c=st.setup.tau_c, delta_p=st.setup.delta_p, kn0=contact.kn0,
                 poisson=contact.poisson, kappa=contact.kappa, **law_attrs(contact.law),
                 pressure_convention=PRESSURE_CONVENTION, **protocol.as_attrs(),
                 c_dt_used=run.c_dt, dt_halvings=len(restarts), steps_discarded=discarded,
                 restart_reasons="; ".join(restarts) if restarts else "none",
                 threads=threads)
    if progress is not None:
        print(f"{reason}: N={n} mu={contact.mu:g} p={p:g} seed={seed} steps={steps} "
              f"wall={wall:.1f}s p/p_t={s['p'] / p:.6f} max|F|/<f_n>={scaled['f']:.2e} "
              f"contacts={s['ci'].size}", file=progress)
    return Packing(x=st.x.copy(), y=st.y.copy(), radius=st.R.copy(), box_length=st.L,
                   contact_i=s["ci"], contact_j=s["cj"], delta=s["delta"], f_n=s["f_n"],
                   f_t=s["f_t"], attrs=attrs)


def _relax(st: Preparation, t0: float, progress, progress_seconds: float,
           trace: list | None) -> tuple[str, dict, dict]:
    """Run one preparation to convergence or a stop; returns (stop reason, static state,
    scaled residuals) of its last configuration."""
    protocol, p = st.setup.protocol, st.setup.p
    reason, last_print = "max_steps", time.perf_counter()
    while st.steps < protocol.max_steps:
        if not st.advance(min(protocol.check_every, protocol.max_steps - st.steps)):
            reason = "non-finite force (unstable time step?)"
            break
        if st.p_max > P_BLOWUP * p:
            reason = (f"blow-up: the pressure reached {st.p_max / p:.3g} p_target by step "
                      f"{st.steps}; the time step is unstable here")
            break
        if st.L < 2.0 * (2.0 * R_MAX):
            reason = "box smaller than twice the contact range: minimum image invalid, use larger N"
            break
        s = st.static_state()
        ok, scaled = st.converged(s)
        if trace is not None:
            trace.append(st.trace_row(s, scaled, time.perf_counter() - t0))
        if ok:
            return "converged", s, scaled
        now = time.perf_counter()
        if progress is not None and now - last_print > progress_seconds:
            last_print = now
            print(f"step {st.steps:>10d}  p/p_t {s['p'] / p:10.6f}  max|F|/<f_n> {scaled['f']:9.2e}"
                  f"  KE/(<f_n><delta>) {scaled['k']:9.2e}  contacts {s['ci'].size}", file=progress)
    s = st.static_state()
    _, scaled = st.converged(s)
    return reason, s, scaled


def jammed_preparation(n: int = 1000, mu: float = 0.3, p: float = 1e-4, seed: int = 1,
                       **protocol) -> Preparation:
    """A preparation run until nearly static (p within 1 %, force residual 1e-2 <f_n>): the
    state the kernel benchmarks time (benchmarks/bench_kernel.py, fricjam.peers.lammps_peer), made
    with the scaled damping (fricjam.params.SCALED_DAMPING) unless protocol says otherwise,
    so that they time the same state as before the default protocol changed (issue #27)."""
    st = Preparation(n, seed, ContactParams(mu=mu), p, ProtocolParams(**{**SCALED_DAMPING, **protocol}))
    while st.steps < 2_000_000:
        st.advance(2000)
        s = st.static_state()
        if abs(s["p"] / p - 1) < 1e-2 and s["f_res"] < 1e-2 * s["mean_fn"]:
            break
    return st


def compile_kernels(contact: ContactParams, p: float, protocol: ProtocolParams, threads: int = 1) -> float:
    """Compile (or load from numba's cache) every kernel a preparation with these settings
    calls, on a 24-disc box run for one chunk, and return the seconds it took: the first
    ``fricjam pack`` on a machine spends them (about 20-30 s) before its first step. The
    packing of a later :func:`prepare` is the same to the bit (nothing here is shared)."""
    t0 = time.perf_counter()
    st = Preparation(24, 0, contact, p, replace(protocol, check_every=1), threads)
    st.advance(1)
    st.converged(st.static_state())
    return time.perf_counter() - t0


def kernels_cached() -> bool:
    """Whether numba's cache folder (fricjam.kernel_cache) holds compiled integrator kernels."""
    import glob

    folder = numba.config.CACHE_DIR or ""
    return bool(folder) and bool(glob.glob(os.path.join(glob.escape(folder), "**", "integrate.run_chunk*.nbi"),
                                           recursive=True))


def use_threads(threads: int) -> None:
    """Give the kernel's threaded passes `threads` numba threads (1: the serial passes)."""
    most = numba.config.NUMBA_NUM_THREADS
    if not (isinstance(threads, (int, np.integer)) and 1 <= threads <= most):
        raise ValueError(f"parameter 'threads' = {threads!r} must be an integer from 1 to {most} "
                         "(the cores numba sees; NUMBA_NUM_THREADS)")
    if threads > 1:
        numba.set_num_threads(int(threads))


def validate_request(n: int, seed: int, p: float) -> None:
    """Reject bad (N, seed, p) with a message naming the parameter."""
    if not (isinstance(n, (int, np.integer)) and n >= N_MIN):
        raise ValueError(f"parameter 'n' = {n!r} must be an integer >= {N_MIN} (the config's minimum: a smaller "
                         "box is less than twice the contact range across, where the minimum image fails)")
    if not (isinstance(seed, (int, np.integer)) and seed >= 0):
        raise ValueError(f"parameter 'seed' = {seed!r} must be an integer >= 0")
    if not (math.isfinite(p) and p > 0):
        raise ValueError(f"parameter 'p' = {p!r} must be finite and > 0")
