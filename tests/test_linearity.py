"""The censored fit of w* = a dz + b (fricjam.studies.linearity): gradient, recovery of a known line
with upper limits, the bias of dropping them, and the linearity and collapse tests."""
import numpy as np
import pytest
from scipy.optimize import approx_fprime

from fricjam.studies.linearity import _design, _neg_log_likelihood, censored_fit, linearity_report


def synthetic(seed=3, n=200, a=0.08, b=0.003, scatter=0.004, limit=0.02, curve=0.0, mu_trend=0.0):
    """Packings on a known line with errors in both variables, an intrinsic scatter and every
    w* below ``limit`` reported as an upper limit there (as the resolution test does)."""
    rng = np.random.default_rng(seed)
    dz = rng.uniform(0.02, 0.5, n)
    sx, sy = np.full(n, 0.005), np.full(n, 0.002)
    mu = 10.0 ** rng.uniform(-3, 3, n)
    p = 10.0 ** rng.uniform(-6, -3, n)
    w = (a * (dz + rng.normal(0, 1, n) * sx) + b + curve * dz**2 + mu_trend * np.log10(mu)
         + rng.normal(0, np.hypot(scatter, sy)))
    res = (w > limit).astype(int)
    return dict(dz=dz, w=w, resolved=res, limit=np.full(n, limit), sigma_dz=sx, sigma_w=sy, mu=mu, p=p)


def report(d, n_boot=40, keep=None):
    keep = np.ones(d["dz"].size, bool) if keep is None else keep
    return linearity_report(*(d[k][keep] for k in ("dz", "w", "resolved", "limit", "sigma_dz",
                                                   "sigma_w", "mu", "p")), n_boot=n_boot)


def test_likelihood_gradient_matches_finite_differences():
    d = synthetic(n=40)
    for terms in (["slope", "intercept"], ["slope", "intercept", "quadratic"],
                  ["slope", "intercept", "mu_slope", "p_slope"]):
        X = _design(d["dz"], np.log10(d["mu"]), np.log10(d["p"]), terms)
        theta = np.append(np.linspace(0.01, 0.05, len(terms)), np.log(0.004))
        args = (X, d["w"], d["limit"], d["resolved"] == 1, d["sigma_dz"], d["sigma_w"], d["dz"], terms)
        grad = _neg_log_likelihood(theta, *args)[1]
        num = approx_fprime(theta, lambda q: _neg_log_likelihood(q, *args)[0], 1e-7)
        np.testing.assert_allclose(grad, num, rtol=1e-4, atol=1e-3)


@pytest.mark.slow  # 20-30 s: bootstrap fits
def test_censored_fit_recovers_the_line_and_dropping_the_limits_does_not():
    d = synthetic()
    assert 30 < (d["resolved"] == 0).sum() < 100  # a real fraction of upper limits
    r = report(d)
    assert r["n_upper_limits"] == (d["resolved"] == 0).sum()
    assert r["slope_low"] < 0.08 < r["slope_high"] and abs(r["slope"] - 0.08) < 0.006
    assert r["intercept_low"] < 0.003 < r["intercept_high"]
    assert r["intrinsic_scatter_low"] < 0.004 < r["intrinsic_scatter_high"]
    assert r["quadratic_low"] < 0 < r["quadratic_high"]  # a true line passes the linearity test
    assert r["mu_slope_low"] < 0 < r["mu_slope_high"] and r["p_slope_low"] < 0 < r["p_slope_high"]
    dropped = report(d, keep=d["resolved"] == 1)  # what the pooled fit used to do
    assert dropped["n_upper_limits"] == 0
    assert not dropped["intercept_low"] < 0.003 < dropped["intercept_high"]
    assert not dropped["slope_low"] < 0.08 < dropped["slope_high"]


@pytest.mark.slow  # 20-30 s: bootstrap fits
def test_curvature_and_a_mu_trend_are_detected():
    r = report(synthetic(curve=0.15, b=0.0))
    assert r["quadratic_low"] > 0
    r = report(synthetic(mu_trend=0.004))
    assert r["mu_slope_low"] > 0 and r["p_slope_low"] < 0 < r["p_slope_high"]


@pytest.mark.slow  # 20-30 s: bootstrap fits
def test_intercept_zero_tested_apart_from_linearity():
    assert report(synthetic(b=0.0))["intercept_zero_pvalue"] > 0.01
    assert report(synthetic(b=0.012))["intercept_zero_pvalue"] < 1e-3


def test_too_few_resolved_points_give_nan_not_a_number():
    d = synthetic(n=20, limit=0.025)
    keep = np.flatnonzero(d["resolved"] == 0).tolist() + np.flatnonzero(d["resolved"] == 1)[:2].tolist()
    r = report(d, keep=np.isin(np.arange(20), keep))
    assert np.isnan(r["slope"]) and r["n_resolved"] == 2


