"""Contact classification of a static packing (model §4): force-carrying contacts, rattlers, z,
mobilization, n_m, dz.

Contract
--------
* **A contact carries force or it is not a contact.** A contact with f_n < eps_f <f_n>,
  <f_n> the mean normal force over *every* contact of the packing file, is dropped before
  anything else (:func:`carries_force`): its f_n is below what the preparation determines
  (the packer stops when the largest force residual is below tol_f <f_n>, tol_f = 1e-6), so
  its f_n, and m = |f_t| / (mu f_n), a ratio of two numbers at the noise level, are not
  properties of the packing. eps_f = 0 keeps every overlap (the classification before the
  rule, reproduced bit for bit). Default eps_f: config ``classify.eps_f``.
* Rattlers, by one of two rules (config ``classify.rattler_rule``), on the kept contacts,
  iterated until none is left (a disc that loses contacts because a neighbour was removed is
  tested again):
  - ``degree`` (model §4): fewer than 2 contacts (mu > 0) or fewer than 3 (mu = 0 exactly);
  - ``stability``: fewer than 3 constraints on the disc's 3 degrees of freedom (x, y,
    theta), a fully mobilized contact counting 1 (its normal force only) and a sticking one
    2 (normal and tangential). At mu = 0 every contact slides and the two rules agree.
* z = 2 N_c / N' over the N' non-rattlers and the N_c kept contacts among them.
* Mobilization m = |f_t| / (mu f_n); a contact is fully mobilized when m >= 1 - eps_m.
  At mu = 0 exactly every contact slides (m := 1); the generalized isostaticity counting then
  counts N' trivial rotations as constrained, so dz is reported but is not meaningful there.
* n_m = (fully mobilized backbone contacts) / N'; dz = z - 3 - n_m (2D).
* :func:`scan` gives z, n_m, dz for every eps_f of :data:`EPS_F_LIST` and both rattler rules,
  so the sensitivity to the contact rule is stored with every packing.
* A packing whose particles are all rattlers gets z = n_m = dz = NaN and flag
  ``all_rattlers``; nothing is divided by zero.

All quantities are dimensionless. No approximation is made here.
"""
from __future__ import annotations

import numpy as np

from fricjam.store.contactset import ContactSet
from fricjam.params import EPS_F_LIST, EPS_M_LIST, RATTLER_RULES, eps_label  # noqa: F401  (the classification's parameters)

def carries_force(f_n, eps_f: float) -> np.ndarray:
    """(C,) bool: f_n >= eps_f <f_n>, <f_n> the mean over all C contacts (every one if eps_f = 0)."""
    f_n = np.asarray(f_n, float)
    if not 0 <= eps_f < 1:
        raise ValueError(f"parameter 'eps_f' = {eps_f!r} must be in [0, 1)")
    if eps_f == 0 or f_n.size == 0:
        return np.ones(f_n.shape, bool)
    return f_n >= eps_f * f_n.mean()


def find_rattlers(n_particles: int, ci, cj, mu: float, weight=None) -> np.ndarray:
    """Boolean (N,) mask of rattlers by iterative removal. ci, cj: (C,) contact ends.

    Without ``weight`` the degree rule of model §4 (fewer than 2 contacts, 3 at mu = 0); with
    ``weight`` (C,) constraints per contact, the stability rule (fewer than 3 constraints).
    """
    ci = np.asarray(ci, np.int64)
    cj = np.asarray(cj, np.int64)
    if weight is None:
        need, weight = (3 if mu == 0 else 2), None
    else:
        need, weight = 3, np.asarray(weight, float)
    rattler = np.zeros(n_particles, bool)
    alive = np.ones(ci.shape[0], bool)
    while True:
        w = None if weight is None else weight[alive]
        deg = (np.bincount(ci[alive], weights=w, minlength=n_particles)
               + np.bincount(cj[alive], weights=w, minlength=n_particles))
        new = (~rattler) & (deg < need)
        if not new.any():
            return rattler
        rattler |= new
        alive &= ~(rattler[ci] | rattler[cj])


