"""Contact classification of a static packing (SPEC 4): rattlers, z, mobilization, n_m, dz.

Contract
--------
* Rattlers are removed iteratively: a particle with fewer than 2 contacts (mu > 0) or fewer
  than 3 (mu = 0 exactly) is removed together with its contacts, until none is left; a
  particle that loses contacts because a neighbour was removed is tested again.
* z = 2 N_c / N' over the N' non-rattlers and the N_c contacts among them.
* Mobilization m = |f_t| / (mu f_n); a contact is fully mobilized when m >= 1 - eps_m.
  At mu = 0 exactly every contact slides (m := 1); the generalized isostaticity counting then
  counts N' trivial rotations as constrained, so dz is reported but is not meaningful there.
* n_m = (fully mobilized contacts among non-rattlers) / N'; dz = z - 3 - n_m (2D).
* A packing whose particles are all rattlers gets z = n_m = dz = NaN and flag
  ``all_rattlers``; nothing is divided by zero.

All quantities are dimensionless. No approximation is made here.
"""
from __future__ import annotations

import numpy as np

from fricjam.contactset import ContactSet

EPS_M_LIST = (1e-2, 1e-4, 1e-6, 1e-8)


def eps_label(eps: float) -> str:
    """Attribute suffix of a threshold: 1e-06 -> '1e-6'."""
    mant, exp = f"{eps:.0e}".split("e")
    return f"{mant}e{int(exp)}"


def find_rattlers(n_particles: int, ci, cj, mu: float) -> np.ndarray:
    """Boolean (N,) mask of rattlers by iterative removal (SPEC 4). ci, cj: (C,) contact ends."""
    ci = np.asarray(ci, np.int64)
    cj = np.asarray(cj, np.int64)
    need = 3 if mu == 0 else 2
    rattler = np.zeros(n_particles, bool)
    alive = np.ones(ci.shape[0], bool)
    while True:
        deg = np.bincount(ci[alive], minlength=n_particles) + np.bincount(cj[alive], minlength=n_particles)
        new = (~rattler) & (deg < need)
        if not new.any():
            return rattler
        rattler |= new
        alive &= ~(rattler[ci] | rattler[cj])


def classify(contacts: ContactSet, n_particles: int, mu: float, eps_m: float = 1e-6,
             eps_list=EPS_M_LIST) -> dict:
    """Classification of one packing.

    Returns a dict with ``rattler`` (N,) bool, ``backbone`` (C,) bool (contact between two
    non-rattlers), ``mobilization`` (C,), ``fully_mobilized`` (C,) bool at eps_m, scalars
    ``z``, ``n_m``, ``dz``, ``n_nonrattlers``, ``n_contacts_backbone``, ``n_m_eps`` (dict
    eps -> n_m) and ``flag`` ('' or 'all_rattlers').
    """
    rattler = find_rattlers(n_particles, contacts.i, contacts.j, mu)
    backbone = ~(rattler[contacts.i] | rattler[contacts.j])
    n_prime = int((~rattler).sum())
    m = contacts.mobilization
    out = dict(rattler=rattler, backbone=backbone, mobilization=m,
               fully_mobilized=m >= 1.0 - eps_m, n_nonrattlers=n_prime,
               n_contacts_backbone=int(backbone.sum()), flag="")
    if n_prime == 0:
        out.update(z=np.nan, n_m=np.nan, dz=np.nan, flag="all_rattlers",
                   n_m_eps={e: np.nan for e in eps_list})
        return out
    z = 2.0 * backbone.sum() / n_prime
    n_m_eps = {e: float(((m >= 1.0 - e) & backbone).sum() / n_prime) for e in eps_list}
    n_m = float(((m >= 1.0 - eps_m) & backbone).sum() / n_prime)
    out.update(z=float(z), n_m=n_m, dz=float(z - 3.0 - n_m), n_m_eps=n_m_eps)
    return out
