"""fricjam.studies.finite_size on synthetic per-N datasets: rows, resolved points, upper limits near the
line, and the line read at one dz."""
import json
import os

import numpy as np
import pytest
import xarray as xr

from fricjam.pages.report import point_text
from fricjam.studies.finite_size import line_at, point_rows, read_beyond, resolved_points, unresolved_near_line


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


def per_seed(n, law, seeds, rng, mus=(0.3,), ps=(1e-5, 1e-4), resolved=True):
    """A study dataset at N whose per-seed z, n_m, dz and w* scatter around law(N, q) with a
    spread 0.05 (N / 1000)^(-1/2), every packing converged."""
    sh = (len(mus), len(ps), seeds)
    sd = 0.05 * (n / 1000) ** -0.5
    v = {q: law(n, q) + sd * rng.standard_normal(sh) for q in ("z", "n_m", "dz", "w_star")}
    return xr.Dataset(
        dict(z=(("mu", "p", "seed"), v["z"]), n_m=(("mu", "p", "seed"), v["n_m"]), dz=(("mu", "p", "seed"), v["dz"]),
             converged=(("mu", "p", "seed"), np.ones(sh, int)),
             omega_star_packing=(("mu", "p", "seed"), v["w_star"]),
             omega_star_packing_resolved=(("mu", "p", "seed"), np.full(sh, 1 if resolved else 0))),
        coords=dict(mu=list(mus), p=list(ps), seed=np.arange(seeds)),
        attrs=dict(config=json.dumps(dict(N=n))))


def power(n, q):
    return {"z": 3.4, "n_m": 0.1, "dz": 0.3, "w_star": 0.05}[q] + 0.2 * (n / 1000) ** -0.5


def logarithmic(n, q):
    return 0.4 - 0.05 * np.log10(n)


@pytest.mark.parametrize("law,limit", [(power, "q_inf = "), (logarithmic, "no limit within N <= 64000")])
def test_size_laws_give_a_limit_for_a_power_law_and_none_for_a_log_law(law, limit):
    """A quantity converging as N^(-1/2) to a limit gets q_inf with an interval that holds the
    limit; one falling as log10 N does not (the log law is preferred, no limit within N)."""
    from fricjam.pages.report import limit_text
    from fricjam.studies.finite_size import size_laws

    rng = np.random.default_rng(1)
    dss = {n: per_seed(n, law, 16, rng) for n in (256, 1000, 4000, 16000)}
    extra = {(64000, 0.3, 1e-5): {q: law(64000, q) + 0.002 * rng.standard_normal(8) for q in ("z", "n_m", "dz")}}
    laws = {(r["p"], r["q"]): r["law"] for r in size_laws(dss, extra, n_boot=100)}
    assert set(laws) == {(p, q) for p in (1e-5, 1e-4) for q in ("z", "n_m", "dz", "w_star")}
    r = laws[(1e-5, "n_m")]
    assert r["sizes"] == [256, 1000, 4000, 16000, 64000] and limit_text(r).startswith(limit), limit_text(r)
    if law is power:
        assert r["q_inf_low"] <= 0.1 <= r["q_inf_high"]


def test_precision_rows_say_which_points_meet_the_bounds_and_the_seeds_that_would():
    from fricjam.studies.finite_size import SE_BOUNDS, precision_rows

    rng = np.random.default_rng(2)
    dss = {256: per_seed(256, power, 8, rng), 16000: per_seed(16000, power, 8, rng)}
    rows = {(r["N"], r["p"]): r for r in precision_rows(dss)}
    small, big = rows[(256, 1e-5)], rows[(16000, 1e-5)]
    assert small["seeds"] == 8 and not small["within"] and big["within"]  # SD 0.1 at N = 256: SE 0.035
    sd = small["n_m"][2]
    assert small["seeds_needed"] >= int(np.ceil((sd / SE_BOUNDS["n_m"]) ** 2)) > 8
    assert small["n_m"][1] == pytest.approx(sd / np.sqrt(8))


def test_dz_at_the_smallest_pressure_against_n():
    from fricjam.studies.finite_size import smallest_p_trend

    rng = np.random.default_rng(3)
    grows = lambda n, q: 0.1 + 0.05 * np.log10(n)  # noqa: E731
    dss = {n: per_seed(n, grows, 12, rng, ps=(1.41e-6, 1e-5) if n <= 4000 else (1e-5,)) for n in (256, 1000, 4000, 16000)}
    (r,) = smallest_p_trend(dss)
    assert r["p"] == 1.41e-6 and [x[0] for x in r["per_n"]] == [256, 1000, 4000]
    b, e = r["slope"]
    assert b == pytest.approx(0.05, abs=3 * e) and b > 2 * e


