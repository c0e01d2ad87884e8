"""omega* on synthetic spectra with a known answer, the fit, and hard cases end to end."""
import numpy as np
import pytest
import xarray as xr

from fricjam.cli import main
from fricjam.spectrum.dos import (bandwidth_at, count_grid, histogram_from_counts, linear_fit, omega_star,
                         omega_star_counts, omega_star_with_errors)
from fricjam.spectrum.eigen import spectrum
from fricjam.store.ncio import write_atomic
from fricjam.store.records import packing_record


def debye_then_flat(rng, w0, w_max, n):
    """Samples of D(w) ~ w / w0 for w < w0, 1 for w0 <= w <= w_max (inverse CDF)."""
    a = w0 / 2  # area of the Debye part
    total = a + (w_max - w0)
    u = rng.uniform(0, total, n)
    return np.where(u < a, np.sqrt(2 * u * w0), w0 + (u - a))


@pytest.mark.parametrize("w0", [0.25, 0.5])
def test_omega_star_recovers_debye_crossover(rng, w0):
    w = debye_then_flat(rng, w0, 3.0, 200_000)
    expected = 0.2 * w0  # D(w*)/D(1) = w*/w0 = 0.2
    got = omega_star(w, h=0.01)
    assert abs(got - expected) <= 0.05 * expected


EDGES = np.linspace(0, 3, 61)


def counts_on(w, grid):
    """The integrated DOS C(w) of samples on a count grid (what a modes file stores)."""
    return np.searchsorted(np.sort(w), grid, side="left")


def test_omega_star_errors_and_smoothing(rng):
    grid = count_grid(EDGES, 0.01)
    seeds = [counts_on(debye_then_flat(rng, 0.5, 3.0, 20_000), grid) for _ in range(5)]
    r = omega_star_with_errors(seeds, grid, h=0.01, n_boot=50)
    assert r["omega_star_low"] <= r["omega_star"] <= r["omega_star_high"]
    for k in ("omega_star_h_half", "omega_star_h_double"):
        assert abs(r[k] - 0.1) < 0.02


def test_binned_smoothing_matches_direct_kde(rng):
    from fricjam.spectrum.dos import _grid, smoothed_dos

    w = rng.uniform(0, 2.5, 2000)
    grid = _grid()
    h = 0.05
    direct = (np.exp(-0.5 * ((grid[:, None] - w) / h) ** 2)
              + np.exp(-0.5 * ((grid[:, None] + w) / h) ** 2)).sum(1) / (w.size * h * np.sqrt(2 * np.pi))
    np.testing.assert_allclose(smoothed_dos(w, grid, h), direct, rtol=0, atol=1e-3 * direct.max())


@pytest.mark.parametrize("h", [0.005, 0.02, 0.05])
@pytest.mark.parametrize("w0", [0.25, 0.5, 1.0])
def test_count_estimator_matches_exact_frequencies(rng, h, w0):
    """w* from C(w) on the count grid (all a slice spectrum gives) equals w* from the exact
    frequencies (the kernel density estimate of the paper's method) to 2e-3."""
    w = debye_then_flat(rng, w0, 3.0, 40_000)
    grid = count_grid(EDGES, h)
    assert omega_star_counts(grid, counts_on(w, grid), h) == pytest.approx(omega_star(w, h), abs=min(2e-3, 0.15 * h))


@pytest.mark.parametrize("h", [0.005, 0.01])
@pytest.mark.parametrize("kind", ["debye", "gap"])
def test_count_estimator_near_the_resolution_limit(rng, h, kind):
    """w* of a few h, as the large boxes of the finite-size study give (bandwidth shrunk with
    the box): a Debye onset up to w0 = 0.05, or a gap below w = 0.02 then flat. The count
    estimator equals the exact-frequency one to 0.15 h, and a gapped DOS puts w* below the gap
    edge by 0.84 h, the smoothing's bias (a step smoothed by a Gaussian of width h crosses 0.2
    of its height at Phi^-1(0.2) h = -0.84 h): why a w* of about h or less is unresolved."""
    w = debye_then_flat(rng, 0.05, 3.0, 40_000) if kind == "debye" else rng.uniform(0.02, 3.0, 40_000)
    grid = count_grid(EDGES, h)
    exact = omega_star(w, h)
    assert omega_star_counts(grid, counts_on(w, grid), h) == pytest.approx(exact, abs=0.15 * h)
    if kind == "gap":
        assert exact == pytest.approx(0.02 - 0.8416 * h, abs=0.25 * h)  # 0.25 h: sampling noise


def test_histogram_from_counts_is_the_histogram(rng):
    w = rng.uniform(0, 3.5, 1000)
    grid = count_grid(EDGES, 0.05)
    d = histogram_from_counts(grid, counts_on(w, grid), EDGES)
    n, _ = np.histogram(w, EDGES)
    np.testing.assert_allclose(d, n / (n.sum() * 0.05), rtol=1e-12)
    assert np.sum(d * np.diff(EDGES)) == pytest.approx(1.0)
    assert np.all(histogram_from_counts(grid, np.zeros(grid.size), EDGES) == 0)
    with pytest.raises(ValueError, match="w_grid"):
        histogram_from_counts(grid, counts_on(w, grid), EDGES + 0.013)


