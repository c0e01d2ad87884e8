"""The frictional dynamical matrix of paper eq. (2) (model §5).

Contract
--------
Degrees of freedom: (x_i, y_i, theta_i) for every non-rattler, in particle order, dof index
3k + {0, 1, 2} for the k-th non-rattler. Each backbone contact c (between non-rattlers) adds

    V_c = 1/2 [ k_n (du.n)^2 - (f_n / r) (du.t)^2 + k_t (du.t - R_i dth_i - R_j dth_j)^2 ],

du = u_j - u_i, written as V_c = 1/2 sum_a s_a (g_a . dq)^2 over three constraint vectors
g_a on the 6 local dofs (normal, pre-stress, tangential). H = d^2 V/dq dq is assembled as
sum_c sum_a s_a g_a g_a^T (COO, 36 entries a contact, symmetric by construction) and
mass-weighted, D = M^(-1/2) H M^(-1/2), M = diag(m_i, m_i, I_i), m = pi R^2, I = m R^2 / 2.

Treatments of k_t (model §5): ``slip`` kappa k_n at non-mobilized, 0 at fully mobilized
contacts (the paper); ``elastic`` kappa k_n everywhere; ``soft`` s^2 k_n at non-mobilized, 0
at mobilized; ``frictionless`` 0 everywhere.

SciPy is imported inside the assembly, so importing this module (e.g. for ``TREATMENTS``) is
cheap. This is exact to floating-point accuracy for eq. (2); the only approximation is the paper's:
the non-potential term of order f_t is neglected. Units: stiffnesses in force per length
(k_n0 mean diameter); D in 1/time^2, so its eigenvalues are omega^2.
"""
from __future__ import annotations

import numpy as np

from fricjam.store.contactset import ContactSet

TREATMENTS = ("slip", "elastic", "soft", "frictionless")


def tangential_stiffness(cs: ContactSet, treatment: str, kappa: float, soft_scale: float = 0.04):
    """k_t per contact for a treatment (C,)."""
    if treatment == "slip":
        return np.where(cs.mobilized, 0.0, kappa * cs.k_n)
    if treatment == "elastic":
        return kappa * cs.k_n
    if treatment == "soft":
        return np.where(cs.mobilized, 0.0, soft_scale**2 * cs.k_n)
    if treatment == "frictionless":
        return np.zeros_like(cs.k_n)
    raise ValueError(f"treatment {treatment!r} is not one of {TREATMENTS}")


def constraint_vectors(cs: ContactSet, R_i, R_j):
    """(C, 3, 6) vectors g_a on local dofs (x_i, y_i, th_i, x_j, y_j, th_j): normal, pre-stress, tangential."""
    C = cs.size
    nx, ny = cs.n[:, 0], cs.n[:, 1]
    tx, ty = -ny, nx
    g = np.zeros((C, 3, 6))
    g[:, 0, [0, 1, 3, 4]] = np.column_stack([-nx, -ny, nx, ny])
    g[:, 1, [0, 1, 3, 4]] = np.column_stack([-tx, -ty, tx, ty])
    g[:, 2, [0, 1, 3, 4]] = np.column_stack([-tx, -ty, tx, ty])
    g[:, 2, 2] = -R_i
    g[:, 2, 5] = -R_j
    return g


def dof_index(n_particles: int, particles):
    """(n_particles,) index k of each disc's dofs 3k + {0, 1, 2}, where particles[k] is the k-th
    non-rattler (in particle order); -1 for a rattler."""
    out = np.full(n_particles, -1, np.int64)
    out[particles] = np.arange(len(particles))
    return out


def local_dofs(cs: ContactSet, dof_of_particle):
    """(C, 6) dof indices (x_i, y_i, th_i, x_j, y_j, th_j) of each contact; ValueError if a
    contact touches a rattler (dof_of_particle -1)."""
    ki, kj = dof_of_particle[cs.i], dof_of_particle[cs.j]
    if cs.size and (np.any(ki < 0) or np.any(kj < 0)):
        raise ValueError("a contact touches a rattler; pass backbone contacts only")
    return np.column_stack([3 * ki, 3 * ki + 1, 3 * ki + 2, 3 * kj, 3 * kj + 1, 3 * kj + 2])


