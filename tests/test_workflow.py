"""End-to-end runs of the Snakefile on tests/config.tiny.yaml, in a copy of the repository:
the full DAG, the dataset's contents and the data behind the figures, partial reruns,
code-change invalidation, config validation."""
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
pytestmark = pytest.mark.workflow
SNAKEMAKE = [sys.executable, "-m", "snakemake"]
# the rules call `python -m fricjam`: make that the interpreter running the tests, activated or not
TINY = Path("results") / "tiny"  # tests/config.tiny.yaml's own tree (config results_root)
ENV = dict(os.environ, PATH=os.path.dirname(sys.executable) + os.pathsep + os.environ.get("PATH", ""))


def smk(cwd, *args, check=True):
    r = subprocess.run(SNAKEMAKE + ["--configfile", "tests/config.tiny.yaml", *args], cwd=cwd,
                       capture_output=True, text=True, env=ENV)
    if check and r.returncode != 0:
        raise AssertionError(r.stdout[-3000:] + r.stderr[-3000:])
    return r


def planned(cwd, *args):
    """{rule: count} of a dry run."""
    out = smk(cwd, "-n", *args).stdout
    if "Nothing to be done" in out:
        return {}
    block = out.split("Job stats:")[1].split("\n\n")[0]
    rows = [l.split() for l in block.splitlines()[3:] if l.strip()]
    return {r[0]: int(r[1]) for r in rows if r[0] != "total"}


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    """The tiny study, run by README's first-look line itself (tests/test_readme.py)."""
    from test_readme import first_look_study

    d = tmp_path_factory.mktemp("study")
    for name in ("Snakefile", "config.yaml", "rules", "schemas", "envs", "profiles", "report",
                 "src", "tests"):
        src = ROOT / name
        (shutil.copytree if src.is_dir() else shutil.copy)(src, d / name)
    for f, data in EARLIER_DEFAULT.items():  # an earlier default run's files, which the tiny study must not touch
        (d / f).parent.mkdir(parents=True, exist_ok=True)
        (d / f).write_bytes(data)
    r = subprocess.run(SNAKEMAKE + first_look_study(), cwd=d, capture_output=True, text=True, env=ENV)
    if r.returncode != 0:
        raise AssertionError(r.stdout[-3000:] + r.stderr[-3000:])
    return d


EARLIER_DEFAULT = {"results/dataset.nc": b"an earlier default run's dataset", "results/figures/fig1.png": b"its fig1",
                   "results/packings/N24/mu0.3/p0.001/seed0.nc": b"a packing of another config at N = 24"}


def test_the_tiny_study_leaves_the_default_tree_alone(study):
    """tests/config.tiny.yaml writes under results/tiny/ (config results_root): the default
    study's results/dataset.nc, figures and per-packing files are byte for byte as they were."""
    for f, data in EARLIER_DEFAULT.items():
        assert (study / f).read_bytes() == data, f
    outside = {str(p.relative_to(study)) for p in (study / "results").rglob("*") if p.is_file()
               and (study / TINY) not in p.parents and p.name != "report.html"}
    assert outside == set(EARLIER_DEFAULT), sorted(outside - set(EARLIER_DEFAULT))[:5]
    assert (study / TINY / "dataset.nc").exists()


