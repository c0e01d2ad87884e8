"""The Hertz–Mindlin law (model §2), the default: f_n = kn0 sqrt(R_eff) delta^(3/2), the
incremental Mindlin spring k_t = kappa k_n(delta), the Coulomb cap |f_t| <= mu f_n.

Contract (what every law module supplies; docs/model.md "Contact laws")
-----------------------------------------------------------------------
* ``NAME`` (the value of config ``contact.law``), ``CODE`` (its index in the compiled
  dispatch, :mod:`fricjam.law.compiled`), ``VERSION`` (bumped when what the law computes
  changes: its packings rerun), ``LAMMPS_STYLE`` and :func:`lammps_lines`;
* the scalar kernels :func:`normal` (f_n, k_n) and :func:`tangential` (k_t), plain Python on
  floats, compiled by :mod:`fricjam.law.compiled` (this module imports no numba, so the light
  stages never pay for it), and their NumPy twins :func:`normal_numpy`, :func:`energy`;
* the scales as functions of p: :func:`overlap_scale` (delta_p), :func:`stiffness_scale`
  (k_n(delta_p)), :func:`dashpot_unit`, :func:`overlap_per_log_pressure` (d delta_p / d ln p, the barostat's
  gain), and the frequency unit :func:`frequency_unit` (p^(1/6): omega ~ sqrt(k_n) ~
  delta^(1/4) ~ p^(1/6)), with its ``FREQUENCY_LABEL``.

Units: lengths in mean diameters, forces in k_n0 (mean diameter)^2, p in k_n0; kn0 is the
Hertz prefactor (1 in our units). These are the operations the kernels ran before the law
became a sub-model, in the same order, so every Hertz result keeps its bits.
"""
from __future__ import annotations

import math

import numpy as np

NAME = "hertz_mindlin"
CODE = 0
VERSION = 1  # what this law computes (fricjam.versions.pack_version); the default's adds no suffix
FREQUENCY_LABEL = "omega / p^(1/6)"
LAMMPS_STYLE = "gran/hertz/history"
R_EFF_TYPICAL = 0.25  # R_eff of two mean discs, used for the overlap scale delta_p


def normal(delta, R_eff, kn0):
    """Hertz force f_n = kn0 sqrt(R_eff) delta^(3/2) and stiffness k_n = df_n/ddelta (eq. 1)."""
    s = kn0 * np.sqrt(R_eff * delta)
    return s * delta, 1.5 * s


def tangential(k_n, kappa):
    """Mindlin stiffness k_t = kappa k_n(delta) of the incremental tangential spring (eq. 2)."""
    return kappa * k_n


def normal_numpy(delta, R_eff, kn0=1.0):
    """NumPy twin of :func:`normal` on arrays (delta <= 0 gives 0): (f_n, k_n)."""
    d = np.clip(delta, 0, None)
    return kn0 * np.sqrt(R_eff) * d**1.5, 1.5 * kn0 * np.sqrt(R_eff * d)


def energy(delta, R_eff, kn0=1.0):
    """Hertz elastic energy (2/5) kn0 sqrt(R_eff) delta^(5/2) per contact (delta > 0)."""
    return 0.4 * kn0 * np.sqrt(R_eff) * np.clip(delta, 0.0, None) ** 2.5


def overlap_scale(p: float, kn0: float = 1.0) -> float:
    """Typical overlap delta_p at pressure p, from f_n = kn0 sqrt(R_eff) delta^(3/2) with f_n ~ p.

    In 2D with z ~ 4 contacts of length ~ 1 and area ~ 0.95 per disc, the virial gives
    f_n ~ p per contact; with R_eff = 0.25 this is delta_p = (p / (kn0 * 0.5))^(2/3).
    """
    return (p / (kn0 * math.sqrt(R_EFF_TYPICAL))) ** (2.0 / 3.0)


def stiffness_scale(p: float, kn0: float = 1.0) -> float:
    """k_n(delta_p) = 1.5 kn0 sqrt(R_eff delta_p), the contact stiffness at pressure p."""
    return 1.5 * kn0 * math.sqrt(R_EFF_TYPICAL * overlap_scale(p, kn0))


def dashpot_unit(p: float, kn0: float, m: float) -> float:
    """sqrt(m k_n(delta_p)), the unit of a contact dashpot of mass m at pressure p (written out,
    not m * stiffness_scale: the product in this order is the one pack.py had, so the dashpots
    keep their bits)."""
    return math.sqrt(m * 1.5 * kn0 * math.sqrt(R_EFF_TYPICAL * overlap_scale(p, kn0)))


def overlap_per_log_pressure(p: float, kn0: float = 1.0) -> float:
    """d delta_p / d ln p = (2/3) delta_p: the box strain that moves ln p by one (the
    barostat's gain, fricjam.packer.pack)."""
    return (2.0 / 3.0) * overlap_scale(p, kn0)


def frequency_unit(p):
    """p^(1/6), the frequency of a Hertz contact at pressure p: w = omega / p^(1/6) (model §6)."""
    return p ** (1.0 / 6.0)


def lammps_lines(mu: float, poisson: float, kappa: float, kn0: float = 1.0) -> dict:
    """The LAMMPS pair_style and pair_coeff lines of the styles that are this law:
    ``gran/hertz/history`` with k_n = kn0, k_t = kn0, no damping (F_n = sqrt(R_eff)
    delta^(3/2), F_t increment k_t sqrt(R_eff delta) v_t dt = kappa k_n(delta) v_t dt at
    nu = 0.5), and ``granular`` with ``hertz/material E nu`` (E = 1.5 (1 - nu^2) so that
    4/3 E_eff = 1) and ``mindlin/force`` (k_t = 8 G_eff sqrt(R_eff delta) = kappa k_n(delta)):
    both set kappa through poisson, so kappa itself is unused here."""
    E = 1.5 * (1.0 - poisson**2) * kn0
    return {
        "gran/hertz/history": [f"pair_style gran/hertz/history {kn0!r} {kn0!r} 0.0 0.0 {mu!r} 0",
                               "pair_coeff * *"],
        "granular": ["pair_style granular",
                     f"pair_coeff * * hertz/material {E!r} 0.0 {poisson!r} tangential mindlin/force "
                     f"NULL 0.0 {mu!r} damping viscoelastic"],
    }
