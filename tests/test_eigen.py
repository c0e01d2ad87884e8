"""Eigen-solvers: spectrum slicing (inertia counts) against dense eigenvalues on real and hard
matrices, the shift of a sigma that sits on an eigenvalue, failures that raise, and the two
methods of `analyse` giving one modes file content."""
import numpy as np
import pytest
import scipy.sparse as sp

from fricjam.spectrum.classify import classify
from fricjam.store.contactset import build_contact_set
from fricjam.spectrum.dos import count_grid, omega_star_counts
from fricjam.spectrum.dynmat import TREATMENTS, dynamical_matrix
from fricjam.spectrum.eigen import (SHIFTS, SliceError, analyse, count_below, counts_from_eigenvalues,
                           largest_eigenvalue, slice_counts, spectrum)

EDGES = np.linspace(0, 3, 61)


def matrix(pk, mu, treatment):
    cs = build_contact_set(pk.x, pk.y, pk.radius, pk.box_length, pk.contact_i, pk.contact_j,
                           pk.f_t, mu, f_n=pk.f_n)
    c = classify(cs, pk.x.size, mu)
    return dynamical_matrix(cs, pk.radius, c["rattler"], treatment, 2 / 3)[0]


def tiled(pk, k=3):
    """The packing repeated k x k times (a periodic packing of k^2 N discs): its modes are
    Bloch waves, and those of wave vectors q and -q are exactly degenerate (time reversal),
    so the spectrum is full of degenerate pairs."""
    from fricjam.store.contactset import separations

    L, n = pk.box_length, pk.x.size
    dx, dy, _ = separations(pk.x, pk.y, pk.contact_i, pk.contact_j, L)
    cells = [(a, b) for a in range(k) for b in range(k)]
    ci, cj = [], []
    for a, b in cells:
        xj, yj = pk.x[pk.contact_i] + a * L + dx, pk.y[pk.contact_i] + b * L + dy
        cell = (np.floor(xj / L).astype(int) % k) * k + np.floor(yj / L).astype(int) % k
        ci.append(pk.contact_i + (a * k + b) * n)
        cj.append(pk.contact_j + cell * n)
    out = type(pk)(**{**pk.__dict__})
    out.x = np.concatenate([pk.x + a * L for a, b in cells])
    out.y = np.concatenate([pk.y + b * L for a, b in cells])
    out.radius, out.box_length = np.tile(pk.radius, k * k), k * L
    out.contact_i, out.contact_j = np.concatenate(ci), np.concatenate(cj)
    out.f_n, out.f_t = np.tile(pk.f_n, k * k), np.tile(pk.f_t, k * k)
    return out


@pytest.mark.parametrize("mu,p", [(0.001, 1e-3), (0.3, 1e-4), (1000.0, 1e-4)])
@pytest.mark.parametrize("treatment", TREATMENTS)
def test_slice_counts_equal_dense_on_every_grid_point(packings, mu, p, treatment):
    pk = packings(n=48, mu=mu, p=p, seed=4)
    D = matrix(pk, mu, treatment)
    sig = (count_grid(EDGES, 0.05) * p ** (1 / 6)) ** 2
    dense = spectrum(D)
    s = slice_counts(D, sig)
    np.testing.assert_array_equal(s["count_below"], counts_from_eigenvalues(dense["omega2"], dense["tol"], sig))
    assert (s["n_zero"], s["n_negative"]) == (dense["n_zero"], dense["n_negative"])
    assert s["lambda_max"] == pytest.approx(dense["omega2"][-1], rel=1e-8)


@pytest.mark.parametrize("treatment", ["frictionless", "soft", "slip"])
def test_sigma_on_an_eigenvalue_is_moved_and_recorded(packings, treatment):
    """Hard matrices: frictionless (N' exact zero rotation modes), soft (negative modes from
    the pre-stress), and a 2 x 2 tiling (exactly degenerate multiplets). A sigma placed on an
    eigenvalue (to rounding) is detected, moved by a stated amount, and the count is the
    dense count below the sigma actually used."""
    pk = tiled(packings(n=24, mu=0.3, p=1e-4, seed=2)) if treatment == "slip" else \
        packings(n=48, mu=0.3, p=1e-4, seed=4)
    D = matrix(pk, 0.3, treatment)
    lam = spectrum(D)["omega2"]
    lam_max = largest_eigenvalue(D)
    if treatment == "soft":
        assert np.sum(lam < -1e-9 * lam_max) > 0, "the hard case needs negative modes"
    if treatment == "frictionless":
        assert np.sum(np.abs(lam) <= 1e-9 * lam_max) > 20, "the hard case needs many zero modes"
    if treatment == "slip":
        gaps = np.diff(lam) / lam_max
        assert np.sum(gaps < 1e-12) > 10, "the hard case needs degenerate pairs"
    for k in range(0, lam.size, 5):
        r = count_below(D, lam[k], lam_max)
        assert any(r["shift"] == pytest.approx(s * lam_max, rel=1e-6) for s in SHIFTS), (k, r)
        assert r["count"] == int(np.sum(lam < r["sigma"])), (k, r)


def test_unreliable_factorisation_raises():
    bad = sp.csr_matrix(np.array([[1.0, np.nan], [np.nan, 1.0]]))
    with pytest.raises(SliceError, match="no reliable inertia count"):
        count_below(bad, 0.5, 1.0)


@pytest.mark.parametrize("mu,p", [(0.001, 1e-4), (0.001, 1e-3), (0.3, 1e-4), (0.3, 1e-3)])
def test_both_methods_give_one_modes_content(packings, mu, p):
    """On the packings of tests/config.tiny.yaml: counts equal at every grid point, so w* from
    slice equals w* from dense (within 1e-3, here exactly); the lowest modes agree."""
    pk = packings(n=24, mu=mu, p=p, seed=0)
    D = matrix(pk, mu, "slip")
    grid = count_grid(np.linspace(0, 3, 31), 0.1)
    a = analyse(D, p, grid, "dense", n_lowest=3, n_vectors=2)
    b = analyse(D, p, grid, "slice", n_lowest=3, n_vectors=2)
    np.testing.assert_array_equal(a["count_below"], b["count_below"])
    assert (a["n_zero"], a["n_negative"]) == (b["n_zero"], b["n_negative"])
    wa, wb = omega_star_counts(grid, a["count_below"], 0.1), omega_star_counts(grid, b["count_below"], 0.1)
    assert wa == pytest.approx(wb, abs=1e-3) or (np.isnan(wa) and np.isnan(wb))
    np.testing.assert_allclose(a["lowest_omega2"], b["lowest_omega2"], rtol=1e-7)
    v = b["vectors"]
    np.testing.assert_allclose(D @ v, v * b["vector_omega2"], atol=1e-8 * a["lambda_max"])
    assert "omega2" in a and "omega2" not in b and b["method"] == "slice"
