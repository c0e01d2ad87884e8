"""The contact law as a sub-model (fricjam.law): the registry's contract, linear springs
against their analytic form, energy and NumPy twin, a linear-spring packing through the
light stages, the law in the tree's name, and no law exponent outside the law modules."""
import io
import re
import tokenize
from pathlib import Path

import numpy as np
import pytest

from fricjam import law as laws
from fricjam.packer.contacts import Law, pair_forces, pair_forces_numpy
from fricjam.law import hertz_mindlin, linear_spring

SRC = Path(__file__).resolve().parents[1] / "src" / "fricjam"
LAW_DIR = SRC / "law"
CONTRACT = ("NAME", "CODE", "VERSION", "FREQUENCY_LABEL", "LAMMPS_STYLE", "normal", "tangential",
            "normal_numpy", "energy", "overlap_scale", "stiffness_scale", "dashpot_unit",
            "overlap_per_log_pressure", "frequency_unit", "lammps_lines")

# delta^(3/2), delta^(1/2), delta^(5/2), p^(1/3), p^(1/6), p^(2/3) as code writes them, and a
# square root of an overlap (sqrt(R_eff * delta) is delta^(1/2)).
EXPONENT = re.compile(r"\*\*\s*\(?\s*(?:1\.5|2\.5|0\.5|3(?:\.0)?\s*/\s*2|1(?:\.0)?\s*/\s*[236]"
                      r"|2(?:\.0)?\s*/\s*3|5(?:\.0)?\s*/\s*2)\b")
SQRT_OVERLAP = re.compile(r"sqrt\([^()]*delta")


def law_exponents(source: str) -> list[str]:
    """The code lines (strings and comments dropped) that write an exponent of a law."""
    kept = []
    for tok in tokenize.generate_tokens(io.StringIO(source).readline):
        if tok.type in (tokenize.STRING, tokenize.COMMENT):
            continue
        kept.append((tok.start[0], tok.string))
    lines = {}
    for row, s in kept:
        lines[row] = lines.get(row, "") + " " + s
    # tokens come spaced: undo it around the operators the patterns read
    return [t for t in (re.sub(r"\s*([*()/.])\s*", r"\1", v).replace("**", " ** ") for v in lines.values())
            if EXPONENT.search(t) or SQRT_OVERLAP.search(t)]


def test_the_exponent_check_flags_each_form_it_must():
    """The input that must fail first: each way a law's exponent can be written is caught."""
    for code in ("f = kn0 * np.sqrt(R_eff) * delta**1.5\n", "k = np.sqrt(R_eff * delta)\n",
                 "u = p ** (1.0 / 6.0)\n", "u = p**(1/3)\n", "d = (p / a) ** (2.0 / 3.0)\n",
                 "e = 0.4 * delta ** 2.5\n", "r = (pb / pa) ** (1 / 6)\n", "x = y ** 0.5\n"):
        assert law_exponents(code), code
    for code in ('s = "delta^(3/2) and p ** (1/6)"  # p ** (1/6)\n', "h = h * np.sqrt(n_ref / n)\n",
                 "y = x ** 2\n", "v = a ** 1.25\n"):
        assert not law_exponents(code), code


def test_no_module_outside_the_laws_writes_a_law_exponent():
    found = {}
    for path in sorted(SRC.rglob("*.py")):
        if LAW_DIR in path.parents:
            continue
        hits = law_exponents(path.read_text())
        if hits:
            found[str(path.relative_to(SRC))] = hits
    assert not found, f"a law's exponent outside src/fricjam/law/: {found}"


def test_every_law_module_supplies_the_contract():
    assert laws.DEFAULT_LAW == "hertz_mindlin" and set(laws.LAWS) == {"hertz_mindlin", "linear_spring"}
    codes = [m.CODE for m in laws.LAWS.values()]
    assert sorted(codes) == list(range(len(codes)))  # the compiled dispatch's indices
    for name, m in laws.LAWS.items():
        missing = [k for k in CONTRACT if not hasattr(m, k)]
        assert not missing and m.NAME == name, (name, missing)
        assert m.LAMMPS_STYLE in m.lammps_lines(0.3, 0.5, 2 / 3)
    with pytest.raises(ValueError, match="contact.law 'cubic'"):
        laws.get("cubic")


def test_frequency_units():
    p = 1e-4
    assert hertz_mindlin.frequency_unit(p) == p ** (1.0 / 6.0)
    assert linear_spring.frequency_unit(p) == 1.0
    np.testing.assert_array_equal(linear_spring.frequency_unit(np.array([1e-5, 1e-3])), [1.0, 1.0])


def two_discs(delta, Ri=0.5, Rj=0.4, angle=0.3):
    d = Ri + Rj - delta
    x = np.array([2.0, 2.0 + d * np.cos(angle)])
    y = np.array([3.0, 3.0 + d * np.sin(angle)])
    return x, y, np.array([Ri, Rj]), 10.0, np.array([0]), np.array([1]), angle


