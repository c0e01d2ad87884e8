"""Dynamical matrix: finite-difference Hessian of eq. (2), symmetry, zero modes, the
Maxwell-Calladine counting of the paper, the soft -> frictionless limit."""
import numpy as np
import pytest
import scipy.linalg

from fricjam.spectrum.classify import classify
from fricjam.store.contactset import build_contact_set
from fricjam.spectrum.dynmat import TREATMENTS, dynamical_matrix, hessian, tangential_stiffness
from fricjam.spectrum.eigen import spectrum

KAPPA = 2.0 / 3.0


def contact_set(pk, mu, eps_m=1e-6):
    return build_contact_set(pk.x, pk.y, pk.radius, pk.box_length, pk.contact_i, pk.contact_j,
                             pk.f_t, mu, kappa=KAPPA, eps_m=eps_m, f_n=pk.f_n)


def effective_potential(q, cs, R, dof, k_t):
    """V of paper eq. (2) written out independently in plain NumPy. q: (3N',) dofs."""
    u = q.reshape(-1, 3)
    a, b = dof[cs.i], dof[cs.j]
    du = u[b, :2] - u[a, :2]
    n = cs.n
    t = np.column_stack([-n[:, 1], n[:, 0]])
    dn = np.sum(du * n, 1)
    dtt = np.sum(du * t, 1)
    slide = dtt - (R[cs.i] * u[a, 2] + R[cs.j] * u[b, 2])
    return 0.5 * np.sum(cs.k_n * dn**2 - cs.f_n / cs.r * dtt**2 + k_t * slide**2)


@pytest.fixture(scope="module")
def mixed(packings_module):
    return packings_module


@pytest.fixture(scope="module")
def packings_module():
    from fricjam.packer.pack import prepare
    from fricjam.params import SCALED_DAMPING, ContactParams, ProtocolParams

    out = {}
    for mu in (0.3, 0.001):
        # the scaled damping (fricjam.params.SCALED_DAMPING): at p = 1e-3 the default's weak
        # drag leaves no contact mobilized, and this test needs both kinds
        out[mu] = prepare(24, 4, ContactParams(mu=mu), 1e-3, ProtocolParams(**SCALED_DAMPING),
                          progress=None)
    return out


@pytest.mark.parametrize("treatment", TREATMENTS)
def test_hessian_equals_finite_difference_of_V(packings_module, treatment):
    mu = 0.001
    pk = packings_module[mu]
    cs = contact_set(pk, mu)
    c = classify(cs, pk.x.size, mu)
    assert 0 < c["fully_mobilized"][c["backbone"]].sum() < c["backbone"].sum()  # mixed contacts
    back = cs.subset(c["backbone"])
    dof = np.full(pk.x.size, -1)
    dof[~c["rattler"]] = np.arange((~c["rattler"]).sum())
    k_t = tangential_stiffness(back, treatment, KAPPA, 0.04)
    H = hessian(back, pk.radius, dof, k_t).toarray()
    n = H.shape[0]
    h = 1e-3
    E = np.eye(n) * h
    V = lambda q: effective_potential(q, back, pk.radius, dof, k_t)
    Hfd = np.empty((n, n))
    for a in range(n):
        for b in range(a, n):
            Hfd[a, b] = Hfd[b, a] = (V(E[a] + E[b]) - V(E[a] - E[b]) - V(E[b] - E[a])
                                     + V(-E[a] - E[b])) / (4 * h * h)
    np.testing.assert_allclose(H, Hfd, rtol=0, atol=1e-6 * np.abs(H).max())
    np.testing.assert_array_equal(H, H.T)


def masses_and_D(pk, mu, treatment, s=0.04):
    cs = contact_set(pk, mu)
    c = classify(cs, pk.x.size, mu)
    D, mass, dofp, _ = dynamical_matrix(cs, pk.radius, c["rattler"], treatment, KAPPA, s)
    return D, mass, c


