"""fricjam.spectrum.measures on cases whose answer is known: a flat and a Debye DOS, identical and
disjoint spectra, pure rolling and pure spins, Maxwell's count on a real packing, and the w*
estimator's bias on spectra with a known onset."""
from types import SimpleNamespace

import numpy as np
import pytest
from scipy.stats import norm

from fricjam.spectrum import measures as M
from fricjam.spectrum.classify import classify
from fricjam.store.contactset import build_contact_set
from fricjam.spectrum.dos import count_grid, omega_star_counts
from fricjam.spectrum.dynmat import dynamical_matrix
from fricjam.spectrum.eigen import spectrum

EDGES = np.linspace(0.0, 3.0, 61)
H = 0.02
GRID = count_grid(EDGES, H)


def test_dos_slope_zero_on_a_plateau_one_for_debye():
    assert M.dos_slope(GRID, M.synthetic_counts(GRID, 0.0, "flat", 100000)) == pytest.approx(0, abs=0.01)
    # D ~ w (2D Debye): the "linear" DOS from w0 = 0
    assert M.dos_slope(GRID, M.synthetic_counts(GRID, 0.0, "linear", 100000)) == pytest.approx(1, abs=0.02)
    # an empty bin in the window: undefined, not a number made up
    assert np.isnan(M.dos_slope(GRID, M.synthetic_counts(GRID, 0.3, "flat")))


def test_total_variation_limits():
    a = M.synthetic_counts(GRID, 0.0, "flat", 3000, w_max=1.0)
    b = M.synthetic_counts(GRID, 2.0, "flat", 3000, w_max=3.0)
    assert M.total_variation(GRID, a, a, EDGES) == 0.0
    assert M.total_variation(GRID, a, b, EDGES) == pytest.approx(1.0)
    c = M.synthetic_counts(GRID, 0.0, "linear", 3000)
    assert M.total_variation(GRID, a, c, EDGES) == pytest.approx(M.total_variation(GRID, c, a, EDGES))
    assert 0 < M.total_variation(GRID, a, c, EDGES) < 1


def test_count_at_adds_the_zero_modes():
    c = M.synthetic_counts(GRID, 0.0, "flat", 3000)  # 1000 modes per unit w
    assert M.count_at(GRID, c, 0.2, n_zero=7) == pytest.approx(200 + 7, abs=1)


def test_seed_bootstrap():
    per = np.ones((5, 4))
    v, se = M.seed_bootstrap(lambda x: x.sum(), [per])
    assert v == 20 and se == 0
    rng = np.random.default_rng(0)
    per = rng.normal(size=(40, 1))
    v, se = M.seed_bootstrap(lambda x: x[0] / 40, [per], n_boot=400)
    assert se == pytest.approx(per.std(ddof=1) / np.sqrt(40), rel=0.2)  # the SE of a mean
    assert np.isnan(M.seed_bootstrap(lambda x: x.sum(), [per[:1]])[1])


def test_contact_sliding_rolling_and_uniform():
    mob = np.array([True, False, False, True])
    r = M.contact_sliding(np.array([1.0, 0.0, 0.0, -2.0]), mob)  # slip only at mobilized contacts
    assert r["share"] == 1 and r["rms_ratio"] == 0 and r["mobilized_share"] == 0.5
    r = M.contact_sliding(np.ones(4), mob)  # slip that does not care about mobilization
    assert r["share"] == pytest.approx(r["mobilized_share"]) and r["rms_ratio"] == pytest.approx(1)
    assert np.isnan(M.contact_sliding(np.zeros(4), mob)["share"])


def _two_discs(R_i=0.5, R_j=0.4):
    """Discs 0 and 1 touching along +x (n = (1, 0), t = (0, 1)), both non-rattlers."""
    R = np.array([R_i, R_j])
    x, y = np.array([0.0, R_i + R_j - 0.01]), np.zeros(2)
    cs = build_contact_set(x, y, R, 10.0, [0], [1], [0.0], 0.3, f_n=[1e-3])
    return cs, R, SimpleNamespace(dof_particle=np.repeat([0, 1], 3), dof_mass=np.ones(6))


def test_mode_contact_motion_known_answers():
    """Paper eq. 2 on two discs: j moving along t slips by 1, j moving along n opens by 1, a
    spin of i slips its contact point by -R_i, a rigid translation moves nothing, a rigid
    rotation slips by -delta (nothing at touching); a contact with a rattler is refused."""
    cs, R, modes = _two_discs()
    u = np.zeros((6, 5))
    u[4, 0] = 1.0  # y_j: along t
    u[3, 1] = 1.0  # x_j: along n
    u[2, 2] = 1.0  # th_i
    u[[0, 3], 3] = 1.0  # rigid translation along x
    u[[2, 5], 4], u[4, 4] = 1.0, cs.r[0]  # rigid rotation about disc 0's centre
    modes.vectors = u
    dn, dt = M.mode_contact_motion(cs, R, modes)
    assert dn.shape == dt.shape == (1, 5)
    assert np.allclose(dt[0], [1.0, 0.0, -R[0], 0.0, cs.r[0] - R[0] - R[1]])
    assert np.allclose(dn[0], [0.0, 1.0, 0.0, 0.0, 0.0])
    assert dt[0, 4] == pytest.approx(-cs.delta[0])
    lone = SimpleNamespace(dof_particle=np.repeat([0], 3), dof_mass=np.ones(3), vectors=np.ones((3, 1)))
    with pytest.raises(ValueError, match="rattler"):  # disc 1 has no dofs
        M.mode_contact_motion(cs, R, lone)


