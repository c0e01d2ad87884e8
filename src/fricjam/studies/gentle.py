"""The gentleness ladder: the approach to the line as p -> 0 per protocol rung, fitted where it
applies, with the two known limits through the same fit (issue #50; the ledger's claim 1).

Contract
--------
:func:`compute` takes the ladder's preparation table (:func:`fricjam.studies.preparation.
build_preparation` over rungs = protocols) and the classes files of its smallest pressure, and
returns an ``xarray.Dataset`` (``results/gentle/gentle_fits.nc``) with, per (rung, N, mu):

* the fit region (:func:`fit_region`): the pressures from the smallest up to the last one at
  which the mean n_m stays within ``NM_CHANGE`` + 2 SE of its value at the smallest p (below
  the change of n_m; at mu = 0 every contact is at the cap by definition, so all pressures);
  ``p_fit_max`` and ``n_fit``;
* the approach quantity q: dz = z - 3 - n_m for mu > 0, z - 4 for mu = 0 exactly (its known
  limit, the frictionless isostatic z = 4); its limit q0 from the offset power law
  q = q0 + A p^alpha (:func:`fricjam.studies.approach.offset_fit`, bounded q0 >= 0) with a 95 %
  bootstrap interval over seeds (``limit``, ``limit_low``, ``limit_high``), the AIC of that
  form and of the pure power law q = A p^alpha (``aic_offset``, ``aic_power``, ``offset_chosen``:
  1 where the offset form has the lower AIC);
* z and n_m extrapolated separately, z = z0 + A p^alpha and n_m = n_m0 + B p^beta (B of
  either sign), and dz0' = z0 - 3 - n_m0 with its bootstrap interval (mu > 0);
* the control: ``known_limit`` (0 at mu = 0 for z0 - 4 and at mu >= ``MU_INFINITE`` for dz0;
  NaN where no limit is known) and ``control_pass`` (1 where the 95 % interval of the limit
  contains the known one, 0 where it excludes it);
* at the smallest p: mean dz, its SE and seeds, the median steps and wall time per packing;
* the mobilization threshold at the smallest p: dz against eps_m (``EPS_GRID``, 1e-8 to 0.1;
  n_m recounted from every backbone contact's mobilization m) and the histogram of
  log10(1 - m) of the backbone contacts per non-rattler (``LOG_GAP_EDGES``; m >= 1 in the
  lowest bin, "at the cap").

:func:`gentlest` names the rung the ledger reads: among the rungs whose controls pass, the one
with the largest mean n_m at the smallest p over 0.01 <= mu <= 0.3 (the paper's operational
sign of gentleness: stronger damping gives larger n_m), measured, not named.

All quantities dimensionless (p in k_n0); wall times in s.
"""
from __future__ import annotations

import numpy as np

from fricjam.spectrum.classify import backbone_counts
from fricjam.stats import mean_se
from fricjam.studies.approach import offset_fit, power_fit

NM_CHANGE = 0.05  # a mean n_m this far (plus 2 SE) from its value at the smallest p: n_m has changed
MU_INFINITE = 1000.0  # from this mu on the friction counts as infinite: n_m = 0, dz -> z - 3 -> 0
EPS_GRID = (1e-8, 1e-6, 1e-4, 1e-3, 1e-2, 3e-2, 1e-1)  # the threshold eps_m of the sensitivity table
LOG_GAP_EDGES = np.linspace(-16.0, 0.0, 33)  # bins of log10(1 - m); m >= 1 goes into the lowest
GENTLE_MU = (0.01, 0.3)  # the friction range whose n_m ranks the rungs' gentleness
MIN_FIT = 4  # pressures the offset fit needs (3 parameters)
N_M_MAX = 2.0  # n_m0 <= z0 / 2 <= 2: every contact of an isostatic frictionless packing mobilized
BETA_MIN = 0.1  # n_m = n_m0 + B p^beta: below this p^beta is flat over the ladder's decades and n_m0, B degenerate


# ------------------------------------------------------------------------------ fits
def fit_region(ps, nm_mean, nm_se, mu: float) -> int:
    """How many pressures, from the smallest, lie below the change of n_m (module contract)."""
    if mu == 0:
        return len(ps)
    ref, ref_se = nm_mean[0], nm_se[0] if np.isfinite(nm_se[0]) else 0.0
    k = 1
    while k < len(ps):
        se = nm_se[k] if np.isfinite(nm_se[k]) else 0.0
        if not np.isfinite(nm_mean[k]) or abs(nm_mean[k] - ref) > NM_CHANGE + 2 * np.hypot(se, ref_se):
            break
        k += 1
    return k


