"""Finished packings, checked from the file alone: pressure, force and torque balance,
determinism, the file contract, bad input."""
import os
from dataclasses import replace

import numpy as np
import pytest
import xarray as xr

from fricjam.cli import main
from fricjam.spectrum.classify import find_rattlers
from fricjam.store.ncio import FileFormatError, open_checked, write_atomic
from fricjam.packer.pack import prepare
from fricjam.store.records import PACKING_VARS, packing_record
from fricjam.params import ContactParams, ProtocolParams


def balance_from_file(ds):
    """Pressure and per-particle residuals recomputed from the file's arrays alone."""
    x, y, R = ds["x"].values, ds["y"].values, ds["radius"].values
    L = float(ds["box_length"])
    i, j = ds["contact_i"].values, ds["contact_j"].values
    dx = x[j] - x[i]
    dy = y[j] - y[i]
    dx -= L * np.round(dx / L)
    dy -= L * np.round(dy / L)
    r = np.hypot(dx, dy)
    delta = R[i] + R[j] - r
    R_eff = R[i] * R[j] / (R[i] + R[j])
    f_n = np.sqrt(R_eff) * delta**1.5
    f_t = ds["f_t"].values
    nx, ny = dx / r, dy / r
    gx, gy = f_n * nx - f_t * ny, f_n * ny + f_t * nx
    N = x.size
    Fx = np.bincount(j, gx, N) - np.bincount(i, gx, N)
    Fy = np.bincount(j, gy, N) - np.bincount(i, gy, N)
    T = -np.bincount(i, R[i] * f_t, N) - np.bincount(j, R[j] * f_t, N)
    p = np.sum(f_n * r) / (2 * L**2)
    return p, f_n, np.hypot(Fx, Fy), np.abs(T) / R, delta


@pytest.mark.parametrize("mu,integrator", [(0.001, "damped"), (0.3, "damped"), (1000.0, "damped"),
                                           (0.3, "fire")])
def test_finished_packing_balanced_from_file(packings, mu, integrator, tmp_path):
    pk = packings(n=48, mu=mu, p=1e-4, seed=2, integrator=integrator)
    path = tmp_path / "pk.nc"
    write_atomic(packing_record(pk), str(path), kind="packing")
    ds = open_checked(str(path), "packing", PACKING_VARS)
    a = ds.attrs
    assert a["converged"] == 1, a["stop_reason"]
    p, f_n, F, T, delta = balance_from_file(ds)
    assert np.all(delta > 0)
    # recomputed f_n agrees with the stored (kernel) f_n up to the rounding of small overlaps
    np.testing.assert_allclose(f_n, ds["f_n"].values, rtol=0, atol=1e-9 * f_n.mean())
    assert abs(p - a["p_target"]) / a["p_target"] <= a["tol_p"]
    np.testing.assert_allclose(p, a["p_measured"], rtol=1e-10)
    rat = find_rattlers(ds.sizes["particle"], ds["contact_i"].values, ds["contact_j"].values, mu)
    back = ~(rat[ds["contact_i"].values] | rat[ds["contact_j"].values])
    mean_fn = f_n[back].mean()
    assert F[~rat].max() <= a["tol_f"] * mean_fn * (1 + 1e-6)
    assert T[~rat].max() <= a["tol_f"] * mean_fn * (1 + 1e-6)
    # the Coulomb cap holds exactly against the stored f_n (mobilization consistent with positions)
    assert np.all(np.abs(ds["f_t"].values) <= mu * ds["f_n"].values)
    for name in ds.variables:
        assert "units" in ds[name].attrs and "long_name" in ds[name].attrs, name


@pytest.mark.parametrize("p", [1e-3, 1e-5, 1e-7])
def test_barostat_is_gentle(packings, p):
    """The pressure never overshoots far above the target on the way in (model §3)."""
    pk = packings(n=24, mu=0.3, p=p, seed=3)
    assert pk.attrs["converged"] == 1
    assert 1 - pk.attrs["tol_p"] <= pk.attrs["p_max_over_target"] < 1.5, pk.attrs["p_max_over_target"]


def test_same_seed_bit_identical():
    a = prepare(24, 7, ContactParams(mu=0.3), 1e-3, ProtocolParams(), progress=None)
    b = prepare(24, 7, ContactParams(mu=0.3), 1e-3, ProtocolParams(), progress=None)
    for k in ("x", "y", "radius", "contact_i", "contact_j", "delta", "f_n", "f_t"):
        assert np.array_equal(getattr(a, k), getattr(b, k)), k
    assert a.attrs["steps"] == b.attrs["steps"]
    c = prepare(24, 8, ContactParams(mu=0.3), 1e-3, ProtocolParams(), progress=None)
    assert not np.array_equal(a.radius, c.radius)


