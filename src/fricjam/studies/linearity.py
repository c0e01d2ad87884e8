"""The test of the paper's claim w* = a dz + b (model §6): a censored fit, one point per packing.

Contract
--------
:func:`censored_fit` fits w*_k = a dz_k + b [+ c dz_k^2] [+ s_mu log10 mu_k + s_p log10 p_k]
to one point per packing k by maximum likelihood with

* errors in both variables and an intrinsic scatter: the residual of point k is Gaussian
  with variance s_k^2 = sigma_w,k^2 + (df/d dz)^2 sigma_dz,k^2 + sigma_int^2 (the effective
  variance of a line with errors in x), sigma_int >= 0 fitted;
* unresolved packings as upper limits (censored, not dropped): a packing whose w* is below
  its resolution U_k contributes P(w* < U_k) = Phi((U_k - f(dz_k)) / s_k) to the likelihood.

Intervals are 95 % percentile intervals of a bootstrap over packings (resampled with
replacement, refitted). :func:`linearity_report` gives the verdict's numbers:

* ``slope``, ``intercept``, ``intrinsic_scatter`` with ``_low`` / ``_high``;
* ``chi2_reduced``: sum over resolved packings of r_k^2 / (sigma_w,k^2 + a^2 sigma_dz,k^2),
  divided by (resolved - 2), i.e. with the measurement errors alone: well above 1 says the
  packings scatter about the line beyond their measurement errors (sigma_int > 0);
* ``quadratic`` (+ ``_low``, ``_high``): c of the model with c dz^2; an interval that
  excludes 0 says the relation is not linear over the range of dz;
* ``mu_slope`` and ``p_slope`` (+ intervals): residual slopes against log10 mu and log10 p
  of the model with both terms; an interval excluding 0 says the points do not collapse onto
  one line in dz (the paper's "collapse in spite of the mu-n_m change");
* ``intercept_zero_pvalue``: the likelihood-ratio test of b = 0 within the linear model,
  apart from the linearity test;
* ``r2``: R^2 of the linear fit over the resolved packings, a description only.

* :func:`across_populations`: the sharpest test, where n_m is bimodal (packings at one
  (mu, p) with nearly one z but dz differing by up to 1): each population's z, dz and w*,
  the law's prediction a dz + b for each, and the alternative that w* follows z alone,
  w* = c (z - z_J) at that mu (z_J the mean z at the smallest p, c by least squares through
  the origin over the resolved packings at that mu), with the chi^2 of each over the two
  populations.

w* and dz are dimensionless (w = omega / p^(1/6)).
"""
from __future__ import annotations

import numpy as np

TERMS = ("slope", "intercept", "quadratic", "mu_slope", "p_slope")


def _design(x, log_mu, log_p, terms):
    """(n, T) columns of the model for the terms in ``terms`` (subset of :data:`TERMS`)."""
    cols = dict(slope=x, intercept=np.ones_like(x), quadratic=x * x, mu_slope=log_mu, p_slope=log_p)
    return np.column_stack([cols[t] for t in terms])


def _slope_of_model(theta, x, terms):
    """d f / d dz at each point (for the effective variance)."""
    k = dict(zip(terms, theta))
    return k.get("slope", 0.0) + 2.0 * k.get("quadratic", 0.0) * x


def _neg_log_likelihood(params, X, y, limit, resolved, sx, sy, x, terms):
    """-ln L and its gradient in (theta..., ln sigma_int) (module docstring's model)."""
    from scipy.special import log_ndtr

    theta, log_sint = params[:-1], params[-1]
    f = X @ theta
    g = _slope_of_model(theta, x, terms)
    sint2 = np.exp(2 * log_sint)
    s2 = sy**2 + (g * sx) ** 2 + sint2
    s = np.sqrt(s2)
    r = np.where(resolved, y, limit) - f
    u = r / s
    log_cdf = log_ndtr(u)
    ll = np.where(resolved, -0.5 * u * u - np.log(s), log_cdf)
    mills = np.exp(-0.5 * u * u - 0.5 * np.log(2 * np.pi) - log_cdf)  # phi(u) / Phi(u)
    dl_df = np.where(resolved, r / s2, -mills / s)
    dl_ds2 = np.where(resolved, 0.5 * u * u / s2 - 0.5 / s2, -mills * u / (2 * s2))
    dg = np.zeros_like(X)
    for j, t in enumerate(terms):
        if t == "slope":
            dg[:, j] = 1.0
        elif t == "quadratic":
            dg[:, j] = 2.0 * x
    ds2_dtheta = (2.0 * g * sx**2)[:, None] * dg
    grad = X.T @ dl_df + ds2_dtheta.T @ dl_ds2
    grad_l = np.sum(dl_ds2 * 2.0 * sint2)
    return -float(ll.sum()), -np.append(grad, grad_l)