def _chi2(model, mean, se):
    ok = np.isfinite(mean) & np.isfinite(se) & (se > 0)
    return float(np.sum(((mean[ok] - model[ok]) / se[ok]) ** 2))


def aic_pair(ps, mean, se) -> tuple[float, float]:
    """(AIC of q = q0 + A p^alpha, AIC of q = A p^alpha): chi^2 of each on the means + 2 k."""
    ps = np.asarray(ps, float)
    q0, a, al = offset_fit(ps, mean, se)
    alpha, amp = power_fit(ps, mean, se)
    off = _chi2(q0 + a * ps**al, mean, se) + 6 if np.isfinite(q0) else np.nan
    pw = _chi2(amp * ps**alpha, mean, se) + 4 if np.isfinite(alpha) else np.nan
    return off, pw


def signed_offset_fit(ps, mean, se) -> float:
    """n0 of n = n0 + B p^beta with B of either sign (n_m may rise or fall as p -> 0), 0 <= n0 <=
    N_M_MAX and beta >= BETA_MIN (a flatter power is an offset over 2.5 decades of p);
    the mean itself where every seed agrees (se = 0: n_m = 0 at mu = 1000)."""
    from scipy.optimize import curve_fit

    ps, mean, se = (np.asarray(x, float) for x in (ps, mean, se))
    if np.all(np.isfinite(mean)) and np.nanmax(np.abs(mean - mean[0])) == 0:
        return float(mean[0])
    ok = np.isfinite(mean) & np.isfinite(se) & (se > 0)
    if ok.sum() < MIN_FIT:
        return np.nan
    try:
        (n0, _, _), _ = curve_fit(lambda x, n, b, be: n + b * x**be, ps[ok], mean[ok],
                                  p0=(float(mean[ok][0]), 0.0, 0.3), sigma=se[ok], absolute_sigma=True,
                                  bounds=([0.0, -np.inf, BETA_MIN], [N_M_MAX, np.inf, 2.0]), max_nfev=20000)
    except (RuntimeError, ValueError):
        return np.nan
    return float(n0)


def _limits(ps, q, z, nm, mu):
    """(q0, z0, n_m0) of one resample: q (P, S), z and n_m the same shape."""
    qm, qs, _ = mean_se(q)
    q0 = offset_fit(ps, qm, qs)[0]
    if mu == 0:
        return q0, 4.0 + q0, np.nan
    zm, zs, _ = mean_se(z - 3.0)
    nmm, nms, _ = mean_se(nm)
    return q0, 3.0 + offset_fit(ps, zm, zs)[0], signed_offset_fit(ps, nmm, nms)


def _interval(x):
    x = np.asarray(x, float)
    x = x[np.isfinite(x)]
    return (float(np.percentile(x, 2.5)), float(np.percentile(x, 97.5))) if x.size >= 10 else (np.nan, np.nan)


def point_fit(ps, z, nm, dz, mu: float, n_boot: int, rng) -> dict:
    """Every fitted number of one (rung, N, mu): ps (P,) ascending, z, nm, dz (P, S) per seed."""
    q = z - 4.0 if mu == 0 else dz
    nm_mean, nm_se, _ = mean_se(nm)
    k = fit_region(ps, nm_mean, nm_se, mu)
    out = dict(n_fit=k, p_fit_max=float(ps[k - 1]))
    nan = dict(limit=np.nan, limit_amp=np.nan, limit_alpha=np.nan, limit_low=np.nan, limit_high=np.nan, aic_offset=np.nan, aic_power=np.nan,
               z0=np.nan, z0_low=np.nan, z0_high=np.nan, n_m0=np.nan, n_m0_low=np.nan, n_m0_high=np.nan,
               dz0_sep=np.nan, dz0_sep_low=np.nan, dz0_sep_high=np.nan)
    if k < MIN_FIT:
        return {**out, **nan}
    ps, q, z, nm = ps[:k], q[:k], z[:k], nm[:k]
    qm, qs, _ = mean_se(q)
    q0, z0, n0 = _limits(ps, q, z, nm, mu)
    _, amp, alpha = offset_fit(ps, qm, qs)
    off, pw = aic_pair(ps, qm, qs)
    boots = []
    for _ in range(n_boot):
        idx = [_resample_index(row, rng) for row in q]
        boots.append(_limits(ps, _take(q, idx), _take(z, idx), _take(nm, idx), mu))
    b = np.array(boots, float).reshape(-1, 3)
    bounds = {}
    for key, col in (("limit", b[:, 0]), ("z0", b[:, 1]), ("n_m0", b[:, 2]), ("dz0_sep", b[:, 1] - 3.0 - b[:, 2])):
        bounds[f"{key}_low"], bounds[f"{key}_high"] = _interval(col)
    return {**out, **bounds, "limit": q0, "limit_amp": amp, "limit_alpha": alpha, "aic_offset": off, "aic_power": pw,
            "z0": z0, "n_m0": n0, "dz0_sep": z0 - 3.0 - n0}