def test_dataset_and_figures(study):
    ds = xr.open_dataset(study / TINY / "dataset.nc")
    assert set(ds["z"].dims) == {"mu", "p", "seed"}
    assert ds.sizes["mu"] == 2 and ds.sizes["p"] == 2 and ds.sizes["seed"] == 2
    for v in ds.data_vars:
        assert "units" in ds[v].attrs and "long_name" in ds[v].attrs, v
    assert "fricjam_version" in ds.attrs and "config" in ds.attrs
    ok = ds["converged"].values == 1
    assert ok.sum() + ds.attrs["n_unconverged"] == ok.size
    # fig1's points lie on or right of the line n_m = z - 3 (dz >= 0 up to tolerance)
    assert np.all(ds["dz"].values[ok] >= -1e-9)
    # DOS curves normalised; computed only where a figure needs them
    edges = ds["w_edges"].values
    t = {k: i for i, k in enumerate(ds["treatment"].values)}
    slip = ds["dos"].values[t["slip"]]
    np.testing.assert_allclose(np.sum(slip * np.diff(edges), axis=-1), 1.0, rtol=1e-12)
    assert np.isnan(ds["dos"].values[t["frictionless"]]).all()
    el = ds["dos"].values[t["elastic"]]
    pmin = int(np.argmin(ds["p"].values))
    assert np.isfinite(el[:, pmin]).all() and np.isnan(np.delete(el, pmin, axis=1)).all()
    for f in ("fig1", "fig2a", "fig2b", "fig3a", "fig3b", "fig3c", "fig3d", "fig4"):
        for ext in ("pdf", "png"):
            assert (study / TINY / "figures" / f"{f}.{ext}").stat().st_size > 1000
    # the contact rule and the per-packing fit (model §4, 6)
    assert ds.attrs["eps_f"] == 1e-5 and ds.attrs["rattler_rule"] == "degree"
    assert ds["dz_eps_f"].dims == ("mu", "p", "seed", "rattler_rule", "eps_f")
    k0 = list(ds["eps_f"].values).index(0.0)
    for name in ("z", "n_m", "dz"):  # the scan at eps_f = 1e-5 is the classification used
        np.testing.assert_array_equal(ds[f"{name}_eps_f"].sel(rattler_rule="degree", eps_f=1e-5).values,
                                      ds[name].values)
    assert np.all(ds["n_dropped"].values >= 0) and ds["z_eps_f"].values[..., 0, k0].size == 8
    flag = ds["omega_star_packing_resolved"].values
    assert set(np.unique(flag)) <= {0, 1} and int(ds["fit_n_packings"]) == ok.sum()
    assert np.all(np.isnan(ds["omega_star_packing"].values[flag == 0]))
    assert np.all(ds["omega_star_packing_resolution"].values[ok] >= 0.1)  # the tiny bandwidth
    for v in ("fit_slope", "fit_chi2_reduced", "fit_quadratic_low", "fit_mu_slope_high",
              "fit_p_slope", "fit_intercept_zero_pvalue", "pooled_fit_slope"):
        assert v in ds, v
    with open(study / TINY / "dataset.nc", "rb"):
        import netCDF4

        netCDF4.Dataset(study / TINY / "dataset.nc").close()


def test_fig2a_draws_the_dataset_fit(study, tmp_path):
    from fricjam.pages import figures

    ds = xr.open_dataset(study / TINY / "dataset.nc")
    d = figures.fig2a(ds, [str(tmp_path / "f.png")])
    if int(ds["fit_n_resolved"]) >= 3:  # the drawn line is the dataset's censored fit
        assert d["slope"] == float(ds["fit_slope"]) and d["intercept"] == float(ds["fit_intercept"])
    else:  # fewer than 3 resolved packings: no line is drawn and the fit is NaN, not invented
        assert np.isnan(d["slope"]) and np.isnan(float(ds["fit_slope"]))
    assert "no fit" in figures.verdict_text(ds) or "censored fit" in figures.verdict_text(ds)
    res = ds["omega_star_resolved"].sel(treatment="slip").values == 1
    w = ds["omega_star"].sel(treatment="slip").values
    r = ds["omega_star_resolution"].sel(treatment="slip").values
    assert np.all(w[res] > r[res]) and np.all(~(w[~res] > r[~res]))
    assert d["dz"].size == int(res.sum()) and int(ds["pooled_fit_n_points"]) == int(res.sum())
    pk = ds["omega_star_packing_resolved"].values
    assert d["packing_dz"].size == int((pk == 1).sum()) and d["packing_dz_limits"].size == int((pk == 0).sum())


def test_results_page_is_read_from_the_dataset(study, tmp_path):
    import shutil

    from fricjam.store.ncio import open_dataset_checked
    from fricjam.pages.report import page

    # a copy: the other tests hold results/dataset.nc open lazily, and netCDF4 crashes when a
    # file open in xarray's cache is opened and closed again in the same process
    path = str(tmp_path / "dataset.nc")
    shutil.copy(study / TINY / "dataset.nc", path)
    ds = open_dataset_checked(path, "dataset")
    text = page("paper", path)
    assert f"| slope a | {float(ds['fit_slope']):.4f}" in text
    assert text.count("\n| 0.") + text.count("\n| 1") >= ds.sizes["mu"] * ds.sizes["p"]  # one row per (mu, p)
    z = ds["z"].values[0, 0][ds["converged"].values[0, 0] == 1]
    assert f"{z.mean():.3f} ± " in text