def _start(X, y, resolved):
    """Least squares over the resolved points (the fit's starting point)."""
    theta, *_ = np.linalg.lstsq(X[resolved], y[resolved], rcond=None)
    res = y[resolved] - X[resolved] @ theta
    return np.append(theta, np.log(max(np.std(res), 1e-4)))


def _maximise(X, y, limit, resolved, sx, sy, x, terms, fixed=None, start=None):
    """Maximum-likelihood parameters (theta..., log sigma_int) and the log-likelihood."""
    from scipy.optimize import minimize

    args = (X, y, limit, resolved, sx, sy, x, terms)
    p0 = _start(X, y, resolved) if start is None else np.array(start, float)
    bounds = [(None, None)] * (len(p0) - 1) + [(np.log(1e-6), np.log(1.0))]
    if fixed:
        for k, v in fixed.items():
            i = terms.index(k)
            p0[i] = v
            bounds[i] = (v, v)
    r = minimize(_neg_log_likelihood, p0, args=args, jac=True, method="L-BFGS-B", bounds=bounds)
    return r.x, -r.fun


def censored_fit(dz, w, resolved, limit, sigma_dz, sigma_w, log_mu=None, log_p=None,
                 terms=("slope", "intercept"), fixed=None, start=None) -> dict:
    """Maximum-likelihood fit of one model (see the module docstring) to n packings.

    dz, w, resolved, limit, sigma_dz, sigma_w: (n,) arrays (w is ignored where not resolved,
    limit where resolved); log_mu, log_p: (n,) log10 mu and log10 p (needed by those terms);
    start: initial (theta..., ln sigma_int), else least squares over the resolved points.
    Returns {term: value}, ``intrinsic_scatter``, ``log_likelihood``, ``params`` (the vector).
    """
    x = np.asarray(dz, float)
    zeros = np.zeros_like(x)
    X = _design(x, zeros if log_mu is None else np.asarray(log_mu, float),
                zeros if log_p is None else np.asarray(log_p, float), terms)
    res = np.asarray(resolved, bool)
    y = np.where(res, np.asarray(w, float), 0.0)
    lim = np.where(res, 0.0, np.asarray(limit, float))
    theta, ll = _maximise(X, y, lim, res, np.asarray(sigma_dz, float), np.asarray(sigma_w, float),
                          x, list(terms), fixed, start)
    out = dict(zip(terms, map(float, theta[:-1])))
    out.update(intrinsic_scatter=float(np.exp(theta[-1])), log_likelihood=float(ll), params=theta)
    return out


def _usable(dz, w, resolved, limit, sigma_dz, sigma_w, log_mu, log_p):
    """The packings with a finite dz and either a resolved w* or a finite upper limit."""
    a = [np.asarray(v, float).ravel() for v in (dz, w, resolved, limit, sigma_dz, sigma_w, log_mu, log_p)]
    res = a[2] == 1
    ok = np.isfinite(a[0]) & np.isfinite(a[4]) & np.isfinite(a[6]) & np.isfinite(a[7])
    ok &= np.where(res, np.isfinite(a[1]) & np.isfinite(a[5]), np.isfinite(a[3]))
    a[2] = res.astype(float)
    return [v[ok] for v in a]


def _ci(values):
    v = np.asarray(values, float)
    v = v[np.isfinite(v)]
    return (float(np.percentile(v, 2.5)), float(np.percentile(v, 97.5))) if v.size else (np.nan, np.nan)


