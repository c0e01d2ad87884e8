"""LAMMPS, the DEM code our users would otherwise use, side by side with fricjam's kernel:
one step from the same packing with random velocities large enough that contacts reach the
Coulomb cap, and the forces, torques and virial pressure compared."""
import numpy as np
import pytest

from fricjam.store.contactset import separations

pytestmark = pytest.mark.lammps
lp = pytest.importorskip("fricjam.peers.lammps_peer")
try:
    lp.open_lammps().close()
except (ImportError, OSError) as exc:  # the optional extra is not installed
    pytest.skip(f'LAMMPS is an optional extra (pip install -e ".[lammps]"): {exc}', allow_module_level=True)


@pytest.fixture(scope="module", params=[(0.3, 1e-3), (0.001, 1e-4), (1000.0, 1e-3)])
def step(request, tmp_path_factory):
    """A packing, velocities that cap some contacts in one step, and LAMMPS's step of it with
    both styles. Velocities: a tangential increment k_t v dt of about mu f_n."""
    from fricjam.packer.pack import prepare
    from fricjam.params import ContactParams, ProtocolParams

    mu, p = request.param
    pk = prepare(64, 1, ContactParams(mu=mu), p, ProtocolParams(), progress=None)
    dt = pk.attrs["dt"]
    v = min(mu, 1.0) * np.median(pk.f_n) / (np.sqrt(0.25 * np.median(pk.delta)) * dt)
    rng = np.random.default_rng(3)
    vel = rng.normal(0, v, (3, pk.x.size))
    path = str(tmp_path_factory.mktemp("lammps") / "packing.data")
    lp.write_data(path, pk.x, pk.y, pk.radius, pk.box_length, *vel)
    runs = {style: lp.lammps_step(path, lines, dt) for style, lines in lp.pair_styles(mu).items()}
    return mu, dt, runs


def contacts(st, ours):
    """Contact mask, f_n and the force and torque scales of the step (largest contact force,
    largest contact torque): a balanced packing's net forces are far smaller than its contact
    forces, so differences are measured against the contact forces."""
    pi, pj = ours["pairs"]
    R = st["R"]
    _, _, r = separations(st["x"], st["y"], pi, pj, st["L"])
    on = r < R[pi] + R[pj]
    R_eff = R[pi] * R[pj] / (R[pi] + R[pj])
    f_n = np.sqrt(R_eff) * np.clip(R[pi] + R[pj] - r, 0, None) ** 1.5
    f_scale = np.hypot(f_n, ours["ft"]).max()
    t_scale = (np.maximum(R[pi], R[pj]) * np.abs(ours["ft"])).max()
    return on, f_n, f_scale, t_scale


def diff(a, b, scale):
    return np.abs(np.asarray(a) - np.asarray(b)).max() / scale


def test_gran_hertz_history_is_our_law(step):
    """kn = 1, kt = 1, no damping: forces, torques and virial equal fricjam's to 1e-12 of the
    contact forces."""
    mu, dt, runs = step
    st = runs["gran/hertz/history"]
    ours = lp.fricjam_forces(st, mu, dt)
    on, f_n, fs, ts = contacts(st, ours)
    assert diff(np.r_[st["fx"], st["fy"]], np.r_[ours["fx"], ours["fy"]], fs) < 1e-12
    assert diff(st["tau"], ours["tau"], ts) < 1e-12
    assert st["p_virial"] == pytest.approx(ours["p_virial"], rel=1e-12)
    capped = on & (np.abs(ours["ft"]) >= (1 - 1e-12) * mu * f_n)
    if mu < 1000:
        assert capped.sum() >= 3, "the step should put contacts on the Coulomb cap"
    assert np.abs(ours["ft"][on]).max() > 0.05 * min(mu, 1.0) * f_n[on].mean(), "tangential forces are exercised"


