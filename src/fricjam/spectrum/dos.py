"""Density of states and the crossover frequency omega* (model §6), from a spectrum.

Contract
--------
The eigen-solvers live in :mod:`fricjam.spectrum.eigen`; this module turns their output into the
quantities of the paper:

* Rescaled frequency w = omega / p^(1/6) of the positive, non-zero modes.
* Every spectrum reaches the study as its integrated DOS C(w), the exact number of modes
  below w, on a standard grid (:func:`count_grid`: the DOS bin edges and a fine grid of
  spacing h/2), whether it was computed from dense eigenvalues or by spectrum slicing.
* :func:`histogram_from_counts`: the histogram DOS, differences of C at the bin edges, unit
  area over the bin range.
* :func:`smoothed_dos_counts` / :func:`omega_star_counts`: C(w) smoothed by a Gaussian of
  width h (bandwidth, config; a kernel density estimate reflected at w = 0, where the DOS
  ends), whose derivative is the interpolated D_s(w); w* is the smallest w with
  D_s(w) / D_s(1) >= 0.2 (linear interpolation on a grid of spacing 0.001).
  :func:`smoothed_dos` / :func:`omega_star` are the same estimator on exact frequencies, the
  reference the count version is tested against.
* :func:`bandwidth_at`: the bandwidth at N discs. Fixed by default; with a reference size
  N_ref it shrinks as the box's inverse length above N_ref, h(N) = h sqrt(N_ref / N), so
  that a bigger box resolves a smaller w* (the smoothing, not the lowest mode, is what limits
  the resolution from N = 1000 on).
* :func:`omega_star_with_errors`: w* with a bootstrap over seeds (95 % percentile interval)
  and w* at h/2 and 2h.
* :func:`linear_fit`: w* = a dz + b by least squares, R^2, bootstrap 95 % intervals.

Units: omega in 1/time (time unit sqrt(density d^2 / k_n0)); w dimensionless.
"""
from __future__ import annotations

import numpy as np

from fricjam.law import frequency_unit
from fricjam.params import DOS_DEFAULTS

W_REF = 1.0  # normalisation frequency of D_s (paper: the plateau height at w = 1)
THRESHOLD = 0.2  # the paper's level D_s(w*) / D_s(1) = 0.2


def rescaled_frequencies(omega2, tol: float, p: float, law: str | None = None):
    """w = sqrt(lambda) / u(p) of the modes with lambda > tol (model §6), u the law's frequency
    unit (fricjam.law: p^(1/6) for Hertz, the default; 1 for linear springs)."""
    lam = np.asarray(omega2)
    return np.sqrt(lam[lam > tol]) / frequency_unit(p, law)


def omega2_at(w, p: float, law: str | None = None):
    """lambda = omega^2 = (w u(p))^2 at rescaled frequencies w: the inverse of
    :func:`rescaled_frequencies`, where counts on a w grid are taken."""
    return (np.asarray(w, float) * frequency_unit(p, law)) ** 2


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


def crossing(grid, Ds, level: float = THRESHOLD) -> float:
    """Smallest w on grid with Ds(w) / Ds(1) >= level (0.2), linearly interpolated (NaN if none)."""
    ref = np.interp(W_REF, grid, Ds)
    if not ref > 0:
        return float("nan")
    r = Ds / ref - level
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
    """Smallest w with D_s(w) / D_s(1) >= 0.2 (NaN if D_s(1) = 0 or never reached), from the
    exact frequencies w (the reference estimator; the study uses :func:`omega_star_counts`)."""
    grid = _grid(w_max, n_grid)
    return crossing(grid, smoothed_dos(w, grid, h))


def bandwidth_at(h: float, n: int, n_ref: int | None = None) -> float:
    """The w* bandwidth at n discs: h, or h sqrt(n_ref / n) above n_ref (h ~ 1 / L, L ~ n^(1/2)
    in 2D), spelled to 12 significant digits so that paths, grids and attributes agree.

    The number of modes within one bandwidth of a given w still grows as n^(1/2), so the
    smoothed D_s does not get noisier where the box gets bigger.
    """
    if not h > 0:
        raise ValueError(f"bandwidth h = {h!r} must be > 0")
    if n_ref is None or n <= n_ref:
        return float(h)
    return float(f"{h * np.sqrt(n_ref / n):.12g}")


H_REF = DOS_DEFAULTS["omega_star_bandwidth"]  # the study's w* bandwidth h at N_REF (docs/choices.md)
N_REF = 1000


def default_bandwidth(n: int) -> float:
    """The bandwidth ``fricjam dos`` takes where none is given: H_REF at N_REF discs, as 1 / L
    at any other n (h sqrt(N_REF / n), :func:`bandwidth_at`'s law on both sides of N_REF), so
    that a small packing is not smoothed with the width tuned for N = 1000's 3000 modes."""
    if not (isinstance(n, (int, np.integer)) and n >= 1):
        raise ValueError(f"number of discs n = {n!r} must be an integer >= 1")
    return float(f"{H_REF * np.sqrt(N_REF / n):.12g}")


