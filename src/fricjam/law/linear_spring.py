"""The linear-spring law (Cundall & Strack 1979): f_n = kn0 delta, a constant tangential
stiffness k_t = kappa kn0 in the same incremental spring, the same Coulomb cap
|f_t| <= mu f_n and the same history (LAMMPS ``gran/hooke/history``).

Contract: as :mod:`fricjam.law.hertz_mindlin` (docs/model.md "Contact laws"). A linear
contact has no softening: k_n = kn0 at every overlap, so the contact time, the dashpot unit
and the frequency unit are the same at every pressure (``frequency_unit`` = p^0 = 1: w is
omega itself), and the fixed and the scaled damping are one protocol.

Units: lengths in mean diameters, forces and p in kn0 (mean diameter), the spring constant
(1 in our units).
"""
from __future__ import annotations

import math

import numpy as np

NAME = "linear_spring"
CODE = 1
VERSION = 1  # what this law computes: the pack version of its packings is 1.linear_spring1
FREQUENCY_LABEL = "omega"
LAMMPS_STYLE = "gran/hooke/history"


def normal(delta, R_eff, kn0):
    """Linear spring f_n = kn0 delta and its stiffness k_n = kn0 (R_eff unused)."""
    return kn0 * delta, kn0


def tangential(k_n, kappa):
    """Constant tangential stiffness k_t = kappa k_n = kappa kn0."""
    return kappa * k_n


def normal_numpy(delta, R_eff, kn0=1.0):
    """NumPy twin of :func:`normal` on arrays (delta <= 0 gives 0): (f_n, k_n)."""
    d = np.clip(np.asarray(delta, float), 0, None)
    return kn0 * d, np.full(d.shape, float(kn0))


def energy(delta, R_eff, kn0=1.0):
    """Elastic energy kn0 delta^2 / 2 per contact (delta > 0)."""
    d = np.clip(delta, 0.0, None)
    return 0.5 * kn0 * d * d


def overlap_scale(p: float, kn0: float = 1.0) -> float:
    """Typical overlap delta_p = p / kn0 (f_n ~ p per contact, as for Hertz)."""
    return p / kn0


def stiffness_scale(p: float, kn0: float = 1.0) -> float:
    """k_n = kn0 at every pressure."""
    return float(kn0)


def dashpot_unit(p: float, kn0: float, m: float) -> float:
    """sqrt(m kn0), the unit of a contact dashpot of mass m (the same at every p)."""
    return math.sqrt(m * kn0)


def overlap_per_log_pressure(p: float, kn0: float = 1.0) -> float:
    """d delta_p / d ln p = delta_p (the barostat's gain)."""
    return overlap_scale(p, kn0)


def frequency_unit(p):
    """1 (p^0): a linear contact's frequency does not depend on p, so w = omega."""
    return np.ones(np.shape(p)) if np.ndim(p) else 1.0


def lammps_lines(mu: float, poisson: float, kappa: float, kn0: float = 1.0) -> dict:
    """``gran/hooke/history`` with Kn = kn0, Kt = kappa kn0, no damping: F_n = Kn delta,
    shear displacement history capped at mu F_n, as here (poisson: unused, kappa carries it)."""
    return {"gran/hooke/history": [f"pair_style gran/hooke/history {kn0!r} {kappa * kn0!r} 0.0 0.0 {mu!r} 0",
                                   "pair_coeff * *"]}
