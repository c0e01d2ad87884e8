"""The laws page (fricjam.studies.laws): the tests of the paper's law, each by its interval, written
first with the inputs that must fail them; the page from a comparison alone."""
from fricjam.pages.laws import page
from fricjam.studies.laws import TESTS, LawComparison, LawStudy, holds

GOOD = dict(slope=(0.2, 0.18, 0.22), intercept=(0.001, -0.002, 0.004), quadratic=(0.0, -0.01, 0.01),
            mu_slope=(0.0, -0.001, 0.001), p_slope=(0.0, -0.001, 0.001), n_packings=100, n_resolved=80,
            pvalue_b0=0.4)


def test_each_test_fails_on_the_input_that_must_fail_it():
    bad = dict(slope=(0.01, -0.01, 0.03), intercept=(-0.02, -0.03, -0.01), quadratic=(-0.2, -0.3, -0.1),
               mu_slope=(0.002, 0.001, 0.003), p_slope=(-0.004, -0.006, -0.002))
    for key, _, _, term in TESTS:
        v = holds({**GOOD, term: bad[term]})
        assert not v[key] and all(v[k] for k in v if k != key), key
    assert all(holds(GOOD).values())


def study(label, law, fit, n=256):
    st = LawStudy(label, law, n, 2, [0.3], [1e-4], fit=fit)
    st.points.append(dict(mu=0.3, p=1e-4, n=2, z=3.5, n_m=0.2, n_m_se=0.01, dz=0.3, dz_se=0.02, w=0.05,
                          w_lo=0.04, w_hi=0.06, limit=0.02, resolved=True))
    return st


def test_the_page_says_which_test_fails_and_when_the_tests_are_weak():
    weak = {**GOOD, "intercept": (-0.02, -0.03, -0.01), "n_resolved": 8, "n_packings": 70}
    text = page(LawComparison([study("Hertz", "hertz_mindlin", GOOD), study("linear", "linear_spring", weak)],
                              {"Hertz": "snakemake -j2", "linear": "snakemake -j2 --config x"}), "fig.png")
    assert "**Hertz** (hertz_mindlin, N = 256, 2 seeds): every test of the paper's law holds." in text
    assert "4 of 5 tests hold; not through the origin (b = -0.0200 [-0.0300, -0.0100])" in text
    assert "Only 8 of 70 packings resolve w*" in text
    assert "| through the origin (b holds 0) | holds | fails |" in text
    assert "`snakemake -j2 --config x`" in text and "![" in text
