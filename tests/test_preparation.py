"""fricjam.preparation: the protocol design (and its refusal of a key that is not a protocol
parameter), the study's point list, the two-mode test, and the table on stored packings."""
import numpy as np
import pytest

from fricjam.params import PROTOCOL_DEFAULTS
from fricjam.preparation import (BASE, bimodality, closest_protocol, protocol_design, protocol_values,
                                 study_files, study_points)

BASE_PROTOCOL = dict(PROTOCOL_DEFAULTS)


def test_design_is_a_star_around_the_base():
    d = protocol_design(BASE_PROTOCOL, {"gamma_g": [0.03, 0.3, 3.0], "gamma_n+gamma_t": [0.5]})
    assert list(d) == [BASE, "gamma_g=0.03", "gamma_g=3", "gamma_n+gamma_t=0.5"]  # 0.3 is the base
    assert d["gamma_n+gamma_t=0.5"] == {"gamma_n": 0.5, "gamma_t": 0.5}
    v = protocol_values(BASE_PROTOCOL, d["gamma_g=3"])
    assert v["gamma_g"] == 3.0 and v["gamma_n"] == 0.0 and v["barostat_rate"] == PROTOCOL_DEFAULTS["barostat_rate"]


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
    assert len(pts) == 2 * 2 * 2 + 2 * 1 * 2 + 2 * 2 * 1
    assert ("gamma_g=3", 64, 0.1, 1e-5, 0) not in pts and ("gamma_g=3", 256, 0.1, 1e-5, 0) in pts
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
