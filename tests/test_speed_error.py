"""Speed against error: the packer summary's errors and standard errors, the spectrum methods
measured on one matrix (slicing exact against dense, shift-invert covering only its modes),
and w*'s interval shrinking with the seeds."""
import numpy as np
import pytest

from fricjam.studies import speed_error as se
from fricjam.spectrum.classify import classify
from fricjam.store.contactset import build_contact_set
from fricjam.spectrum.dos import count_grid
from fricjam.spectrum.dynmat import dynamical_matrix

EDGES = np.linspace(0, 3, 61)


def rows(method, rng, shift, n=16, **kw):
    return [dict(kind="packer", method=method, setting="{}", N=256, mu=0.3, p=1e-5, seed=s, converged=1,
                 wall_time_s=1.0 + s, steps=1000, z=3.4 + shift + 0.01 * rng.standard_normal(),
                 n_m=0.25, dz=0.15 + shift, **kw) for s in range(n)]


def test_packer_errors_against_the_reference(rng):
    r = rows("strict", rng, 0.0) + rows("fast", rng, 0.05) + rows("same", rng, 0.0)
    s = {x["method"]: x for x in se.packer_summary(r, "strict")}
    assert s["strict"]["z_error"] == 0 and s["strict"]["n_m_ks_p"] == 1.0
    assert s["fast"]["z_error"] == pytest.approx(0.05, abs=0.02)
    assert s["fast"]["z_error"] > 3 * s["fast"]["z_error_se"]
    assert abs(s["same"]["z_error"]) < 4 * s["same"]["z_error_se"]
    assert s["fast"]["wall_time_s"] == pytest.approx(8.5) and s["fast"]["n_seeds"] == 16


def test_spectrum_methods_on_one_matrix(packings):
    pk = packings(n=48, mu=0.3, p=1e-4, seed=4)
    cs = build_contact_set(pk.x, pk.y, pk.radius, pk.box_length, pk.contact_i, pk.contact_j,
                           pk.f_t, 0.3, f_n=pk.f_n)
    c = classify(cs, 48, 0.3)
    D = dynamical_matrix(cs, pk.radius, c["rattler"], "slip", 2 / 3)[0]
    got = []
    for m, s in (("dense", 0), ("slice", 2), ("slice", 4), ("shift-invert", 20)):
        r = se.spectrum_measure(D, 1e-4, m, s, EDGES, 0.05)
        r["N"] = 48
        got.append(r)
        assert r["wall_time_s"] > 0 and r["peak_mem_mb"] > 10
    summary = {(r["method"], r["setting"]): r for r in se.spectrum_summary(got, EDGES)}
    assert summary[("slice", 2.0)]["count_error_max"] == 0 and summary[("slice", 2.0)]["dos_l1"] == 0
    assert summary[("slice", 2.0)]["omega_star_error"] == pytest.approx(0, abs=1e-12)
    assert summary[("slice", 4.0)]["count_error_max"] == 0
    si = summary[("shift-invert", 20.0)]
    assert si["count_error_max"] == 0 and np.isnan(si["omega_star"]) and si["coverage_w"] < 3
    assert np.isfinite(summary[("dense", 0.0)]["omega_star_exact"])


def debye_seed_counts(rng, grid, n_seeds, n=20000, w0=0.5):
    a = w0 / 2
    out = []
    for _ in range(n_seeds):
        u = rng.uniform(0, a + 3 - w0, n)
        w = np.sort(np.where(u < a, np.sqrt(2 * u * w0), w0 + (u - a)))
        out.append(np.searchsorted(w, grid))
    return np.array(out)


def test_bootstrap_vs_seeds(rng):
    grid = count_grid(EDGES, 0.02)
    counts = {(0.3, 1e-5): debye_seed_counts(rng, grid, 16)}
    r, need = se.bootstrap_vs_seeds(counts, grid, 0.02, subsets=(4, 16), n_boot=200)
    hw = [x["half_width_rel"] for x in r]
    assert hw[-1] < hw[0] and all(np.isfinite(hw))
    assert need[(0.3, 1e-5)] > 0