@pytest.mark.parametrize("delta", [1e-6, 1e-4, 1e-2])
def test_linear_spring_force_stiffness_and_energy(delta):
    x, y, R, L, pi, pj, ang = two_discs(delta)
    z = np.zeros(2)
    f = (np.zeros(2), np.zeros(2), np.zeros(2))
    fn = np.zeros(1)
    law = Law(2.0, 2 / 3, 0.5, 0.0, 0.0, linear_spring.CODE)
    _, nc = pair_forces((x, y, z, z, z, R), L, 0.0, (pi, pj), np.zeros(1), law, 0.0, f, fn)
    d = R.sum() - np.hypot(x[1] - x[0], y[1] - y[0])
    n = np.array([np.cos(ang), np.sin(ang)])
    assert nc == 1
    np.testing.assert_allclose([f[0][1], f[1][1]], 2.0 * d * n, rtol=1e-12)
    assert fn[0] == 2.0 * d
    # force = dE/ddelta and k_n = df_n/ddelta by central differences
    h = delta * 1e-3
    R_eff = R[0] * R[1] / R.sum()
    dE = (linear_spring.energy(delta + h, R_eff, 2.0) - linear_spring.energy(delta - h, R_eff, 2.0)) / (2 * h)
    np.testing.assert_allclose(dE, 2.0 * delta, rtol=1e-7)
    f_n, k_n = linear_spring.normal_numpy(np.array([delta]), R_eff, 2.0)
    assert f_n[0] == 2.0 * delta and k_n[0] == 2.0


def test_linear_spring_tangential_stiffness_is_constant():
    """The Mindlin increment with k_t = kappa kn0 at every overlap (a Hertz k_t grows as
    delta^(1/2)): one step of v_t dt at two overlaps gives the same f_t."""
    out = []
    for delta in (1e-5, 1e-3):
        x, y, R, L, pi, pj, ang = two_discs(delta)
        t = np.array([-np.sin(ang), np.cos(ang)])
        vx, vy = np.array([0.0, 1e-3 * t[0]]), np.array([0.0, 1e-3 * t[1]])
        z = np.zeros(2)
        ft = np.zeros(1)
        f = (np.zeros(2), np.zeros(2), np.zeros(2))
        pair_forces((x, y, vx, vy, z, R), L, 0.0, (pi, pj), ft, Law(1.0, 2 / 3, 10.0, 0.0, 0.0, 1), 0.1, f,
                    np.zeros(1))
        out.append(ft[0])
    np.testing.assert_allclose(out, -2 / 3 * 1e-3 * 0.1, rtol=1e-9)


def test_linear_spring_kernel_against_its_numpy_twin():
    rng = np.random.default_rng(3)
    n, L = 40, 6.0
    x, y = rng.uniform(0, L, n), rng.uniform(0, L, n)
    R = rng.uniform(0.4, 0.6, n)
    vx, vy, w = (rng.normal(0, 1e-3, n) for _ in range(3))
    pi, pj = np.triu_indices(n, 1)
    ft = rng.normal(0, 1e-4, pi.size)
    f = (np.zeros(n), np.zeros(n), np.zeros(n))
    ft_k = ft.copy()
    vir, nc = pair_forces((x, y, vx, vy, w, R), L, -1e-4, (pi, pj), ft_k,
                          Law(1.0, 2 / 3, 0.3, 0.1, 0.05, linear_spring.CODE), 0.1, f, np.zeros(pi.size))
    rfx, rfy, rtau, rft, rvir, rnc = pair_forces_numpy(x, y, vx, vy, w, R, L, -1e-4, pi, pj, ft, 1.0, 2 / 3,
                                                       0.3, 0.1, 0.05, 0.1, law="linear_spring")
    assert nc == rnc > 10
    for a, b in ((f[0], rfx), (f[1], rfy), (f[2], rtau), (ft_k, rft)):
        np.testing.assert_allclose(a, b, rtol=1e-10, atol=1e-15)
    np.testing.assert_allclose(vir, rvir, rtol=1e-12)
    # and the two laws differ on the same input (the code reaches the kernel)
    fh = (np.zeros(n), np.zeros(n), np.zeros(n))
    pair_forces((x, y, vx, vy, w, R), L, -1e-4, (pi, pj), ft.copy(), Law(1.0, 2 / 3, 0.3, 0.1, 0.05), 0.1, fh,
                np.zeros(pi.size))
    assert not np.allclose(fh[0], f[0])


