"""fricjam.intensive on constructed tables: an intensive protocol passes the size test, one
whose n_m falls with log N by a known slope fails it and its slope is recovered."""
import numpy as np
import pytest

from fricjam.intensive import intensive_protocols, log_slope, size_test
from fricjam.preparation import preparation_table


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