def test_max_steps_flags_unconverged():
    pk = prepare(24, 1, ContactParams(mu=0.3), 1e-4, ProtocolParams(max_steps=300), progress=None)
    assert pk.attrs["converged"] == 0 and pk.attrs["stop_reason"] == "max_steps"
    assert pk.attrs["steps"] == 300


def test_cli_pack_writes_contract_file(tmp_path):
    out = tmp_path / "sub" / "pk.nc"
    assert main(["pack", "--n", "20", "--mu", "0.5", "--p", "1e-3", "--seed", "3",
                 "--out", str(out)]) == 0
    ds = xr.open_dataset(out)
    for k in ("n_particles", "mu", "p_target", "p_measured", "seed", "converged", "stop_reason",
              "steps", "wall_time_s", "max_force_residual", "max_torque_residual",
              "kinetic_energy", "gamma_g", "gamma_n", "gamma_t", "barostat_rate", "c_dt",
              "tol_p", "tol_f", "tol_k", "max_steps", "phi_init", "poisson",
              "pressure_convention", "fricjam_version", "c_dt_used", "dt_halvings",
              "steps_discarded", "restart_reasons"):
        assert k in ds.attrs, k
    assert ds.attrs["dt_halvings"] == 0 and ds.attrs["c_dt_used"] == ds.attrs["c_dt"]
    assert set(ds.sizes) == {"particle", "contact"}
    assert [f for f in os.listdir(out.parent) if f.startswith(".tmp")] == []


@pytest.mark.parametrize("args,name", [
    (["--mu", "-1"], "mu"), (["--p", "0"], "'p'"), (["--n", "3"], "'n'"),
    (["--seed", "-2"], "seed"), (["--tol-f", "2"], "tol_f"), (["--tol-p", "0"], "tol_p"),
    (["--c-dt", "5"], "c_dt"), (["--out", "/proc/nope/pk.nc"], "output path")])
def test_cli_bad_input_named(tmp_path, capsys, args, name):
    base = {"--n": "20", "--mu": "0.5", "--p": "1e-3", "--seed": "1", "--out": str(tmp_path / "x.nc")}
    for k, v in zip(args[::2], args[1::2]):
        base[k] = v
    argv = ["pack"] + [t for kv in base.items() for t in kv]
    assert main(argv) == 2
    assert name in capsys.readouterr().err
    assert not (tmp_path / "x.nc").exists()


def test_truncated_file_named(tmp_path, packings):
    path = tmp_path / "pk.nc"
    write_atomic(packing_record(packings(n=24, p=1e-3)), str(path), kind="packing")
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])
    with pytest.raises(FileFormatError, match="pk.nc"):
        open_checked(str(path), "packing")


def _packing_file(tmp_path, name, threads, **protocol):
    pk = prepare(64, 3, ContactParams(mu=0.3), 1e-4, ProtocolParams(**protocol), progress=None,
                 threads=threads)
    path = tmp_path / f"{name}-T{threads}.nc"
    write_atomic(packing_record(pk), str(path), kind="packing")
    return pk, xr.load_dataset(path)


@pytest.mark.slow  # compiles the threaded kernel (about 40 s from a cold cache)
@pytest.mark.parametrize("protocol", [dict(check_every=150), dict(integrator="fire", check_every=150),
                                      dict(check_every=150, gamma_n=0.5, gamma_t=0.5)],
                         ids=["damped", "fire", "pairwise dashpots"])
def test_threads_give_the_same_file(tmp_path, protocol):
    """fricjam pack --threads: every variable and attribute but the wall time and the thread
    count equal to the bit for T = 1 and T = 2, over many list rebuilds and chunks (the
    kernel hands its history back and forth at every check)."""
    a, fa = _packing_file(tmp_path, "a", 1, **protocol)
    b, fb = _packing_file(tmp_path, "b", 2, **protocol)
    assert a.attrs["neighbor_rebuilds"] >= 3 and a.attrs["steps"] >= 3 * protocol["check_every"]
    assert fa.attrs["threads"] == 1 and fb.attrs["threads"] == 2
    for v in fa.variables:
        assert np.array_equal(fa[v].values, fb[v].values), v
    skip = {"wall_time_s", "threads"}
    assert {k: v for k, v in fa.attrs.items() if k not in skip} == \
        {k: v for k, v in fb.attrs.items() if k not in skip}