def contact_motion(cs: ContactSet, radius, dof_of_particle, u):
    """Relative motion at each backbone contact of physical displacements u (n_dof, K) (not
    mass-weighted; dofs as :func:`hessian`'s): (C, 3, K) g_a . u over the constraint vectors of
    :func:`constraint_vectors`, a = 0 normal du.n, 1 du.t, 2 the slip of the contact point
    delta t = du.t - R_i dth_i - R_j dth_j (paper eq. 2). Units: those of u."""
    g = constraint_vectors(cs, radius[cs.i], radius[cs.j])
    return np.einsum("cak,ckm->cam", g, u[local_dofs(cs, dof_of_particle)])


def hessian(cs: ContactSet, radius, dof_of_particle, k_t):
    """H = d^2 V / dq dq over the dofs (sparse, symmetric). Contacts must be backbone contacts.

    radius: (N,) radii; dof_of_particle: (N,) index k of each non-rattler (-1 for rattlers);
    k_t: (C,) tangential stiffness of each contact.
    """
    import scipy.sparse as sp

    local = local_dofs(cs, dof_of_particle)
    n_dof = 3 * int((dof_of_particle >= 0).sum())
    g = constraint_vectors(cs, radius[cs.i], radius[cs.j])
    s = np.column_stack([cs.k_n, -cs.f_n / cs.r, k_t])  # (C, 3)
    block = np.einsum("ca,cak,cal->ckl", s, g, g)  # (C, 6, 6)
    rows = np.repeat(local[:, :, None], 6, axis=2).ravel()
    cols = np.repeat(local[:, None, :], 6, axis=1).ravel()
    H = sp.coo_matrix((block.ravel(), (rows, cols)), shape=(n_dof, n_dof)).tocsr()
    return (0.5 * (H + H.T)).tocsr()  # bitwise symmetric: IEEE addition commutes


def free_rotations(cs: ContactSet, rattler, k_t) -> int:
    """Non-rattlers none of whose backbone contacts keeps a tangential stiffness (k_t > 0).

    Each one can spin freely: an exact zero mode of D beyond the 2 translations (in the
    slip treatment, a disc all of whose contacts are fully mobilized). cs, k_t: backbone.
    """
    n = rattler.shape[0]
    held = np.bincount(cs.i[k_t > 0], minlength=n) + np.bincount(cs.j[k_t > 0], minlength=n)
    return int(np.sum(~rattler & (held == 0)))


def dof_masses(radius, keep):
    """Mass of every dof (3N',): m_i, m_i, I_i with m = pi R^2, I = m R^2 / 2."""
    R = radius[keep]
    m = np.pi * R**2
    return np.column_stack([m, m, 0.5 * m * R**2]).ravel()


def dynamical_matrix(cs: ContactSet, radius, rattler, treatment: str, kappa: float,
                     soft_scale: float = 0.04):
    """D = M^(-1/2) H M^(-1/2) for the backbone of a classified packing.

    cs: all contacts; rattler: (N,) bool. Returns (D csr, dof_mass (3N',), dof_particle (3N',)).
    """
    import scipy.sparse as sp

    keep = ~rattler
    back = cs.subset(~(rattler[cs.i] | rattler[cs.j]))
    dof_of_particle = dof_index(radius.shape[0], np.flatnonzero(keep))
    k_t = tangential_stiffness(back, treatment, kappa, soft_scale)
    H = hessian(back, radius, dof_of_particle, k_t)
    mass = dof_masses(radius, keep)
    w = sp.diags(1.0 / np.sqrt(mass))
    D = (w @ H @ w).tocsr()
    D = 0.5 * (D + D.T)  # exact symmetry against rounding in the products
    return D.tocsr(), mass, np.repeat(np.flatnonzero(keep), 3), free_rotations(back, rattler, k_t)
