"""The approach to the generalized isostaticity line as p -> 0 (the paper's fig1 claim, tested).

Contract
--------
:func:`build_approach` reads the classes files of a grid (mu, p, seed) and returns an
``xarray.Dataset`` with

* (mu, p, seed): dz, z, n_m of every converged packing (NaN otherwise);
* (mu, p): dz_mean, dz_se (standard error over converged seeds), n_seeds, z_mean, n_m_mean;
* (mu,): the power law dz = A p^alpha fitted to the means by weighted least squares in
  log dz against log p (weights from the standard errors), with a 95 % bootstrap interval
  on alpha from resampling the seeds of every (mu, p) (alpha_low, alpha_high); NaN where
  fewer than 3 pressures have a positive mean;
* (mu,): the same with an offset, dz = dz0 + A' p^alpha' (weighted least squares on the
  means), and a 95 % bootstrap interval on dz0: an interval above 0 says the packings do not
  reach the line as p -> 0 at this protocol (dz0, dz0_low, dz0_high; NaN where fewer than 4
  pressures).

The paper: for gentle preparation, packings approach the line in the limit p -> 0, i.e. dz -> 0;
frictionless Hertz packings have dz ~ p^(1/3). dz is dimensionless; p in units of k_n0.
"""
from __future__ import annotations

import numpy as np

from fricjam.store.ncio import var
from fricjam.store.records import read_classes
from fricjam.stats import mean_se

APPROACH_P_MAX = 1e-4  # the approach is fitted below the pressures where n_m changes (the paper's 2.4e-4)


def power_fit(p, mean, se):
    """Weighted least squares of log(mean) = log A + alpha log p: (alpha, A)."""
    p, mean, se = (np.asarray(a, float) for a in (p, mean, se))
    ok = np.isfinite(mean) & (mean > 0) & np.isfinite(se)
    if ok.sum() < 3:
        return np.nan, np.nan
    x, y = np.log(p[ok]), np.log(mean[ok])
    rel = np.maximum(se[ok] / mean[ok], 1e-3)  # relative error of the mean = error of log
    w = 1.0 / rel**2
    X = np.column_stack([np.ones_like(x), x])
    coef = np.linalg.solve(X.T @ (X * w[:, None]), X.T @ (w * y))
    return float(coef[1]), float(np.exp(coef[0]))


def offset_fit(p, mean, se):
    """Weighted least squares of mean = dz0 + A p^alpha: (dz0, A, alpha), NaN if it fails.

    Bounded to dz0 >= 0, A >= 0, 0 < alpha <= 2: a rigid packing has z >= 3 + n_m (the
    counting bound behind the generalized isostaticity line), so dz cannot level off below 0.
    """
    from scipy.optimize import curve_fit

    p, mean, se = (np.asarray(a, float) for a in (p, mean, se))
    ok = np.isfinite(mean) & np.isfinite(se) & (se > 0)
    if ok.sum() < 4:
        return np.nan, np.nan, np.nan
    alpha0, a0 = power_fit(p[ok], mean[ok], se[ok])
    start = (0.0, a0 if np.isfinite(a0) and a0 > 0 else 1.0,
             alpha0 if np.isfinite(alpha0) and 0 < alpha0 <= 2 else 0.3)
    try:
        (dz0, a, alpha), _ = curve_fit(lambda x, d, a, al: d + a * x**al, p[ok], mean[ok],
                                       p0=start, sigma=se[ok], absolute_sigma=True,
                                       bounds=([0.0, 0.0, 1e-3], [np.inf, np.inf, 2.0]),
                                       max_nfev=20000)
    except (RuntimeError, ValueError):
        return np.nan, np.nan, np.nan
    return float(dz0), float(a), float(alpha)


def _resample(d, rng):
    """The seeds of every pressure resampled with replacement (rows: pressures)."""
    res = np.full_like(d, np.nan)
    for j in range(d.shape[0]):
        good = d[j][np.isfinite(d[j])]
        if good.size:
            res[j, :good.size] = rng.choice(good, good.size)
    return res