def _resample_index(row, rng):
    good = np.flatnonzero(np.isfinite(row))
    return rng.choice(good, good.size) if good.size else good


def _take(a, idx):
    """a (P, S) with each pressure's seeds resampled by idx (one index array per pressure; the
    same seeds for q, z and n_m, so their covariance is kept)."""
    out = np.full_like(a, np.nan)
    for j, ix in enumerate(idx):
        out[j, :ix.size] = a[j, ix]
    return out


# ------------------------------------------------------------------------------ threshold
def threshold_rows(classes) -> tuple[np.ndarray, np.ndarray]:
    """Per classes file: dz at each eps_m of EPS_GRID (E,) and the histogram of log10(1 - m) of
    its backbone contacts per non-rattler (LOG_GAP_EDGES bins); classes: Classes records."""
    dz = np.full((len(classes), len(EPS_GRID)), np.nan)
    hist = np.zeros((len(classes), len(LOG_GAP_EDGES) - 1))
    for i, cl in enumerate(classes):
        n_prime = int(cl.attrs["n_nonrattlers"])
        if n_prime == 0:
            continue
        back, m = np.asarray(cl.backbone, bool), np.asarray(cl.mobilization, float)
        dz[i] = [backbone_counts(back, m, e, n_prime)[2] for e in EPS_GRID]  # the classification's own count
        gap = np.log10(np.clip(1.0 - m[back], 10.0 ** LOG_GAP_EDGES[0], None))
        hist[i] = np.histogram(np.clip(gap, LOG_GAP_EDGES[0], LOG_GAP_EDGES[-1] - 1e-12), LOG_GAP_EDGES)[0] / n_prime
    return dz, hist


# ------------------------------------------------------------------------------ the dataset
def known_limit(mu: float) -> float:
    """The exactly known limit of the approach quantity: 0 for z0 - 4 at mu = 0 and for dz0 at
    mu >= MU_INFINITE; NaN where the claim itself is the question."""
    return 0.0 if mu == 0 or mu >= MU_INFINITE else np.nan


def control_pass(low: float, high: float, limit: float) -> float:
    """1 if [low, high] holds the known limit (a bounded fit's low end at its bound 0 counts as
    reaching it), 0 if it excludes it, NaN where no limit is known or nothing was fitted."""
    if not (np.isfinite(limit) and np.isfinite(low) and np.isfinite(high)):
        return np.nan
    return float(low <= limit + 1e-9 and high >= limit - 1e-9)


FIT_KEYS = ("n_fit", "p_fit_max", "limit", "limit_amp", "limit_alpha", "limit_low", "limit_high", "aic_offset", "aic_power", "z0", "z0_low",
            "z0_high", "n_m0", "n_m0_low", "n_m0_high", "dz0_sep", "dz0_sep_low", "dz0_sep_high")
LONG = dict(
    n_fit="pressures in the fit region (from the smallest p, below the change of n_m)",
    p_fit_max="largest pressure of the fit region",
    limit="limit q0 of q = q0 + A p^alpha (q = dz for mu > 0, z - 4 for mu = 0)",
    limit_amp="A of q = q0 + A p^alpha", limit_alpha="alpha of q = q0 + A p^alpha",
    limit_low="q0 2.5 % bootstrap bound (seeds resampled)", limit_high="q0 97.5 % bootstrap bound",
    aic_offset="AIC of q = q0 + A p^alpha (chi^2 on the means + 6)",
    aic_power="AIC of q = A p^alpha (chi^2 on the means + 4)",
    z0="z0 of z = z0 + A p^alpha", z0_low="z0 2.5 % bootstrap bound", z0_high="z0 97.5 % bootstrap bound",
    n_m0="n_m0 of n_m = n_m0 + B p^beta", n_m0_low="n_m0 2.5 % bootstrap bound",
    n_m0_high="n_m0 97.5 % bootstrap bound",
    dz0_sep="dz0' = z0 - 3 - n_m0 (z and n_m extrapolated separately)",
    dz0_sep_low="dz0' 2.5 % bootstrap bound", dz0_sep_high="dz0' 97.5 % bootstrap bound")