def test_fit_without_errors_is_least_squares():
    rng = np.random.default_rng(0)
    x = rng.uniform(0, 1, 50)
    y = 0.3 * x + 0.1 + rng.normal(0, 0.01, 50)
    f = censored_fit(x, y, np.ones(50, bool), np.zeros(50), np.zeros(50), np.zeros(50))
    a, b = np.polyfit(x, y, 1)
    assert f["slope"] == pytest.approx(a, rel=1e-4) and f["intercept"] == pytest.approx(b, rel=1e-3)


def _bimodal_dataset(w_of):
    """One mu, two pressures, 8 seeds; at the second p two populations of n_m (0 and 1) with
    one z, so dz differs by 1; w* = w_of(z, dz)."""
    import xarray as xr

    from fricjam.studies.dataset import bimodal

    z = np.array([[3.9 + 0.01 * s for s in range(8)], [4.3 + 0.001 * s for s in range(8)]])[None]
    n_m = np.array([[0.8 + 0.01 * s for s in range(8)], [0.0] * 3 + [1.0] * 5])[None]
    dz = z - 3 - n_m
    per = dict(converged=np.ones_like(z), n_m=n_m, n_nonrattlers=np.full_like(z, 900))
    bi = bimodal(per, n_boot=20)
    d3, d2 = ("mu", "p", "seed"), ("mu", "p")
    w = w_of(z, dz)
    return xr.Dataset(dict(z=(d3, z), n_m=(d3, n_m), dz=(d3, dz), converged=(d3, per["converged"]),
                           omega_star_packing=(d3, w), omega_star_packing_error=(d3, np.full_like(w, 0.002)),
                           n_m_population=(d3, bi["population"]), n_m_bimodal_dbic=(d2, bi["dbic"]),
                           fit_slope=0.2, fit_intercept=0.0),
                      coords=dict(mu=[0.001], p=[1e-5, 2.4e-4], seed=np.arange(8)))


def test_the_law_across_two_populations_tells_dz_from_z():
    """w* = 0.2 dz: the law predicts both populations (chi^2 ~ 0) and the difference of their
    w* (0.2 x 1); the alternative in z alone predicts almost no difference and fails. With
    w* following z instead, the verdict turns."""
    from fricjam.studies.linearity import across_populations

    (r,) = across_populations(_bimodal_dataset(lambda z, dz: 0.2 * dz))
    assert (r["mu"], r["p"], r["low"]["n"], r["high"]["n"]) == (0.001, 2.4e-4, 3, 5)
    assert r["dw_law"] == pytest.approx(0.2, abs=0.01) and r["dw_observed"] == pytest.approx(0.2, abs=0.01)
    assert abs(r["dw_z_only"]) < 0.02 and r["chi2_law"] < 1 < 100 < r["chi2_z"]
    (r,) = across_populations(_bimodal_dataset(lambda z, dz: 0.3 * (z - 3.9)))
    assert r["chi2_z"] < 1 < 100 < r["chi2_law"]


def test_no_populations_below_six_seeds():
    from fricjam.studies.dataset import bimodal

    per = dict(converged=np.ones((1, 1, 5)), n_m=np.array([[[0, 0, 1, 1, 1.0]]]),
               n_nonrattlers=np.full((1, 1, 5), 900))
    bi = bimodal(per, n_boot=20)
    assert np.isnan(bi["dbic"]).all() and np.isnan(bi["population"]).all()


def test_dataset_dz_std_is_the_sample_deviation_the_pages_ses_use():
    """dz_std over converged seeds has ddof = 1, so dz_std / sqrt(n) is text.seed_mean_se's SE
    (it was ddof = 0, 7 % low at 8 seeds); unconverged seeds left out; one seed: NaN."""
    from fricjam.studies.dataset import means
    from fricjam.text import seed_mean_se

    dz = np.array([[[0.10, 0.14, 0.12, 0.30], [0.2, 0.0, 0.0, 0.0]]])  # (mu, p, seed)
    conv = np.array([[[1, 1, 1, 0], [1, 0, 0, 0]]])
    out = means(dict(z=3 + dz, n_m=0 * dz, dz=dz, converged=conv))
    m, se = seed_mean_se([0.10, 0.14, 0.12])
    assert out["dz"][0, 0] == pytest.approx(m)
    assert out["dz_std"][0, 0] / np.sqrt(3) == pytest.approx(se)
    assert np.isnan(out["dz_std"][0, 1]) and out["n_converged"][0, 1] == 1
