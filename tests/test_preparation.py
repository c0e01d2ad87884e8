"""fricjam.studies.preparation: the protocol design (and its refusal of a key that is not a protocol
parameter), the study's point list, the two-mode test, and the table on stored packings."""
import numpy as np
import pytest

from fricjam.params import PROTOCOL_DEFAULTS, SCALED_DAMPING
from fricjam.studies.preparation_design import BASE, protocol_design, protocol_values, study_files, study_points
from fricjam.studies.preparation_findings import closest_protocol
from fricjam.stats import bimodality

BASE_PROTOCOL = {**PROTOCOL_DEFAULTS, **SCALED_DAMPING}  # the preparation study's base


def test_design_is_a_star_around_the_base():
    d = protocol_design(BASE_PROTOCOL, {"gamma_g": [0.03, 0.3, 3.0], "gamma_n+gamma_t": [0.5]})
    assert list(d) == [BASE, "gamma_g=0.03", "gamma_g=3", "gamma_n+gamma_t=0.5"]  # 0.3 is the base
    assert d["gamma_n+gamma_t=0.5"] == {"gamma_n": 0.5, "gamma_t": 0.5}
    v = protocol_values(BASE_PROTOCOL, d["gamma_g=3"])
    assert v["gamma_g"] == 3.0 and v["gamma_n"] == 0.0 and v["barostat_rate"] == PROTOCOL_DEFAULTS["barostat_rate"]


def test_an_axis_can_hold_the_damping_units_fixed():
    """gamma_g@damping_p_ref=0.00024: the drag varied in the physical units of one pressure."""
    d = protocol_design(BASE_PROTOCOL, {"gamma_g@damping_p_ref=0.00024": [0.1, 0.3]})
    assert list(d) == [BASE, "gamma_g=0.1@damping_p_ref=0.00024", "gamma_g=0.3@damping_p_ref=0.00024"]
    assert d["gamma_g=0.3@damping_p_ref=0.00024"] == {"gamma_g": 0.3, "damping_p_ref": 0.00024}
    assert protocol_values(BASE_PROTOCOL, d[BASE])["damping_p_ref"] is None
    with pytest.raises(ValueError, match="'damping_p_ref' is not key=value"):
        protocol_design(BASE_PROTOCOL, {"gamma_g@damping_p_ref": [0.1]})
    with pytest.raises(ValueError, match="'damping_p_ref=x' is not key=number"):
        protocol_design(BASE_PROTOCOL, {"gamma_g@damping_p_ref=x": [0.1]})


def test_an_axis_can_hold_a_word_fixed():
    """gamma_n+gamma_t@dashpot_update=explicit: the dashpots varied under the explicit update."""
    d = protocol_design(BASE_PROTOCOL, {"gamma_n+gamma_t@dashpot_update=explicit": [0.05]})
    assert d["gamma_n+gamma_t=0.05@dashpot_update=explicit"] == {
        "gamma_n": 0.05, "gamma_t": 0.05, "dashpot_update": "explicit"}
    # several held fixed: the dashpots with a drag floor in the physical units of p_ref
    d = protocol_design(BASE_PROTOCOL, {"gamma_n+gamma_t@gamma_g=0.005,damping_p_ref=0.00024": [0.1]})
    assert d["gamma_n+gamma_t=0.1@gamma_g=0.005,damping_p_ref=0.00024"] == {
        "gamma_n": 0.1, "gamma_t": 0.1, "gamma_g": 0.005, "damping_p_ref": 0.00024}
    with pytest.raises(ValueError, match="'p_ref' is not a protocol parameter"):
        protocol_design(BASE_PROTOCOL, {"gamma_g@p_ref=1": [0.1]})


@pytest.mark.parametrize("axes", [{"eps_f": [1e-5]}, {"gamma_n+gamma_x": [0.1]}])
def test_a_key_that_is_no_protocol_parameter_is_refused_by_name(axes):
    bad = "eps_f" if "eps_f" in axes else "gamma_x"
    with pytest.raises(ValueError, match=f"'{bad}' is not a protocol parameter"):
        protocol_design(BASE_PROTOCOL, axes)
    with pytest.raises(ValueError, match=f"'{bad}' is not a protocol parameter"):
        protocol_design(BASE_PROTOCOL, {}, {"mine": {k: 1 for k in next(iter(axes)).split("+")}})


