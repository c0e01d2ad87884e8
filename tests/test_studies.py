"""The other studies end to end on tiny grids: the finite-size study (per-N datasets and fig5)
and the approach to the line (dz against p with its fit), each writing only its own folder."""
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

ROOT = Path(__file__).resolve().parents[1]
ENV = dict(os.environ, PATH=os.path.dirname(sys.executable) + os.pathsep + os.environ.get("PATH", ""))
pytestmark = pytest.mark.workflow

FINITE = """study: finite_size
mu: [0.3]
pressures: [1.0e-3]
finite_size: {n_discs: [24, 32], pooled_discs: 48, low_pressure: 1.0e-4, low_pressure_max_n: 24,
              approach_pressures: [3.0e-5], classify_only: [{n_discs: 48, mu: 0.3, p: 1.0e-3, seeds: 2}],
              beyond_grid: [{n_discs: 32, mu: 0.3, p: 1.0e-4}]}
dos: {method: auto, zero_tol: 1.0e-9, bins: {w_min: 0.0, w_max: 3.0, n: 30}, omega_star_bandwidth: 0.1,
      bandwidth_ref_n: 24, bootstrap: 20}
"""
APPROACH = """study: approach
n_discs: 24
mu: [0.3]
pressures: [1.0e-3, 1.0e-4, 1.0e-5]
seeds: 3
"""


@pytest.fixture
def workdir(tmp_path):
    for name in ("Snakefile", "config.yaml", "rules", "schemas", "envs", "profiles", "report", "src", "tests"):
        src = ROOT / name
        (shutil.copytree if src.is_dir() else shutil.copy)(src, tmp_path / name)
    return tmp_path


def run(d, cfg):
    (d / "study.yaml").write_text(cfg)
    r = subprocess.run([sys.executable, "-m", "snakemake", "-j2", "--configfile", "study.yaml"], cwd=d,
                       capture_output=True, text=True, env=ENV)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]


def test_finite_size_study(workdir):
    run(workdir, FINITE)
    fs = workdir / "results" / "finite_size"
    for n, seeds, n_p in ((24, 2, 2), (32, 2, 1)):  # seeds = max(2, ceil(48 / N))
        ds = xr.open_dataset(fs / f"N{n}" / "dataset.nc")
        assert ds.sizes["seed"] == seeds and ds.sizes["p"] == n_p  # the low pressure only at N = 24
        assert np.all(np.isfinite(ds["dz"].values))
        assert ds.attrs["omega_star_bandwidth"] == pytest.approx(0.1 * min(1, np.sqrt(24 / n)))  # h ~ 1/L above 24
    one = xr.open_dataset(fs / "beyond" / "N32" / "mu0.3" / "p0.0001" / "dataset.nc")  # the point beyond the grid
    assert one.sizes["mu"] == 1 and one.sizes["p"] == 1 and one.sizes["seed"] == 2
    assert float(one["p"].values[0]) == pytest.approx(1e-4) and np.all(np.isfinite(one["dz"].values))
    assert (fs / "figures" / "fig5.png").stat().st_size > 1000
    log = (workdir / "logs" / "finite_size" / "fig5.log").read_text()
    assert "beyond the grid: N = 32, mu = 0.3, p = 0.0001" in log
    # the study's page: the fit and the point's reading are fig5's, number for number
    from fricjam.pages.report import page

    text = page("finite_size", str(workdir / "results"))
    readings = re.findall(r"fit there (\S+ \[\S+, \S+\]): ([a-z ]+?)(?:;|\n|$)", log)  # all N, then N = 32's own
    assert len(readings) == 2
    assert "| " + " | ".join(f"{line} | {where}" for line, where in readings) + " |" in text
    assert "| 32 | 0.3 | 0.0001 |" in text and "## dz and w* per (mu, p) and N" in text
    # fig1 as N grows, the precision table (the classify-only N = 48 in it), the approach per N
    assert (fs / "figures" / "fig1_sizes.png").stat().st_size > 1000
    fig1_log = (workdir / "logs" / "finite_size" / "fig1_sizes.log").read_text()
    assert "classify-only points: N = 48, mu = 0.3, p = 0.001\n" in fig1_log  # not the approach pressures
    assert (workdir / "results" / "classes" / "N24" / "mu0.3" / "p3e-05" / "seed1.nc").exists()
    assert "| 48 | 0.3 | 0.001 | 2 |" in text and "## The approach as N grows: dz0 per N" in text
    assert "protocol: the default's, the fixed damping" in text
    assert not (workdir / "results" / "dataset.nc").exists()  # the paper study is not touched