def test_scales_of_each_law():
    from fricjam.params import contact_time, dashpot_unit, delta_scale

    for p in (1e-5, 1e-3):
        assert delta_scale(p, law="linear_spring") == p
        assert contact_time(p, law="linear_spring") == contact_time(1e-4, law="linear_spring")
        assert dashpot_unit(p, law="linear_spring") == np.sqrt(np.pi * 0.4**2)
    # Hertz: tau_c ~ p^(-1/6), delta_p ~ p^(2/3)
    assert contact_time(1e-6) / contact_time(1e-5) == pytest.approx(10 ** (1 / 6))
    assert delta_scale(1e-3) / delta_scale(1e-6) == pytest.approx(100.0)


def test_a_linear_spring_packing_through_the_light_stages(tmp_path):
    from fricjam.spectrum.classify import classify
    from fricjam.store.contactset import from_packing
    from fricjam.spectrum.dos import lowest_w
    from fricjam.spectrum.dynmat import dynamical_matrix
    from fricjam.spectrum.eigen import analyse
    from fricjam.packer.pack import prepare
    from fricjam.params import ContactParams, ProtocolParams

    pk = prepare(48, 0, ContactParams(mu=0.3, law="linear_spring"), 1e-4, ProtocolParams())
    assert pk.attrs["converged"] == 1 and pk.attrs["contact_law"] == "linear_spring"
    assert abs(pk.attrs["p_measured"] / 1e-4 - 1) <= 1e-3
    # f_n = kn0 delta, to rounding, from the stored positions
    np.testing.assert_allclose(pk.f_n, pk.delta, rtol=1e-9)
    cs = from_packing(pk)
    np.testing.assert_array_equal(cs.k_n, 1.0)
    c = classify(cs, pk.n, 0.3)
    cs = cs.subset(c["carries_force"])
    D = dynamical_matrix(cs, pk.radius, c["rattler"], "slip", 2 / 3)[0]
    r = analyse(D, 1e-4, np.linspace(0, 3, 31), law="linear_spring")
    lam = r["lowest_omega2"][0]
    assert lowest_w(r["lowest_omega2"], 1e-4, "linear_spring") == pytest.approx(np.sqrt(lam), rel=1e-15)
    # w = omega for linear springs: the count at w is the number of modes with omega < w
    lam_all = np.linalg.eigvalsh(D.toarray())
    assert r["count_below"][10] == np.sum((lam_all > r["tol"]) & (lam_all < 1.0))
    # a Hertz packing of the same seed carries no law attribute (its files keep their bits)
    assert "contact_law" not in prepare(16, 0, ContactParams(mu=0.3), 1e-3, ProtocolParams()).attrs


def test_the_law_names_the_tree_and_the_pack_version():
    from fricjam.params import PROTOCOL_DEFAULTS, PROTOCOL_PRESETS
    from fricjam.store.paths import law_root, tree_root
    from fricjam.versions import PACK_VERSION, pack_version

    d, pr = PROTOCOL_DEFAULTS, PROTOCOL_PRESETS
    assert tree_root(d, d, pr) == tree_root(d, d, pr, law="hertz_mindlin") == "results" == law_root()
    assert tree_root(d, d, pr, law="linear_spring") == "results/law-linear_spring"
    weak = {**d, **pr["weak_drag"]}
    assert tree_root(weak, d, pr, "weak_drag", "linear_spring") == "results/law-linear_spring/protocol-weak_drag"
    assert pack_version(d) == pack_version(d, "hertz_mindlin") == PACK_VERSION
    assert pack_version(d, "linear_spring", linear_spring.VERSION) == f"{PACK_VERSION}.linear_spring1"


def _fricjam_imports(path: Path) -> set[str]:
    import ast

    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("fricjam"):
            out.add(node.module)
        elif isinstance(node, ast.Import):
            out |= {a.name for a in node.names if a.name.startswith("fricjam")}
    return out


def test_the_law_is_the_ground_floor():
    """The law modules import no other part of fricjam (the compiled dispatch: numba's cache
    folder only), and the modules under them never import the packer or the spectrum: the
    arrows run one way, the rest -> law."""
    for path in sorted(LAW_DIR.glob("*.py")):
        allowed = {"fricjam.law", "fricjam.kernel_cache"} if path.name == "compiled.py" else {"fricjam.law"}
        assert _fricjam_imports(path) <= allowed, (path.name, _fricjam_imports(path) - allowed)
    assert _fricjam_imports(SRC / "stats.py") == set()


def test_the_compiled_dispatch_has_a_branch_for_every_law():
    """A law added to the registry without its branch in fricjam.law.compiled would be given
    Hertz's forces silently: each law's compiled kernels equal its module's, by its CODE."""
    from fricjam.law import compiled

    for m in laws.LAWS.values():
        for delta in (1e-6, 1e-3):
            assert compiled.normal(m.CODE, delta, 0.24, 1.3) == m.normal(delta, 0.24, 1.3), m.NAME
            k_n = m.normal(delta, 0.24, 1.3)[1]
            assert compiled.tangential(m.CODE, k_n, 2 / 3) == m.tangential(k_n, 2 / 3), m.NAME
