"""The threaded kernel against the serial one: microseconds per particle-step and wall time of
a run, at several N, for each thread count, side by side in one run (alternated, median of
--repeats), with the states checked bit-identical after every run.

A jammed N = 1000 packing at p = 1e-4 (mu = 0.3) and its k x k periodic tilings (as
benchmarks/bench_lammps.py) are advanced by Preparation.advance (the whole step: particle
passes, forces, Verlet list, barostat) for --steps steps per 1000 discs. Wall time, since
threads are what is measured; the machine's other load shows up as spread (min and max are
printed beside the median).

    python benchmarks/bench_threads.py --n 1000 4000 16000 64000 --threads 1 2 --repeats 5
"""
import argparse
import copy
import dataclasses
import json
import os
import statistics
import time

import numba
import numpy as np

from fricjam.peers.lammps_peer import tile_preparation
from fricjam.packer.pack import jammed_preparation, use_threads

STATE = ("x", "y", "th", "vx", "vy", "w", "fx", "fy", "tau", "ft", "pi", "pj", "box")


def run(st0, threads, nsteps):
    """Wall seconds of nsteps steps on a copy of st0 with `threads` threads, and the copy."""
    use_threads(threads)
    numba.set_num_threads(threads)
    st = copy.deepcopy(st0)
    st.setup = dataclasses.replace(st.setup, threads=threads)
    st.advance(2)  # first call of this thread count: the threading layer starts
    t = time.perf_counter()
    st.advance(nsteps)
    return time.perf_counter() - t, st


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, nargs="+", default=[1000, 4000, 16000, 64000])
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--steps", type=int, default=1000, help="steps per run at N = 1000 (fewer at larger N)")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--out", default="benchmarks/results/threads.json")
    a = ap.parse_args()
    base = jammed_preparation()
    base.advance(10)
    out = {}
    for n in a.n:
        k = int(round(np.sqrt(n / base.setup.n)))
        st0 = base if k == 1 else tile_preparation(base, k)
        nsteps = max(100, a.steps * 1000 // st0.setup.n)
        wall = {t: [] for t in a.threads}
        identical = True
        for _ in range(a.repeats):
            ends = {}
            for t in a.threads:
                w, ends[t] = run(st0, t, nsteps)
                wall[t].append(w)
            ref = ends[a.threads[0]]
            identical &= all(np.array_equal(getattr(ref, v), getattr(e, v)) for e in ends.values()
                             for v in STATE)
        med = {t: statistics.median(v) for t, v in wall.items()}
        us = {t: m / (nsteps * st0.setup.n) * 1e6 for t, m in med.items()}
        t1 = a.threads[0]
        print(f"N = {st0.setup.n:6d}, {nsteps} steps: " + "; ".join(
            f"T={t} {us[t]:.4f} us/particle-step ({med[t]:.2f} s, min {min(wall[t]):.2f} max "
            f"{max(wall[t]):.2f}; x{med[t1] / med[t]:.2f} vs T={t1})" for t in a.threads)
            + f"; states bit-identical: {identical}")
        out[str(st0.setup.n)] = dict(steps=nsteps, wall_s=wall, wall_median_s=med,
                               us_per_particle_step_median=us, speedup_vs_first={
                                   t: med[t1] / med[t] for t in a.threads},
                               bit_identical=bool(identical), pairs=int(st0.pi.size))
    out["cpu_count"] = os.cpu_count()
    out["threading_layer"] = numba.threading_layer()
    os.makedirs(os.path.dirname(a.out), exist_ok=True)
    with open(a.out, "w") as f:
        json.dump(out, f, indent=1)


if __name__ == "__main__":
    main()
