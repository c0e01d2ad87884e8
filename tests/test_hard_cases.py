"""Hard cases, each ending in a correct flagged result or a clear error: never a crash, a hang
or an unexplained NaN. Each test says why its case is hard."""
import os
import shutil
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from fricjam.spectrum.classify import classify
from fricjam.cli import main
from fricjam.store.contactset import build_contact_set
from fricjam.spectrum.dos import count_grid
from fricjam.spectrum.dynmat import dynamical_matrix
from fricjam.spectrum.eigen import METHODS, analyse, spectrum
from fricjam.store.ncio import write_atomic
from fricjam.packer.pack import prepare
from fricjam.store.records import packing_record
from fricjam.params import SCALED_DAMPING, ContactParams, ProtocolParams

ROOT = Path(__file__).resolve().parents[1]
ENV = dict(os.environ, PATH=os.path.dirname(sys.executable) + os.pathsep + os.environ.get("PATH", ""))


def converged_and_balanced(pk):
    a = pk.attrs
    assert a["converged"] == 1, a["stop_reason"]
    assert abs(a["p_measured"] / a["p_target"] - 1) <= a["tol_p"]
    assert a["max_force_residual"] <= a["tol_f"] and a["max_torque_residual"] <= a["tol_f"]


@pytest.mark.parametrize("p", [1e-7, 1e-2])
def test_extreme_pressures(p):
    """p = 1e-7: overlaps ~ 2e-5, stiffness 10x softer than at p_min, so a time step fixed in
    absolute units would be 3x too large or the run 3x too long; p = 1e-2: overlaps ~ 5 %
    of a diameter, where the Hertz law is stiff and the barostat could overshoot."""
    pk = prepare(32, 3, ContactParams(mu=0.3), p, ProtocolParams(), progress=None)
    converged_and_balanced(pk)
    assert pk.attrs["p_max_over_target"] < 1.5
    assert np.all(pk.delta > 0) and np.all(np.isfinite(pk.f_t))


@pytest.mark.parametrize("mu", [0.0, 1e-3, 1e3])
def test_friction_limits(mu):
    """mu = 0 exactly: every contact at the cap (f_t = 0), rattlers need 3 contacts, and the
    dynamical matrix has N' exact rotation zero modes; mu = 1e-3: caps of 1e-3 f_n, where a
    recomputed f_n would move a capped contact off m = 1; mu = 1e3: nothing ever slides."""
    pk = prepare(48, 5, ContactParams(mu=mu), 1e-4, ProtocolParams(), progress=None)
    converged_and_balanced(pk)
    cs = build_contact_set(pk.x, pk.y, pk.radius, pk.box_length, pk.contact_i, pk.contact_j,
                           pk.f_t, mu, f_n=pk.f_n)
    c = classify(cs, 48, mu)
    assert np.isfinite(c["z"]) and np.isfinite(c["dz"])
    back = c["backbone"]
    if mu == 0:
        assert np.all(pk.f_t == 0) and c["n_m"] == pytest.approx(c["z"] / 2)
        D = dynamical_matrix(cs, pk.radius, c["rattler"], "slip", 2 / 3)[0]
        assert spectrum(D)["n_zero"] >= c["n_nonrattlers"]  # every disc spins freely
    elif mu == 1e-3:
        capped = np.abs(pk.f_t) >= (1 - 1e-12) * mu * pk.f_n
        assert np.all(c["mobilization"][capped] == 1.0)
    else:
        assert c["n_m"] == 0 and np.median(c["mobilization"][back]) < 1e-3


def test_eight_discs():
    """N = 8: the box is barely larger than twice the contact range (the all-pairs search
    replaces the cell list, minimum image only just valid)."""
    pk = prepare(8, 2, ContactParams(mu=0.3), 1e-3, ProtocolParams(), progress=None)
    assert pk.attrs["stop_reason"] in ("converged", "box smaller than twice the contact range: "
                                       "minimum image invalid, use larger N")
    if pk.attrs["converged"]:
        converged_and_balanced(pk)


def test_cannot_jam_within_max_steps_is_flagged(tmp_path):
    """A preparation cut short: written with converged = 0 and its reason; every later stage
    refuses it unless told, and then carries the flag."""
    pk = prepare(24, 1, ContactParams(mu=0.3), 1e-5, ProtocolParams(max_steps=2000), progress=None)
    assert pk.attrs["converged"] == 0 and pk.attrs["stop_reason"] == "max_steps"
    write_atomic(packing_record(pk), str(tmp_path / "pk.nc"), kind="packing")
    assert main(["classify", str(tmp_path / "pk.nc"), "--out", str(tmp_path / "cl.nc")]) == 3
    assert main(["classify", str(tmp_path / "pk.nc"), "--allow-unconverged", "--out",
                 str(tmp_path / "cl.nc")]) == 0
    assert xr.open_dataset(tmp_path / "cl.nc").attrs["packing_converged"] == 0


