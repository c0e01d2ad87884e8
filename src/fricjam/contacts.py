"""The Hertz–Mindlin–Coulomb contact law (SPEC 2) and the one contact structure.

Contract
--------
The law is a fixed chain of small pure ``numba.njit`` kernels over scalars, evaluated per
pair in :func:`pair_forces`:

    geometry -> normal (Hertz) -> damping (dashpots) -> Coulomb limit -> tangential
    (incremental Mindlin) -> force and torque.

Conventions (SPEC 2): for a pair (i, j), r_ij = r_j - r_i (minimum image), n = r_ij/|r_ij|,
t = (-n_y, n_x), delta = R_i + R_j - |r_ij|. Forces on j are +f_n n + f_t t, on i the
opposite; torques are -R_i f_t on i and -R_j f_t on j. Relative tangential velocity of the
contact point (j relative to i): v_t = (v_j - v_i).t - (R_i w_i + R_j w_j).

Units: lengths in mean diameters, forces in k_n0 (mean diameter)^2, time in
sqrt(density (mean diameter)^2 / k_n0). Arrays are float64, shapes given per function.

:class:`ContactSet` is the single contact structure (flat arrays i, j, n, delta, f_n, f_t,
k_n, k_t, mobilized) used by classification and by the dynamical matrix.
"""
from __future__ import annotations

from dataclasses import dataclass

import numba
import numpy as np

# ---------------------------------------------------------------------------------------
# scalar kernels (each one equation of SPEC 2)
# ---------------------------------------------------------------------------------------


@numba.njit(cache=True, inline="always")
def minimum_image(d, L):
    """Minimum-image component of a separation d in a periodic box of side L.

    Equal to d - L floor(d/L + 1/2) for every d; the division is done only for the few pairs
    that cross the boundary (|d| > L/2), which is where the pair loop spent its time.
    """
    if d > 0.5 * L or d < -0.5 * L:
        return d - L * np.floor(d / L + 0.5)
    return d


@numba.njit(cache=True, inline="always")
def geometry(dx, dy, Ri, Rj):
    """Centre distance r, unit normal n = r_ij/r (i -> j) and overlap delta = Ri + Rj - r."""
    r = np.sqrt(dx * dx + dy * dy)
    inv_r = 1.0 / r
    return r, dx * inv_r, dy * inv_r, Ri + Rj - r


@numba.njit(cache=True, inline="always")
def hertz_normal(delta, R_eff, kn0):
    """Hertz force f_n = kn0 sqrt(R_eff) delta^(3/2) and stiffness k_n = df_n/ddelta (SPEC 2)."""
    s = kn0 * np.sqrt(R_eff * delta)
    return s * delta, 1.5 * s


@numba.njit(cache=True, inline="always")
def dashpot(gamma, v):
    """Linear dashpot force -gamma v on a relative velocity v (normal or tangential)."""
    return -gamma * v


@numba.njit(cache=True, inline="always")
def mindlin_increment(f_t, k_t, v_t, dt):
    """Incremental Mindlin spring, force-history form: f_t <- f_t - k_t v_t dt (SPEC 2)."""
    return f_t - k_t * v_t * dt


@numba.njit(cache=True, inline="always")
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


