"""fricjam.studies.approach: the power-law and offset fits recover known laws."""
import numpy as np

from fricjam.studies.approach import offset_fit, power_fit

P = np.array([3e-7, 6e-7, 1.41e-6, 3e-6, 1e-5, 3e-5, 1e-4])


def test_power_fit_recovers_a_pure_power_law():
    mean = 2.0 * P ** (1 / 3)
    alpha, amplitude = power_fit(P, mean, 0.01 * mean)
    assert abs(alpha - 1 / 3) < 1e-9 and abs(amplitude - 2.0) < 1e-8


def test_offset_fit_recovers_an_offset_and_finds_none_without_one():
    dz0, a, alpha = offset_fit(P, 0.1 + 2.0 * P ** 0.4, np.full(P.size, 0.005))
    assert abs(dz0 - 0.1) < 1e-6 and abs(alpha - 0.4) < 1e-5 and abs(a - 2.0) < 1e-4
    dz0, _, alpha = offset_fit(P, 2.0 * P ** (1 / 3), np.full(P.size, 0.005))
    assert dz0 < 1e-6 and abs(alpha - 1 / 3) < 1e-4


def test_offset_fit_stays_at_or_above_the_line():
    """Means that bend down faster than a power law would want a negative dz0: the fit stops
    at dz0 = 0 (z >= 3 + n_m for a rigid packing) instead of running off."""
    rng = np.random.default_rng(0)
    mean = 3.0 * P ** 0.25 - 0.05 + rng.normal(0, 0.003, P.size)
    dz0, _, alpha = offset_fit(P, mean, np.full(P.size, 0.003))
    assert dz0 >= 0.0 and np.isfinite(alpha)