def _models(lmu, lp):
    """The three models; a residual term whose covariate does not vary is left out."""
    collapse = ("slope", "intercept") + tuple(t for t, v in (("mu_slope", lmu), ("p_slope", lp))
                                              if np.ptp(v) > 0)
    return dict(linear=("slope", "intercept"), quadratic=("slope", "intercept", "quadratic"),
                collapse=collapse)


def linearity_report(dz, w, resolved, limit, sigma_dz, sigma_w, mu, p, n_boot: int = 200,
                     seed: int = 0, band_at=None) -> dict:
    """The verdict's numbers (module docstring) from per-packing arrays of any shape.

    resolved: 1 where w* is resolved, 0 where it is an upper limit at ``limit``; mu, p: the
    packing's friction and pressure (broadcast like dz). With ``band_at`` (dz values), also
    ``band_dz`` (those values) and ``band_low`` / ``band_high``: the 95 % band of the linear
    model there, from the same bootstrap. NaN everywhere when fewer than 3 packings are
    resolved.
    """
    from scipy.stats import chi2

    mu, p = np.broadcast_to(mu, np.shape(dz)), np.broadcast_to(p, np.shape(dz))
    x, y, res, lim, sx, sy, lmu, lp = _usable(dz, w, resolved, limit, sigma_dz, sigma_w,
                                               np.log10(mu), np.log10(p))
    res = res == 1
    keys = ("slope", "intercept", "intrinsic_scatter", "quadratic", "mu_slope", "p_slope")
    out = {k: np.nan for k in keys}
    out.update({f"{k}_{e}": np.nan for k in keys for e in ("low", "high")})
    out.update(chi2_reduced=np.nan, intercept_zero_pvalue=np.nan, r2=np.nan,
               n_packings=int(x.size), n_upper_limits=int((~res).sum()), n_resolved=int(res.sum()))
    xx = np.asarray([] if band_at is None else band_at, float)
    if band_at is not None:
        out.update(band_dz=xx, band_low=np.full_like(xx, np.nan), band_high=np.full_like(xx, np.nan))
    if res.sum() < 3 or np.ptp(x[res]) == 0:
        return out

    models = _models(lmu, lp)
    warm = {}

    def fits(idx):
        args = (x[idx], y[idx], res[idx], lim[idx], sx[idx], sy[idx], lmu[idx], lp[idx])
        f = {name: censored_fit(*args, terms=t, start=warm.get(name)) for name, t in models.items()}
        if not warm:  # the full sample's optimum starts every resample's fit
            warm.update({name: r["params"] for name, r in f.items()})
        return dict(slope=f["linear"]["slope"], intercept=f["linear"]["intercept"],
                    intrinsic_scatter=f["linear"]["intrinsic_scatter"],
                    quadratic=f["quadratic"]["quadratic"],
                    mu_slope=f["collapse"].get("mu_slope", np.nan),
                    p_slope=f["collapse"].get("p_slope", np.nan), ll=f["linear"]["log_likelihood"])

    best = fits(np.arange(x.size))
    rng = np.random.default_rng(seed)
    boots = []
    for _ in range(n_boot):
        k = rng.integers(0, x.size, x.size)
        if res[k].sum() >= 3 and np.ptp(x[k][res[k]]) > 0:
            boots.append(fits(k))
    for key in keys:
        out[key] = best[key]
        out[f"{key}_low"], out[f"{key}_high"] = _ci([b[key] for b in boots])
    a, b = best["slope"], best["intercept"]
    r = y[res] - (a * x[res] + b)
    out["chi2_reduced"] = float(np.sum(r**2 / (sy[res] ** 2 + (a * sx[res]) ** 2))
                                / max(int(res.sum()) - 2, 1))
    if band_at is not None and boots:
        lines = np.array([bt["slope"] * xx + bt["intercept"] for bt in boots])
        out["band_low"], out["band_high"] = np.percentile(lines, [2.5, 97.5], axis=0)
    zero = censored_fit(x, y, res, lim, sx, sy, terms=("slope", "intercept"), fixed=dict(intercept=0.0))
    lr = max(2.0 * (best["ll"] - zero["log_likelihood"]), 0.0)
    out["intercept_zero_pvalue"] = float(chi2.sf(lr, 1))
    ss = np.sum((y[res] - y[res].mean()) ** 2)
    out["r2"] = float(1.0 - r @ r / ss) if ss > 0 else np.nan
    return out