@pytest.mark.slow  # compiles the threaded kernel (about 40 s from a cold cache)
def test_threads_same_across_a_restart(tmp_path, monkeypatch):
    """A run that blows up and restarts from the seed at half the time step (forced here with
    a blow-up threshold below the target) gives the same file with 1 and 2 threads."""
    import fricjam.packer.pack

    monkeypatch.setattr(fricjam.packer.pack, "P_BLOWUP", 0.95)
    a, fa = _packing_file(tmp_path, "a", 1, check_every=100)
    b, fb = _packing_file(tmp_path, "b", 2, check_every=100)
    assert a.attrs["dt_halvings"] == 1 and "blow-up" in a.attrs["restart_reasons"]
    for v in fa.variables:
        assert np.array_equal(fa[v].values, fb[v].values), v
    assert a.attrs["steps"] == b.attrs["steps"] and a.attrs["p_measured"] == b.attrs["p_measured"]


def test_bad_thread_count_named():
    with pytest.raises(ValueError, match="'threads'"):
        prepare(16, 0, ContactParams(mu=0.3), 1e-3, ProtocolParams(), progress=None, threads=0)


def test_overlap_removal_modulo_is_pythons():
    """remove_overlaps' _mod is Python's v % L to the bit, signed zeros and the values that
    round onto L included (its fast path only for 0 < v < L)."""
    import numba

    from fricjam.packer.pack import _mod

    mod = numba.njit(lambda v, L: _mod(v, L))
    L = 37.25
    tiny = np.nextafter(0.0, 1.0)
    for v in [0.0, -0.0, tiny, -tiny, -1e-300, 1e-300, L, -L, np.nextafter(L, 0), 0.5 * L,
              L + 0.3, 2 * L + 0.1, -0.7, -L - 0.2, -3.1 * L, np.nextafter(-L, 0)]:
        want, got = v % L, mod(v, L)
        assert got == want and np.signbit(got) == np.signbit(want), v


def _same_packing(a, b, skip=("wall_time_s",)):
    for k in ("x", "y", "radius", "contact_i", "contact_j", "delta", "f_n", "f_t"):
        assert np.array_equal(getattr(a, k), getattr(b, k)), k
    keys = (set(a.attrs) | set(b.attrs)) - set(skip)
    assert {k: a.attrs.get(k) for k in keys} == {k: b.attrs.get(k) for k in keys}


@pytest.mark.parametrize("dashpots", [0.0, 0.05])
def test_damping_at_the_target_pressure_is_todays_protocol(dashpots):
    """damping_p_ref = p (the damping's units at the target pressure) is the unset protocol
    to the bit; the file records it, an unset one does not (files made before it match)."""
    kw = dict(gamma_n=dashpots, gamma_t=dashpots)
    a = prepare(24, 5, ContactParams(mu=0.3), 1e-3, ProtocolParams(damping_p_ref=None, **kw),
                progress=None)
    b = prepare(24, 5, ContactParams(mu=0.3), 1e-3, ProtocolParams(damping_p_ref=1e-3, **kw),
                progress=None)
    assert "damping_p_ref" not in a.attrs and b.attrs["damping_p_ref"] == 1e-3
    _same_packing(a, b, skip=("wall_time_s", "damping_p_ref"))


def test_damping_in_physical_units_scales_as_the_contact_time():
    """One physical damping at every p: the drag is gamma_g / tau_c(p_ref) and the dashpots
    gamma sqrt(m_min k_n(delta(p_ref))) whatever the target, so relative to the target's
    contact (gamma_g tau_c(p)) the drag is (p_ref / p)^(1/6) times the reduced one (Hertz)."""
    from fricjam.packer.pack import Setup, dashpot_dt
    from fricjam.params import contact_time

    pr = ProtocolParams(gamma_g=0.1, gamma_n=0.2, gamma_t=0.2, damping_p_ref=2.4e-4,
                        dashpot_update="explicit")
    ref = Setup.of(16, 0, ContactParams(mu=0.3), 2.4e-4, pr)
    for p in (1.41e-6, 1e-3):
        su = Setup.of(16, 0, ContactParams(mu=0.3), p, pr)
        assert su.gamma_g == ref.gamma_g and su.gamma_n == ref.gamma_n == su.gamma_t
        assert su.gamma_g * contact_time(p) == pytest.approx(0.1 * (2.4e-4 / p) ** (1 / 6), rel=1e-12)
        assert su.dt == min(0.5 * contact_time(p), dashpot_dt(ref.gamma_n, ref.gamma_t))
        pw = Setup.of(16, 0, ContactParams(mu=0.3), p, replace(pr, dashpot_update="pairwise"))
        assert pw.dt == 0.5 * contact_time(p)  # the pairwise substep: no cap
        assert pw.consts.law.gamma_n == pw.consts.law.gamma_t == 0.0
        assert (pw.consts.dash_n, pw.consts.dash_t) == (su.gamma_n, su.gamma_t)
    unset = ProtocolParams(gamma_g=0.1, damping_p_ref=None)
    assert Setup.of(16, 0, ContactParams(mu=0.3), 1e-3, unset).gamma_g \
        == pytest.approx(0.1 / contact_time(1e-3), rel=1e-15)