def count_grid(edges, h: float) -> np.ndarray:
    """The w values at which every modes file gives the integrated DOS C(w) (``w_grid``).

    The DOS bin edges, and a fine grid of spacing h/2 from 0 to W_REF + 12 h: what the w*
    estimator needs for bandwidths h/2, h and 2h (D_s on [0, W_REF]; each point of it draws on
    counts within 6 bandwidths). Sorted, unique, spelled to 12 significant digits.
    """
    dw = h / 2.0
    fine = dw * np.arange(int(np.ceil((W_REF + 12.0 * h) / dw)) + 1)
    return np.unique(np.round(np.concatenate([fine, np.asarray(edges, float)]), 12))


def _bins(w_grid, counts):
    """Bins [w_k, w_k+1) of a count grid and the number of modes in each."""
    w_grid = np.asarray(w_grid, float)
    c = np.asarray(counts, float)
    return w_grid[:-1], w_grid[1:], np.diff(c, axis=-1)


def smoothed_dos_counts(w_grid, counts, h: float, grid) -> np.ndarray:
    """D_s on grid from an integrated DOS known at w_grid (counts: (G,) or (S, G)).

    Within each bin the modes are spread uniformly (the only assumption), mirrored at w = 0,
    and convolved with a Gaussian of variance h^2 - dw^2 / 12 (dw the bin width), so that
    the total smoothing variance is exactly h^2, as for the kernel density estimate of the
    exact frequencies; the two differ at O((dw / h)^4). Unnormalised (sum over modes of the
    kernel), which the ratio D_s(w) / D_s(1) does not need; linear in the counts.
    """
    from scipy.special import ndtr

    a, b, n = _bins(w_grid, counts)
    width = b - a
    hk = np.sqrt(np.maximum(h * h - width**2 / 12.0, 0.25 * h * h))[:, None]
    g = np.asarray(grid, float)[None, :]
    kern = (ndtr((b[:, None] - g) / hk) - ndtr((a[:, None] - g) / hk)
            + ndtr((-a[:, None] - g) / hk) - ndtr((-b[:, None] - g) / hk)) / width[:, None]
    return n @ kern


def _eval_grid():
    return np.linspace(0.0, W_REF, 1001)


def omega_star_counts(w_grid, counts, h: float, level: float = THRESHOLD) -> float:
    """w* (the smallest w with D_s(w) / D_s(1) >= level, 0.2) from an integrated DOS on w_grid."""
    g = _eval_grid()
    return crossing(g, smoothed_dos_counts(w_grid, counts, h, g), level)


def lowest_w(lowest_omega2, p: float, law: str | None = None) -> float:
    """w = omega / u(p) of a spectrum's lowest non-trivial mode (NaN if none stored)."""
    low = np.asarray(lowest_omega2, float)
    return float(rescaled_frequencies(low[:1], 0.0, p, law)[0]) if low.size and low[0] > 0 else float("nan")


def omega_star_counting_error(w_grid, counts, h: float, n_boot: int = 100, seed: int = 0) -> float:
    """Standard deviation of one spectrum's w* under Poisson resampling of its mode counts in
    each bin of w_grid: the measurement noise of a w* from a finite number of modes (NaN if
    w* is undefined in most resamples). D_s is linear in the counts, so each resample costs
    one matrix product."""
    g = _eval_grid()
    n = _bins(w_grid, counts)[2]
    rng = np.random.default_rng(seed)
    draws = rng.poisson(np.clip(n, 0, None), size=(n_boot, n.size)).astype(float)
    cum = np.concatenate([np.zeros((n_boot, 1)), np.cumsum(draws, axis=1)], axis=1)
    curves = smoothed_dos_counts(w_grid, cum, h, g)
    ws = np.array([crossing(g, c) for c in curves])
    ws = ws[np.isfinite(ws)]
    return float(np.std(ws, ddof=1)) if ws.size > n_boot // 2 else float("nan")


def packing_w_star(w_grid, counts, lowest: float, h: float, level: float = THRESHOLD, seed: int = 0):
    """One packing's w* from its own integrated DOS: (w*, resolution, counting error, flag).

    The resolution is max(h, the packing's lowest mode w) (NaN without modes); the flag is
    1 for a resolved w* (w* > resolution), 0 for an upper limit, -1 for no estimate. The
    counting error is :func:`omega_star_counting_error` with the given seed."""
    w = omega_star_counts(w_grid, counts, h, level)
    res = max(h, lowest) if np.isfinite(lowest) else float("nan")
    err = omega_star_counting_error(w_grid, counts, h, seed=seed)
    return w, res, err, (int(w > res) if np.isfinite(w) else -1)