def test_study_points_follow_pressures_of_and_large():
    s = dict(protocols=protocol_design(BASE_PROTOCOL, {"gamma_g": [3.0]}), n_discs=64, mu=[0.1, 1],
             pressures=[1e-5, 1e-4], seeds=2, pressures_of={"gamma_g=3": [1e-4]},
             large=dict(n_discs=256, seeds=1, protocols=["gamma_g=3"]))
    pts = study_points(s)
    assert len(pts) == 2 * 2 * 2 + 2 * 1 * 2 + 2 * 1 * 1  # at the larger N too, at its pressures
    assert ("gamma_g=3", 64, 0.1, 1e-5, 0) not in pts and ("gamma_g=3", 256, 0.1, 1e-5, 0) not in pts
    assert ("gamma_g=3", 256, 0.1, 1e-4, 0) in pts
    files = study_files(s, "packings", "results/preparation")
    assert files[0] == "results/packings/N64/mu0.1/p1e-05/seed0.nc"  # the base: shared files
    assert "results/preparation/packings/gamma_g=3/N64/mu0.1/p0.0001/seed0.nc" in files
    with pytest.raises(ValueError, match="'nope' is not a protocol"):
        study_points({**s, "pressures_of": {"nope": [1e-4]}})


def test_bimodality_tells_one_mode_from_two():
    # one mode: 10 samples of 16 seeds, the p-value below 0.05 at most twice (calibration)
    ones = [bimodality(np.random.default_rng(s).normal(0.5, 0.03, 16), 1 / 256, n_boot=100) for s in range(10)]
    assert sum(p < 0.05 for _, p in ones) <= 2 and np.median([d for d, _ in ones]) < 0
    rng = np.random.default_rng(3)
    two = np.r_[rng.normal(0.3, 0.02, 8), rng.normal(0.6, 0.02, 8)]
    d2, p2 = bimodality(two, 1 / 256, n_boot=100)
    assert d2 > 10 and p2 < 0.02
    assert np.isnan(bimodality(np.full(16, 0.4), 1 / 256)[0])  # no spread: no test
    assert np.isnan(bimodality(two[:5], 1 / 256)[0])  # too few seeds


def test_closest_protocol_skips_protocols_not_run_at_the_smallest_p():
    import xarray as xr

    dz = np.array([[0.2, 0.1], [np.nan, 0.05], [0.1, 0.1]])  # (protocol, p)
    ds = xr.Dataset(dict(dz_mean=(("protocol", "N", "mu", "p"), np.repeat(dz[:, None, None, :], 2, 2))),
                    coords=dict(protocol=["base", "a", "b"], N=[256], mu=[0.01, 0.3], p=[1e-6, 1e-5]))
    name, score = closest_protocol(ds)
    assert name == "b" and np.isnan(score["a"]) and score["base"] == pytest.approx(0.2)


def _rows(protocol, gamma_g, n_m_of):
    """Synthetic packings: dz = 0.1 + 0.2 log10(p / 1e-6), n_m from n_m_of(p, seed)."""
    rows = []
    for p in (1e-6, 1e-5, 1e-4):
        for seed in range(8):
            nm = n_m_of(p, seed)
            dz = 0.1 + 0.2 * np.log10(p / 1e-6) + 0.01 * (seed % 2)
            rows.append(dict(protocol=protocol, N=64, mu=0.001, p=p, seed=seed, converged=1,
                             z=3 + nm + dz, n_m=nm, dz=dz, steps=100.0, wall_time_s=1.0,
                             n_nonrattlers=60, eps_f=1e-5, rule="degree"))
    return rows


