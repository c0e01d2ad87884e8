"""Figures that need no study: the contact-geometry sketch draws the dt it writes; one
packing's DOS is drawn with its w*."""
import os

import numpy as np

from fricjam.pages import figures


def test_fig2b_sketch_is_consistent(tmp_path):
    d = figures.fig2b([str(tmp_path / "f.png"), str(tmp_path / "f.pdf")])
    # the drawn material point moves along t by dr.t - R_j dalpha_j up to O(dalpha^2)
    assert abs(d["delta_t"] - d["expected"]) < 0.75 * 0.35**2 / 2 + 1e-12
    assert (tmp_path / "f.png").stat().st_size > 1000 and (tmp_path / "f.pdf").stat().st_size > 1000


def test_one_packings_dos_is_drawn_with_its_w_star(tmp_path, capsys):
    """fricjam figure fig_dos: the DOS of one packing's modes file (here the N = 64 test
    packing, slip treatment); the w* it marks is the dos module's estimator on that file."""
    from pathlib import Path

    from fricjam.cli import main
    from fricjam.spectrum.dos import omega_star_counts
    from fricjam.store.records import read_modes

    pk = str(Path(__file__).parent / "data" / "packing_N64_mu0.1_p1e-4_seed1.nc")
    f = {k: str(tmp_path / f"{k}.nc") for k in ("cl", "D", "modes")}
    assert main(["classify", pk, "--out", f["cl"]]) == 0
    assert main(["dynmat", pk, "--classes", f["cl"], "--treatment", "slip", "--out", f["D"]]) == 0
    assert main(["dos", f["D"], "--bandwidth", "0.1", "--out", f["modes"]]) == 0
    m = read_modes(f["modes"])
    r = figures.fig_dos(m, [str(tmp_path / "dos.png")])
    assert (tmp_path / "dos.png").stat().st_size > 5000
    assert r["w_star"] == omega_star_counts(m.w_grid, m.count_below, 0.1) or not np.isfinite(r["w_star"])
    area = np.sum(0.5 * (r["dos"][1:] + r["dos"][:-1]) * np.diff(r["w"]))
    assert 0.5 < area <= 1.0 + 1e-6  # unit area over the non-zero modes, less what lies above w = 3
    assert main(["figure", "fig_dos", "--out", str(tmp_path / "x.png")]) == 2
    assert "fig_dos needs --modes" in capsys.readouterr().err


def test_fig1_sizes_draws_n_1000_beside_the_largest_n_and_the_limits(tmp_path):
    """Synthetic per-N datasets whose z and n_m converge as N^(-1/2): panels at N = 1000 and
    16000, and a star at (z_inf, n_m_inf) for each (mu, p), near the true limits."""
    from test_finite_size import per_seed, power

    from fricjam.pages.figures import fig1_sizes

    rng = np.random.default_rng(5)
    dss = [per_seed(n, power, 12, rng) for n in (256, 1000, 4000, 16000)]
    outs = [str(tmp_path / "f.pdf"), str(tmp_path / "f.png")]
    r = fig1_sizes(dss, outs, n_boot=40)
    assert r["shown"] == [1000, 16000] and all(os.path.getsize(o) > 0 for o in outs)
    assert len(r["limits"]) == 2
    for _, _, z, nm in r["limits"]:
        assert abs(z - 3.4) < 0.05 and abs(nm - 0.1) < 0.05