def rattlers_by_rule(n_particles: int, ci, cj, mu: float, mobilized, rule: str) -> np.ndarray:
    """Rattlers (N,) of the kept contacts by ``rule`` (:data:`RATTLER_RULES`)."""
    if rule == "degree":
        return find_rattlers(n_particles, ci, cj, mu)
    if rule == "stability":
        return find_rattlers(n_particles, ci, cj, mu, np.where(mobilized, 1.0, 2.0))
    raise ValueError(f"parameter 'rattler_rule' = {rule!r} is not one of {RATTLER_RULES}")


def backbone_counts(backbone, m, eps_m, n_prime):
    """(z, n_m, dz) of a backbone (boolean over the contacts, m their mobilization) at the
    threshold eps_m; NaN when N' = 0."""
    if n_prime == 0:
        return np.nan, np.nan, np.nan
    z = 2.0 * backbone.sum() / n_prime
    n_m = float(((m >= 1.0 - eps_m) & backbone).sum() / n_prime)
    return float(z), n_m, float(z - 3.0 - n_m)


def classify(contacts: ContactSet, n_particles: int, mu: float, eps_m: float = 1e-6,
             eps_list=EPS_M_LIST, eps_f: float = 0.0, rattler_rule: str = "degree") -> dict:
    """Classification of one packing.

    Returns a dict with ``carries_force`` (C,) bool (f_n >= eps_f <f_n>), ``rattler`` (N,)
    bool, ``backbone`` (C,) bool (a kept contact between two non-rattlers), ``mobilization``
    (C,), ``fully_mobilized`` (C,) bool at eps_m, scalars ``z``, ``n_m``, ``dz``,
    ``n_nonrattlers``, ``n_contacts_backbone``, ``n_dropped`` (contacts below eps_f),
    ``f_n_mean``, ``n_m_eps`` (dict eps_m -> n_m) and ``flag`` ('' or 'all_rattlers').
    """
    kept = carries_force(contacts.f_n, eps_f)
    m = contacts.mobilization
    mobilized = m >= 1.0 - eps_m
    rattler = rattlers_by_rule(n_particles, contacts.i[kept], contacts.j[kept], mu,
                               mobilized[kept], rattler_rule)
    backbone = kept & ~(rattler[contacts.i] | rattler[contacts.j])
    n_prime = int((~rattler).sum())
    z, n_m, dz = backbone_counts(backbone, m, eps_m, n_prime)
    return dict(carries_force=kept, rattler=rattler, backbone=backbone, mobilization=m,
                fully_mobilized=mobilized, n_nonrattlers=n_prime,
                n_contacts_backbone=int(backbone.sum()), n_dropped=int((~kept).sum()),
                f_n_mean=float(contacts.f_n.mean()) if contacts.size else float("nan"),
                z=z, n_m=n_m, dz=dz, flag="" if n_prime else "all_rattlers",
                n_m_eps={e: backbone_counts(backbone, m, e, n_prime)[1] for e in eps_list})


def scan(contacts: ContactSet, n_particles: int, mu: float, eps_m: float = 1e-6,
         eps_f_list=EPS_F_LIST, rules=RATTLER_RULES) -> dict:
    """z, n_m, dz, N' and the dropped contacts for every (rule, eps_f): arrays (R, F)."""
    out = {k: np.full((len(rules), len(eps_f_list)), np.nan)
           for k in ("z", "n_m", "dz", "n_nonrattlers", "n_dropped")}
    for r, rule in enumerate(rules):
        for f, eps_f in enumerate(eps_f_list):
            c = classify(contacts, n_particles, mu, eps_m, (), eps_f, rule)
            for k in out:
                out[k][r, f] = c[k]
    return out