def test_three_observations_on_a_made_up_table():
    """Observation 1: dz's slope in log10 p (0.2 here) and dz at the smallest p; 2: the n_m
    change and the two populations of a bimodal point (3 seeds at 0, 5 at 1); 3: d n_m /
    d log10 gamma_g between protocols differing only in the drag (0.5 over a decade: 1 / 2)."""
    from fricjam.studies.preparation import preparation_table
    from fricjam.studies.preparation_findings import damping_families, damping_slope, observations
    from fricjam.stats import two_populations

    assert two_populations([1.0, 0.0, 1.0, 0.0, 0.0]) == (0.0, 3, 1.0, 2)
    weak = lambda p, s: (0.0 if s < 3 else 1.0) if p == 1e-4 else 0.9  # noqa: E731
    strong = lambda p, s: 1.4 if p == 1e-4 else 1.4  # noqa: E731
    protocols = {"weak": {"gamma_g": 0.03}, "strong": {"gamma_g": 0.3}}
    ds = preparation_table(_rows("weak", 0.03, weak) + _rows("strong", 0.3, strong), protocols,
                           BASE_PROTOCOL, n_boot=20)
    o = observations(ds, "weak", 64)
    dz0, _, slope, se, p0 = o["approach"][0.001]
    assert p0 == 1e-6 and dz0 == pytest.approx(0.105) and slope == pytest.approx(0.2, abs=1e-9)
    assert o["change"][0.001][0] == pytest.approx(5 / 8 - 0.9)
    (mu, p, dbic, _, lo, n_lo, hi, n_hi), = o["bimodal"]
    assert (mu, p, n_lo, n_hi, lo, hi) == (0.001, 1e-4, 3, 5, 0.0, 1.0) and dbic > 0
    assert damping_families(ds) == {"drag, target units": ("gamma_g", ["weak", "strong"])}
    d, _ = damping_slope(ds, 0.001, 1e-6, 64, damping_families(ds)["drag, target units"][1])
    assert d == pytest.approx(1.4 - 0.9)
    assert np.isnan(damping_slope(ds, 0.001, 1e-6, 64, ["weak"])[0])  # one protocol: no slope


def test_a_dashpot_family_varies_gamma_n_equal_to_gamma_t_alone():
    """Observation 3 for the contact damping: protocols that differ only in gamma_n = gamma_t
    (the drag floor the same) form one family, whose slope is in log10 gamma_n; a protocol
    with gamma_n != gamma_t or without dashpots is in no dashpot family."""
    from fricjam.studies.preparation import preparation_table
    from fricjam.studies.preparation_findings import damping_families, damping_slope

    floor = {"gamma_g": 0.005}
    protocols = {"d1": {**floor, "gamma_n": 0.1, "gamma_t": 0.1}, "d3": {**floor, "gamma_n": 0.3, "gamma_t": 0.3},
                 "odd": {**floor, "gamma_n": 0.3, "gamma_t": 0.1}, "drag": dict(floor)}
    nm = dict(d1=0.5, d3=1.0, odd=0.7, drag=0.2)
    rows = sum((_rows(k, 0.005, lambda p, s, v=nm[k]: v + 0.01 * (s % 3)) for k in protocols), [])
    ds = preparation_table(rows, protocols, BASE_PROTOCOL, n_boot=20)
    fams = damping_families(ds)
    assert list(fams.values()) == [("gamma_n", ["d1", "d3"])]
    label, = fams
    assert label.startswith("dashpots, ")
    d, e = damping_slope(ds, 0.001, 1e-5, 64, fams[label][1], "gamma_n")
    assert d == pytest.approx(0.5 / np.log10(3)) and e > 0


def test_damping_slope_is_not_pinned_by_points_at_zero():
    """n_m = 0, 0, 0.8 +- 0.1 over gamma = 0.05, 0.1, 0.2 (two points with every seed at 0, SE 0):
    the slope is (0.8 - 0) / log10(4) with SE 0.1 / (2 log10 2), not the 0 a weighted fit gives."""
    from fricjam.stats import ols_slope

    x = np.log10([0.05, 0.1, 0.2])
    d, e = ols_slope(x, np.array([0.0, 0.0, 0.8]), np.array([0.0, 0.0, 0.1]))
    assert d == pytest.approx(0.8 / np.log10(4)) and e == pytest.approx(0.1 / (2 * np.log10(2)))
    assert np.isnan(ols_slope(x[:1], np.zeros(1), np.zeros(1))[0])
