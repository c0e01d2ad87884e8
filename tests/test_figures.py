"""Figures that need no study: the contact-geometry sketch draws the dt it writes."""
from fricjam import figures


def test_fig2b_sketch_is_consistent(tmp_path):
    d = figures.fig2b([str(tmp_path / "f.png"), str(tmp_path / "f.pdf")])
    # the drawn material point moves along t by dr.t - R_j dalpha_j up to O(dalpha^2)
    assert abs(d["delta_t"] - d["expected"]) < 0.75 * 0.35**2 / 2 + 1e-12
    assert (tmp_path / "f.png").stat().st_size > 1000 and (tmp_path / "f.pdf").stat().st_size > 1000