@pytest.mark.parametrize("mu", [0.3, 0.001])
def test_zero_modes(packings_module, mu):
    pk = packings_module[mu]
    for treatment in ("slip", "elastic"):
        D, mass, c = masses_and_D(pk, mu, treatment)
        A = D.toarray()
        np.testing.assert_array_equal(A, A.T)
        s = spectrum(D)
        # the 2 uniform translations are exact zero modes
        for e in (np.array([1.0, 0, 0]), np.array([0, 1.0, 0])):
            v = np.sqrt(mass) * np.tile(e, mass.size // 3)
            assert np.abs(A @ v).max() <= 1e-12 * np.abs(A).max() * np.abs(v).max()
        floppy = counting(pk, mu, treatment)["floppy"]
        assert floppy == 2, "these packings have no mechanism beyond the translations"
        assert s["n_zero"] == 2 and s["n_negative"] == 0
    # frictionless: N' exact pure-rotation zero modes (the theta rows of D vanish) ...
    D, mass, c = masses_and_D(pk, mu, "frictionless")
    A = D.toarray()
    rot = np.arange(2, A.shape[0], 3)
    assert np.all(A[rot] == 0)
    s = spectrum(D)
    np_ = c["n_nonrattlers"]
    # ... plus the translational floppy modes of the bare contact network (by rank); the
    # pre-stress term can only push floppy modes below zero, never above
    trans_floppy = counting(pk, mu, "frictionless")["floppy"] - np_
    assert s["n_zero"] >= np_ + 2
    assert s["n_zero"] + s["n_negative"] >= np_ + trans_floppy
    trans = np.setdiff1d(np.arange(A.shape[0]), rot)
    lam_t = scipy.linalg.eigvalsh(A[np.ix_(trans, trans)])
    assert np.sum(lam_t <= s["tol"]) >= trans_floppy


def constraint_matrix(cs, R, dof, sliding):
    """Rows: the normal constraint of every contact and the no-slip constraint of every
    non-sliding contact, on dofs (x, y, theta) (the paper's counting argument)."""
    n_dof = 3 * (dof.max() + 1)
    rows = []
    for k in range(cs.size):
        a, b = dof[cs.i[k]], dof[cs.j[k]]
        nx, ny = cs.n[k]
        g = np.zeros(n_dof)
        g[[3 * a, 3 * a + 1, 3 * b, 3 * b + 1]] = [-nx, -ny, nx, ny]
        rows.append(g)
        if not sliding[k]:
            g = np.zeros(n_dof)
            g[[3 * a, 3 * a + 1, 3 * b, 3 * b + 1]] = [ny, -nx, -ny, nx]
            g[3 * a + 2], g[3 * b + 2] = -R[cs.i[k]], -R[cs.j[k]]
            rows.append(g)
    return np.array(rows).reshape(-1, n_dof)


def counting(pk, mu, treatment):
    cs = contact_set(pk, mu)
    c = classify(cs, pk.x.size, mu)
    back = cs.subset(c["backbone"])
    dof = np.full(pk.x.size, -1)
    dof[~c["rattler"]] = np.arange((~c["rattler"]).sum())
    sliding = {"slip": back.mobilized, "elastic": np.zeros(back.size, bool),
               "frictionless": np.ones(back.size, bool)}[treatment]
    A = constraint_matrix(back, pk.radius, dof, sliding)
    r = np.linalg.matrix_rank(A)
    n_dof = 3 * int(dof.max() + 1)
    return dict(floppy=n_dof - r, self_stress=A.shape[0] - r, n_dof=n_dof, n_c=A.shape[0], c=c)


@pytest.mark.parametrize("mu", [0.3, 0.001])
def test_maxwell_calladine_counting(packings_module, mu):
    pk = packings_module[mu]
    k = counting(pk, mu, "slip")
    c = k["c"]
    Np = c["n_nonrattlers"]
    rhs = 3 * Np - Np * c["z"] / 2 - (Np * c["z"] / 2 - Np * c["n_m"])
    assert k["floppy"] - k["self_stress"] == pytest.approx(rhs, abs=1e-9)
    assert k["floppy"] >= 2  # the global translations
    # the stiffness part of D (no pre-stress) has exactly the floppy modes as zero modes
    cs = contact_set(pk, mu).subset(c["backbone"])
    cs0 = type(cs)(**{**cs.__dict__, "f_n": np.zeros(cs.size)})
    dof = np.full(pk.x.size, -1)
    dof[~c["rattler"]] = np.arange(Np)
    H = hessian(cs0, pk.radius, dof, tangential_stiffness(cs0, "slip", KAPPA)).toarray()
    lam = scipy.linalg.eigvalsh(H)
    assert np.sum(np.abs(lam) < 1e-9 * lam.max()) == k["floppy"]


def test_counting_on_isostatic_triangle():
    """Three touching discs, isolated in a large box, three sticking contacts: 9 dofs,
    6 constraints, generalized isostatic: only the 3 rigid-body motions are floppy, no
    self-stress. Letting one contact slide adds exactly one mechanism."""
    R = np.array([0.5, 0.5, 0.5])
    x = np.array([5.0, 6.0, 5.5])
    y = np.array([5.0, 5.0, 5.0 + np.sqrt(3) / 2])
    cs = build_contact_set(x, y, R, 20.0, np.array([0, 1, 0]), np.array([1, 2, 2]), np.zeros(3), 0.5)
    dof = np.arange(3)
    for sliding, floppy in [(np.zeros(3, bool), 3), (np.array([True, False, False]), 4)]:
        A = constraint_matrix(cs, R, dof, sliding)
        r = np.linalg.matrix_rank(A)
        assert 9 - r == floppy and A.shape[0] - r == 0


def test_soft_tends_to_frictionless(packings_module):
    mu = 0.3
    pk = packings_module[mu]
    lf = np.sort(spectrum(masses_and_D(pk, mu, "frictionless")[0])["omega2"])
    errs = []
    for s in (0.1, 0.01, 0.001):
        ls = np.sort(spectrum(masses_and_D(pk, mu, "soft", s)[0])["omega2"])
        errs.append(np.abs(ls - lf).max() / lf.max())
    assert errs[2] < 1e-5 and errs[0] > errs[1] > errs[2]


def test_disc_sliding_at_all_contacts_is_one_extra_zero_mode(packings_module):
    """Make every contact of one well-connected disc fully mobilized: in the slip treatment it
    spins freely, exactly one more zero mode, and free_rotations counts it."""
    mu = 0.3
    pk = packings_module[mu]
    cs = contact_set(pk, mu)
    c = classify(cs, pk.x.size, mu)
    back = c["backbone"]
    deg = np.bincount(cs.i[back], minlength=pk.x.size) + np.bincount(cs.j[back], minlength=pk.x.size)
    k = int(np.argmax(deg))
    touch = (cs.i == k) | (cs.j == k)
    m = np.where(touch, 1.0, cs.mobilization)
    cs2 = type(cs)(**{**cs.__dict__, "mobilization": m, "mobilized": m >= 1 - 1e-6})
    D0, *_ = dynamical_matrix(cs, pk.radius, c["rattler"], "slip", KAPPA)
    D1, _, _, n_free = dynamical_matrix(cs2, pk.radius, c["rattler"], "slip", KAPPA)
    assert n_free == 1
    assert spectrum(D1)["n_zero"] == spectrum(D0)["n_zero"] + 1