def build_approach(classes_files, n_boot: int = 2000, seed: int = 0):
    import xarray as xr

    rows = []
    for path in classes_files:
        a = read_classes(path).attrs
        rows.append((float(a["mu"]), float(a["p_target"]), int(a["seed"]), int(a["packing_converged"]),
                     float(a["dz"]), float(a["z"]), float(a["n_m"]), int(a["n_particles"])))
    mus = sorted({r[0] for r in rows})
    ps = sorted({r[1] for r in rows})
    seeds = sorted({r[2] for r in rows})
    shape = (len(mus), len(ps), len(seeds))
    per = {k: np.full(shape, np.nan) for k in ("dz", "z", "n_m")}
    for mu, p, s, ok, dz, z, nm, _ in rows:
        if ok:
            k = (mus.index(mu), ps.index(p), seeds.index(s))
            per["dz"][k], per["z"][k], per["n_m"][k] = dz, z, nm
    mean, se, n = mean_se(per["dz"])
    rng = np.random.default_rng(seed)
    alpha = np.full(len(mus), np.nan)
    amp, lo, hi = alpha.copy(), alpha.copy(), alpha.copy()
    dz0, dz0_lo, dz0_hi = alpha.copy(), alpha.copy(), alpha.copy()
    amp2, alpha2 = alpha.copy(), alpha.copy()
    for i in range(len(mus)):
        alpha[i], amp[i] = power_fit(ps, mean[i], se[i])
        dz0[i], amp2[i], alpha2[i] = offset_fit(ps, mean[i], se[i])
        boots, boots0 = [], []
        for _ in range(n_boot if np.isfinite(alpha[i]) else 0):
            m, e, _ = mean_se(_resample(per["dz"][i], rng))
            boots.append(power_fit(ps, m, e)[0])
            if np.isfinite(dz0[i]) and len(boots0) < n_boot // 10:
                boots0.append(offset_fit(ps, m, e)[0])
        for arr, (a, b) in ((boots, (lo, hi)), (boots0, (dz0_lo, dz0_hi))):
            arr = np.array(arr, float)
            arr = arr[np.isfinite(arr)]
            if arr.size:
                a[i], b[i] = np.percentile(arr, [2.5, 97.5])
    zm, _, _ = mean_se(per["z"])
    nmm, _, _ = mean_se(per["n_m"])
    dims = ("mu", "p", "seed")
    data = {
        "dz": var(dims, per["dz"], "1", "distance to generalized isostaticity z - 3 - n_m"),
        "z": var(dims, per["z"], "1", "contact number (rattlers removed)"),
        "n_m": var(dims, per["n_m"], "1", "fully mobilized contacts per non-rattler"),
        "dz_mean": var(("mu", "p"), mean, "1", "mean dz over converged seeds"),
        "dz_se": var(("mu", "p"), se, "1", "standard error of the mean dz"),
        "n_seeds": var(("mu", "p"), n, "1", "converged seeds"),
        "z_mean": var(("mu", "p"), zm, "1", "mean z"),
        "n_m_mean": var(("mu", "p"), nmm, "1", "mean n_m"),
        "alpha": var(("mu",), alpha, "1", "exponent of dz = A p^alpha (weighted fit of the means)"),
        "alpha_low": var(("mu",), lo, "1", "alpha 2.5 % bootstrap bound (seeds resampled)"),
        "alpha_high": var(("mu",), hi, "1", "alpha 97.5 % bootstrap bound (seeds resampled)"),
        "amplitude": var(("mu",), amp, "1", "A of dz = A p^alpha"),
        "dz0": var(("mu",), dz0, "1", "offset of the fit dz = dz0 + A p^alpha (dz as p -> 0)"),
        "dz0_low": var(("mu",), dz0_lo, "1", "dz0 2.5 % bootstrap bound (seeds resampled)"),
        "dz0_high": var(("mu",), dz0_hi, "1", "dz0 97.5 % bootstrap bound (seeds resampled)"),
        "offset_amplitude": var(("mu",), amp2, "1", "A' of dz = dz0 + A' p^alpha'"),
        "offset_alpha": var(("mu",), alpha2, "1", "alpha' of dz = dz0 + A' p^alpha'"),
    }
    coords = dict(mu=("mu", mus, dict(units="1", long_name="friction coefficient")),
                  p=("p", ps, dict(units="1", long_name="target pressure")),
                  seed=("seed", seeds, dict(units="1", long_name="seed")))
    n_discs = sorted({r[7] for r in rows})
    return xr.Dataset(data, coords=coords, attrs=dict(title="fricjam approach to the line",
                                                        n_discs=",".join(map(str, n_discs)),
                                                        n_unconverged=int(sum(1 for r in rows if not r[3]))))
