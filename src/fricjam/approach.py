"""The approach to the generalized isostaticity line as p -> 0 (the paper's fig1 claim, tested).

Contract
--------
:func:`build_approach` reads the classes files of a grid (mu, p, seed) and returns an
``xarray.Dataset`` with

* (mu, p, seed): dz, z, n_m of every converged packing (NaN otherwise);
* (mu, p): dz_mean, dz_se (standard error over converged seeds), n_seeds, z_mean, n_m_mean;
* (mu,): the power law dz = A p^alpha fitted to the means by weighted least squares in
  log dz against log p (weights from the standard errors), with a 95 % bootstrap interval
  on alpha and A from resampling the seeds of every (mu, p) (alpha_low, alpha_high);
  NaN where fewer than 3 pressures have a positive mean.

The paper: for gentle preparation, packings approach the line in the limit p -> 0, i.e. dz -> 0;
frictionless Hertz packings have dz ~ p^(1/3). dz is dimensionless; p in units of k_n0.
"""
from __future__ import annotations

import numpy as np

from fricjam.ncio import open_checked, var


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


def _means(d):
    """Mean and standard error over the last axis (seeds), NaN-aware."""
    n = np.sum(np.isfinite(d), axis=-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = np.nanmean(d, axis=-1)
        se = np.nanstd(d, axis=-1, ddof=1) / np.sqrt(n)
    return mean, np.where(n >= 2, se, np.nan), n


def build_approach(classes_files, n_boot: int = 2000, seed: int = 0):
    import xarray as xr

    rows = []
    for path in classes_files:
        a = open_checked(path, "classes").attrs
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
    mean, se, n = _means(per["dz"])
    rng = np.random.default_rng(seed)
    alpha = np.full(len(mus), np.nan)
    amp, lo, hi = alpha.copy(), alpha.copy(), alpha.copy()
    for i in range(len(mus)):
        alpha[i], amp[i] = power_fit(ps, mean[i], se[i])
        if not np.isfinite(alpha[i]):
            continue
        boots = []
        for _ in range(n_boot):
            d = per["dz"][i]
            res = np.full_like(d, np.nan)
            for j in range(len(ps)):
                good = d[j][np.isfinite(d[j])]
                if good.size:
                    res[j, :good.size] = rng.choice(good, good.size)
            m, e, _ = _means(res)
            boots.append(power_fit(ps, m, e)[0])
        boots = np.array(boots)
        boots = boots[np.isfinite(boots)]
        if boots.size:
            lo[i], hi[i] = np.percentile(boots, [2.5, 97.5])
    zm, _, _ = _means(per["z"])
    nmm, _, _ = _means(per["n_m"])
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
    }
    coords = dict(mu=("mu", mus, dict(units="1", long_name="friction coefficient")),
                  p=("p", ps, dict(units="1", long_name="target pressure")),
                  seed=("seed", seeds, dict(units="1", long_name="seed")))
    n_discs = sorted({r[7] for r in rows})
    return xr.Dataset(data, coords=coords, attrs=dict(title="fricjam approach to the line",
                                                        n_discs=",".join(map(str, n_discs)),
                                                        n_unconverged=int(sum(1 for r in rows if not r[3]))))