def test_granular_differs_only_by_the_torque_lever_arm(step):
    """pair_style granular (hertz/material with E = 1.5 (1 - nu^2), mindlin/force) gives the
    same forces; its torques use the distance from the centre to the contact point,
    R_i - delta/2, as lever arm, where fricjam (model §2) and gran/hertz/history use R_i. That
    one convention accounts for the whole difference (to 1e-12)."""
    mu, dt, runs = step
    st = runs["granular"]
    ours = lp.fricjam_forces(st, mu, dt)
    on, f_n, fs, ts = contacts(st, ours)
    assert diff(np.r_[st["fx"], st["fy"]], np.r_[ours["fx"], ours["fy"]], fs) < 1e-12
    assert st["p_virial"] == pytest.approx(ours["p_virial"], rel=1e-12)
    pi, pj = ours["pairs"]
    _, _, r = separations(st["x"], st["y"], pi, pj, st["L"])
    R = st["R"]
    delta = np.clip(R[pi] + R[pj] - r, 0, None)
    ft = ours["ft"]
    tau = -np.bincount(pi, (R[pi] - delta / 2) * ft, R.size) - np.bincount(pj, (R[pj] - delta / 2) * ft, R.size)
    assert diff(st["tau"], tau, ts) < 1e-12
    assert diff(st["tau"], ours["tau"], ts) > 1e3 * diff(st["tau"], tau, ts), \
        "the lever arm must be the whole difference"


@pytest.fixture(scope="module", params=[(0.3, 1e-2), (0.001, 3e-3), (1000.0, 1e-2)])
def linear_step(request, tmp_path_factory):
    """A linear-spring packing (fricjam.law.linear_spring), velocities that cap some contacts
    in one step (a tangential increment k_t v dt of about mu f_n, k_t = kappa kn0) and
    LAMMPS's step of it with gran/hooke/history. The pressures give the Hertz fixture's
    overlaps (delta = p here, 3e-3 to 1.6e-2 there): the comparison's floor is the rounding of
    the positions against the overlap, eps L / delta, 4e-12 at p = delta = 1e-4 (measured)."""
    from fricjam.packer.pack import prepare
    from fricjam.params import ContactParams, ProtocolParams

    mu, p = request.param
    contact = ContactParams(mu=mu, law="linear_spring")
    pk = prepare(64, 1, contact, p, ProtocolParams(), progress=None)
    assert pk.attrs["converged"] == 1 and pk.attrs["contact_law"] == "linear_spring"
    dt = pk.attrs["dt"]
    v = min(mu, 1.0) * np.median(pk.f_n) / (contact.kappa * dt)
    vel = np.random.default_rng(3).normal(0, v, (3, pk.x.size))
    path = str(tmp_path_factory.mktemp("lammps_linear") / "packing.data")
    lp.write_data(path, pk.x, pk.y, pk.radius, pk.box_length, *vel)
    (style, lines), = lp.pair_styles(mu, law="linear_spring").items()
    assert style == "gran/hooke/history"
    return mu, dt, lp.lammps_step(path, lines, dt)


def test_gran_hooke_history_is_our_linear_spring(linear_step):
    """Kn = 1, Kt = kappa, no damping: forces, torques and virial of a linear-spring packing
    equal fricjam's to 1e-12 of the contact forces, with contacts on the Coulomb cap; and the
    Hertz law on the same state does not (the comparison can fail)."""
    mu, dt, st = linear_step
    ours = lp.fricjam_forces(st, mu, dt, law="linear_spring")
    pi, pj = ours["pairs"]
    R = st["R"]
    _, _, r = separations(st["x"], st["y"], pi, pj, st["L"])
    on = r < R[pi] + R[pj]
    f_n = np.clip(R[pi] + R[pj] - r, 0, None)  # kn0 delta
    fs = np.hypot(f_n, ours["ft"]).max()
    ts = (np.maximum(R[pi], R[pj]) * np.abs(ours["ft"])).max()
    assert diff(np.r_[st["fx"], st["fy"]], np.r_[ours["fx"], ours["fy"]], fs) < 1e-12
    assert diff(st["tau"], ours["tau"], ts) < 1e-12
    assert st["p_virial"] == pytest.approx(ours["p_virial"], rel=1e-12)
    if mu < 1000:
        assert (on & (np.abs(ours["ft"]) >= (1 - 1e-12) * mu * f_n)).sum() >= 3
    assert np.abs(ours["ft"][on]).max() > 0.05 * min(mu, 1.0) * f_n[on].mean()
    hertz = lp.fricjam_forces(st, mu, dt)
    assert diff(np.r_[st["fx"], st["fy"]], np.r_[hertz["fx"], hertz["fy"]], fs) > 1e-3
