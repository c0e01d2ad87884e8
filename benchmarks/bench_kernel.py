"""Cost of the force-and-integration kernel per particle-step at a jammed state.

Prepares one jammed packing (N, mu, p below), then times `run_chunk` (velocity Verlet +
Hertz-Mindlin-Coulomb forces + neighbour-list checks) over `--steps` steps, `--repeats`
times, on one core. Baseline in the same run: one NumPy evaluation of the same pair forces
(`pair_forces_numpy`), so the ratio is robust to machine noise.

    python benchmarks/bench_kernel.py --n 1000 --repeats 7
"""
import argparse
import json
import os
import statistics
import time

import numpy as np

from fricjam.contacts import pair_forces_numpy
from fricjam.pack import Preparation
from fricjam.params import ContactParams, ProtocolParams


def jammed_state(n, mu, p, seed):
    st = Preparation(n, seed, ContactParams(mu=mu), p, ProtocolParams())
    while st.steps < 2_000_000:
        st.advance(2000)
        s = st.static_state()
        if abs(s["p"] / p - 1) < 1e-2 and s["f_res"] < 1e-2 * s["mean_fn"]:
            break
    return st


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=1000)
    ap.add_argument("--mu", type=float, default=0.3)
    ap.add_argument("--p", type=float, default=1e-4)
    ap.add_argument("--steps", type=int, default=5000)
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--out", default="benchmarks/results/kernel.json")
    a = ap.parse_args()
    st = jammed_state(a.n, a.mu, a.p, 1)
    st.advance(10)  # compiled already; warm caches
    per = []
    for _ in range(a.repeats):
        t = time.perf_counter()
        st.advance(a.steps)
        per.append((time.perf_counter() - t) / (a.steps * a.n) * 1e6)
    c = st.contact
    base = []
    for _ in range(a.repeats):
        t = time.perf_counter()
        for _ in range(20):
            pair_forces_numpy(st.x, st.y, st.vx, st.vy, st.w, st.R, st.L, 0.0, st.pi, st.pj,
                              st.ft, c.kn0, c.kappa, c.mu, 0.0, 0.0, st.dt)
        base.append((time.perf_counter() - t) / (20 * a.n) * 1e6)
    med, bmed = statistics.median(per), statistics.median(base)
    res = dict(n=a.n, mu=a.mu, p=a.p, steps=a.steps, repeats=a.repeats,
               us_per_particle_step_median=med, us_per_particle_step_all=per,
               numpy_forces_only_us_per_particle_median=bmed, ratio_numpy_over_kernel=bmed / med,
               pairs_in_list=int(st.pi.size), cpu=os.cpu_count())
    print(f"N={a.n} mu={a.mu} p={a.p}: kernel {med:.4f} us/particle-step (median of {a.repeats}; "
          f"min {min(per):.4f} max {max(per):.4f}); NumPy forces alone {bmed:.3f} us/particle "
          f"({bmed / med:.1f}x slower); {st.pi.size} pairs in list")
    os.makedirs(os.path.dirname(a.out), exist_ok=True)
    with open(a.out, "w") as f:
        json.dump(res, f, indent=1)


if __name__ == "__main__":
    main()
