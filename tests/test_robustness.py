"""The robustness scan (fricjam.studies.robustness) on the stored N = 64 packing: one spectrum per
distinct backbone, rows for every setting, and the settings the table fits."""
from pathlib import Path

import numpy as np

from fricjam.spectrum.classify import EPS_F_LIST
from fricjam.studies.robustness import H_FACTORS, LEVELS, all_settings, fit_rows, fit_settings, packing_rows

PACKING = str(Path(__file__).parent / "data" / "packing_N64_mu0.1_p1e-4_seed1.nc")


def test_rows_for_every_setting_and_shared_spectra():
    edges = np.linspace(0, 3, 31)
    rows = packing_rows([PACKING], edges, 0.1, settings=all_settings())
    assert len(rows) == len(all_settings()) * len(H_FACTORS) * len(LEVELS)
    # the packing's two contacts below 1e-7 <f_n> hold rattlers only: one backbone, one spectrum
    assert max(r["spectra"] for r in rows) == 1
    assert {r["n_dropped"] for r in rows if r["eps_f"] >= 1e-7} == {2}
    assert {r["n_dropped"] for r in rows if r["eps_f"] == 0} == {0}
    for r in rows:
        assert r["resolved"] in (-1, 0, 1) and (r["resolved"] != 1 or r["w"] > r["resolution"])
    # a wider smoothing cannot resolve a smaller w*: the resolution grows with h
    res = {r["h_factor"]: r["resolution"] for r in rows if r["eps_f"] == 0 and r["level"] == 0.2
           and r["rattler_rule"] == "degree"}
    assert res[0.5] <= res[1.0] <= res[2.0]


def test_fit_settings_and_rows():
    rows = [dict(eps_f=e, rattler_rule=r, h_factor=f, level=lev) for e, r in all_settings()
            for f in H_FACTORS for lev in LEVELS]
    s = fit_settings(rows, 1e-5, "degree")
    assert len(s) == len(all_settings()) + 2 + 2  # every rule at (h, 0.2); h/2, 2h; 0.15, 0.3
    assert (1e-5, "degree", 0.5, 0.2) in s and (0.0, "stability", 1.0, 0.2) in s
    assert (0.0, "stability", 2.0, 0.2) not in s
    edges = np.linspace(0, 3, 31)
    fits = fit_rows(packing_rows([PACKING], edges, 0.1, settings=[(1e-5, "degree")]), n_boot=5)
    assert len(fits) == 5 and all(f["n_packings"] == 1 and np.isnan(f["slope"]) for f in fits)
    assert {f["eps_f"] for f in fits} == {1e-5} and EPS_F_LIST[0] == 0.0


def test_rows_from_the_study_files_equal_a_fresh_spectrum(tmp_path):
    """rows_from_files reads the study's classes and modes files instead of recomputing: the
    same w*, resolution and dz as packing_rows at the study's contact rule."""
    from fricjam.cli import main
    from fricjam.studies.robustness import rows_from_files

    c, d, m = (str(tmp_path / f"{k}.nc") for k in ("classes", "dynmat", "modes"))
    assert main(["classify", PACKING, "--eps-f", "1e-5", "--out", c]) == 0
    assert main(["dynmat", PACKING, "--classes", c, "--treatment", "slip", "--out", d]) == 0
    assert main(["dos", d, "--method", "dense", "--bins", "0,3,30", "--bandwidth", "0.1", "--out", m]) == 0
    got = rows_from_files([(c, m)])
    want = packing_rows([PACKING], np.linspace(0, 3, 31), 0.1, settings=[(1e-5, "degree")])
    assert len(got) == len(want) == len(H_FACTORS) * len(LEVELS)
    for g, w in zip(got, want):
        for k in ("dz", "h_factor", "level", "resolved", "n_zero", "n_dropped"):
            assert g[k] == w[k], k
        np.testing.assert_allclose([g["w"], g["resolution"]], [w["w"], w["resolution"]], rtol=1e-9)
