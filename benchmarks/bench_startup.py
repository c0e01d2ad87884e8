"""Start-up cost of a `fricjam pack` process: cold numba cache (first call compiles) against
warm cache (a second process loads the compiled kernels), with `python -c pass` and
`python -m fricjam --help` as baselines measured in the same run.

    python benchmarks/bench_startup.py --repeats 5
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time


def timed(cmd, env):
    t = time.perf_counter()
    subprocess.run(cmd, env=env, check=True, capture_output=True)
    return time.perf_counter() - t


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--out", default="benchmarks/results/startup.json")
    a = ap.parse_args()
    tiny = [sys.executable, "-m", "fricjam", "pack", "--n", "16", "--mu", "0.3", "--p", "1e-3",
            "--seed", "0"]
    res = {"python_pass": [], "fricjam_help": [], "pack_cold_cache": [], "pack_warm_cache": []}
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(a.repeats):
            env = dict(os.environ, NUMBA_CACHE_DIR=os.path.join(tmp, f"cache{k}"))
            out = ["--out", os.path.join(tmp, "pk.nc")]
            res["python_pass"].append(timed([sys.executable, "-c", "pass"], env))
            res["fricjam_help"].append(timed([sys.executable, "-m", "fricjam", "--help"], env))
            res["pack_cold_cache"].append(timed(tiny + out, env))
            res["pack_warm_cache"].append(timed(tiny + out, env))
    med = {k: statistics.median(v) for k, v in res.items()}
    for k, v in med.items():
        print(f"{k:18s} median {v:6.2f} s  (runs: {', '.join(f'{x:.2f}' for x in res[k])})")
    print(f"compilation paid by a cold process: {med['pack_cold_cache'] - med['pack_warm_cache']:.2f} s; "
          f"warm pack start-up over bare python: {med['pack_warm_cache'] - med['python_pass']:.2f} s")
    os.makedirs(os.path.dirname(a.out), exist_ok=True)
    with open(a.out, "w") as f:
        json.dump(dict(runs=res, median=med), f, indent=1)


if __name__ == "__main__":
    main()