def test_the_page_prints_precision_laws_and_the_smallest_pressure():
    """The page's new sections from synthetic datasets (the rest of the page needs the full
    dataset variables, so those sections are checked through their writers)."""
    from fricjam.pages import report
    from fricjam.studies.finite_size import precision_rows, size_laws, smallest_p_trend

    rng = np.random.default_rng(4)
    dss = {n: per_seed(n, power, 8, rng) for n in (256, 1000, 4000, 16000)}
    text = "\n".join(report._fs_precision(precision_rows(dss, {})) + report._fs_laws(size_laws(dss, {}, n_boot=40))
                     + report._fs_smallest_p(smallest_p_trend(dss)))
    assert "SE(n_m) <= 0.01" in text and "points are within them" in text
    assert "q_inf = " in text and "| 0.3 | 1e-05 | n_m | 256, 1000, 4000, 16000 |" in text


def _write_classes(root, n, mu, p, seed, dz, nm=0.2):
    """A classes file with the attributes the approach fit and the size laws read."""
    from fricjam.store.paths import point

    path = point("classes", mu, p, seed, n=n, tree=str(root))
    os.makedirs(os.path.dirname(path), exist_ok=True)
    one = ("particle", np.zeros(1, np.int8))
    xr.Dataset(dict(rattler=one, mobilization=("contact", np.zeros(1)), fully_mobilized=("contact", np.zeros(1, np.int8)),
                    backbone=("contact", np.zeros(1, np.int8))),
               attrs=dict(fricjam_kind="classes", fricjam_version="0.1.0", mu=mu, p_target=p, seed=seed,
                          packing_converged=1, dz=dz, z=3 + nm + dz, n_m=nm, n_particles=n)).to_netcdf(path)
    return path


def test_the_approach_per_n_finds_a_limit_above_the_line_and_one_at_it(tmp_path):
    """dz = dz0 + 2 p^0.3 with dz0 = 0.1 at N = 256 and 0 at N = 1000 (plus seed noise), five
    pressures <= 1e-4 from the grid and the approach pressures: dz0's interval excludes 0 at
    N = 256 and holds 0 at N = 1000; the classify-only point N = 64000 is read by the laws."""
    from fricjam.studies.finite_size import approach_by_n, classes_only_files, classes_samples

    rng = np.random.default_rng(6)
    grid, extra_p = [1e-4, 1e-5, 1.41e-6], [3e-6, 2.4e-5]
    fs = dict(low_pressure_max_n=4000, approach_pressures=extra_p,
              classify_only=[dict(n_discs=64000, mu=0.3, p=1e-5, seeds=2)])
    dss = {}
    for n, dz0 in ((256, 0.1), (1000, 0.0)):
        for p in grid + extra_p:
            for s in range(12):
                _write_classes(tmp_path, n, 0.3, p, s, dz0 + 2 * p ** 0.3 + 0.005 * rng.standard_normal())
        cfg = dict(N=n, mu=[0.3], p=grid, seeds=12, config=dict(protocol={}, finite_size=fs))
        dss[n] = xr.Dataset(attrs=dict(config=json.dumps(cfg)))
    for s in range(2):
        _write_classes(tmp_path, 64000, 0.3, 1e-5, s, 0.4, nm=0.05)
    rows = {r["N"]: r for r in approach_by_n(dss, str(tmp_path), n_boot=400)}
    assert len(rows[256]["p"]) == 5 and rows[256]["seeds"] == 12
    assert rows[256]["dz0_low"][0] > 0.05 and rows[1000]["dz0_low"][0] <= 1e-6 < rows[1000]["dz0_high"][0] < 0.05
    extra = classes_samples(classes_only_files(dss, str(tmp_path)))
    assert list(extra) == [(64000, 0.3, 1e-5)] and extra[(64000, 0.3, 1e-5)]["n_m"].tolist() == [0.05, 0.05]


def test_page_header_names_the_planned_points_it_has_not_got():
    """A point beyond the grid without its dataset and a classify-only point short of its seeds
    are named in the header; with everything in, nothing is."""
    from fricjam.pages.report import _fs_points_pending
    from fricjam.studies.finite_size import pending_points

    cfg = dict(finite_size=dict(beyond_grid=[dict(n_discs=16000, mu=1000, p=1.41e-6, seeds=2)],
                                classify_only=[dict(n_discs=64000, mu=0.3, p=1e-5, seeds=2)]))
    one = {(64000, 0.3, 1e-5): dict(z=np.array([3.446]))}
    text = _fs_points_pending(pending_points(cfg, [], one))
    assert "N = 16000, mu = 1000, p = 1.41e-06 beyond the grid" in text and "1 of 2 seeds" in text
    import json

    import xarray as xr
    b = xr.Dataset(coords=dict(mu=[1000.0], p=[1.41e-6]), attrs=dict(config=json.dumps(dict(N=16000))))
    two = {(64000, 0.3, 1e-5): dict(z=np.array([3.446, 3.446]))}
    assert pending_points(cfg, [b], two) == [] and _fs_points_pending([]) == ""