def test_nothing_to_do_after_full_run(study):
    assert planned(study) == {}


def test_forcerun_one_packing_reruns_only_its_chain(study):
    jobs = planned(study, "--forcerun", "results/tiny/packings/N24/mu0.3/p0.001/seed1.nc")
    assert jobs == {"pack": 1, "classify": 1, "dynmat": 1, "dos": 1, "dataset": 1,
                    "figure_from_dataset": 6, "all": 1}


def test_added_seed_runs_only_new_points(study):
    jobs = planned(study, "--config", "seeds=3")
    assert jobs["pack"] == 4 and jobs["classify"] == 4  # 2 mu x 2 p, one new seed


def test_reruns_follow_stage_versions_not_source_text(study):
    """A comment in the integrator reruns nothing; a stage's version bump reruns that stage
    and what depends on it (fricjam.versions); a figure edit only that figure; the layer in a
    module's path (fricjam.studies.X against fricjam.X) nothing."""
    src = study / "src" / "fricjam"
    original = (src / "packer" / "integrate.py").read_text()
    try:
        (src / "packer" / "integrate.py").write_text(original + "\n# a comment: no number changes\n")
        assert planned(study) == {}
    finally:
        (src / "packer" / "integrate.py").write_text(original)
    original = (src / "versions.py").read_text()
    try:
        (src / "versions.py").write_text(original.replace("PACK_VERSION = 1", "PACK_VERSION = 99"))
        assert planned(study)["pack"] == 8
        (src / "versions.py").write_text(original.replace("DYNMAT_VERSION = 2", "DYNMAT_VERSION = 99"))
        jobs = planned(study)
        assert "pack" not in jobs and "classify" not in jobs and jobs["dynmat"] == jobs["dos"] > 0
    finally:
        (src / "versions.py").write_text(original)
    original = (src / "pages" / "figures.py").read_text()
    try:  # a module's layer is not hashed: naming it without its sub-package (as before the move) reruns nothing
        assert "fricjam.studies.linearity" in original
        (src / "pages" / "figures.py").write_text(original.replace("fricjam.studies.linearity", "fricjam.linearity"))
        assert planned(study) == {}
        # an edit inside fig1's function reruns fig1 and nothing else
        (src / "pages" / "figures.py").write_text(original.replace('    """z against n_m for every converged',
                                                         '    # edited\n    """z against n_m for every converged'))
        assert planned(study) == {"figure_from_dataset": 1, "all": 1}
        # an edit of a helper every figure shares reruns every figure, still nothing upstream
        (src / "pages" / "figures.py").write_text(original.replace("def _save(fig, outs):",
                                                         "def _save(fig, outs):\n    # edited"))
        assert planned(study) == {"figure_from_dataset": 6, "figure_sketch": 1, "figure_mode": 1,
                                  "all": 1}
    finally:
        (src / "pages" / "figures.py").write_text(original)


@pytest.mark.parametrize("override,key", [
    ("pressures: [-1.0e-4]", "pressures"), ("mu: []", "mu"), ("n_discs: many", "n_discs"),
    ("bogus: 1", "bogus"),
    ("figures: {fig3c_mu: 0.5, fig3d_mu: 0.001, soft_scale: 0.04, fig4: {mu: 0.001, seed: 0, vectors: 2}}",
     "fig3c_mu")])
def test_bad_config_stops_before_any_job(study, override, key):
    (study / "bad.yaml").write_text(override + "\n")
    r = subprocess.run(SNAKEMAKE + ["-n", "--configfile", "tests/config.tiny.yaml", "bad.yaml"],
                       cwd=study, capture_output=True, text=True, env=ENV)
    assert r.returncode != 0
    assert re.search(rf"\b{key}\b", r.stdout + r.stderr), r.stdout[-1500:] + r.stderr[-1500:]