def omega_star_with_errors(counts_per_seed, w_grid, h: float, n_boot: int = 200,
                           seed: int = 0) -> dict:
    """w* of the pooled spectra with bootstrap over seeds and its smoothing sensitivity.

    counts_per_seed: (S, G) integrated DOS C(w) of each packing on w_grid (count_below).
    Returns omega_star, omega_star_low / omega_star_high (95 % bootstrap percentile interval
    over seeds), omega_star_h_half, omega_star_h_double, n_seeds. D_s is linear in the
    counts, so the curve of a resample of seeds is a weighted sum of per-seed curves, each
    computed once.
    """
    c = np.atleast_2d(np.asarray(counts_per_seed, float))
    pooled = c.sum(axis=0)
    out = dict(omega_star=omega_star_counts(w_grid, pooled, h),
               omega_star_h_half=omega_star_counts(w_grid, pooled, h / 2),
               omega_star_h_double=omega_star_counts(w_grid, pooled, 2 * h), n_seeds=c.shape[0])
    lo = hi = float("nan")
    if c.shape[0] >= 2:
        g = _eval_grid()
        curves = smoothed_dos_counts(w_grid, c, h, g)
        rng = np.random.default_rng(seed)
        weights = rng.multinomial(c.shape[0], np.full(c.shape[0], 1 / c.shape[0]), n_boot)
        boots = np.array([crossing(g, wk @ curves) for wk in weights])
        boots = boots[np.isfinite(boots)]
        if boots.size:
            lo, hi = np.percentile(boots, [2.5, 97.5])
    out.update(omega_star_low=float(lo), omega_star_high=float(hi))
    return out


def histogram_from_counts(w_grid, counts, edges) -> np.ndarray:
    """The unit-area histogram DOS on edges from an integrated DOS C on w_grid (edges must be
    points of w_grid): bin counts are differences of C at the edges."""
    w_grid = np.asarray(w_grid, float)
    idx = np.searchsorted(w_grid, np.round(np.asarray(edges, float), 12))
    if np.any(idx >= w_grid.size) or not np.allclose(w_grid[np.minimum(idx, w_grid.size - 1)], edges,
                                                     rtol=1e-9, atol=1e-12):
        raise ValueError("the DOS bin edges are not points of the modes files' w_grid")
    n = np.diff(np.asarray(counts, float)[..., idx], axis=-1)
    total = n.sum(axis=-1, keepdims=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(total > 0, n / (total * np.diff(edges)), 0.0)


def _bootstrap_fits(x, y, n_boot: int, seed: int):
    """(n, 2) slopes and intercepts of least-squares fits to resamples of the points."""
    rng = np.random.default_rng(seed)
    fits = []
    for _ in range(n_boot):
        k = rng.integers(0, x.size, x.size)
        if np.ptp(x[k]) > 0:
            fits.append(np.polyfit(x[k], y[k], 1))
    return np.asarray(fits)


def _finite(x, y):
    x, y = np.asarray(x, float), np.asarray(y, float)
    ok = np.isfinite(x) & np.isfinite(y)
    return x[ok], y[ok]


def linear_fit(x, y, n_boot: int = 2000, seed: int = 0) -> dict:
    """Least-squares y = a x + b with R^2 and bootstrap (over points) 95 % intervals."""
    x, y = _finite(x, y)
    nan = float("nan")
    if x.size < 3 or np.ptp(x) == 0:
        return dict(slope=nan, intercept=nan, r2=nan, slope_low=nan, slope_high=nan,
                    intercept_low=nan, intercept_high=nan, n_points=int(x.size))
    a, b = np.polyfit(x, y, 1)
    res = y - (a * x + b)
    r2 = 1.0 - res @ res / np.sum((y - y.mean()) ** 2) if np.ptp(y) > 0 else nan
    fits = _bootstrap_fits(x, y, n_boot, seed)
    (al, bl), (ah, bh) = np.percentile(fits, 2.5, axis=0), np.percentile(fits, 97.5, axis=0)
    return dict(slope=float(a), intercept=float(b), r2=float(r2), slope_low=float(al),
                slope_high=float(ah), intercept_low=float(bl), intercept_high=float(bh),
                n_points=int(x.size))


def fit_band(x, y, xx, n_boot: int = 2000, seed: int = 0):
    """95 % bootstrap band (low, high) of the fitted line a xx + b at the points xx: the
    percentiles, at each xx, of the lines fitted to the same resamples as :func:`linear_fit`."""
    x, y = _finite(x, y)
    xx = np.asarray(xx, float)
    if x.size < 3 or np.ptp(x) == 0:
        return np.full_like(xx, np.nan), np.full_like(xx, np.nan)
    fits = _bootstrap_fits(x, y, n_boot, seed)
    lines = fits[:, :1] * xx[None, :] + fits[:, 1:]
    return np.percentile(lines, 2.5, axis=0), np.percentile(lines, 97.5, axis=0)
