"""The workflow through a real SLURM (a single-node cluster on this machine, tests/slurm/
cluster.sh): the tiny study gives the same dataset as a local -j2 run, value for value, and a
run whose jobs are cancelled and whose Snakemake is killed completes on a rerun without
redoing what had finished."""
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from base64 import urlsafe_b64encode
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

ROOT = Path(__file__).resolve().parents[2]
CLUSTER = ROOT / "tests" / "slurm" / "cluster.sh"
SNAKEMAKE = [sys.executable, "-m", "snakemake"]
ENV = dict(os.environ, PATH=os.path.dirname(sys.executable) + os.pathsep + os.environ.get("PATH", ""))
# The tiny study at one mu (4 packings; 17 SLURM jobs instead of 25): each job starts
# Snakemake and fricjam on the node, which is what the SLURM tests spend their time on.
TINY = ["--configfile", "tests/config.tiny.yaml", "--config", "mu=[0.3]"]
# The profile waits 20 s before the first status check and the plugin adds 10 s to every
# round that sees no finished job (fine on a real cluster, where jobs take minutes); the tiny
# study's jobs take seconds, so the tests poll from 2 s (most of their time was waiting).
SLURM = ["--workflow-profile", "profiles/slurm", "--slurm-init-seconds-before-status-checks", "2"] + TINY
# per-packing wall times differ between any two runs; everything else must be identical
TIMINGS = {"wall_time_s"}

pytestmark = pytest.mark.slurm


def _cluster_or_skip(tmp_path_factory):
    if os.geteuid() != 0:
        pytest.skip("a local SLURM needs root (daemons, apt): run as root, as CI does")
    try:
        import snakemake_executor_plugin_slurm  # noqa: F401
    except ImportError:
        pytest.skip('the SLURM executor plugin is an extra: pip install -e ".[slurm]"')
    subprocess.run([str(CLUSTER), "install"], check=True)
    return tmp_path_factory.mktemp("slurm")


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    d = _cluster_or_skip(tmp_path_factory)
    subprocess.run([str(CLUSTER), "start", str(d)], check=True)
    yield d
    subprocess.run([str(CLUSTER), "stop", str(d)], check=False)


def workdir(tmp: Path, name: str) -> Path:
    d = tmp / name
    d.mkdir()
    for item in ("Snakefile", "config.yaml", "rules", "schemas", "envs", "profiles", "report", "src", "tests"):
        src = ROOT / item
        (shutil.copytree if src.is_dir() else shutil.copy)(src, d / item)
    return d


def run(cwd, args, check=True, **kw):
    r = subprocess.run(SNAKEMAKE + args, cwd=cwd, capture_output=True, text=True, env=ENV, **kw)
    if check and r.returncode != 0:
        raise AssertionError(r.stdout[-3000:] + r.stderr[-3000:])
    return r


def slurm_job_ids(text: str):
    return re.findall(r"submitted with SLURM jobid (\d+)", text)


def assert_same_dataset(a: Path, b: Path):
    da, db = xr.open_dataset(a), xr.open_dataset(b)
    assert set(da.variables) == set(db.variables)
    for v in da.variables:
        if v in TIMINGS:
            continue
        np.testing.assert_array_equal(da[v].values, db[v].values, err_msg=v)
    assert {k: v for k, v in da.attrs.items()} == {k: v for k, v in db.attrs.items()}


def test_slurm_dataset_equals_local(cluster, tmp_path):
    local, remote = workdir(tmp_path, "local"), workdir(tmp_path, "slurm")
    run(local, ["-j2"] + TINY)
    t = time.perf_counter()
    r = run(remote, SLURM)
    elapsed = time.perf_counter() - t
    jobs = slurm_job_ids(r.stdout + r.stderr)
    print(f"SLURM run: {len(jobs)} SLURM jobs, {elapsed:.0f} s")
    # 4 packings, 4 group jobs (classify + dynamical matrices + spectra of one point),
    # the dataset and the 8 figures
    assert len(jobs) == 17, len(jobs)
    assert_same_dataset(local / "results" / "tiny" / "dataset.nc", remote / "results" / "tiny" / "dataset.nc")


def _wait_for_empty_queue(timeout=120):
    """scancel only signals the jobs: wait until they have left the queue, so that nothing a
    cancelled job does while it winds down can change the files after we look at them."""
    deadline = time.time() + timeout
    while time.time() < deadline:
        q = subprocess.run(["squeue", "-h", "-u", "root"], capture_output=True, text=True)
        if q.returncode == 0 and not q.stdout.strip():
            return
        time.sleep(0.5)
    raise AssertionError("cancelled SLURM jobs are still in the queue after %d s" % timeout)


def _queued_jobs():
    """The ids of the jobs in the SLURM queue (pending or running); [] if squeue fails."""
    q = subprocess.run(["squeue", "-h", "-u", "root", "-o", "%i"], capture_output=True, text=True)
    return q.stdout.split() if q.returncode == 0 else []


def _recorded_finished(d: Path, outputs):
    """The outputs that Snakemake recorded as finished: a metadata record and no incomplete
    marker (a job that completed on the cluster after Snakemake was killed has neither)."""
    key = lambda p: urlsafe_b64encode(str(p.relative_to(d)).encode()).decode()
    meta, marks = d / ".snakemake" / "metadata", d / ".snakemake" / "incomplete"
    return [p for p in outputs if (meta / key(p)).is_file() and not (marks / key(p)).exists()]


def test_slurm_cancel_kill_and_resume(cluster, tmp_path):
    """Kill Snakemake and cancel its jobs once some packings are recorded as finished and
    jobs are still in the queue; the rerun completes, and every output that Snakemake had
    recorded as finished is left untouched.

    The moment is chosen by state, not by time: on an idle machine all 4 tiny packings can
    finish before Snakemake's first status check, so "fewer than 4 packings exist" is not a
    condition one can wait for; "2 recorded and at least one job queued or running" is (the
    per-point group jobs follow the packings)."""
    d = workdir(tmp_path, "resume")
    proc = subprocess.Popen(SNAKEMAKE + SLURM, cwd=d, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True, env=ENV)
    packs = d / "results" / "tiny" / "packings"
    deadline, live = time.time() + 300, []
    while time.time() < deadline and proc.poll() is None:
        if len(_recorded_finished(d, packs.rglob("seed*.nc"))) >= 2:
            live = _queued_jobs()
            if live:
                break
        time.sleep(0.2)
    os.killpg(proc.pid, signal.SIGKILL)  # first Snakemake (it would delete a failed job's output)
    proc.wait()
    subprocess.run(["scancel", "--user", "root"], check=False)  # then its jobs on the cluster
    _wait_for_empty_queue()  # a cancelled job removes the output it had not reported yet
    before = {p: p.stat().st_mtime_ns for p in (d / "results").rglob("*.nc")}
    assert live, "the cancel should land mid-study: no job was queued when Snakemake was killed"
    assert not (d / "results" / "tiny" / "dataset.nc").exists(), "the study had finished before the cancel"
    finished = _recorded_finished(d, before)
    assert len(finished) >= 2, "the packings recorded as finished before the cancel are gone"
    run(d, ["--unlock"] + TINY)
    r = run(d, SLURM)
    for p in finished:
        assert p.stat().st_mtime_ns == before[p], f"{p} had finished but was redone"
    assert (d / "results" / "tiny" / "dataset.nc").exists()
    assert 0 < len(slurm_job_ids(r.stdout + r.stderr)) < 17
    assert not [p for p in (d / "results").rglob(".*tmp-*")], "a temporary file was left"
