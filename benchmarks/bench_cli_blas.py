"""`fricjam dos` by hand against the study's job on the same matrix, with both cores busy (issue #38).

A Snakemake job runs `python -m fricjam dos ...` under the Snakefile's shell prefix
`export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1`; by hand the command line
now sets the same (fricjam.cli.BLAS_ENV) where the user has not. This script times, on slip
matrices of N = 256 and 1000 (packed, classified and assembled by the command line first):

* `by hand`: the command as a user types it, with no BLAS variable in the environment;
* `study job`: the same command under the Snakefile's prefix (the job's environment);
* `2 BLAS threads`: OPENBLAS_NUM_THREADS=2, what a by-hand run used on this 2-core machine
  before the command line set its own (OpenBLAS's default: one thread per core).

while `--busy` processes (default 2, one per core) spin, so that the machine is as busy as during
a study. Runs are interleaved; each row gives the median and range of the process's wall time and
of the eigensolver's own time (`eigen_time_s` of the modes file), and the ratio of the medians to
the study job's, measured in the same run.

    python benchmarks/bench_cli_blas.py --repeats 5 --out benchmarks/results/cli_blas.json
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from fricjam.store.records import read_modes

FRICJAM = [sys.executable, "-m", "fricjam"]
BLAS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")
VARIANTS = {
    "by hand": {},
    "study job": {k: "1" for k in BLAS},
    "2 BLAS threads": {"OPENBLAS_NUM_THREADS": "2"},
}


def environment(extra: dict) -> dict:
    env = {k: v for k, v in os.environ.items() if k not in BLAS}
    return {**env, **extra}


def matrix(folder: Path, n: int) -> Path:
    """A slip matrix of one packing of N = n (mu = 0.3, p = 1e-4, seed 1), made by the command line."""
    pk, cl, D = (folder / f"{k}{n}.nc" for k in ("pk", "cl", "D"))
    for argv in (["pack", "--n", str(n), "--mu", "0.3", "--p", "1e-4", "--seed", "1", "--out", str(pk)],
                 ["classify", str(pk), "--out", str(cl)],
                 ["dynmat", str(pk), "--classes", str(cl), "--treatment", "slip", "--out", str(D)]):
        subprocess.run(FRICJAM + argv, check=True, capture_output=True, env=environment({}))
    return D


def time_dos(D: Path, out: Path, env: dict) -> tuple[float, float]:
    """(wall time of the process, eigen_time_s of its modes file) of one `fricjam dos`."""
    t0 = time.perf_counter()
    subprocess.run(FRICJAM + ["dos", str(D), "--out", str(out)], check=True, capture_output=True, env=env)
    wall = time.perf_counter() - t0
    return wall, float(read_modes(str(out)).attrs["eigen_time_s"])


def spinners(k: int):
    return [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(k)]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[256, 1000])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--busy", type=int, default=2, help="spinning processes during the timings")
    ap.add_argument("--out", default="benchmarks/results/cli_blas.json")
    a = ap.parse_args(argv)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        mats = {n: matrix(folder, n) for n in a.sizes}
        load = spinners(a.busy)
        try:
            time.sleep(1.0)
            runs = {(n, v): [] for n in a.sizes for v in VARIANTS}
            for _ in range(a.repeats):
                for n in a.sizes:
                    for v, extra in VARIANTS.items():
                        runs[(n, v)].append(time_dos(mats[n], folder / "modes.nc", environment(extra)))
        finally:
            for p in load:
                p.kill()
    for n in a.sizes:
        base = statistics.median(w for w, _ in runs[(n, "study job")])
        base_e = statistics.median(e for _, e in runs[(n, "study job")])
        for v in VARIANTS:
            wall, eig = [w for w, _ in runs[(n, v)]], [e for _, e in runs[(n, v)]]
            rows.append(dict(N=n, variant=v, env=VARIANTS[v], wall_s=wall, eigen_s=eig,
                             wall_median_s=statistics.median(wall), eigen_median_s=statistics.median(eig),
                             wall_ratio=statistics.median(wall) / base,
                             eigen_ratio=statistics.median(eig) / base_e))
    print(f"fricjam dos, slip matrix, mu = 0.3, p = 1e-4; {a.busy} spinning processes; "
          f"median of {a.repeats} (range); ratio of medians to the study job's")
    print(f"{'N':>5} {'variant':<15} {'wall s':>22} {'ratio':>6} {'eigensolver s':>24} {'ratio':>6}")
    for r in rows:
        print(f"{r['N']:>5} {r['variant']:<15} {r['wall_median_s']:8.3f} ({min(r['wall_s']):.3f}-"
              f"{max(r['wall_s']):.3f}) {r['wall_ratio']:6.2f} {r['eigen_median_s']:8.3f} "
              f"({min(r['eigen_s']):.3f}-{max(r['eigen_s']):.3f}) {r['eigen_ratio']:6.2f}")
    Path(a.out).parent.mkdir(parents=True, exist_ok=True)
    Path(a.out).write_text(json.dumps(dict(command="python benchmarks/bench_cli_blas.py " + " ".join(
        argv if argv is not None else sys.argv[1:]), machine=platform.processor() or platform.machine(),
        cores=os.cpu_count(), busy=a.busy, repeats=a.repeats, rows=rows), indent=1) + "\n")


if __name__ == "__main__":
    main()
