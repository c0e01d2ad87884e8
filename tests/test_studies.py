"""The other studies end to end on tiny grids: the finite-size study (per-N datasets and fig5)
and the approach to the line (dz against p with its fit), each writing only its own folder."""
import os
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
finite_size: {n_discs: [24, 32], pooled_discs: 48, low_pressure: 1.0e-4, low_pressure_max_n: 24}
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
    assert (fs / "figures" / "fig5.png").stat().st_size > 1000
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
