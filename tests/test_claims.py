"""fricjam.claims: the ledger's pieces on known inputs (the mu -> 0 limit of an exact power
law, the estimators' per-packing sets, the verdict vocabulary) and a results folder where no
study has run (every claim that needs one says so). The ledger of a real study is built by
the workflow test (tests/test_workflow.py::test_claims_target_builds_the_ledger)."""
import numpy as np
import pytest

from fricjam import claims as C


def test_mu_limit_of_an_exact_power_law():
    mus = np.array([0.001, 0.01, 0.1])
    means = 0.97 - 0.8 * mus**0.4
    samples = [np.full(6, m) for m in means]
    assert C.mu_limit(samples) == pytest.approx(0.97)
    # n_m that does not approach a limit (steps growing as mu -> 0): no estimate
    assert np.isnan(C.mu_limit([np.full(3, v) for v in (0.9, 0.5, 0.4)]))


def test_claim_refuses_an_unknown_verdict():
    with pytest.raises(ValueError, match="verdict"):
        C.Claim(1, "t", "q", "s", "test", verdict="probably")


def test_estimator_sets_extrapolate_where_both_bandwidths_resolve():
    pw = {(1.0, "w"): np.array([0.10, 0.05, 0.30]), (0.5, "w"): np.array([0.11, 0.06, 0.31]),
          (1.0, "flag"): np.array([1, 0, 1.0]), (0.5, "flag"): np.array([1, 1, 1.0]),
          (1.0, "limit"): np.array([0.02, 0.06, 0.02]), (0.5, "limit"): np.array([0.01, 0.01, 0.01]),
          (1.0, "error"): np.array([0.01, 0.01, 0.01]), (0.5, "error"): np.array([0.02, 0.02, 0.02])}
    sets = C.estimator_sets(pw)
    w0, res, lim, err = sets["h -> 0"]
    assert np.allclose(w0, [0.12, 0.07, 0.32])
    assert list(res) == [True, False, True]  # the second is an upper limit at h
    assert np.allclose(err, np.hypot(0.04, 0.01)) and np.allclose(lim, 0.01)
    assert list(sets["h"][1]) == [True, False, True] and list(sets["h/2"][1]) == [True, True, True]


def test_synthetic_bias_flat_onset_removed_by_extrapolation():
    rows = C.synthetic_bias(0.02, np.linspace(0, 3, 61), onsets=(0.1,), n_modes=(100000,))
    flat = [r for r in rows if r[0] == "flat"][0]
    assert flat[4] == pytest.approx(-0.84 * 0.02, abs=0.002) and abs(flat[6]) < 0.001


def test_no_study_run_every_claim_says_so(tmp_path):
    src = C.Sources(str(tmp_path), scans=())
    for claim in C.all_claims(src, n_boot=10):
        assert claim.verdict == "not tested here", claim.number
        assert "`" in claim.lines[0]  # the command that would test it


def test_report_claims_needs_the_dataset(tmp_path):
    from fricjam.report import page

    with pytest.raises(FileNotFoundError, match="dataset.nc"):
        page("claims", str(tmp_path))
