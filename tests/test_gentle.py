"""fricjam.studies.gentle: the gentleness ladder's fit region, limits, controls and threshold on
constructed data whose answers are known (seeded)."""
from types import SimpleNamespace

import numpy as np
import pytest
import xarray as xr

from fricjam.studies import gentle as G

PS = np.array([3e-7, 6e-7, 1.41e-6, 3e-6, 1e-5, 3e-5, 1e-4])


def seeds(mean, sd=0.01, n=16, seed=0):
    """(P, n) values around mean (P,) with Gaussian scatter sd."""
    rng = np.random.default_rng(seed)
    return np.asarray(mean)[:, None] + sd * rng.standard_normal((len(mean), n))


def test_fit_region_stops_at_the_change_of_n_m():
    nm = np.array([0.5, 0.5, 0.49, 0.5, 0.48, 0.2, 0.05])
    assert G.fit_region(PS, nm, np.full(7, 0.005), mu=0.1) == 5
    assert G.fit_region(PS, np.full(7, 0.3), np.full(7, 0.005), mu=0.1) == 7
    assert G.fit_region(PS, nm, np.full(7, 0.005), mu=0.0) == 7  # m = 1 by definition at mu = 0


@pytest.mark.parametrize("offset,contains", [(0.1, False), (0.0, True)])
def test_limit_interval_excludes_an_offset_and_holds_a_pure_power_law(offset, contains):
    """Must fail first: dz = 0.1 + p^(1/3) levels off at 0.1, its interval excludes 0; then
    dz = p^(1/3) reaches 0 and its interval holds it."""
    dz = seeds(offset + 30 * PS ** (1 / 3))
    z = 3.0 + dz + 0.5
    nm = np.full_like(dz, 0.5)
    f = G.point_fit(PS, z, nm, dz, 0.1, 200, np.random.default_rng(1))
    assert f["n_fit"] == 7
    assert (f["limit_low"] <= 1e-9) == contains, f
    if not contains:
        assert abs(f["limit"] - offset) < 0.02 and f["limit_low"] > 0.05
        assert f["aic_offset"] < f["aic_power"]
    assert abs(f["dz0_sep"] - f["limit"]) < 0.03  # z and n_m apart give the same limit here


def test_frictionless_control_reads_z_minus_4():
    """At mu = 0 the approach quantity is z - 4: z = 4 + p^(1/3) passes its control, z = 4.1 +
    p^(1/3) fails it."""
    for shift, ok in ((0.0, 1.0), (0.1, 0.0)):
        z = 4.0 + seeds(shift + 30 * PS ** (1 / 3), seed=2)
        f = G.point_fit(PS, z, z / 2, z / 2 - 3, 0.0, 200, np.random.default_rng(3))
        assert G.control_pass(f["limit_low"], f["limit_high"], G.known_limit(0.0)) == ok, f


def test_known_limits_and_control_pass():
    assert G.known_limit(0.0) == 0.0 and G.known_limit(1000.0) == 0.0 and np.isnan(G.known_limit(0.3))
    assert G.control_pass(0.0, 0.02, 0.0) == 1.0 and G.control_pass(0.03, 0.05, 0.0) == 0.0
    assert np.isnan(G.control_pass(np.nan, 0.1, 0.0)) and np.isnan(G.control_pass(0.0, 0.1, np.nan))


def test_threshold_recounts_n_m_and_bins_the_gap():
    """Two backbone contacts at m = 1 (the cap), one at 1 - 1e-5, one at 0.5, N' = 2: n_m is 1 at
    eps_m = 1e-6 and 1.5 from 1e-4 on; the histogram puts them at the cap, near -5 and near -0.3."""
    cl = SimpleNamespace(attrs=dict(n_nonrattlers=2), backbone=np.array([1, 1, 1, 1, 0], bool),
                         mobilization=np.array([1.0, 1.0, 1 - 1e-5, 0.5, 1.0]))
    dz, hist = G.threshold_rows([cl])
    z = 4.0
    n_m = dict(zip(G.EPS_GRID, (1.0, 1.0, 1.5, 1.5, 1.5, 1.5, 1.5)))
    assert np.allclose(dz[0], [z - 3 - n_m[e] for e in G.EPS_GRID])
    assert hist[0].sum() == pytest.approx(2.0) and hist[0][0] == pytest.approx(1.0)
    centres = 0.5 * (G.LOG_GAP_EDGES[1:] + G.LOG_GAP_EDGES[:-1])
    assert abs(centres[np.flatnonzero(hist[0])[1]] + 5) <= 0.5


def _fits(control, n_m):
    """A fits dataset of two rungs at one N and mu = 0, 0.1, 1000 with given controls and n_m."""
    rungs, mus = ["base", "gamma_g=0.5"], [0.0, 0.1, 1000.0]
    ctrl = np.array([[[control[r], np.nan, control[r]]] for r in rungs], float)
    nm = np.array([[[np.nan, n_m[r], 0.0]] for r in rungs], float)
    return xr.Dataset(dict(control_pass=(("protocol", "N", "mu"), ctrl), n_m_low_p=(("protocol", "N", "mu"), nm)),
                      coords=dict(protocol=rungs, N=[256], mu=mus))


def test_gentlest_is_the_largest_n_m_among_rungs_whose_controls_pass():
    best, score = G.gentlest(_fits({"base": 1, "gamma_g=0.5": 1}, {"base": 0.3, "gamma_g=0.5": 0.4}))
    assert best == "gamma_g=0.5" and score["base"] == pytest.approx(0.3)
    assert G.gentlest(_fits({"base": 1, "gamma_g=0.5": 0}, {"base": 0.3, "gamma_g=0.5": 0.4}))[0] == "base"
    assert G.gentlest(_fits({"base": 0, "gamma_g=0.5": 0}, {"base": 0.3, "gamma_g=0.5": 0.4}))[0] is None