def _population(ds, i, j, pop):
    """Mean and SE of z, dz and the resolved w* of one population of one (mu, p)."""
    sel = ds["n_m_population"].values[i, j] == pop
    w = ds["omega_star_packing"].values[i, j][sel]
    res = np.isfinite(w)
    out = dict(n=int(sel.sum()), n_resolved=int(res.sum()))
    for q in ("z", "dz", "n_m"):
        x = ds[q].values[i, j][sel]
        out[q] = float(x.mean())
        out[q + "_se"] = float(x.std(ddof=1) / np.sqrt(x.size)) if x.size > 1 else np.nan
    if res.sum() == 1:
        out["w"], out["w_se"] = float(w[res][0]), float(ds["omega_star_packing_error"].values[i, j][sel][res][0])
    elif res.sum() > 1:
        out["w"], out["w_se"] = float(w[res].mean()), float(w[res].std(ddof=1) / np.sqrt(res.sum()))
    else:
        out["w"], out["w_se"] = np.nan, np.nan
    return out


def _z_line(ds, i):
    """z_J (mean converged z at the smallest p) and c of w* = c (z - z_J) at the mu index i,
    by least squares through the origin over its resolved packings."""
    ok = ds["converged"].values[i] == 1
    z_j = float(np.nanmean(np.where(ok[0], ds["z"].values[i, 0], np.nan)))
    x = (ds["z"].values[i] - z_j)[ok]
    w = ds["omega_star_packing"].values[i][ok]
    res = np.isfinite(w)
    c = float(np.sum(x[res] * w[res]) / np.sum(x[res] ** 2)) if res.sum() else np.nan
    return z_j, c


def across_populations(ds) -> list[dict]:
    """At every (mu, p) of the study dataset ds where n_m has two populations
    (``n_m_population``): per population ``low`` / ``high`` its n, z, dz, n_m and resolved w*
    (mean +- SE; one packing: its counting error), the law's prediction ``law`` = a dz + b of
    the dataset's censored fit, the alternative ``z_only`` = c (z - z_J), and chi2_law /
    chi2_z over the two populations (2 dof, the parameters fitted elsewhere), the observed
    difference of w* between the populations against each model's."""
    a, b = float(ds["fit_slope"]), float(ds["fit_intercept"])
    out = []
    for i, j in np.ndindex(ds["n_m_bimodal_dbic"].shape):
        pops = ds["n_m_population"].values[i, j]
        if not (np.any(pops == 0) and np.any(pops == 1)):
            continue
        z_j, c = _z_line(ds, i)
        row = dict(mu=float(ds["mu"].values[i]), p=float(ds["p"].values[j]),
                   dbic=float(ds["n_m_bimodal_dbic"].values[i, j]), z_J=z_j, c=c, a=a, b=b)
        chi = dict(law=0.0, z_only=0.0)
        for name, pop in (("low", 0), ("high", 1)):
            q = _population(ds, i, j, pop)
            q["law"] = a * q["dz"] + b
            q["z_only"] = c * (q["z"] - z_j)
            for m in chi:
                chi[m] += ((q["w"] - q[m]) / q["w_se"]) ** 2 if q["w_se"] > 0 else np.nan
            row[name] = q
        row["chi2_law"], row["chi2_z"] = chi["law"], chi["z_only"]
        lo, hi = row["low"], row["high"]
        row["dw_observed"] = lo["w"] - hi["w"]
        row["dw_observed_se"] = float(np.hypot(lo["w_se"], hi["w_se"]))
        row["dw_law"] = a * (lo["dz"] - hi["dz"])
        row["dw_z_only"] = c * (lo["z"] - hi["z"])
        out.append(row)
    return out