def compute(table, classes: dict, n_boot: int = 200, seed: int = 0):
    """The ladder's fits (module contract). table: the preparation table (dims protocol, N, mu,
    p, seed); classes: {(protocol, N, mu, seed): Classes} at the table's smallest p."""
    import xarray as xr

    from fricjam.store.ncio import var

    rungs = [str(r) for r in table["protocol"].values]
    ns, mus, ps = (table[k].values for k in ("N", "mu", "p"))
    shape = (len(rungs), len(ns), len(mus))
    fits = {k: np.full(shape, np.nan) for k in FIT_KEYS}
    ctrl, known = np.full(shape, np.nan), np.array([known_limit(float(m)) for m in mus])
    rng = np.random.default_rng(seed)
    for (i, r), (j, n), (k, mu) in _cells(rungs, ns, mus):
        cell = table.sel(protocol=r, N=n, mu=mu)
        z, nm, dz = (cell[q].values for q in ("z", "n_m", "dz"))
        if not np.isfinite(dz).any(axis=1).all():
            continue  # a rung not run at this (N, mu), or a pressure without a converged seed
        f = point_fit(ps.astype(float), z, nm, dz, float(mu), n_boot, rng)
        for key in FIT_KEYS:
            fits[key][i, j, k] = f[key]
        ctrl[i, j, k] = control_pass(f["limit_low"], f["limit_high"], known[k])
    zq = table["z"].values - 4.0
    qm_all, qs_all, _ = mean_se(np.where((table["mu"].values == 0)[None, None, :, None, None], zq, table["dz"].values))
    low = table.isel(p=0)
    dzm, dzs, nseed = mean_se(low["dz"].values)
    nmm, nms, _ = mean_se(low["n_m"].values)
    eps_dz = np.full(shape + (len(EPS_GRID),), np.nan)
    eps_se = eps_dz.copy()
    hist = np.full(shape + (len(LOG_GAP_EDGES) - 1,), np.nan)
    for (i, r), (j, n), (k, mu) in _cells(rungs, ns, mus):
        cls = [classes[key] for key in sorted(classes) if key[:3] == (r, int(n), float(mu))]
        if not cls:
            continue
        d, h = threshold_rows(cls)
        eps_dz[i, j, k], eps_se[i, j, k], _ = mean_se(d.T)
        hist[i, j, k] = h.mean(axis=0)
    d3, d4 = ("protocol", "N", "mu"), ("protocol", "N", "mu", "eps_m")
    data = {key: var(d3, fits[key], "1", LONG[key]) for key in FIT_KEYS}
    data.update(
        known_limit=var("mu", known, "1", "exactly known limit of q0 (0 at mu = 0 and mu >= 1000; NaN: the claim's question)"),
        control_pass=var(d3, ctrl, "1", "1: the 95 % interval of q0 contains the known limit; 0: excludes it"),
        offset_chosen=var(d3, np.where(np.isfinite(fits["aic_offset"]),
                                       (fits["aic_offset"] < fits["aic_power"]).astype(float), np.nan),
                          "1", "1 where AIC prefers q = q0 + A p^alpha to q = A p^alpha"),
        dz_low_p=var(d3, dzm, "1", "mean dz at the smallest p"), dz_low_p_se=var(d3, dzs, "1", "its standard error"),
        n_seeds_low_p=var(d3, nseed, "1", "converged seeds at the smallest p"),
        n_m_low_p=var(d3, nmm, "1", "mean n_m at the smallest p"), n_m_low_p_se=var(d3, nms, "1", "its standard error"),
        steps_low_p=var(d3, low["steps_median"].values, "1", "median time steps per packing at the smallest p"),
        wall_low_p=var(d3, low["wall_time_median"].values, "s", "median wall time per packing at the smallest p"),
        q_mean=var(d3 + ("p",), qm_all, "1", "mean of q over converged seeds (dz for mu > 0, z - 4 for mu = 0)"),
        q_se=var(d3 + ("p",), qs_all, "1", "standard error of the mean q"),
        dz_eps=var(d4, eps_dz, "1", "mean dz at the smallest p with n_m counted at threshold eps_m"),
        dz_eps_se=var(d4, eps_se, "1", "its standard error over seeds"),
        log_gap_hist=var(("protocol", "N", "mu", "log_gap"), hist, "1",
                         "backbone contacts per non-rattler with log10(1 - m) in the bin, mean over seeds (m >= 1: lowest bin)"),
    )
    coords = dict(protocol=("protocol", rungs, dict(long_name="rung of the ladder (protocol, fricjam.studies.preparation_design)")),
                  N=("N", ns, dict(units="1", long_name="discs")), p=("p", ps, dict(units="1", long_name="target pressure")), mu=("mu", mus, dict(units="1", long_name="friction coefficient")),
                  eps_m=("eps_m", np.array(EPS_GRID), dict(units="1", long_name="mobilization threshold")),
                  log_gap=("log_gap", 0.5 * (LOG_GAP_EDGES[1:] + LOG_GAP_EDGES[:-1]), dict(units="1", long_name="log10(1 - m), bin centre")))
    for key in ("gamma_g", "gamma_n", "gamma_t", "barostat_rate", "barostat_time", "tol_f"):
        coords[key] = ("protocol", table[key].values, table[key].attrs)
    return xr.Dataset(data, coords=coords, attrs=dict(
        title="fricjam gentleness ladder: fits per rung with their controls", p_min=float(ps[0]),
        pressures=",".join(f"{float(p):.3g}" for p in ps), n_boot=int(n_boot), nm_change=NM_CHANGE,
        mu_infinite=MU_INFINITE, fit_region_rule=FIT_REGION_RULE, gentlest_rule=GENTLEST_RULE,
        overrides=table.attrs.get("overrides", "")))


