"""fricjam.studies.ledger and its page fricjam.pages.claims: the ledger's pieces on known inputs (the mu -> 0 limit of an exact power
law, the estimators' per-packing sets, the verdict vocabulary) and a results folder where no
study has run (every claim that needs one says so). The ledger of a real study is built by
the workflow test (tests/test_workflow.py::test_claims_target_builds_the_ledger)."""
import numpy as np
import pytest

from fricjam.pages import claims as P
from fricjam.studies import ledger as C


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
        assert "`" in claim.lines[0] or "What it would take" in claim.lines[0]  # how it would be tested


def test_the_page_writes_a_constructed_ledger_and_is_one_call_into_the_numbers(tmp_path, monkeypatch):
    """pages/claims writes whatever Ledger it is given, reading no file: the table row, the
    section with its test, verdict, reason, lines and sources; claims_page is that writer on
    ledger.study."""
    from types import SimpleNamespace

    src = SimpleNamespace(root="nowhere", default=None, approach=None, preparation=None, finite_size={},
                          speed_error=None, scans=[])
    claim = C.Claim(7, "A made-up claim", "words", "Sec. 1", "a test", verdict="fails", reason="why",
                    key="k = 1", lines=["a line"], sources=["`x.nc`"])
    page = P.render_page(C.Ledger(src, [claim]), out="o.md")
    assert "| 7 | A made-up claim | fails | k = 1 |" in page and "`nowhere/dataset.nc` (not run here)" in page
    assert "## 7. A made-up claim" in page and "**Verdict: fails** (why)." in page and "a line" in page
    assert "from `x.nc`." in page and "--out o.md" in page
    monkeypatch.chdir(tmp_path)  # no stored scans here: nothing for the ledger to read
    assert P.claims_page("results", n_boot=10, out="o.md") == P.render_page(C.study("results", n_boot=10), out="o.md")


def test_report_claims_needs_the_dataset(tmp_path):
    from fricjam.pages.report import page

    with pytest.raises(FileNotFoundError, match="dataset.nc"):
        page("claims", str(tmp_path))


# ------------------------------------------------------------------------------ the rules
# For every rule of fricjam.studies.verdicts: an input that must make it fail, one that must make it
# hold, and (where the rule has one) the reading of too little data, as constructed numbers.
from fricjam.studies import verdicts as V  # noqa: E402

NAN = float("nan")
FIT_OK = dict(slope=0.2, slope_low=0.18, slope_high=0.22, **{f"{k}_{e}": v for k in
              ("intercept", "quadratic", "mu_slope", "p_slope") for e, v in (("low", -0.01), ("high", 0.01))})
