"""Cost of the contact dashpots per particle-step, and per unit of simulated time.

From one jammed packing (fricjam.packer.pack.jammed_preparation, N, mu, p below) the damped step is
timed (thread CPU time, one core) with: the drag alone (the default protocol's step, the
baseline), the pairwise exact dashpot substep (fricjam.packer.integrate.dashpot_sweep, dt = c_dt
tau_c) and the explicit dashpots (forces of the step, dt capped by fricjam.packer.pack.dashpot_dt),
each gamma_n = gamma_t = --gamma in the units of the contact at the packing's pressure,
alternated over --repeats runs so that machine noise hits all alike. The cost per unit of
simulated time divides by dt: the explicit update's cap is most of its cost.

    python benchmarks/bench_dashpots.py --n 1000 --gamma 0.5 --repeats 7
"""
import argparse
import copy
import json
import math
import os
import statistics
import time

from fricjam.packer.contacts import Law
from fricjam.packer.integrate import run_chunk
from fricjam.packer.pack import dashpot_dt, jammed_preparation
from fricjam.params import R_MIN


def consts_for(st, kind, gamma):
    """The step's constants (and dt) for kind in drag, pairwise, explicit."""
    K = st.setup.consts
    damp = math.pi * R_MIN**2 / st.setup.tau_c  # sqrt(m_min k_n(delta_p)) = m_min / tau_c
    g = gamma * damp
    if kind == "drag":
        return K
    if kind == "pairwise":
        return K._replace(dash_n=g, dash_t=g)
    law = Law(*K.law[:3], g, g)
    return K._replace(law=law, dt=min(K.dt, dashpot_dt(g, g)))


def timed(st0, K, steps, n):
    st = copy.deepcopy(st0)
    args = lambda k: (k, st.particles(), st.box, (st.pi, st.pj), st.ft, st.ref, K, None)  # noqa: E731
    pairs, st.ft, st.ref, _ = run_chunk(*args(10))
    st.pi, st.pj = pairs
    t = time.thread_time()
    run_chunk(*args(steps))
    return (time.thread_time() - t) / (steps * n) * 1e6


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=1000)
    ap.add_argument("--mu", type=float, default=0.3)
    ap.add_argument("--p", type=float, default=1e-4)
    ap.add_argument("--gamma", type=float, default=0.5, help="gamma_n = gamma_t [sqrt(m_min k_n(delta_p))]")
    ap.add_argument("--steps", type=int, default=4000)
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--out", default="benchmarks/results/dashpots.json")
    a = ap.parse_args()
    st0 = jammed_preparation(a.n, a.mu, a.p, 1)
    kinds = ("drag", "pairwise", "explicit")
    Ks = {k: consts_for(st0, k, a.gamma) for k in kinds}
    per = {k: [] for k in kinds}
    for _ in range(a.repeats):
        for k in kinds:
            per[k].append(timed(st0, Ks[k], a.steps, a.n))
    med = {k: statistics.median(v) for k, v in per.items()}
    res = dict(n=a.n, mu=a.mu, p=a.p, gamma=a.gamma, steps=a.steps, repeats=a.repeats, rows=[])
    print(f"N={a.n} mu={a.mu} p={a.p} gamma_n = gamma_t = {a.gamma} [sqrt(m_min k_n(delta_p))], "
          f"median of {a.repeats}, thread CPU time")
    print(f"{'step':10s} {'us/particle-step':>17s} {'ratio':>6s} {'dt/tau_c':>9s} {'us/particle/tau_c':>18s} {'ratio':>6s}")
    tau = st0.setup.tau_c
    for k in kinds:
        dt = Ks[k].dt / tau
        row = dict(step=k, us_per_particle_step=med[k], all=per[k], ratio=med[k] / med["drag"],
                   dt_over_tau_c=dt, us_per_particle_tau_c=med[k] / dt,
                   time_ratio=(med[k] / dt) / (med["drag"] / Ks["drag"].dt * tau))
        res["rows"].append(row)
        print(f"{k:10s} {med[k]:17.4f} {row['ratio']:6.2f} {dt:9.4f} {row['us_per_particle_tau_c']:18.4f} "
              f"{row['time_ratio']:6.2f}")
    os.makedirs(os.path.dirname(a.out), exist_ok=True)
    with open(a.out, "w") as f:
        json.dump(res, f, indent=1)


if __name__ == "__main__":
    main()
