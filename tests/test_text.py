"""fricjam.text: the pages' spelling of a mean ± SE and of a Markdown table."""
import numpy as np

from fricjam.text import pm, seed_mean_se, table


def test_pm_spells_a_mean_its_error_and_a_point_not_run():
    assert pm(0.12345, 0.0067) == "0.123 ± 0.007"
    assert pm(0.5, np.nan) == "0.500" and pm(np.nan, 0.1) == "-"
    assert pm(1.0, 0.25, ".1f") == "1.0 ± 0.2"


def test_table_and_seed_mean_se():
    assert table(("a", "b"), [(1, "x")]) == ["| a | b |", "|---|---|", "| 1 | x |"]
    m, e = seed_mean_se([1.0, 2.0, 3.0, np.nan])
    assert isinstance(m, float) and m == 2.0 and e == np.std([1, 2, 3], ddof=1) / np.sqrt(3)


def test_beyond_is_more_than_two_standard_errors():
    from fricjam.text import beyond

    assert beyond(0.21, 0.1) and not beyond(0.2, 0.1) and not beyond(-0.5, 0.1)
    assert beyond(0.5, 0.2, k=2.4) and not beyond(0.5, 0.25, k=2.4)
    assert not beyond(np.nan, 0.1) and not beyond(0.5, np.nan)