CASES = {
    "approach": (dict(controls={"base": True}, gentlest="base",
                      dz0={0.01: {256: (0.0, 0.03), 1000: (0.0, 0.02)}, 0.3: {256: (0.0, 0.04), 1000: (0.0, 0.01)}}),
                 dict(controls={"base": True}, gentlest="base",
                      dz0={0.01: {256: (0.05, 0.08), 1000: (0.04, 0.07)}, 0.3: {256: (0.0, 0.04)}}),
                 dict(controls={}, gentlest=None, dz0={})),
    "pressure": (dict(z_rise=[(0.4, 0.02), (0.5, 0.02)], modes={0.001: [False, True, True], 0.3: [False, False]}),
                 dict(z_rise=[(0.4, 0.02), (0.5, 0.02)], modes={0.001: [False, False], 0.3: [False]}),
                 dict(z_rise=[(0.4, 0.02)], modes={})),
    "damping": (dict(slopes=[(0.5, 0.1), (0.1, 0.2)]), dict(slopes=[(-0.5, 0.1), (0.1, 0.2)]), dict(slopes=[])),
    "limits": (dict(n0_interval=(0.93, 1.02), alpha_interval=(0.2, 0.3)),
               dict(n0_interval=(0.6, 0.8), alpha_interval=(0.2, 0.3)),
               dict(n0_interval=(NAN, NAN), alpha_interval=(NAN, NAN))),
    "plateau": (dict(slip_s=[0.0, 0.1], s_fall=[(0.5, 0.1), (0.6, 0.1)], gap=(1.0, 0.1)),
                dict(slip_s=[0.0, 0.9], s_fall=[(0.5, 0.1), (0.6, 0.1)], gap=(1.0, 0.1)),
                dict(slip_s=[NAN], s_fall=[], gap=(NAN, NAN))),
    "mu_zero": (dict(slip_step=(0.05, 0.01), elastic_gap=(0.1, 0.01)),
                dict(slip_step=(0.0, 0.01), elastic_gap=(0.1, 0.01)),
                dict(slip_step=(NAN, NAN), elastic_gap=(NAN, NAN))),
    "kt_zero": (dict(counts_ok=True, gap=(0.1, 0.01)), dict(counts_ok=False, gap=(0.0, 0.01)),
                dict(counts_ok=None, gap=(NAN, NAN))),
    "law": (dict(primary=FIT_OK, others=[FIT_OK], populations=[(0.21, 0.004, 0.20, 0.0)]),
            dict(primary={**FIT_OK, "mu_slope_low": 0.0001, "mu_slope_high": 0.0009}, others=[FIT_OK], populations=[]),
            dict(primary=None, others=[], populations=[])),
    "sliding": (dict(per_mu=[(0.5, 0.05, 0.9, 0.05)]), dict(per_mu=[(0.0, 0.05, 0.0, 0.05)]), dict(per_mu=[])),
    "floppy": (dict(rows=[(-0.1, 100, 12, 0), (0.1, 100, 2, 0)]), dict(rows=[(-0.1, 100, 5, 0), (0.1, 100, 2, 0)]),
               dict(rows=[])),
    "coupling": (dict(share=(0.44, 0.03)), dict(share=(0.97, 0.01)), dict(share=(NAN, NAN))),
    "debye": (dict(intervals=[(0.8, 1.2)]), dict(intervals=[(-0.2, 0.3)]), dict(intervals=[])),
    "w_star_p": (dict(slopes=[(0.1, 0.01), (0.2, 0.02)]), dict(slopes=[(-0.1, 0.01)]), dict(slopes=[(NAN, NAN)])),
    "half_mobilized": (dict(interval=(0.47, 0.52)), dict(interval=(0.2, 0.3)), dict(interval=(NAN, NAN))),
    "left_of_line": (dict(dz=[0.05, 0.1]), dict(dz=[0.05, -0.02]), dict(dz=[])),
    "normal": (dict(per_mu=[(0.01, 0.005)]), dict(per_mu=[(0.9, 0.05)]), dict(per_mu=[])),
    "scaling": (dict(pairs=[(0.1, 0.01, 0.02, 0.005)]), dict(pairs=[(0.1, 0.01, 0.02, 0.005), (-0.2, 0.01, 0.3, 0.01)]),
                dict(pairs=[])),
}


# claim 1 without its controls (the gentleness ladder not run) is measured but not decided
LITTLE = {"approach": "not decided"}


@pytest.mark.parametrize("name", sorted(CASES))
def test_rule_holds_fails_and_reads_too_little_data_as_not_tested(name):
    rule = getattr(V, f"rule_{name}")
    holds, fails, little = CASES[name]
    assert rule(**holds)[0] == "holds", rule(**holds)
    assert rule(**fails)[0] == "fails", rule(**fails)
    assert rule(**little)[0] == LITTLE.get(name, "not tested here"), rule(**little)
    assert name in V.RULES and all(isinstance(r, str) and r for r in rule(**holds))


def test_every_rule_is_tested_and_stated():
    assert set(CASES) == {n[len("rule_"):] for n in dir(V) if n.startswith("rule_")} == set(V.RULES)


def test_one_outlier_among_six_is_one_mode_and_two_groups_are_two():
    assert V.two_modes([0.0, 0.0, 0.0, 0.0, 0.0, 0.03], 1 / 900)[0] is False
    assert V.two_modes([0.0, 0.0, 0.002, 1.0, 1.02, 1.04], 1 / 900) == (True, 3, 3)
    assert V.two_modes([0.0, 0.1, 0.2, 0.3, 0.4, 0.5], 1 / 900)[0] is False  # evenly spread: no gap wider than a mode


def test_an_equivalence_verdict_does_not_flip_to_fails_as_the_se_shrinks():
    """n0 = 0.95 with ever smaller SE: holds, never fails (a margin, not 'within 2 SE')."""
    for se in (0.02, 0.005, 0.0001):
        assert V.rule_limits((0.95 - 1.96 * se, 0.95 + 1.96 * se), (0.2, 0.3))[0] == "holds"