def test_truncated_packing_named(study, tmp_path):
    bad = tmp_path / "seed0.nc"
    data = (study / "results/tiny/packings/N24/mu0.3/p0.001/seed0.nc").read_bytes()
    bad.write_bytes(data[: len(data) // 3])
    r = subprocess.run([sys.executable, "-m", "fricjam", "classify", str(bad), "--out",
                        str(tmp_path / "c.nc")], capture_output=True, text=True)
    assert r.returncode == 2 and "seed0.nc" in r.stderr and not (tmp_path / "c.nc").exists()


def test_lint_clean(study):
    r = subprocess.run(SNAKEMAKE + ["--lint"], cwd=study, capture_output=True, text=True, env=ENV)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]


def test_sigkill_midway_then_resume(tmp_path):
    """Kill the whole run (SIGKILL to its process group) once some packings exist; a restart
    completes the study, keeps every finished packing untouched, leaves no partial file."""
    import signal
    import time

    d = tmp_path / "killed"
    d.mkdir()
    for name in ("Snakefile", "config.yaml", "rules", "schemas", "envs", "profiles", "report",
                 "src", "tests"):
        src = ROOT / name
        (shutil.copytree if src.is_dir() else shutil.copy)(src, d / name)
    proc = subprocess.Popen(SNAKEMAKE + ["-j2", "--configfile", "tests/config.tiny.yaml"], cwd=d,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True, env=ENV)
    packs = d / TINY / "packings"
    deadline = time.time() + 120
    while time.time() < deadline and len(list(packs.rglob("seed*.nc"))) < 3:
        time.sleep(0.2)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    before = {p: p.stat().st_mtime_ns for p in packs.rglob("seed*.nc")}
    assert 3 <= len(before) < 8, "the kill should land in the middle of the packing stage"
    # Snakemake marks a job's outputs incomplete until it records the job as finished; a file
    # renamed into place by a job killed before that record is (correctly) recomputed
    from base64 import urlsafe_b64decode

    marks = d / ".snakemake" / "incomplete"
    in_flight = {d / urlsafe_b64decode(m.name).decode() for m in marks.iterdir() if m.is_file()
                 and m.name != "migration_underway"} if marks.exists() else set()
    arrays = {p: xr.open_dataset(p)["x"].values.copy() for p in before}
    # a killed Snakemake leaves its lock: the user's recovery is --unlock, then the same command
    subprocess.run(SNAKEMAKE + ["--unlock", "--configfile", "tests/config.tiny.yaml"], cwd=d,
                   check=True, capture_output=True, env=ENV)
    r = subprocess.run(SNAKEMAKE + ["-j2", "--configfile", "tests/config.tiny.yaml"], cwd=d,
                       capture_output=True, text=True, env=ENV)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    finished = [p for p in before if p not in in_flight]
    assert finished, "no packing was recorded finished before the kill"
    for p in finished:
        assert p.stat().st_mtime_ns == before[p], f"{p} was finished but redone"
    for p in before:  # redone or not, the content is the same (the packer is deterministic)
        np.testing.assert_array_equal(xr.open_dataset(p)["x"].values, arrays[p])
    assert (d / TINY / "dataset.nc").exists()
    assert not [p for p in (d / "results").rglob(".*tmp-*")], "a temporary file was left"
    for p in (d / "results").rglob("*.nc"):
        xr.open_dataset(p).close()  # every file complete and readable


def test_report_builds(study):
    r = subprocess.run(SNAKEMAKE + ["--configfile", "tests/config.tiny.yaml", "--report",
                                    "results/report.html"], cwd=study, capture_output=True, text=True, env=ENV)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    assert (study / "results" / "report.html").stat().st_size > 10_000


def test_grid_from_the_command_line(study):
    """Every grid key can be set with --config, list elements arriving as strings; the
    figure choices follow the narrowed grid without further keys."""
    jobs = planned(study, "--config", "n_discs=256", "mu=[0.1,1]", "pressures=[1e-4]", "seeds=1")
    assert jobs["pack"] == 2 and jobs["classify"] == 2
    # slip at both mu, elastic at p_min for both mu, soft at fig3d's mu (nearest 0.001: 0.1)
    assert jobs["dynmat"] == 5 and jobs["dos"] == 5 and jobs["vectors"] == 1
    out = smk(study, "-n", "-p", "--config", "n_discs=256", "mu=[0.1,1]", "pressures=[1e-4]",
              "seeds=1").stdout
    assert "results/tiny/packings/N256/mu0.1/p0.0001/seed0.nc" in out
    assert "--mu 0.1" in out  # fig3c and fig3d at the grid value nearest the paper's choices


@pytest.mark.parametrize("entry,key", [("mu=[abc]", "mu"), ("pressures=[-1e-5]", "pressures"),
                                       ("n_discs=1", "n_discs"), ("seeds=0", "seeds"),
                                       ("figures={fig3c_mu: 0.5}", "fig3c_mu"),
                                       ("contact={law: cubic}", "contact.law")])
def test_bad_command_line_config_refused_before_any_job(study, entry, key):
    r = smk(study, "-n", "--config", entry, check=False)
    assert r.returncode != 0 and "Job stats" not in r.stdout
    assert re.search(rf"\b{key}\b", r.stdout + r.stderr), r.stdout[-1500:] + r.stderr[-1500:]


def test_claims_target_builds_the_ledger(study):
    """`snakemake claims` computes only what the ledger adds to the default study (the
    frictionless spectra and the eigenvectors at the smallest p) and writes a page with every
    claim, its test and a verdict from fricjam.studies.ledger.VERDICTS."""
    from fricjam.studies.ledger import CLAIMS, VERDICTS

    jobs = planned(study, "claims")
    n = 2 * 2  # mu x seeds at the smallest p
    assert jobs == {"dynmat": n, "dos": n, "vectors": n - 1, "claims": 1}  # fig4's vectors exist
    smk(study, "-j2", "claims")
    text = (study / TINY / "claims" / "claims.md").read_text()
    ledger = [l for l in text.split("## The ledger")[1].split("\n## ")[0].splitlines() if l.startswith("| ") and l[2].isdigit()]
    assert len(ledger) == len(CLAIMS)
    assert all(l.split(" | ")[2] in VERDICTS for l in ledger)
    # too little data (2 seeds, N = 24) reads "not tested here", never "fails" on nan numbers
    assert not [l for l in ledger if l.split(" | ")[2] == "fails" and "nan" in l.split(" | ")[3]], ledger
    for k in range(1, len(CLAIMS) + 1):
        assert f"\n## {k}. " in text and text.split(f"\n## {k}. ")[1].count("**Test.**") >= 1
    assert planned(study) == {}  # the default target is untouched


def test_a_second_contact_law_runs_the_study_beside_the_hertz_tree(study):
    """`--config 'contact={law: linear_spring}'` runs the whole paper study under
    results/tiny/law-linear_spring/ (packings to figures, logs and timings beside): not one file of
    the Hertz study changes, and the default study's dry run still plans nothing."""
    def files(root):
        return {p: p.stat().st_mtime_ns for p in root.rglob("*") if p.is_file()
                and "law-linear_spring" not in p.parts}

    before = {r: files(study / r) for r in ("results", "logs")}
    assert planned(study) == {}
    law = ["--config", "contact={law: linear_spring}"]
    smk(study, "-j2", *law)
    root = study / TINY / "law-linear_spring"
    ds = xr.open_dataset(root / "dataset.nc")
    assert ds.attrs["contact_law"] == "linear_spring"
    assert ds["w"].attrs["long_name"] == "rescaled frequency omega"
    assert (root / "figures" / "fig1.png").exists()
    assert not [f for f in (root / "figures").iterdir() if not f.name.startswith("fig1.")]  # w's figures: Hertz's unit
    packing = next((root / "packings").rglob("seed0.nc"))
    assert xr.open_dataset(packing).attrs["contact_law"] == "linear_spring"
    assert list((study / "logs" / "tiny" / "law-linear_spring" / "pack").rglob("*.log"))
    assert list((study / "logs" / "timings" / "tiny" / "law-linear_spring" / "pack").rglob("*.tsv"))
    assert {r: files(study / r) for r in ("results", "logs")} == before
    assert planned(study) == {} and planned(study, *law) == {}