@pytest.mark.slow  # about 30 s: the real N = 16000 seed
def test_blow_up_is_caught_and_restarted_at_half_the_time_step():
    """The one explosion of the default protocol seen in 1500 packings: N = 16000, mu = 1000,
    p = 1e-5, seed 0 at c_dt = 0.5. Between steps 3200 and 3400 the largest overlap grows from
    0.005 to 1.1 diameters and the pressure from 0.43 to 2400 p_target; the barostat then held
    a hot gas at p_target for 57 minutes (never converging, 20 M steps allowed). The packer must
    stop it as a blow-up at once and restart it from the seed at c_dt = 0.25, where the same
    seed is stable (about 15 s here for 4000 + 8000 steps). If a protocol change makes this
    seed stable, find the new hard case rather than delete the test. The seed blows up under
    the scaled damping (SCALED_DAMPING: the default when it was found, still the finite-size
    study's protocol), so the test names it; under the fixed damping (drag 0.085 / tau_c at
    p = 1e-5 instead of 0.3) the same seed ran its first 8000 steps without a blow-up."""
    pk = prepare(16000, 0, ContactParams(mu=1000.0), 1e-5,
                 ProtocolParams(max_steps=8000, **SCALED_DAMPING), progress=None)
    a = pk.attrs
    assert a["dt_halvings"] == 1 and a["c_dt_used"] == 0.25 and a["c_dt"] == 0.5
    assert a["restart_reasons"].startswith("c_dt = 0.5: blow-up"), a["restart_reasons"]
    assert 3000 <= a["steps_discarded"] <= 4000
    # the restarted run: stable (pressure from below, as in every other run), its own steps
    assert a["stop_reason"] == "max_steps" and a["steps"] == a["steps_discarded"] + 8000
    assert a["p_max_over_target"] < 1.01 and a["dt"] == 0.25 * a["tau_c"]


def test_blow_up_check_stops_and_flags(monkeypatch):
    """The check itself on a small run (threshold lowered below where any run passes): the run
    stops at the first check above it, is restarted once at half the time step, stops there
    too, and ends unconverged with both reasons; a normal run never approaches the real
    threshold (p_max <= 1.5 p_t, test_pack.test_barostat_is_gentle)."""
    import fricjam.packer.pack

    monkeypatch.setattr(fricjam.packer.pack, "P_BLOWUP", 0.05)
    pk = prepare(24, 1, ContactParams(mu=0.3), 1e-4, ProtocolParams(), progress=None)
    a = pk.attrs
    assert a["converged"] == 0 and "blow-up" in a["stop_reason"]
    assert a["dt_halvings"] == 1 and a["c_dt_used"] == 0.5 * a["c_dt"]
    assert "blow-up" in a["restart_reasons"] and 0 < a["steps_discarded"] < a["steps"] < 40000
    assert a["p_max_over_target"] > 0.05


@pytest.mark.parametrize("setting", [dict(max_halvings=0), dict(integrator="fire")])
def test_no_restart_when_not_allowed(monkeypatch, setting):
    """No restart when MAX_DT_HALVINGS is 0, nor for FIRE (its dt adapts up to FIRE_DT_MAX
    whatever c_dt is): the first blow-up ends the run, as before restarts existed."""
    import fricjam.packer.pack

    monkeypatch.setattr(fricjam.packer.pack, "P_BLOWUP", 0.05)
    monkeypatch.setattr(fricjam.packer.pack, "MAX_DT_HALVINGS", setting.get("max_halvings", 1))
    proto = ProtocolParams(integrator=setting.get("integrator", "damped"))
    a = prepare(24, 1, ContactParams(mu=0.3), 1e-4, proto, progress=None).attrs
    assert a["converged"] == 0 and a["stop_reason"].startswith("blow-up")
    assert a["dt_halvings"] == 0 and a["steps_discarded"] == 0 and a["restart_reasons"] == "none"


