"""fricjam.finite_size on synthetic per-N datasets: rows, resolved points, upper limits near the
line, and the line read at one dz."""
import json

import numpy as np
import pytest
import xarray as xr

from fricjam.finite_size import (line_at, point_rows, point_text, read_beyond, resolved_points,
                                 unresolved_near_line)


def fake(n, dz, w, resolved):
    """A study dataset of one mu and two p with the variables the analysis reads."""
    sh = (1, 2)
    t = lambda a: np.array(a, float).reshape((1,) + sh)  # noqa: E731  (treatment slip)
    return xr.Dataset(
        dict(dz_mean=(("mu", "p"), np.array(dz, float).reshape(sh)), dz_std=(("mu", "p"), np.full(sh, 0.02)),
             n_converged=(("mu", "p"), np.full(sh, 4)),
             omega_star=(("treatment", "mu", "p"), t([x if r else np.nan for x, r in zip(w, resolved)])),
             omega_star_low=(("treatment", "mu", "p"), t(np.array(w) - 0.002)),
             omega_star_high=(("treatment", "mu", "p"), t(np.array(w) + 0.002)),
             omega_star_resolution=(("treatment", "mu", "p"), t([0.01, 0.01])),
             omega_star_resolved=(("treatment", "mu", "p"), t([int(r) for r in resolved]))),
        coords=dict(treatment=["slip"], mu=[0.3], p=[1e-5, 1e-4]),
        attrs=dict(config=json.dumps(dict(N=n)), omega_star_bandwidth=0.02))


def test_rows_points_and_limits():
    dss = {256: fake(256, [0.2, 0.4], [0.03, 0.06], [True, True]),
           1000: fake(1000, [0.08, 0.3], [0.012, 0.05], [False, True])}
    rows = point_rows(dss)
    assert len(rows) == 4 and {r["N"] for r in rows} == {256, 1000}
    assert rows[0]["dz_se"] == pytest.approx(0.02 / 2)
    assert resolved_points(dss) == [(256, 0.2, 0.03), (256, 0.4, 0.06), (1000, 0.3, 0.05)]
    assert unresolved_near_line(dss) == [(1000, 0.3, 1e-5, 0.08, 0.01)]
    assert point_text(dss[1000], 0, 0).endswith("< 0.0100") and "[" in point_text(dss[256], 0, 0)


def test_line_at_reads_the_line_and_its_band():
    rng = np.random.default_rng(0)
    x = np.linspace(0.1, 0.5, 20)
    y = 0.15 * x + 0.001 * rng.standard_normal(20)
    r = line_at(x, y, 0.05, 0.0)
    assert r["line"] == pytest.approx(0.0075, abs=0.002) and r["lo"] <= r["line"] <= r["hi"]
    assert r["where"] == "below"


def test_beyond_the_grid_is_read_against_the_band():
    rows = [dict(N=16000, mu=1000.0, p=1.41e-6, flag=1, w=w, lo=w - 0.0005, hi=w + 0.0005, res=0.005,
                 dz=0.07, dz_se=0.001) for w in (0.0075, 0.0150, 0.0300)]
    rows.append(dict(rows[0], flag=0, w=np.nan, res=0.004))  # an upper limit below the band
    f = dict(slope=0.1, intercept=0.007, band_low=np.array([0.0, 0.0, 0.012, 0.012, 0.012, 0.012]),
             band_high=np.array([1.0, 1.0, 0.016, 0.016, 0.016, 0.016]))
    out = read_beyond(f, rows, 2)  # band entries 2.. belong to the rows
    assert [r["where"] for r in out] == ["below", "inside", "above", "below"]
    assert out[0]["line"] == pytest.approx(0.014) and out[0]["band_low"] == 0.012
    f_nan = dict(f, band_low=np.full(6, np.nan), band_high=np.full(6, np.nan))
    assert read_beyond(f_nan, rows[:1], 2)[0]["where"] == "no fit"