@numba.njit(cache=True)
def pair_forces(x, y, vx, vy, w, R, L, edot, pi, pj, ft, kn0, kappa, mu, gamma_n, gamma_t, dt,
                fx, fy, tau, fn_pair):
    """Forces and torques of all pairs; updates the tangential history ft in place.

    x, y, vx, vy, w, R : (N,) positions, peculiar velocities, angular velocities, radii.
    L : box side; edot : box strain rate dlnL/dt (affine velocity edot * r enters v_n).
    pi, pj : (P,) candidate pairs (neighbour list); ft : (P,) elastic tangential force history.
    dt : time step of the Mindlin increment (0 evaluates forces without advancing history).
    fx, fy, tau : (N,) outputs, overwritten; fn_pair : (P,) output, the elastic f_n of each
    pair (0 if not in contact): the very value the Coulomb cap used, so f_t and f_n of a
    stored contact are consistent to the last bit.
    Returns (virial sum_c f_n r, number of contacts). A pair with delta <= 0 loses its history.
    """
    fx[:] = 0.0
    fy[:] = 0.0
    tau[:] = 0.0
    virial = 0.0
    n_contacts = 0
    for c in range(pi.shape[0]):
        i = pi[c]
        j = pj[c]
        dx = minimum_image(x[j] - x[i], L)
        dy = minimum_image(y[j] - y[i], L)
        r2 = dx * dx + dy * dy
        s = R[i] + R[j]
        if r2 >= s * s:
            ft[c] = 0.0
            fn_pair[c] = 0.0
            continue
        r, nx, ny, delta = geometry(dx, dy, R[i], R[j])
        tx = -ny
        ty = nx
        f_n, k_n = hertz_normal(delta, R[i] * R[j] / s, kn0)
        dvx = vx[j] - vx[i]
        dvy = vy[j] - vy[i]
        v_n = dvx * nx + dvy * ny + edot * r
        v_t = dvx * tx + dvy * ty - (R[i] * w[i] + R[j] * w[j])
        f_el, _ = coulomb_limit(mindlin_increment(ft[c], kappa * k_n, v_t, dt), mu, f_n)
        ft[c] = f_el
        fn_pair[c] = f_n
        fn_tot = f_n + dashpot(gamma_n, v_n)
        ft_tot = f_el + dashpot(gamma_t, v_t)
        gx = fn_tot * nx + ft_tot * tx
        gy = fn_tot * ny + ft_tot * ty
        fx[j] += gx
        fy[j] += gy
        fx[i] -= gx
        fy[i] -= gy
        tau[i] -= R[i] * ft_tot
        tau[j] -= R[j] * ft_tot
        virial += f_n * r
        n_contacts += 1
    return virial, n_contacts


def separations(x, y, i, j, L):
    """Minimum-image separations r_ij = r_j - r_i of index pairs (NumPy): (dx, dy, |r_ij|)."""
    dx = x[j] - x[i]
    dy = y[j] - y[i]
    dx -= L * np.floor(dx / L + 0.5)
    dy -= L * np.floor(dy / L + 0.5)
    return dx, dy, np.hypot(dx, dy)


def pair_forces_numpy(x, y, vx, vy, w, R, L, edot, pi, pj, ft, kn0, kappa, mu, gamma_n, gamma_t,
                      dt):
    """Plain NumPy evaluation of :func:`pair_forces` (reference for tests).

    Returns (fx, fy, tau, ft_new, virial, n_contacts); inputs are not modified.
    """
    dx, dy, r = separations(x, y, pi, pj, L)
    s = R[pi] + R[pj]
    on = r < s
    delta = np.where(on, s - r, 0.0)
    nx, ny = dx / r, dy / r
    tx, ty = -ny, nx
    R_eff = R[pi] * R[pj] / s
    f_n = kn0 * np.sqrt(R_eff) * delta**1.5
    k_n = 1.5 * kn0 * np.sqrt(R_eff * delta)
    dvx, dvy = vx[pj] - vx[pi], vy[pj] - vy[pi]
    v_n = dvx * nx + dvy * ny + edot * r
    v_t = dvx * tx + dvy * ty - (R[pi] * w[pi] + R[pj] * w[pj])
    f_el = np.clip(ft - kappa * k_n * v_t * dt, -mu * f_n, mu * f_n)
    f_el = np.where(on, f_el, 0.0)
    fn_tot = np.where(on, f_n - gamma_n * v_n, 0.0)
    ft_tot = np.where(on, f_el - gamma_t * v_t, 0.0)
    gx, gy = fn_tot * nx + ft_tot * tx, fn_tot * ny + ft_tot * ty
    N = x.shape[0]
    fx = np.bincount(pj, gx, N) - np.bincount(pi, gx, N)
    fy = np.bincount(pj, gy, N) - np.bincount(pi, gy, N)
    tau = -np.bincount(pi, R[pi] * ft_tot, N) - np.bincount(pj, R[pj] * ft_tot, N)
    return fx, fy, tau, f_el, float(np.sum(f_n * r)), int(on.sum())