@pytest.mark.parametrize("method", METHODS)
def test_degenerate_and_zero_modes_every_method(packings, method):
    """The frictionless matrix of a packing: N' exactly zero rotation modes, negative modes
    from the pre-stress, and a near-degenerate pair made by a rank-one perturbation of size
    1e-12: counts, zero and negative modes must not depend on the method."""
    import scipy.sparse as sp

    pk = packings(n=48, mu=0.3, p=1e-4, seed=4)
    cs = build_contact_set(pk.x, pk.y, pk.radius, pk.box_length, pk.contact_i, pk.contact_j,
                           pk.f_t, 0.3, f_n=pk.f_n)
    c = classify(cs, 48, 0.3)
    D = dynamical_matrix(cs, pk.radius, c["rattler"], "frictionless", 2 / 3)[0]
    lam = spectrum(D)["omega2"]
    v = np.zeros(D.shape[0])
    v[:2] = 1 / np.sqrt(2)
    D = (D + sp.csr_matrix(1e-12 * lam[-1] * np.outer(v, v))).tocsr()
    grid = count_grid(np.linspace(0, 3, 61), 0.05)
    ref = analyse(D, 1e-4, grid, "dense")
    got = analyse(D, 1e-4, grid, method)
    np.testing.assert_array_equal(got["count_below"], ref["count_below"])
    assert (got["n_zero"], got["n_negative"]) == (ref["n_zero"], ref["n_negative"])
    assert ref["n_zero"] >= c["n_nonrattlers"] and ref["n_negative"] > 0


def _stage_files(tmp_path, packings):
    pk = packings(n=24, mu=0.3, p=1e-3, seed=0)
    f = {k: str(tmp_path / f"{k}.nc") for k in ("packing", "classes", "dynmat", "modes")}
    write_atomic(packing_record(pk), f["packing"], kind="packing")
    assert main(["classify", f["packing"], "--out", f["classes"]]) == 0
    assert main(["dynmat", f["packing"], "--classes", f["classes"], "--treatment", "slip",
                 "--out", f["dynmat"]]) == 0
    assert main(["dos", f["dynmat"], "--out", f["modes"]]) == 0
    return f