FIT_REGION_RULE = (f"from the smallest p up to the last pressure at which the mean n_m stays within {NM_CHANGE} "
                   "+ 2 SE (of the difference) of its value at the smallest p; at mu = 0 every pressure (m = 1 by "
                   f"definition); at least {MIN_FIT} pressures, else no fit")
GENTLEST_RULE = ("among the rungs whose controls pass at every N, the largest mean n_m at the smallest p over "
                 f"{GENTLE_MU[0]:g} <= mu <= {GENTLE_MU[1]:g} (stronger damping gives larger n_m: the paper's sign "
                 "of a gentler preparation)")


def _cells(rungs, ns, mus):
    for i, r in enumerate(rungs):
        for j, n in enumerate(ns):
            for k, mu in enumerate(mus):
                yield (i, r), (j, int(n)), (k, float(mu))


def controls_pass(fits, rung: str) -> bool | None:
    """True if every control of the rung (mu = 0 and mu >= MU_INFINITE, at every N it ran) holds
    its known limit, False if one excludes it, None where no control was fitted."""
    c = fits["control_pass"].sel(protocol=rung).values
    c = c[np.isfinite(c)]
    return None if c.size == 0 else bool(np.all(c == 1))


def gentlest(fits) -> tuple[str | None, dict]:
    """(the gentlest rung whose controls pass, or None; {rung: its n_m score}) by GENTLEST_RULE."""
    mus = fits["mu"].values
    sel = (mus >= GENTLE_MU[0]) & (mus <= GENTLE_MU[1])
    score = {}
    for r in fits["protocol"].values:
        v = fits["n_m_low_p"].sel(protocol=r).values[:, sel]
        score[str(r)] = float(np.nanmean(v)) if np.isfinite(v).any() else np.nan
    ok = [r for r in score if controls_pass(fits, r) and np.isfinite(score[r])]
    return (max(ok, key=lambda r: score[r]) if ok else None), score


__all__ = ["compute", "fit_region", "point_fit", "aic_pair", "signed_offset_fit", "threshold_rows", "known_limit",
           "control_pass", "controls_pass", "gentlest", "NM_CHANGE", "MU_INFINITE", "EPS_GRID", "LOG_GAP_EDGES",
           "FIT_REGION_RULE", "GENTLEST_RULE"]
