"""Measures of a spectrum and of its lowest modes that the paper's claims are about (model §6).

Contract
--------
Pure functions of what the modes files (:class:`fricjam.store.records.Modes`) and the classified
packings hold; no new packings or spectra. Each measure has a known answer on a constructed
case (tests/test_measures.py):

* :func:`dos_slope`: d ln D / d ln w of the histogram DOS over a window [lo, hi] of w (least
  squares over bins of the modes files' ``w_grid``): 0 on a plateau, 1 for 2D Debye modes
  D ~ w. The paper's "plateau in the DOS" is a slope near 0 between w* and 1.
* :func:`total_variation`: the distance 1/2 int |D_a - D_b| dw between two unit-area DOS on
  the same bins, in [0, 1] (0: the same DOS; 1: no overlap).
* :func:`count_at`: the modes below w on the grid (the integrated DOS C(w) plus the zero modes).
* :func:`seed_bootstrap`: a statistic of seed-pooled arrays with its standard error from a
  bootstrap over seeds (the seeds are the independent samples).
* :func:`contact_sliding`: in a mode's displacements, the share of the contacts' squared
  tangential slip delta t (paper eq. 2) at fully mobilized contacts, the mobilized share of
  the contacts, and the ratio of rms slip at non-mobilized to mobilized contacts ("rolling
  without sliding for contacts with m != 1, and tangential sliding at contacts with m = 1").
* :func:`mode_contact_motion`: the normal and tangential relative motion (delta t, paper eq.
  2) of every backbone contact in each stored eigenvector, through the constraint vectors of
  the dynamical matrix (:func:`fricjam.spectrum.dynmat.contact_motion`).
* :func:`rotational_share`: the share of a mass-weighted eigenvector's norm in the rotations
  (its kinetic energy in spins): 0 for a pure translation, 1 for a pure spin.
* :func:`floppy_bound`: Maxwell's count of the zero modes a network must have, dofs minus
  constraints, for the slip treatment (3 N' - N_c - (N_c - N_m) = -N' dz: the paper's
  "floppy modes arise at generalized isostaticity") and the frictionless one (3 N' - N_c).
* :func:`synthetic_counts`: the integrated DOS of a spectrum with a known onset w0 (zero
  below, flat or linear above), for testing a w* estimator's bias.
* :func:`extrapolated_w_star`: the bandwidth -> 0 limit of w* from w* at h and h/2,
  2 w*(h/2) - w*(h) (Richardson), which removes the estimator's bias linear in h.

Units: w = omega / p^(1/6) (dimensionless); counts are numbers of modes.
"""
from __future__ import annotations

import numpy as np

from fricjam.spectrum.dos import histogram_from_counts
from fricjam.spectrum.dynmat import contact_motion, dof_index


def _grid_points(w_grid, targets):
    """Indices of the w_grid points nearest to targets, unique and sorted."""
    g = np.asarray(w_grid, float)
    idx = np.clip(np.searchsorted(g, np.asarray(targets, float)), 0, g.size - 1)
    left = np.clip(idx - 1, 0, g.size - 1)
    idx = np.where(np.abs(g[left] - targets) < np.abs(g[idx] - targets), left, idx)
    return np.unique(idx)


def window_edges(w_grid, lo: float, hi: float, width: float) -> np.ndarray:
    """Bin edges on the grid's points between lo and hi, about `width` apart."""
    n = max(int(round((hi - lo) / width)), 1)
    return np.asarray(w_grid, float)[_grid_points(w_grid, np.linspace(lo, hi, n + 1))]


def dos_slope(w_grid, counts, lo: float = 0.1, hi: float = 1.0, width: float = 0.05) -> float:
    """d ln D / d ln w over [lo, hi] (least squares of ln D on ln w at the bin centres) of the
    DOS with integrated counts `counts` (G,) on w_grid; NaN if a bin is empty."""
    edges = window_edges(w_grid, lo, hi, width)
    d = histogram_from_counts(w_grid, counts, edges)
    if edges.size < 3 or np.any(d <= 0):
        return float("nan")
    mid = 0.5 * (edges[1:] + edges[:-1])
    return float(np.polyfit(np.log(mid), np.log(d), 1)[0])


def total_variation(w_grid, counts_a, counts_b, edges) -> float:
    """1/2 sum_k |P_a,k - P_b,k| of the two spectra's shares of modes in the bins `edges`
    (points of w_grid): the total variation distance of the unit-area DOS, in [0, 1]."""
    e = np.asarray(edges, float)
    pa = histogram_from_counts(w_grid, counts_a, e) * np.diff(e)
    pb = histogram_from_counts(w_grid, counts_b, e) * np.diff(e)
    return float(0.5 * np.abs(pa - pb).sum())


def count_at(w_grid, counts, w: float, n_zero: float = 0.0) -> float:
    """The number of modes below w (a point of w_grid): the integrated DOS there plus the
    zero modes (which the integrated DOS of positive modes leaves out)."""
    i = _grid_points(w_grid, [w])[0]
    return float(np.asarray(counts, float)[..., i] + n_zero)


