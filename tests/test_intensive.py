"""fricjam.studies.intensive on constructed tables: an intensive protocol passes the size test, one
whose n_m falls with log N by a known slope fails it and its slope is recovered."""
import numpy as np
import pytest

from fricjam.studies.intensive import intensive_protocols, log_slope, size_test
from fricjam.studies.preparation import preparation_table


def _rows(name, n, n_m, seeds=16, spread=0.01):
    rng = np.random.default_rng(n)
    out = []
    for s in range(seeds):
        nm = n_m + spread * rng.standard_normal()
        out.append(dict(protocol=name, N=n, mu=0.3, p=1e-4, seed=s, converged=1, z=3.6 + 0.001 * rng.standard_normal(),
                        n_m=nm, dz=0.6 - nm, steps=1000.0, wall_time_s=1.0, n_nonrattlers=n, eps_f=1e-5,
                        rule="degree"))
    return out


@pytest.fixture
def table():
    rows = []
    for n in (256, 1000, 4000):
        rows += _rows("base", n, 0.2)  # intensive
        rows += _rows("drift", n, 0.2 - 0.05 * np.log10(n / 256))  # n_m falls 0.05 per decade
    return preparation_table(rows, {"base": {}, "drift": {"gamma_g": 0.1}}, {})


def test_size_test_separates_an_intensive_protocol(table):
    t, a, b, d = size_test(table, "drift", "n_m", 0.3, 1e-4)
    assert t > 10 and (a, b) == (256, 4000) and d == pytest.approx(-0.05 * np.log10(4000 / 256), abs=0.02)
    assert size_test(table, "base", "n_m", 0.3, 1e-4)[0] < 4
    assert "drift" not in intensive_protocols(table)


def test_log_slope_recovers_the_trend(table):
    s, e = log_slope(table, "drift", "n_m", 0.3, 1e-4)
    assert s == pytest.approx(-0.05, abs=3 * e) and e < 0.01
    assert abs(log_slope(table, "base", "n_m", 0.3, 1e-4)[0]) < 0.02
    assert np.isnan(log_slope(table, "base", "n_m", 0.3, 1e-4, n_min=4000)[0])  # one size left


def test_size_steps_pool_the_protocols_and_count_a_packing_once():
    """Two protocols with the same steps in n_m (-0.05, then -0.025: a correction that
    converges); a third that is the first's packings at N = 1000 (as barostat_time_ref_n = 1000
    is the base there) is left out of both steps that touch N = 1000."""
    from fricjam.studies.intensive import size_steps

    drop = {256: 0.2, 1000: 0.15, 4000: 0.125}
    rows = []
    for n in drop:
        rows += _rows("base", n, drop[n], spread=0.005) + _rows("other", n, drop[n] + 0.3, spread=0.005)
        twin = _rows("base", n, drop[n], spread=0.005) if n == 1000 else _rows("twin", n + 1, drop[n], spread=0.005)
        rows += [dict(r, protocol="twin", N=n) for r in twin]
    t = preparation_table(rows, {"base": {}, "other": {"gamma_g": 0.1}, "twin": {"phi_init": 0.3}}, {})
    (a1, b1, d1, e1, k1), (a2, b2, d2, e2, k2) = size_steps(t, "n_m", 0.3, 1e-4)
    assert (a1, b1, a2, b2) == (256, 1000, 1000, 4000) and k1 == k2 == 2
    assert d1 == pytest.approx(-0.05, abs=3 * e1) and d2 == pytest.approx(-0.025, abs=3 * e2)


def test_size_law_tells_a_power_law_limit_from_a_log_fall():
    """fricjam.studies.intensive.size_law on constructed samples: a power law with a limit is found
    with that limit inside its 95 % interval; a straight fall in log N gives no limit."""
    from fricjam.studies.intensive import size_law

    rng = np.random.default_rng(1)
    ns = (256, 1000, 4000, 16000, 64000)
    power = {n: 0.05 + 0.3 * (n / 1000) ** -0.5 + rng.normal(0, 0.01, 16) for n in ns}
    r = size_law(power, n_boot=100)
    assert r["winner"] == "power" and r["q_inf_low"] <= 0.05 <= r["q_inf_high"], r
    fall = {n: 0.2 - 0.04 * np.log10(n / 1000) + rng.normal(0, 0.005, 16) for n in ns}
    r = size_law(fall, n_boot=100)
    assert r["winner"] != "power" and np.isnan(r["q_inf_low"]), r
    assert size_law({256: [0.1, 0.2], 1000: [0.1, 0.2]})["winner"] == "too few sizes"