def test_claim_17_does_not_flip_to_fails_as_the_se_shrinks():
    """A pair moved apart by 0.006 of the modes (inside the margin): never "fails", however
    small its SE (the flip that 30 seeds gave under the rule without a margin)."""
    for se in (0.01, 0.001, 1e-5):
        assert V.rule_scaling([(0.1, 0.01, 0.02, 0.005), (-0.006, se, 0.03, se)])[0] == "holds with a caveat"


def _flat_counts(g, onset, top, n_dof, stretch=1.0):
    """Integrated counts of a flat D over (onset, top) holding 80 % of n_dof modes, read at w * stretch."""
    return 0.8 * n_dof * np.clip((g * stretch - onset) / (top - onset), 0, 1)


@pytest.mark.parametrize("softened,verdict", [(False, "fails"), (True, "holds")])
def test_claim_17_measure_on_spectra_with_and_without_the_hertz_softening(softened, verdict):
    """Two cells a factor 17 apart in p, 3 seeds each. Softened: b's spectrum in w is a's, so
    D_w = 0 < D_omega; not softened: b's spectrum in omega is a's (w_b = w_a / ratio), so the
    rescaling moves it away and the rule fails."""
    g, ratio = np.linspace(0, 3, 161), 17 ** (1 / 6)
    a = dict(seeds=[0, 1, 2], w_grid=g, n_prime=np.full(3, 900.0), counts=np.array([_flat_counts(g, 0.2, 2.5, 2700)] * 3))
    b = dict(a, counts=np.array([_flat_counts(g, 0.2, 2.5, 2700, 1.0 if softened else ratio)] * 3))
    q = C.scaling_pair(a, b, ratio, n_boot=20)
    assert (q["w"] < 0.01) == softened and (q["omega"] < 0.01) != softened  # 0.01: interpolation at the kinks
    assert V.rule_scaling([(q["d"], q["d_se"], q["w"], q["w_se"])])[0] == verdict, q


