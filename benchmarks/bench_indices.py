"""numba's negative-index fix-up, measured: one triad a[k] = b[k] + 0.5 c[k] + r over half of
an array of --n doubles, from its midpoint over signed and over unsigned (np.uint64) indices,
over the whole array from 0, and on two threads (each half), signed and unsigned. Medians of
--repeats timings of 2000 sweeps inside compiled code (no call overhead), in microseconds per
sweep. The kernels of fricjam index with np.uint64 wherever a loop does not start at 0
(benchmarks/RESULTS.md §22.1).

    python benchmarks/bench_indices.py --n 64000
"""
import argparse
import json
import os
import statistics
import time

import numba
import numpy as np


@numba.njit
def _span(a, b, c, lo, hi, reps):
    for r in range(reps):
        for k in range(lo, hi):
            a[k] = b[k] + 0.5 * c[k] + r


@numba.njit
def _span_u(a, b, c, lo, hi, reps):
    for r in range(reps):
        for k in range(np.uint64(lo), np.uint64(hi)):
            a[k] = b[k] + 0.5 * c[k] + r


@numba.njit
def whole(a, b, c, reps):
    _span(a, b, c, 0, a.shape[0], reps)


@numba.njit
def upper_half(a, b, c, reps):
    _span(a, b, c, a.shape[0] // 2, a.shape[0], reps)


@numba.njit
def upper_half_u(a, b, c, reps):
    _span_u(a, b, c, a.shape[0] // 2, a.shape[0], reps)


@numba.njit(parallel=True)
def halves_threads(a, b, c, reps):
    n = a.shape[0]
    for t in numba.prange(2):
        _span(a, b, c, t * n // 2, (t + 1) * n // 2, reps)


@numba.njit(parallel=True)
def halves_threads_u(a, b, c, reps):
    n = a.shape[0]
    for t in numba.prange(2):
        _span_u(a, b, c, t * n // 2, (t + 1) * n // 2, reps)


CASES = {"whole array from 0, 1 thread": whole,
         "upper half, signed indices, 1 thread": upper_half,
         "upper half, unsigned indices, 1 thread": upper_half_u,
         "both halves on 2 threads, signed": halves_threads,
         "both halves on 2 threads, unsigned": halves_threads_u}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=64000)
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--sweeps", type=int, default=2000)
    ap.add_argument("--out", default="benchmarks/results/indices.json")
    a = ap.parse_args()
    numba.set_num_threads(min(2, numba.config.NUMBA_NUM_THREADS))
    rng = np.random.default_rng(0)
    x, y, z = np.zeros(a.n), rng.random(a.n), rng.random(a.n)
    out = {}
    for name, f in CASES.items():
        f(x, y, z, 2)
        runs = []
        for _ in range(a.repeats):
            t = time.perf_counter()
            f(x, y, z, a.sweeps)
            runs.append((time.perf_counter() - t) / a.sweeps * 1e6)
        out[name] = statistics.median(runs)
        print(f"{name:40s} {out[name]:8.2f} us per sweep (n = {a.n})")
    os.makedirs(os.path.dirname(a.out), exist_ok=True)
    with open(a.out, "w") as fh:
        json.dump(dict(n=a.n, us_per_sweep=out), fh, indent=1)


if __name__ == "__main__":
    main()
