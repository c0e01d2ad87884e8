"""Eigenvalues, density of states and the crossover frequency omega* (SPEC 5-6).

Contract
--------
* :func:`spectrum` diagonalises D densely (LAPACK ``eigvalsh``, exact to rounding) and
  counts zero modes (|lambda| <= zero_tol * max lambda) and negative modes
  (lambda < -zero_tol * max lambda, from the pre-stress term) separately; negative values
  are never square-rooted.
* :func:`lowest_modes` returns the K lowest non-trivial eigenpairs by sparse shift-invert
  (ARPACK) around a small negative shift, for when only those are needed (fig4).
* Rescaled frequency w = omega / p^(1/6) of the positive, non-zero modes.
* :func:`histogram_dos`: pooled w on a shared bin grid, normalised to unit area.
* :func:`smoothed_dos` / :func:`omega_star`: the integrated DOS C(w) is smoothed by a
  Gaussian of width h (bandwidth, config), whose derivative is the interpolated D_s(w)
  (a kernel density estimate, reflected at w = 0 where the DOS ends, evaluated by binning on
  a grid of spacing 0.001 and convolving); w* is the smallest w with D_s(w) / D_s(1) >= 0.2
  (linear interpolation on that grid).
* :func:`omega_star_with_errors`: w* with a bootstrap over seeds (95 % percentile interval)
  and w* at h/2 and 2h.
* :func:`linear_fit`: w* = a dz + b by least squares, R^2, bootstrap 95 % intervals.

Units: omega in 1/time (time unit sqrt(density d^2 / k_n0)); w dimensionless.
"""
from __future__ import annotations

import numpy as np
import scipy.linalg
import scipy.sparse.linalg as spla

W_REF = 1.0  # normalisation frequency of D_s (paper: the plateau height at w = 1)
THRESHOLD = 0.2  # the paper's level D_s(w*) / D_s(1) = 0.2


def spectrum(D, zero_tol: float = 1e-9) -> dict:
    """All eigenvalues (ascending) of D (sparse or dense) with zero and negative mode counts."""
    A = D.toarray() if hasattr(D, "toarray") else np.asarray(D)
    if A.shape[0] == 0:
        return dict(omega2=np.zeros(0), n_zero=0, n_negative=0, tol=0.0)
    lam = scipy.linalg.eigvalsh(A, overwrite_a=True, check_finite=False)
    tol = zero_tol * max(abs(lam[-1]), abs(lam[0]), np.finfo(float).tiny)
    return dict(omega2=lam, n_zero=int(np.sum(np.abs(lam) <= tol)),
                n_negative=int(np.sum(lam < -tol)), tol=float(tol))


def lowest_modes(D, k: int, n_trivial: int, scale: float):
    """K lowest eigenpairs above the n_trivial lowest (zero) ones, by shift-invert ARPACK.

    scale: a typical eigenvalue (e.g. the mean diagonal of D) to place the shift at
    -1e-6 scale, just below zero, so that the factorisation is regular.
    Returns (omega2 (K,), vectors (n_dof, K)).
    """
    n = D.shape[0]
    want = min(k + n_trivial, n - 1)
    if want <= 0:
        return np.zeros(0), np.zeros((n, 0))
    lam, vec = spla.eigsh(D.tocsc(), k=want, sigma=-1e-6 * scale, which="LM")
    order = np.argsort(lam)
    lam, vec = lam[order], vec[:, order]
    return lam[n_trivial:n_trivial + k], vec[:, n_trivial:n_trivial + k]


def rescaled_frequencies(omega2, tol: float, p: float):
    """w = sqrt(lambda) / p^(1/6) of the modes with lambda > tol."""
    lam = np.asarray(omega2)
    return np.sqrt(lam[lam > tol]) / p ** (1.0 / 6.0)


def histogram_dos(w, edges):
    """Histogram of w on edges, normalised to unit area (zeros if w is empty)."""
    counts, _ = np.histogram(w, bins=edges)
    total = counts.sum()
    widths = np.diff(edges)
    return counts / (total * widths) if total else np.zeros_like(widths)


def smoothed_dos(w, grid, h: float):
    """D_s on a uniform grid starting at 0: derivative of the Gaussian-smoothed integrated DOS.

    The samples w are binned on the grid (spacing dw, far below h: 0.001 against h >= 0.005
    in practice), mirrored at w = 0 (the DOS ends there) and convolved with the Gaussian of
    width h sampled at dw; this is the kernel density estimate up to O(dw^2 / h^2), costs
    O(n + G), and is linear in the samples (so seed resamples are weighted sums).
    """
    w = np.asarray(w, float)
    grid = np.asarray(grid, float)
    if w.size == 0:
        return np.zeros_like(grid)
    dw = grid[1] - grid[0]
    if grid[0] != 0 or not np.allclose(np.diff(grid), dw, rtol=1e-9, atol=0):
        raise ValueError("smoothed_dos needs a uniform grid starting at w = 0")
    m = int(np.ceil(6 * h / dw))
    n_ext = grid.size + m
    idx = np.rint(w / dw).astype(np.int64)
    idx = idx[idx < n_ext]
    centre = n_ext - 1
    counts = np.bincount(np.concatenate([centre + idx, centre - idx]), minlength=2 * n_ext - 1)
    kernel = np.exp(-0.5 * (np.arange(-m, m + 1) * dw / h) ** 2)
    conv = np.convolve(counts.astype(float), kernel, mode="same")
    return conv[centre:centre + grid.size] / (w.size * h * np.sqrt(2 * np.pi))