def test_approach_study(workdir):
    run(workdir, APPROACH)
    ds = xr.open_dataset(workdir / "results" / "approach" / "approach.nc")
    assert ds.sizes == {"mu": 1, "p": 3, "seed": 3}
    assert np.all(ds["n_seeds"].values == 3) and np.all(ds["dz_mean"].values > 0)
    assert np.isfinite(float(ds["alpha"].values[0]))
    lo, hi = float(ds["alpha_low"].values[0]), float(ds["alpha_high"].values[0])
    assert lo <= float(ds["alpha"].values[0]) <= hi
    assert {"dz0", "offset_amplitude", "offset_alpha"} <= set(ds.data_vars)  # the dashed curve's fit
    assert (workdir / "results" / "approach" / "figures" / "fig_approach.png").stat().st_size > 1000
    assert not (workdir / "results" / "dataset.nc").exists()


PREPARATION = """study: preparation
protocol: {preset: scaled_damping}
n_discs: 24
mu: [0.3]
pressures: [1.0e-4, 1.0e-3]
seeds: 6
preparation:
  axes: {gamma_g: [0.1], gamma_n+gamma_t: [0.05], gamma_g@damping_p_ref=0.001: [0.1]}
  pressures_of: {gamma_n+gamma_t=0.05: [1.0e-3]}
  large: {n_discs: 32, seeds: 6, protocols: [base, gamma_n+gamma_t=0.05]}
"""


def test_preparation_study(workdir):
    run(workdir, PREPARATION)
    from fricjam.store.ncio import open_dataset_checked

    prep = workdir / "results" / "preparation"
    ds = open_dataset_checked(str(prep / "preparation.nc"), "preparation")
    physical = "gamma_g=0.1@damping_p_ref=0.001"
    assert list(ds["protocol"].values) == ["base", "gamma_g=0.1", "gamma_n+gamma_t=0.05", physical]
    assert ds.sizes == {"protocol": 4, "N": 2, "mu": 1, "p": 2, "seed": 6}
    # the protocol values are coordinates along protocol (the base: the scaled damping, as in
    # configs/preparation.yaml; damping_p_ref unset is NaN)
    assert list(ds["gamma_g"].values) == [0.3, 0.1, 0.3, 0.1] and list(ds["gamma_t"].values) == [0, 0, 0.05, 0]
    assert np.isnan(ds["damping_p_ref"].values[:3]).all() and ds["damping_p_ref"].values[3] == 1e-3
    # in the physical units of p = 1e-3 the drag at p = 1e-3 is the target-unit drag to the bit
    same = ds.sel(p=1e-3, N=24)
    np.testing.assert_array_equal(same["n_m"].sel(protocol=physical).values,
                                  same["n_m"].sel(protocol="gamma_g=0.1").values)
    # the dashpot protocol ran at p = 1e-3 only: its p = 1e-4 points are not run (NaN)
    for n in (24, 32):  # at the larger N too (large honours pressures_of)
        d = ds.sel(protocol="gamma_n+gamma_t=0.05", N=n)
        assert np.all(np.isnan(d["steps"].sel(p=1e-4).values)) and np.all(d["steps"].sel(p=1e-3).values > 0)
    assert np.all(np.isnan(ds["steps"].sel(protocol="gamma_g=0.1", N=32).values))  # not in large
    assert np.all(ds["n_seeds"].sel(protocol="base").values >= 5)
    assert set(ds.attrs) >= {"eps_f", "rattler_rule", "overrides"}
    for f in ("fig_prep_nm", "fig_prep_dz", "fig_prep_hist", "fig_prep_fig1", "fig_prep_nm_mu"):
        assert (prep / "figures" / f"{f}.png").stat().st_size > 1000
    from fricjam.pages.report import page

    text = page("preparation", str(prep / "preparation.nc"))
    assert "## n_m" in text and "gamma_g=0.1" in text and "Closest to the line" in text
    assert "## The paper's three observations" in text and "Observation 3" in text
    assert "## The three observations at a glance (N = 24)" in text and "at a glance (N = 32)" in text
    assert "| drag, target units | base, gamma_g=0.1 |" in text  # the drag family, in the glance
    # the base protocol's packings are the shared files of its protocol's tree (not the
    # default protocol's); the default dataset is not built
    tree = workdir / "results" / "protocol-scaled_damping"
    assert (tree / "packings" / "N24" / "mu0.3" / "p0.001" / "seed0.nc").exists()
    # and their logs and timings follow the tree: a default-protocol run of the same point
    # writes logs/pack/..., never over these
    for root in ("logs", "logs/timings"):
        assert list((workdir / root / "protocol-scaled_damping" / "pack" / "N24").rglob("seed0.*"))
        assert not (workdir / root / "pack").exists()
    assert not (workdir / "results" / "packings").exists()
    assert not (workdir / "results" / "dataset.nc").exists()


def test_preparation_refuses_a_non_protocol_axis(workdir):
    (workdir / "study.yaml").write_text(PREPARATION.replace("gamma_g: [0.1]", "eps_f: [0.1]"))
    r = subprocess.run([sys.executable, "-m", "snakemake", "-n", "--configfile", "study.yaml"], cwd=workdir,
                       capture_output=True, text=True, env=ENV)
    assert r.returncode != 0
    assert "'eps_f' is not a protocol parameter" in r.stdout + r.stderr