@pytest.mark.parametrize("stage", ["classify", "dynmat", "dos", "dataset", "figure"])
@pytest.mark.parametrize("damage", ["truncated", "foreign"])
def test_bad_file_at_each_stage_is_named(tmp_path, packings, capsys, stage, damage):
    """A file cut short by a crash, or a netCDF file that fricjam did not write, at the input
    of every stage: exit 2 with the file named, and no output written."""
    f = _stage_files(tmp_path, packings)
    victim = {"classify": f["packing"], "dynmat": f["classes"], "dos": f["dynmat"],
              "dataset": f["modes"], "figure": f["modes"]}[stage]
    if damage == "truncated":
        data = Path(victim).read_bytes()
        Path(victim).write_bytes(data[: len(data) // 3])
    else:
        xr.Dataset({"a": ("x", np.arange(3.0))}, attrs=dict(title="not fricjam")).to_netcdf(victim)
    out = str(tmp_path / "out.nc")
    argv = {"classify": ["classify", f["packing"], "--out", out],
            "dynmat": ["dynmat", f["packing"], "--classes", f["classes"], "--treatment", "slip", "--out", out],
            "dos": ["dos", f["dynmat"], "--out", out],
            "dataset": ["dataset", "--classes", f["classes"], "--modes", f["modes"], "--settings",
                        '{"mu": [0.3], "p": [0.001], "seeds": 1, "dos_bins": {"w_min": 0, "w_max": 3, '
                        '"n": 60}, "omega_star_bandwidth": 0.05}', "--out", out],
            "figure": ["figure", "fig4", "--packing", f["packing"], "--classes", f["classes"],
                       "--modes", f["modes"], "--out", str(tmp_path / "f.png")]}[stage]
    assert main(argv) == 2
    assert os.path.basename(victim) in capsys.readouterr().err
    assert not os.path.exists(out) and not (tmp_path / "f.png").exists()


@pytest.mark.workflow
def test_frictionless_through_the_whole_workflow(tmp_path):
    """mu = 0 exactly, the reference case, from packing to figures: the dataset holds finite
    z, n_m, dz and DOS for it, and NaN only where nothing was computed or w* is unresolved."""
    d = tmp_path / "mu0"
    d.mkdir()
    for name in ("Snakefile", "config.yaml", "rules", "schemas", "envs", "profiles", "report", "src", "tests"):
        src = ROOT / name
        (shutil.copytree if src.is_dir() else shutil.copy)(src, d / name)
    r = subprocess.run([sys.executable, "-m", "snakemake", "-j2", "--configfile", "tests/config.tiny.yaml",
                        "--config", "mu=[0,0.3]", "seeds=1"], cwd=d, capture_output=True, text=True, env=ENV)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    ds = xr.open_dataset(d / "results" / "tiny" / "dataset.nc")
    assert ds.attrs["n_unconverged"] == 0
    for v in ("z", "n_m", "dz", "z_mean", "dz_mean"):
        assert np.all(np.isfinite(ds[v].values)), v
    slip = ds["dos"].sel(treatment="slip").values
    assert np.all(np.isfinite(slip))
    w = ds["omega_star"].sel(treatment="slip").values
    flag = ds["omega_star_resolved"].sel(treatment="slip").values
    assert np.all(np.isfinite(w) == (flag == 1))
    assert (d / "results" / "tiny" / "figures" / "fig4.png").stat().st_size > 1000


def test_strong_tangential_dashpot_is_stable(monkeypatch):
    """A tangential dashpot gamma_t = 0.5 acts on R w with R^2 / I = 2 / m: at dt = 0.5 tau_c
    its explicit update is unstable (lambda dt > 2; the packing never settles, half its contacts
    open). pack.dashpot_dt caps dt by the Gershgorin bound of the damping rates; with the cap
    the same run relaxes, without it it does not (issue: dashpots as a preparation)."""
    import math

    from fricjam.packer import pack

    def run():
        pk = pack.prepare(64, 0, ContactParams(mu=0.001), 1e-3,
                          ProtocolParams(gamma_t=0.5, max_steps=40000, dashpot_update="explicit",
                                         **SCALED_DAMPING),
                          progress=None)
        return packing_record(pk).attrs

    capped = run()
    # gamma_t = 0.5 sqrt(m_min k_n) = 0.5 m_min / tau_c (the dashpot in the units of the contact
    # at the target p): dt = m_min / (8 Z_MAX gamma_t) = tau_c / 28
    assert capped["dt"] == pytest.approx(capped["tau_c"] / (4 * pack.Z_MAX), rel=1e-9)
    assert abs(capped["p_measured"] / 1e-3 - 1) < 0.01 and capped["max_force_residual"] < 0.2
    monkeypatch.setattr(pack, "dashpot_dt", lambda gamma_n, gamma_t: math.inf)
    free = run()
    assert free["dt"] == pytest.approx(0.5 * free["tau_c"])
    assert free["max_force_residual"] > 1.0 or abs(free["p_measured"] / 1e-3 - 1) > 0.1


def test_dashpot_time_step_bound():
    """dt from the damping bound: no cap without dashpots, inverse in the rates otherwise."""
    from fricjam.packer import pack

    assert pack.dashpot_dt(0.0, 0.0) == float("inf")
    m_min = pack.math.pi * pack.R_MIN**2
    assert pack.dashpot_dt(0.0, 1.0) == pytest.approx(m_min / (8 * pack.Z_MAX))
    assert pack.dashpot_dt(1.0, 0.0) == pytest.approx(m_min / (2 * 2**0.5 * pack.Z_MAX))


@pytest.mark.slow  # about 10 s in all, most of it mu = 0.001 at p = 1.41e-6
@pytest.mark.parametrize("mu,p", [(0.001, 1.41e-6), (0.001, 1e-2), (1000.0, 1.41e-6), (1000.0, 1e-2)])
def test_strong_pairwise_dashpots_converge_at_the_full_step(mu, p):
    """gamma_n = gamma_t = 10 (in the units of the contact at p_ref = 2.4e-4; overdamped at
    every p here: critical is about 1.4): the pairwise update keeps dt = 0.5 tau_c and the
    packing converges, balanced, at both ends of the pressure range and of mu (issue #28's
    hard cases at N = 64; N = 256 in benchmarks/RESULTS.md §31). The explicit update would
    need dt below tau_c / 400 here (pack.dashpot_dt), 200 times more steps."""
    from fricjam.packer import pack

    pr = ProtocolParams(gamma_n=10.0, gamma_t=10.0, max_steps=2_000_000)
    pk = pack.prepare(64, 0, ContactParams(mu=mu), p, pr, progress=None)
    a = packing_record(pk).attrs
    assert a["converged"] == 1 and a["dt_halvings"] == 0
    assert a["dt"] == pytest.approx(0.5 * a["tau_c"], rel=1e-12)
    assert a["max_force_residual"] <= 1e-6 and abs(a["p_measured"] / p - 1) <= 1e-3
    su = pack.Setup.of(64, 0, ContactParams(mu=mu), p, replace(pr, dashpot_update="explicit"))
    assert su.dt < a["tau_c"] / 400