@pytest.mark.parametrize("bad", [0.0, -1e-4, float("nan"), float("inf")])
def test_bad_damping_pressure_named(bad):
    with pytest.raises(ValueError, match="damping_p_ref"):
        ProtocolParams(damping_p_ref=bad)


def test_cli_damping_p_ref_recorded(tmp_path):
    out = tmp_path / "pk.nc"
    assert main(["pack", "--n", "20", "--mu", "0.5", "--p", "1e-3", "--seed", "3",
                 "--damping-p-ref", "1e-4", "--out", str(out)]) == 0
    assert xr.open_dataset(out).attrs["damping_p_ref"] == 1e-4


def test_barostat_time_at_its_reference_size_is_todays_protocol():
    """barostat_time_ref_n = N gives tau_p = barostat_time at that N: the unset protocol to the
    bit (the file records the key, an unset one does not)."""
    a = prepare(24, 5, ContactParams(mu=0.3), 1e-3, ProtocolParams(), progress=None)
    b = prepare(24, 5, ContactParams(mu=0.3), 1e-3, ProtocolParams(barostat_time_ref_n=24), progress=None)
    assert "barostat_time_ref_n" not in a.attrs and b.attrs["barostat_time_ref_n"] == 24
    _same_packing(a, b, skip=("wall_time_s", "barostat_time_ref_n"))


def test_barostat_time_grows_as_the_box_side():
    """tau_p = barostat_time (N / N_ref)^(1/2) ~ L: the barostat's gain (2/3) delta_p / tau_p
    halves from N_ref to 4 N_ref; unset, it is the same at every N."""
    from fricjam.packer.pack import Setup

    pr = ProtocolParams(barostat_time_ref_n=1000)
    gain = {n: Setup.of(n, 0, ContactParams(mu=0.3), 1e-4, pr).consts.gain for n in (250, 1000, 4000)}
    assert gain[1000] == pytest.approx(2 * gain[4000], rel=1e-14)
    assert gain[250] == pytest.approx(2 * gain[1000], rel=1e-14)
    flat = {n: Setup.of(n, 0, ContactParams(mu=0.3), 1e-4, ProtocolParams()).consts.gain for n in (250, 4000)}
    assert flat[250] == flat[4000] == gain[1000]
    for bad in (0, -3, 2.5, True):
        with pytest.raises(ValueError, match="barostat_time_ref_n"):
            ProtocolParams(barostat_time_ref_n=bad)


def test_cli_barostat_time_ref_n(tmp_path):
    out = tmp_path / "pk.nc"
    assert main(["pack", "--n", "20", "--mu", "0.5", "--p", "1e-3", "--seed", "3",
                 "--barostat-time-ref-n", "80", "--out", str(out)]) == 0
    assert xr.open_dataset(out).attrs["barostat_time_ref_n"] == 80


def test_contact_events_between_two_records():
    """Made, broken, onto and off the cap, from constructed contact sets (keys i N + j)."""
    from fricjam.packer.pack import contact_events

    prev = (np.array([1, 2, 3, 4]), np.array([2, 3]))  # 2 and 3 at the cap
    now = (np.array([2, 3, 5, 6]), np.array([3, 5]))   # 1, 4 broken; 5, 6 made; 2 off; 5 onto
    assert contact_events(prev, now) == dict(made=2, broken=2, onto_cap=1, off_cap=1, off_cap_broken=0)
    now = (np.array([3, 4]), np.array([4]))            # 2 broken at the cap, 3 off, 4 onto
    assert contact_events(prev, now) == dict(made=0, broken=2, onto_cap=1, off_cap=1, off_cap_broken=1)


def test_trace_events_account_for_the_counts():
    """Along a preparation the trace's events add up: contacts now = before + made - broken,
    and contacts at the cap now = before + onto - off - off_broken, at every record."""
    trace = []
    prepare(64, 3, ContactParams(mu=0.3), 1e-4, ProtocolParams(), progress=None, trace=trace)
    assert len(trace) > 3 and trace[0]["made"] == 0
    for a, b in zip(trace, trace[1:]):
        assert b["n_contacts"] == a["n_contacts"] + b["made"] - b["broken"]
        assert b["n_sliding"] == a["n_sliding"] + b["onto_cap"] - b["off_cap"] - b["off_cap_broken"]
    assert sum(r["onto_cap"] for r in trace) > 0