def seed_bootstrap(stat, per_seed, n_boot: int = 200, seed: int = 0) -> tuple[float, float]:
    """(stat of the seed-summed arrays, its bootstrap standard error over seeds).

    per_seed: a sequence of arrays (S, ...) whose first axis is the seed; stat takes their
    sums over seeds (one argument each). A resample draws S seeds with replacement for all
    arrays at once. SE NaN for fewer than 2 seeds or undefined resamples."""
    arrays = [np.asarray(a, float) for a in per_seed]
    value = float(stat(*(a.sum(axis=0) for a in arrays)))
    s = arrays[0].shape[0]
    if s < 2:
        return value, float("nan")
    rng = np.random.default_rng(seed)
    draws = []
    for _ in range(n_boot):
        k = rng.integers(0, s, s)
        draws.append(stat(*(a[k].sum(axis=0) for a in arrays)))
    draws = np.asarray(draws, float)
    draws = draws[np.isfinite(draws)]
    return value, float(np.std(draws, ddof=1)) if draws.size > n_boot // 2 else float("nan")


def contact_sliding(dt, mobilized) -> dict:
    """One mode's slip at its contacts: dt (C,) tangential slip delta t of the contact point
    (paper eq. 2, :func:`mode_contact_motion`), mobilized (C,) bool. Returns
    ``share`` = sum_mob dt^2 / sum dt^2, ``mobilized_share`` = mobilized contacts / contacts
    (the share if slip did not care about mobilization) and ``rms_ratio`` = rms dt at
    non-mobilized / rms dt at mobilized contacts (0 for pure rolling there); NaN where a
    group is empty (no share without mobilized contacts) or nothing slips."""
    dt = np.asarray(dt, float)
    mob = np.asarray(mobilized, bool)
    tot = float(np.sum(dt**2))
    out = dict(share=float(np.sum(dt[mob] ** 2)) / tot if tot > 0 and mob.any() else np.nan,
               mobilized_share=float(mob.mean()) if mob.size else np.nan, rms_ratio=np.nan)
    if mob.any() and (~mob).any():
        rm = np.sqrt(np.mean(dt[mob] ** 2))
        out["rms_ratio"] = float(np.sqrt(np.mean(dt[~mob] ** 2)) / rm) if rm > 0 else np.nan
    return out


def mode_contact_motion(cs, radius, modes):
    """(dn, dt), each (C, K): the normal relative displacement du.n and the slip of the contact
    point delta t (paper eq. 2) at the contacts cs (a backbone
    :class:`fricjam.store.contactset.ContactSet`) in the physical displacements
    vectors / sqrt(dof_mass) of the K stored eigenvectors of modes
    (:class:`fricjam.store.records.Modes`, read with vectors). radius: (N,) radii."""
    dof_of_particle = dof_index(radius.shape[0], modes.dof_particle[0::3])
    g = contact_motion(cs, radius, dof_of_particle, modes.vectors / np.sqrt(modes.dof_mass)[:, None])
    return g[:, 0], g[:, 2]


def rotational_share(vectors) -> np.ndarray:
    """(K,) share of each mass-weighted eigenvector's squared norm in the rotational dofs
    (dof 3k + 2, :mod:`fricjam.spectrum.dynmat`): the mode's kinetic energy in spins."""
    v = np.asarray(vectors, float)
    return np.sum(v[2::3] ** 2, axis=0) / np.sum(v**2, axis=0)


def floppy_bound(treatment: str, n_prime: float, z: float, n_m: float = 0.0) -> float:
    """Maxwell's lower bound on a network's zero (and, with pre-stress, negative) modes, dofs
    minus constraints: slip 3 N' - N_c - (N_c - N_m) = -N' (z - 3 - n_m); frictionless
    3 N' - N_c (N_c = z N' / 2: normal constraints only, every spin free). Negative means
    the network is over-constrained (no floppy modes needed)."""
    n_c = 0.5 * z * n_prime
    if treatment == "slip":
        return float(3 * n_prime - 2 * n_c + n_m * n_prime)
    if treatment == "frictionless":
        return float(3 * n_prime - n_c)
    raise ValueError(f"floppy_bound: treatment {treatment!r} is not slip or frictionless")


def synthetic_counts(w_grid, w0: float, shape: str = "flat", n_modes: int = 3000,
                     w_max: float = 3.0) -> np.ndarray:
    """The integrated DOS on w_grid of n_modes frequencies at the quantiles of a DOS that is
    zero below w0 and flat (``flat``) or rising linearly from w0 (``linear``) up to w_max."""
    q = (np.arange(n_modes) + 0.5) / n_modes
    if shape == "flat":
        w = w0 + q * (w_max - w0)
    elif shape == "linear":
        w = w0 + np.sqrt(q) * (w_max - w0)
    else:
        raise ValueError(f"synthetic_counts: shape {shape!r} is not flat or linear")
    return np.searchsorted(np.sort(w), np.asarray(w_grid, float), side="left").astype(float)


def true_w_star(w0: float, shape: str, level: float = 0.2, w_ref: float = 1.0) -> float:
    """The crossing D(w) / D(w_ref) = level of :func:`synthetic_counts`' DOS without smoothing."""
    return float(w0 if shape == "flat" else w0 + level * (w_ref - w0))


def extrapolated_w_star(w_h, w_half):
    """2 w*(h/2) - w*(h): the h -> 0 limit of an estimator whose bias is linear in h."""
    return 2.0 * np.asarray(w_half, float) - np.asarray(w_h, float)


__all__ = ["dos_slope", "total_variation", "count_at", "seed_bootstrap", "contact_sliding",
           "rotational_share", "floppy_bound", "synthetic_counts", "true_w_star",
           "extrapolated_w_star", "window_edges"]
