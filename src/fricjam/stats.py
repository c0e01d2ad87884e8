"""The statistics shared by the studies and their pages: one home (imported from here only).

Contract
--------
* :func:`mean_se`: mean, standard error (ddof = 1) and count over the last axis (seeds),
  NaN-aware;
* :func:`bimodality`: two Gaussian modes against one for the n_m of one point's seeds (BIC
  difference and a parametric-bootstrap p-value of the likelihood ratio);
* :func:`largest_gap`, :func:`two_populations`: a bimodal sample split at its largest gap;
* :func:`weighted_slope`, :func:`ols_slope`: slopes with their standard errors.

Pure NumPy; every quantity dimensionless or in the units of its input.
"""
from __future__ import annotations

import math
import warnings

import numpy as np


def mean_se(d):
    """Mean, standard error (NaN below 2 values) and count over the last axis (seeds),
    NaN-aware; a point with no value stays NaN without a warning."""
    n = np.sum(np.isfinite(d), axis=-1)
    with np.errstate(invalid="ignore", divide="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        mean = np.nanmean(d, axis=-1)
        se = np.nanstd(d, axis=-1, ddof=1) / np.sqrt(n)
    return mean, np.where(n >= 2, se, np.nan), n



def _loglik_one(x):
    """Maximum log-likelihood of one Gaussian for each row of x (shape (B, n))."""
    s = np.maximum(np.std(x, axis=-1), 1e-12)
    return -0.5 * x.shape[-1] * (1.0 + np.log(2 * np.pi * s**2))


def _loglik_two(x, floor, iters: int = 100):
    """Maximum log-likelihood of w N(m1, s) + (1 - w) N(m2, s) for each row of x (shape
    (B, n)): EM started from a split at every gap of the sorted row (the best start wins);
    s >= floor keeps identical values from a singular fit. Vectorized over rows and starts."""
    xs = np.sort(x, axis=-1)
    n = xs.shape[-1]
    cut = np.arange(1, n)
    left = np.arange(n)[None, None, :] < cut[None, :, None]  # (1, n - 1, n): start's first mode
    xb = np.broadcast_to(xs[:, None, :], (xs.shape[0], n - 1, n))
    r = np.broadcast_to(left, xb.shape).astype(float)
    for _ in range(iters):
        w = np.clip(r.mean(-1), 1e-6, 1 - 1e-6)
        m1 = np.sum(r * xb, -1) / np.maximum(r.sum(-1), 1e-300)
        m2 = np.sum((1 - r) * xb, -1) / np.maximum((1 - r).sum(-1), 1e-300)
        var = np.mean(r * (xb - m1[..., None]) ** 2 + (1 - r) * (xb - m2[..., None]) ** 2, -1)
        s = np.maximum(np.sqrt(var), floor)
        a = w[..., None] * np.exp(-0.5 * ((xb - m1[..., None]) / s[..., None]) ** 2)
        b = (1 - w[..., None]) * np.exp(-0.5 * ((xb - m2[..., None]) / s[..., None]) ** 2)
        r = a / np.maximum(a + b, 1e-300)
    ll = np.sum(np.log(np.maximum(a + b, 1e-300)), -1) - n * np.log(s * np.sqrt(2 * np.pi))
    return ll.max(-1)


def bimodality(x, floor: float, n_boot: int = 200, seed: int = 0) -> tuple[float, float]:
    """(dBIC, p-value) of two modes against one for the sample x.

    dBIC = BIC(one) - BIC(two) (> 0 favours two modes; the mixture has 2 more parameters);
    the p-value is the fraction of n_boot samples drawn from the fitted single Gaussian whose
    likelihood ratio is at least the observed one (the ratio has no chi-square law for a
    mixture). floor: the smallest width of a mode (the resolution of x, e.g. 1 / N'). NaN for
    fewer than 6 values or all values within floor.
    """
    x = np.asarray(x, float)
    x = x[np.isfinite(x)]
    if x.size < 6 or np.ptp(x) <= floor:
        return np.nan, np.nan
    sig = max(float(np.std(x)), floor)
    rng = np.random.default_rng(seed)
    xs = np.vstack([x[None, :], rng.normal(x.mean(), sig, (n_boot, x.size))])
    lr = 2.0 * (_loglik_two(xs, floor) - _loglik_one(xs))
    return float(lr[0] - 2 * math.log(x.size)), float((1 + np.sum(lr[1:] >= lr[0])) / (n_boot + 1))


def largest_gap(xs) -> int:
    """Where an ascending sample (at least 2 values) splits at its largest gap: the number
    of values below it."""
    return int(np.argmax(np.diff(xs))) + 1


def two_populations(x) -> tuple:
    """The two populations of a bimodal sample, split at its largest gap: (mean_low, n_low,
    mean_high, n_high) of the values below and above it (NaN, 0, ... for fewer than 2)."""
    x = np.sort(np.asarray(x, float)[np.isfinite(x)])
    if x.size < 2:
        return np.nan, 0, np.nan, 0
    k = largest_gap(x)
    return float(x[:k].mean()), k, float(x[k:].mean()), int(x.size - k)


def weighted_slope(x, y, e):
    """Weighted least-squares slope of y against x (errors e; equal weights where e = 0)
    with its standard error; NaN for fewer than 2 finite points."""
    ok = np.isfinite(x) & np.isfinite(y) & np.isfinite(e)
    if ok.sum() < 2:
        return np.nan, np.nan
    x, y, e = x[ok], y[ok], e[ok]
    w = 1.0 / np.maximum(e, max(float(np.max(e)), 1e-12) * 1e-3) ** 2 if np.any(e > 0) else np.ones_like(x)
    xm = np.sum(w * x) / w.sum()
    sxx = np.sum(w * (x - xm) ** 2)
    b = np.sum(w * (x - xm) * (y - np.sum(w * y) / w.sum())) / sxx
    return float(b), float(np.sqrt(1.0 / sxx))


def ols_slope(x, y, e):
    """Least-squares slope of y against x with equal weights, and its standard error from the
    points' own errors e (independent): sqrt(sum (x - xm)^2 e^2) / sum (x - xm)^2. Unlike the
    weighted slope it stays unbiased where some points have e = 0 (every seed at n_m = 0);
    NaN for fewer than 2 finite points."""
    ok = np.isfinite(x) & np.isfinite(y) & np.isfinite(e)
    if ok.sum() < 2:
        return np.nan, np.nan
    x, y, e = x[ok], y[ok], e[ok]
    dx = x - x.mean()
    sxx = float(np.sum(dx ** 2))
    return float(np.sum(dx * y) / sxx), float(np.sqrt(np.sum(dx ** 2 * e ** 2)) / sxx)