INTENSIVE = """study: intensive
n_discs: 16
mu: [0.3]
pressures: [1.0e-3]
seeds: 3
preparation:
  axes: {barostat_time_ref_n: [16]}
  extra: {scaled: {gamma_g: 0.3, damping_p_ref: null}}
  sizes: [{n_discs: 32, seeds: 2}]
"""


def test_intensive_study(workdir):
    """The intensive study: every protocol at every size, its table, page and figure; a
    barostat time referred to N = 16 is the base protocol to the bit at N = 16."""
    run(workdir, INTENSIVE)
    from fricjam.store.ncio import open_dataset_checked
    from fricjam.pages.report import page

    out = workdir / "results" / "intensive"
    ds = open_dataset_checked(str(out / "intensive.nc"), "preparation")
    assert list(ds["protocol"].values) == ["base", "barostat_time_ref_n=16", "scaled"]
    assert ds.sizes == {"protocol": 3, "N": 2, "mu": 1, "p": 1, "seed": 3}
    assert np.all(ds["n_seeds"].sel(N=32).values == 2) and np.all(ds["n_seeds"].sel(N=16).values == 3)
    at16 = ds.sel(N=16)
    np.testing.assert_array_equal(at16["z"].sel(protocol="base").values,
                                  at16["z"].sel(protocol="barostat_time_ref_n=16").values)
    # the mobilization near the threshold is measured per packing, below z's count of contacts
    ok = np.isfinite(ds["n_near"].values)
    assert ok.sum() == np.isfinite(ds["z"].values).sum() and np.all(ds["n_near"].values[ok] <= ds["z"].values[ok])
    assert np.all((ds["m_mean"].values[ok] >= 0) & (ds["m_mean"].values[ok] <= 1 + 1e-12))
    assert (out / "figures" / "fig_intensive.png").stat().st_size > 1000
    text = page("intensive", str(out / "intensive.nc"))
    assert "## N-independence" in text and "## Candidate causes" in text and "barostat_time_ref_n=16" in text
    assert not (workdir / "results" / "preparation").exists() and not (workdir / "results" / "dataset.nc").exists()


GENTLE = """study: gentle
n_discs: 24
mu: [0.0, 0.3, 1000]
pressures: [1.0e-5, 1.0e-4, 3.0e-4, 1.0e-3]
seeds: 3
dos: {bootstrap: 20}
preparation:
  axes:
    tol_f: [1.0e-4]
  seeds_of:
    tol_f=0.0001: 2
"""


def test_gentle_study(workdir):
    """The gentleness ladder end to end on 24 discs (`snakemake gentle`): the preparation table
    over its rungs (seeds_of gives a rung fewer seeds), the fits with their controls at mu = 0
    and 1000, the threshold, the figures, and the approach page's ladder sections from them."""
    (workdir / "study.yaml").write_text(GENTLE)
    r = subprocess.run([sys.executable, "-m", "snakemake", "-j2", "gentle", "--configfile", "study.yaml"], cwd=workdir,
                       capture_output=True, text=True, env=ENV)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    out = workdir / "results" / "gentle"
    table = xr.open_dataset(out / "gentle.nc")
    assert list(table["protocol"].values) == ["base", "tol_f=0.0001"]
    assert int(np.isfinite(table["z"].sel(protocol="tol_f=0.0001").values).sum()) == 3 * 4 * 2
    fits = xr.open_dataset(out / "gentle_fits.nc")
    assert fits.attrs["fricjam_kind"] == "gentle" and list(fits["known_limit"].values[[0, 2]]) == [0.0, 0.0]
    assert np.isnan(fits["known_limit"].values[1]) and np.isnan(fits["control_pass"].values[:, :, 1]).all()
    # the base rung's control at mu = 1000 is fitted (at N = 24, z - 4 at mu = 0 can be < 0 at the
    # smallest p, where the bounded fit has no solution: not fitted, NaN, never a pass)
    assert float(fits["control_pass"].values[0, 0, 2]) in (0.0, 1.0)
    assert set(np.unique(fits["control_pass"].values[np.isfinite(fits["control_pass"].values)])) <= {0.0, 1.0}
    assert fits["dz_eps"].sizes["eps_m"] == 7 and np.all(np.isfinite(fits["dz_eps"].values[0, 0, 1:]))
    for f in ("fig_gentle", "fig_threshold"):
        assert (out / "figures" / f"{f}.png").stat().st_size > 1000
    from fricjam.pages.report import gentle_sections

    text = "\n".join(gentle_sections(fits))
    for heading in ("## The gentleness ladder", "## Controls", "## The mobilization threshold"):
        assert heading in text
    assert "| 1000 | base (gamma_g = 0.05) | 24 | dz0 | 0 |" in text and "| 0 | base (gamma_g = 0.05) | 24 | z0 - 4 | 0 |" in text
    assert not (workdir / "results" / "dataset.nc").exists()