def test_mode_contact_motion_is_the_figures_slip(packings, rng):
    """The ledger's slip (through the dynamical matrix's constraint vectors) is the slip fig4
    draws (fricjam.pages.figures.contact_slip), mode by mode, on a real packing."""
    from fricjam.pages.figures import _mode_displacement, contact_slip
    from fricjam.store.contactset import separations

    pk = packings(n=48, mu=0.3, p=1e-4, seed=1)
    cs = build_contact_set(pk.x, pk.y, pk.radius, pk.box_length, pk.contact_i, pk.contact_j,
                           pk.f_t, 0.3, kappa=2 / 3, f_n=pk.f_n)
    c = classify(cs, pk.x.size, 0.3)
    keep = ~c["rattler"]
    back = cs.subset(keep[cs.i] & keep[cs.j])
    n_dof = 3 * int(keep.sum())
    modes = SimpleNamespace(vectors=rng.normal(size=(n_dof, 4)), dof_mass=rng.uniform(0.5, 2, n_dof),
                            dof_particle=np.repeat(np.flatnonzero(keep), 3))
    dn, dt = M.mode_contact_motion(back, pk.radius, modes)
    dx, dy, r = separations(pk.x, pk.y, back.i, back.j, pk.box_length)
    for k in range(4):
        u = _mode_displacement(modes, k, pk.x.size)
        assert np.allclose(dt[:, k], contact_slip(u, pk.radius, back.i, back.j, dx / r, dy / r), atol=1e-12)
        du = u[back.j, :2] - u[back.i, :2]
        assert np.allclose(dn[:, k], du[:, 0] * dx / r + du[:, 1] * dy / r, atol=1e-12)


def test_rotational_share():
    v = np.zeros((9, 3))
    v[2::3, 0] = 1.0  # spins only
    v[0::3, 1] = 1.0  # x translations only
    v[:, 2] = 1.0  # one third of the norm in spins
    assert np.allclose(M.rotational_share(v), [1.0, 0.0, 1 / 3])


def test_floppy_bound_on_a_packing(packings):
    """The counted zero (and pre-stress negative) modes of real packings are at least
    Maxwell's bound, for the slip and the frictionless treatments."""
    for mu in (0.001, 1000.0):
        pk = packings(n=48, mu=mu, p=1e-4, seed=1)
        cs = build_contact_set(pk.x, pk.y, pk.radius, pk.box_length, pk.contact_i, pk.contact_j,
                               pk.f_t, mu, kappa=2 / 3, f_n=pk.f_n)
        c = classify(cs, pk.x.size, mu)
        n_prime = int(c["n_nonrattlers"])
        for t in ("slip", "frictionless"):
            D = dynamical_matrix(cs, pk.radius, c["rattler"], t, 2 / 3)[0]
            s = spectrum(D)
            assert s["n_zero"] + s["n_negative"] >= M.floppy_bound(t, n_prime, c["z"], c["n_m"]) - 1e-9
        # frictionless: every spin is free, and the bound counts them
        assert M.floppy_bound("frictionless", n_prime, c["z"]) == pytest.approx(3 * n_prime - c["z"] * n_prime / 2)
    assert M.floppy_bound("slip", 100, 3.5, 0.5) == 0.0  # on the line: no excess constraints
    with pytest.raises(ValueError, match="treatment"):
        M.floppy_bound("elastic", 10, 4.0)


@pytest.mark.parametrize("w0", [0.05, 0.1, 0.3])
def test_w_star_bias_of_a_sharp_onset_and_its_extrapolation(w0):
    """A DOS zero below w0 and flat above: the smoothed estimator finds w0 + Phi^-1(0.2) h
    (its bias, linear in h); 2 w*(h/2) - w*(h) removes it."""
    c = M.synthetic_counts(GRID, w0, "flat", 100000)
    a, b = omega_star_counts(GRID, c, H), omega_star_counts(GRID, c, H / 2)
    assert a - w0 == pytest.approx(norm.ppf(0.2) * H, abs=0.05 * H)
    assert b - w0 == pytest.approx(norm.ppf(0.2) * H / 2, abs=0.05 * H)
    assert abs(M.extrapolated_w_star(a, b) - w0) < 0.05 * H
    assert M.true_w_star(w0, "flat") == w0
    assert M.true_w_star(w0, "linear") == pytest.approx(w0 + 0.2 * (1 - w0))


def test_synthetic_counts_refuses_unknown_shape():
    with pytest.raises(ValueError, match="shape"):
        M.synthetic_counts(GRID, 0.1, "cubic")