def _law_inputs(rng, shuffle: bool):
    """A per-packing table as fricjam.studies.ledger.packing_w_stars gives it: w* = 0.2 dz exactly (plus
    a counting error), every packing resolved at h and h/2; dz shuffled across packings if asked."""
    n = 60
    mu = np.repeat([0.001, 0.01, 0.1, 0.3, 1.0, 1000.0], n // 6)
    p = np.tile([1e-5, 1e-4, 1e-3], n // 3)
    dz = rng.uniform(0.2, 1.2, n)
    X = np.column_stack([np.ones(n), dz, np.log10(mu), np.log10(p)])
    noise = rng.normal(0, 0.004, n)
    noise -= X @ np.linalg.lstsq(X, noise, rcond=None)[0]  # no trend in dz, log mu or log p: an exact law
    w = 0.2 * dz + noise
    pw = {"dz": rng.permutation(dz) if shuffle else dz, "sigma_dz": np.full(n, 0.005), "mu": mu, "p": p}
    for f in C.H_FACTORS:
        pw[(f, "w")] = w + rng.normal(0, 0.001, n)
        pw[(f, "limit")], pw[(f, "error")], pw[(f, "flag")] = np.full(n, 0.02), np.full(n, 0.004), np.ones(n)
    return pw


@pytest.mark.slow
@pytest.mark.parametrize("shuffle,verdict", [(False, "holds"), (True, "fails")])
def test_claim_8_rule_on_a_law_and_on_its_dz_shuffled(shuffle, verdict):
    """The claim's own fits (fricjam.studies.ledger.estimator_fits) on a table where w* = a dz holds, and
    on the same table with dz shuffled across packings (no law): holds, then fails. The law's
    scatter is made free of trends in log mu and log p: the rule tests four 95 % intervals on
    the primary estimator, so a noisy exact law would fail it by chance in about 1 - 0.95^4 =
    19 % of draws."""
    fits = C.estimator_fits(_law_inputs(np.random.default_rng(3), shuffle), n_boot=20)
    primary = next(r for r in fits if r["estimator"] == "h" and r["censored"] and r["weighted"])
    got = V.rule_law(primary, [r for r in fits if r is not primary], [])
    assert got[0] in ((verdict,) if verdict == "fails" else ("holds", "holds with a caveat")), got


def test_doctored_networks_obey_maxwell_below_the_line(packings):
    """fricjam.studies.counting on a small packing: every doctored matrix at dz < 0 has at least -N' dz
    zero and negative modes (Maxwell's count cannot fail there)."""
    from fricjam.spectrum.classify import classify
    from fricjam.store.contactset import from_packing
    from fricjam.studies.counting import doctored_rows

    pk = packings(n=48, mu=0.3, p=1e-4)
    cs = from_packing(pk)
    c = classify(cs, pk.n, 0.3, 1e-6, eps_f=1e-5)
    rows = doctored_rows(cs.subset(c["carries_force"]), pk.radius, c["rattler"], 2 / 3, c["n_nonrattlers"], c["dz"],
                         targets=(0.1, -0.1, -0.3))
    left = [r for r in rows if r[0] < 0]
    assert left and all(r[2] >= -r[1] * r[0] - 0.5 for r in left)


def test_readme_ledger_is_the_page_ledger():
    """README's ledger is written by `python -m fricjam report claims --readme README.md` from the
    page's: the two tables are the same lines."""
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    readme = (root / "README.md").read_text()
    block = readme.split(P.LEDGER_BEGIN, 1)[1].split(P.LEDGER_END, 1)[0].strip().splitlines()
    assert block == P.ledger_of_page((root / "docs" / "results" / "claims.md").read_text())
    assert P.with_ledger(readme, block) == readme


CAVEATS = {
    "approach": dict(controls={"base": True}, gentlest="base", dz0={0.1: {256: (0.0, 0.04)}}),  # N = 1000 not run
    "pressure": dict(z_rise=[(0.4, 0.02)], modes={0.001: [True, False]}),
    "damping": dict(slopes=[(0.5, 0.1), (-0.5, 0.1)]),
    "limits": dict(n0_interval=(0.85, 1.0), alpha_interval=(0.2, 0.3)),
    "plateau": dict(slip_s=[0.0], s_fall=[(0.0, 0.1)], gap=(1.0, 0.1)),
    "mu_zero": dict(slip_step=(0.05, 0.01), elastic_gap=(0.0, 0.01)),
    "kt_zero": dict(counts_ok=True, gap=(0.0, 0.01)),
    "law": dict(primary=FIT_OK, others=[{**FIT_OK, "intercept_low": 0.01, "intercept_high": 0.02}], populations=[]),
    "sliding": dict(per_mu=[(0.5, 0.05, 0.9, 0.05), (0.0, 0.05, 0.0, 0.05)]),
    "floppy": dict(rows=[(-0.1, 100, 12, 0)]),
    "coupling": dict(share=(0.12, 0.02)),
    "debye": dict(intervals=[(0.3, 1.2)]),
    "w_star_p": dict(slopes=[(0.1, 0.01), (0.01, 0.02)]),
    "half_mobilized": dict(interval=(0.42, 0.5)),
    "normal": dict(per_mu=[(0.2, 0.01)]),
    "scaling": dict(pairs=[(0.1, 0.01, 0.02, 0.005), (0.1, 0.01, 0.08, 0.005)]),
}


@pytest.mark.parametrize("name", sorted(CAVEATS))
def test_rule_can_hold_with_a_caveat(name):
    assert getattr(V, f"rule_{name}")(**CAVEATS[name])[0] == "holds with a caveat"


def test_left_of_line_has_no_caveat_and_the_law_fails_on_populations_that_follow_z():
    """left_of_line is a bound: it holds or fails. The law fails where two populations' w*
    differ as z alone says (here: not at all) and not as the law says."""
    assert set(CAVEATS) | {"left_of_line"} == set(CASES)
    assert V.rule_law(FIT_OK, [FIT_OK], [(0.0, 0.004, 0.20, 0.0)])[0] == "fails"


def test_the_page_lists_the_verdicts_that_changed():
    head = "# x\n\n## The ledger\n\n| # | claim | verdict | key number |\n|---|---|---|---|\n"
    old = head + "| 1 | A | holds | 1 |\n| 2 | B | holds | 2 |\n\nText.\n\n## 1. A\n"
    new = head + "| 1 | A | holds | 1 |\n| 2 | B | fails | 2 |\n| 3 | C | holds | 3 |\n\nText.\n\n## 1. A\n"
    out = P.with_changes(new, old, "before")
    assert "- 2. B: holds -> **fails**" in out and "3. C (holds)" in out and "A: holds" not in out
    assert out.index("Verdicts changed") < out.index("## 1. A") and P.with_changes(new, None, "x") == new


def test_the_page_beside_another_lists_each_verdict_that_differs_with_both_numbers():
    head = "# x\n\n## The ledger\n\n| # | claim | verdict | key number |\n|---|---|---|---|\n"
    small = head + "| 1 | A | holds | 1.0 |\n| 2 | B | holds | 2.0 |\n\nText.\n\n## 1. A\n"
    large = head + "| 1 | A | holds | 1.1 |\n| 2 | B | fails | 2.5 |\n\nText.\n\n## 1. A\n"
    out = P.with_comparison(large, small, "`small.md`")
    assert "- 2. B: **fails** here (2.5); holds there (2.0)" in out and "- 1. A" not in out
    assert "1 of 2 claims have the same verdict" in out and out.index("beside `small.md`") < out.index("## 1. A")
    assert "no verdict differs" in P.with_comparison(small, small, "itself")
    with pytest.raises(ValueError, match="small.md has no"):
        P.with_comparison(large, "# no ledger\n", "small.md")


def test_a_verdict_as_n_grows_fails_to_hold_where_the_largest_n_differs():
    """Written first: a number that moves by 2 SE at the largest N turns "holds" into "holds with a
    caveat" (open as N grows); one that stays leaves it; "fails" and "not tested" stand; no study, no change."""
    moved, still = [("dz", 0.09, 0.013)], [("dz", 0.01, 0.013)]
    assert V.as_n_grows("holds", "r", moved)[0] == "holds with a caveat"
    assert "open as N grows" in V.as_n_grows("holds", "r", moved)[1]
    assert V.as_n_grows("holds", "r", still) == ("holds", "r")
    assert V.as_n_grows("fails", "r", moved) == ("fails", "r")
    assert V.as_n_grows("not tested here", "r", moved)[0] == "not tested here"
    assert V.as_n_grows("holds", "r", []) == ("holds", "r")


def _fs_dataset(n, dz, seeds=8, rng=None):
    """A finite-size study dataset at N: mu 0.001, 0.3, 1000 and p 1e-5, 1e-4, per-seed z, n_m and
    dz around the given dz (n_m 0.9, 0.2, 0; z = 3 + n_m + dz), spread 0.01."""
    import json

    import xarray as xr

    rng = rng or np.random.default_rng(0)
    sh = (3, 2, seeds)
    nm = np.array([0.9, 0.2, 0.0])[:, None, None] + np.zeros(sh)
    d = dz + 0.01 * rng.standard_normal(sh)
    v = dict(n_m=nm, dz=d, z=3 + nm + d, converged=np.ones(sh, int))
    return xr.Dataset({k: (("mu", "p", "seed"), a) for k, a in v.items()},
                      coords=dict(mu=[0.001, 0.3, 1000.0], p=[1e-5, 1e-4], seed=np.arange(seeds)),
                      attrs=dict(config=json.dumps(dict(N=n))))


@pytest.mark.parametrize("dz_big,verdict", [(0.30, "holds with a caveat"), (0.20, "holds")])
def test_claim_1_reads_the_finite_size_study_beside_n_1000(dz_big, verdict):
    class Src:
        root = "results"
        finite_size = {1000: _fs_dataset(1000, 0.20), 16000: _fs_dataset(16000, dz_big, rng=np.random.default_rng(1))}

    c = C.Claim(1, "t", "q", "s", "test")
    c.verdict, c.reason, c.key, c.lines, c.sources = "holds", "r", "k", [], []
    C._as_n_grows(c, Src(), C._approach_numbers)
    assert c.verdict == verdict and "| number | larger N | N = 1000 | at the larger N | difference |" in c.lines
    assert "| dz, mu = 0.001, p = 1e-05 | 16000 |" in "\n".join(c.lines) and "N = 16000 beside 1000" in c.key


def test_as_n_grows_reads_the_smallest_pressure_at_the_largest_n_that_has_it():
    """p = 1.41e-6 up to N = 4000 only, a point beyond the grid at N = 16000: the comparison at
    1e-5 is N = 16000's; at 1.41e-6 it is N = 4000's and the beyond point's (its one mu only).
    Written first, the input that must move the verdict only through the N = 4000 row."""
    import json

    def grid(n, dz, ps, rng):
        ds = _fs_dataset(n, dz, rng=rng).isel(p=slice(0, len(ps))).assign_coords(p=ps)
        return ds

    rng = np.random.default_rng(3)
    low = [1.41e-6, 1e-5]

    class Src:
        root = "results"
        finite_size = {1000: grid(1000, 0.20, low, rng), 4000: grid(4000, 0.30, low, rng),
                       16000: grid(16000, 0.20, [1e-5], rng)}
        fs_beyond = [grid(16000, 0.20, [1.41e-6], rng).sel(mu=[1000.0]).assign_attrs(config=json.dumps(dict(N=16000)))]

    c = C.Claim(1, "t", "q", "s", "test")
    c.verdict, c.reason, c.key, c.lines, c.sources = "holds", "r", "k", [], []
    C._as_n_grows(c, Src(), C._approach_numbers)
    text = "\n".join(c.lines)
    assert "| dz, mu = 0.3, p = 1e-05 | 16000 |" in text and "| dz, mu = 0.3, p = 1.41e-06 | 4000 |" in text
    assert "| dz, mu = 1000, p = 1.41e-06 | 16000 |" in text and "| dz, mu = 0.3, p = 1.41e-06 | 16000 |" not in text
    assert c.verdict == "holds with a caveat" and "(N = 4000)" in c.reason and "(N = 16000)" not in c.reason
    assert "N = 4000 and 16000 beside 1000" in c.key and any("beyond" in s for s in c.sources)
    c2 = C.Claim(2, "t", "q", "s", "test")
    c2.verdict, c2.reason, c2.key, c2.lines, c2.sources = "holds", "r", "k", [], []
    C._as_n_grows(c2, Src(), C._pressure_numbers)  # reads no beyond-grid row: not its source
    assert not any("beyond" in s for s in c2.sources)


def test_claim_1_fails_only_where_its_controls_pass():
    """Claim 1 (issue #50), in this order: the input that must fail (the gentlest rung's controls
    pass, dz0's interval above 0 at N = 256 and at N = 1000), then the one that must hold, then
    "not decided": a control fails (an exact limit the fit calls > 0), one N only, or the
    finite-size study's dz0 reaching 0 where the ladder's does not."""
    above = {0.1: {256: (0.05, 0.09), 1000: (0.04, 0.07)}}
    assert V.rule_approach({"base": True, "gamma_g=0.5": True}, "gamma_g=0.5", above)[0] == "fails"
    at_zero = {0.1: {256: (0.0, 0.03), 1000: (0.0, 0.02)}}
    assert V.rule_approach({"base": True}, "base", at_zero)[0] == "holds"
    verdict, reason = V.rule_approach({"base": True}, "base", {0.1: {256: (0.0, 0.2)}})
    assert verdict == "not decided" and "too wide" in reason  # [0, 0.2] tells 0 from 0.13 no better than a coin
    verdict, reason = V.rule_approach({"base": False, "gamma_g=0.5": False}, None, above)
    assert verdict == "not decided" and "2 of 2 rungs" in reason
    assert V.rule_approach({"base": True}, "base", {0.1: {256: (0.05, 0.09)}})[0] == "not decided"
    assert V.rule_approach({"base": True}, "base", above, {0.1: [(0.0, 0.05), (0.02, 0.06)]})[0] == "not decided"
    assert V.rule_approach({"base": True}, "base", above, {0.1: [(0.01, 0.05)]})[0] == "fails"


def test_one_claim_recomputed_alone_replaces_its_section_and_row_only():
    """`fricjam claim N` (pages.claims.with_claim): the page with claim 2 replaced is the page
    rendered with the new claim 2 (plus the note that says so); the other sections and rows stay."""
    from types import SimpleNamespace

    src = SimpleNamespace(root="nowhere", default=None, approach=None, preparation=None, finite_size={},
                          speed_error=None, scans=[])
    made = [C.Claim(k, f"claim {k}", "words", "Sec. 1", "a test", verdict="holds", reason="why", key=f"k = {k}",
                    lines=[f"line {k}"], sources=["`x.nc`"]) for k in (1, 2, 3)]
    page = P.render_page(C.Ledger(src, made), out="o.md")
    new = C.Claim(2, "claim 2", "words", "Sec. 1", "a test", verdict="not decided", reason="no control",
                  key="k = 2'", lines=["line 2'"], sources=["`y.nc`"])
    got = P.with_claim(page, new, "recomputed alone")
    want = P.render_page(C.Ledger(src, [made[0], new, made[2]]), out="o.md")
    assert got == want.replace("**Verdict: not decided** (no control).\n", "**Verdict: not decided** (no control).\n\n"
                               "recomputed alone\n")
    assert P.with_claim(got, made[1], "") .count("## 3. claim 3") == 1
    with pytest.raises(ValueError, match="no section '## 4. '"):
        P.with_claim(page, C.Claim(4, "x", "q", "s", "t"), "")