def hertz_energy(delta, R_eff, kn0=1.0):
    """Hertz elastic energy (2/5) kn0 sqrt(R_eff) delta^(5/2) per contact (delta > 0)."""
    return 0.4 * kn0 * np.sqrt(R_eff) * np.clip(delta, 0.0, None) ** 2.5


# ---------------------------------------------------------------------------------------
# the one contact structure
# ---------------------------------------------------------------------------------------


@dataclass(frozen=True)
class ContactSet:
    """All contacts (delta > 0) of a static packing, as flat arrays of length C.

    i, j : int64 particle indices (i < j not required); n : (C, 2) unit normals i -> j;
    r : centre distances; delta : overlaps; f_n, f_t : normal and elastic tangential forces;
    k_n : Hertz stiffness 1.5 kn0 sqrt(R_eff delta); k_t : kappa k_n;
    mobilization : |f_t| / (mu f_n) (1 for mu = 0, where every contact slides);
    mobilized : mobilization >= 1 - eps_m.
    """

    i: np.ndarray
    j: np.ndarray
    n: np.ndarray
    r: np.ndarray
    delta: np.ndarray
    f_n: np.ndarray
    f_t: np.ndarray
    k_n: np.ndarray
    k_t: np.ndarray
    mobilization: np.ndarray
    mobilized: np.ndarray

    @property
    def size(self) -> int:
        return int(self.i.shape[0])

    def subset(self, keep: np.ndarray) -> "ContactSet":
        """The contacts selected by a boolean mask or index array."""
        return ContactSet(**{k: getattr(self, k)[keep] for k in self.__dataclass_fields__})


def mobilization(f_t, f_n, mu):
    """m = |f_t| / (mu f_n) (SPEC 4); defined as 1 when mu == 0 (the contact cannot stick)."""
    f_t, f_n = np.asarray(f_t, float), np.asarray(f_n, float)
    if mu == 0:
        return np.ones_like(f_t)
    with np.errstate(divide="ignore", invalid="ignore"):
        m = np.abs(f_t) / (mu * f_n)
    return np.where(f_n > 0, m, 0.0)


def build_contact_set(x, y, R, L, ci, cj, f_t, mu, kn0=1.0, kappa=2.0 / 3.0, eps_m=1e-6,
                      f_n=None):
    """The :class:`ContactSet` of contacts (ci, cj) with stored elastic f_t (and f_n).

    Geometry and k_n are recomputed from the stored positions. Pass the stored f_n (the value
    the packer's Coulomb cap used at these positions) so that the mobilization of a contact
    at the cap is exactly 1; recomputing f_n would differ by rounding, by up to 1e-9 relative
    for a barely touching contact, and move m off 1 (SPEC 3's consistency trap).
    """
    ci = np.asarray(ci, np.int64)
    cj = np.asarray(cj, np.int64)
    dx, dy, r = separations(x, y, ci, cj, L)
    s = R[ci] + R[cj]
    delta = s - r
    R_eff = R[ci] * R[cj] / s
    if f_n is None:
        f_n = kn0 * np.sqrt(R_eff) * np.clip(delta, 0, None) ** 1.5
    f_n = np.asarray(f_n, float)
    k_n = 1.5 * kn0 * np.sqrt(R_eff * np.clip(delta, 0, None))
    m = mobilization(f_t, f_n, mu)
    n = np.column_stack([dx / r, dy / r]) if r.size else np.zeros((0, 2))
    return ContactSet(i=ci, j=cj, n=n, r=r, delta=delta, f_n=f_n, f_t=np.asarray(f_t, float),
                      k_n=k_n, k_t=kappa * k_n, mobilization=m, mobilized=m >= 1.0 - eps_m)