def crossing(grid, Ds) -> float:
    """Smallest w on grid with Ds(w) / Ds(1) >= 0.2, linearly interpolated (NaN if none)."""
    ref = np.interp(W_REF, grid, Ds)
    if not ref > 0:
        return float("nan")
    r = Ds / ref - THRESHOLD
    above = np.flatnonzero(r >= 0)
    if above.size == 0:
        return float("nan")
    k = above[0]
    if k == 0:
        return 0.0
    return float(grid[k - 1] + (grid[k] - grid[k - 1]) * (-r[k - 1]) / (r[k] - r[k - 1]))


def _grid(w_max=3.0, n_grid=3001):
    return np.linspace(0.0, w_max, n_grid)


def omega_star(w, h: float, w_max: float = 3.0, n_grid: int = 3001) -> float:
    """Smallest w with D_s(w) / D_s(1) >= 0.2 (NaN if D_s(1) = 0 or never reached)."""
    grid = _grid(w_max, n_grid)
    return crossing(grid, smoothed_dos(w, grid, h))


def omega_star_with_errors(w_per_seed, h: float, n_boot: int = 200, seed: int = 0) -> dict:
    """w* of the pooled spectra with bootstrap over seeds and its smoothing sensitivity.

    w_per_seed: list of arrays of w, one per packing. Returns omega_star, omega_star_low /
    omega_star_high (95 % bootstrap percentile interval over seeds), omega_star_h_half,
    omega_star_h_double. The smoothed DOS of a resample of seeds is exactly the
    count-weighted mean of the per-seed curves, so each seed's curve is computed once.
    """
    grid = _grid()
    n = np.array([len(w) for w in w_per_seed], float)
    pooled = np.concatenate(w_per_seed) if len(w_per_seed) else np.zeros(0)
    out = dict(omega_star=omega_star(pooled, h), omega_star_h_half=omega_star(pooled, h / 2),
               omega_star_h_double=omega_star(pooled, 2 * h), n_seeds=len(w_per_seed))
    lo = hi = float("nan")
    if len(w_per_seed) >= 2:
        curves = np.array([smoothed_dos(w, grid, h) * k for w, k in zip(w_per_seed, n)])
        rng = np.random.default_rng(seed)
        counts = rng.multinomial(len(w_per_seed), np.full(len(w_per_seed), 1 / len(w_per_seed)), n_boot)
        weights = counts / np.maximum(counts @ n, 1)[:, None]
        boots = np.array([crossing(grid, wk @ curves) for wk in weights])
        boots = boots[np.isfinite(boots)]
        if boots.size:
            lo, hi = np.percentile(boots, [2.5, 97.5])
    out.update(omega_star_low=float(lo), omega_star_high=float(hi))
    return out


def linear_fit(x, y, n_boot: int = 2000, seed: int = 0) -> dict:
    """Least-squares y = a x + b with R^2 and bootstrap (over points) 95 % intervals."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    ok = np.isfinite(x) & np.isfinite(y)
    x, y = x[ok], y[ok]
    nan = float("nan")
    if x.size < 3 or np.ptp(x) == 0:
        return dict(slope=nan, intercept=nan, r2=nan, slope_low=nan, slope_high=nan,
                    intercept_low=nan, intercept_high=nan, n_points=int(x.size))
    a, b = np.polyfit(x, y, 1)
    res = y - (a * x + b)
    r2 = 1.0 - res @ res / np.sum((y - y.mean()) ** 2) if np.ptp(y) > 0 else nan
    rng = np.random.default_rng(seed)
    fits = []
    for _ in range(n_boot):
        k = rng.integers(0, x.size, x.size)
        if np.ptp(x[k]) > 0:
            fits.append(np.polyfit(x[k], y[k], 1))
    fits = np.asarray(fits)
    (al, bl), (ah, bh) = np.percentile(fits, 2.5, axis=0), np.percentile(fits, 97.5, axis=0)
    return dict(slope=float(a), intercept=float(b), r2=float(r2), slope_low=float(al),
                slope_high=float(ah), intercept_low=float(bl), intercept_high=float(bh),
                n_points=int(x.size))