def test_fit_recovers_slope(rng):
    x = rng.uniform(0, 0.4, 40)
    y = 1.7 * x + 0.02 + rng.normal(0, 0.01, x.size)
    f = linear_fit(x, y, n_boot=500)
    assert f["slope_low"] < 1.7 < f["slope_high"] and abs(f["slope"] - 1.7) < 0.1
    assert f["r2"] > 0.95
    assert np.isnan(linear_fit([1.0, 2.0], [1.0, 2.0])["slope"])  # too few points: NaN, no crash


def test_negative_eigenvalues_counted_not_rooted():
    A = np.diag([-1e-3, 0.0, 1e-12, 2.0, 5.0])
    s = spectrum(A)
    assert s["n_negative"] == 1 and s["n_zero"] == 2
    from fricjam.spectrum.dos import rescaled_frequencies
    w = rescaled_frequencies(s["omega2"], s["tol"], 1e-6)
    assert np.all(np.isfinite(w)) and w.size == 2


def _run(tmp_path, pk, *extra, treatment="slip"):
    write_atomic(packing_record(pk), str(tmp_path / "pk.nc"), kind="packing")
    rc = main(["dynmat", str(tmp_path / "pk.nc"), "--treatment", treatment,
               "--out", str(tmp_path / "dm.nc"), *extra])
    if rc:
        return rc, None
    rc = main(["dos", str(tmp_path / "dm.nc"), "--out", str(tmp_path / "md.nc")])
    return rc, xr.open_dataset(tmp_path / "md.nc")


def test_unconverged_refused_unless_allowed(tmp_path, packings):
    pk = packings(n=24, p=1e-4, max_steps=200)
    assert pk.attrs["converged"] == 0
    rc, _ = _run(tmp_path, pk)
    assert rc == 3 and not (tmp_path / "dm.nc").exists()
    rc, md = _run(tmp_path, pk, "--allow-unconverged")
    assert rc == 0 and md.attrs["packing_converged"] == 0


def test_tiny_pressure_spectrum(tmp_path, packings):
    pk = packings(n=24, mu=0.3, p=1e-7, seed=3)
    assert pk.attrs["converged"] == 1
    rc, md = _run(tmp_path, pk)
    assert rc == 0 and md.attrs["n_zero"] >= 2
    lam = md["omega2"].values
    assert np.all(np.isfinite(lam)) and lam[-1] > 0


def test_all_rattlers_and_single_contact(tmp_path, packings):
    pk = packings(n=24, p=1e-3)
    for keep in (0, 1):  # no contact at all, then a single contact: every particle a rattler
        sub = type(pk)(**{**pk.__dict__})
        for k in ("contact_i", "contact_j", "delta", "f_n", "f_t"):
            setattr(sub, k, getattr(pk, k)[:keep])
        sub.attrs = dict(pk.attrs)
        write_atomic(packing_record(sub), str(tmp_path / "pk.nc"), kind="packing")
        assert main(["classify", str(tmp_path / "pk.nc"), "--out", str(tmp_path / "cl.nc")]) == 0
        cl = xr.open_dataset(tmp_path / "cl.nc")
        assert cl.attrs["flag"] == "all_rattlers" and np.isnan(cl.attrs["z"])
        rc, md = _run(tmp_path, sub)
        assert rc == 0 and md.sizes.get("mode", 0) == 0


def test_bootstrap_shortcut_equals_recomputation(rng):
    """The weighted per-seed curves give exactly the w* of the pooled resample."""
    from fricjam.spectrum.dos import _eval_grid, crossing, smoothed_dos_counts

    grid = count_grid(EDGES, 0.02)
    seeds = np.array([counts_on(debye_then_flat(rng, 0.4, 3.0, n), grid) for n in (3000, 5000, 4000)])
    weights = np.array([2, 0, 1])
    g = _eval_grid()
    direct = omega_star_counts(grid, 2 * seeds[0] + seeds[2], 0.02)
    via = crossing(g, weights @ smoothed_dos_counts(grid, seeds, 0.02, g))
    assert via == pytest.approx(direct, rel=1e-10)


def test_bandwidth_shrinks_with_the_box_above_the_reference_size():
    assert bandwidth_at(0.02, 4000) == 0.02  # no reference size: the same h at every N
    assert bandwidth_at(0.02, 256, 1000) == bandwidth_at(0.02, 1000, 1000) == 0.02
    assert bandwidth_at(0.02, 4000, 1000) == pytest.approx(0.01, rel=1e-12)  # h ~ 1 / L ~ N^(-1/2)
    assert bandwidth_at(0.02, 16000, 1000) == pytest.approx(0.005, rel=1e-12)
    assert count_grid(EDGES, bandwidth_at(0.02, 16000, 1000)).size > 4 * count_grid(EDGES, 0.02).size - 4 * EDGES.size
    with pytest.raises(ValueError, match="bandwidth"):
        bandwidth_at(0.0, 1000)
