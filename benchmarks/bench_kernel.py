"""Cost of the force-and-integration kernel per particle-step at a jammed state.

Prepares one jammed packing (N, mu, p below), then times `run_chunk` (velocity Verlet +
Hertz-Mindlin-Coulomb forces + neighbour-list checks) over `--steps` steps, `--repeats`
times, on one core (thread CPU time, robust to a busy second core). Baselines in the same run,
alternated with it: the same pair forces in plain NumPy (`pair_forces_numpy`), and, with
`--baseline REV`, the kernel of an earlier git revision (its contacts, neighbors and integrate
modules loaded from git into a private package), started from the same state, whose
trajectory is checked to be bit-identical.

    python benchmarks/bench_kernel.py --n 1000                      # prints; writes nothing
    python benchmarks/bench_kernel.py --n 1000 --out benchmarks/results/kernel.json   # the record
    python benchmarks/bench_kernel.py --n 1000 --repeats 7 --baseline c83acd2
    python benchmarks/bench_kernel.py --n 1000 --integrator fire --baseline cb1a1a9
"""
import argparse
import copy
import importlib
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

from fricjam.packer.contacts import pair_forces_numpy
from fricjam.packer.integrate import TINY
from fricjam.packer.pack import jammed_preparation
from fricjam.params import ProtocolParams

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def baseline_kernel(rev: str, tmp: str):
    """The integrate module of git revision rev, as the private package fricjam_base_<rev>."""
    name = f"fricjam_base_{rev}"
    pkg = os.path.join(tmp, name)
    os.makedirs(pkg, exist_ok=True)
    open(os.path.join(pkg, "__init__.py"), "w").close()
    for mod in ("contacts", "neighbors", "integrate", "contactset"):
        r = subprocess.run(["git", "show", f"{rev}:src/fricjam/{mod}.py"], cwd=ROOT,
                           capture_output=True, text=True)
        if r.returncode:
            continue  # a module that did not exist yet
        src = r.stdout
        for m in ("contacts", "neighbors", "contactset"):
            src = src.replace(f"from fricjam.{m} import", f"from {name}.{m} import")
        with open(os.path.join(pkg, f"{mod}.py"), "w") as f:
            f.write(src)
    sys.path.insert(0, tmp)
    return importlib.import_module(f"{name}.integrate")


def advance_with(mod, st, nsteps):
    """st.advance (mod None), or the same steps through an earlier revision's integrate
    module mod: its bundle interface (Particles, Consts; run_chunk_fire under FIRE) from
    219d06d on, before that run_chunk with loose arguments (damped or FIRE in one)."""
    if mod is None:
        st.advance(nsteps)
        return
    if hasattr(mod, "Particles"):
        law = importlib.import_module(mod.__name__.replace(".integrate", ".contacts")).Law
        K = mod.Consts(law(*st.setup.consts.law), *st.setup.consts[1:len(mod.Consts._fields)])
        args = (nsteps, mod.Particles(*st.particles()), st.box, (st.pi, st.pj), st.ft, st.ref, K)
        if st.setup.fire:
            pairs, st.ft, st.ref, _ = mod.run_chunk_fire(*args, st.fire_state, None)
        else:
            pairs, st.ft, st.ref, _ = mod.run_chunk(*args, None)
        st.pi, st.pj = pairs
        return
    fn = mod.run_chunk
    su = st.setup
    c, pr = su.contact, su.protocol
    out = fn(nsteps, st.x, st.y, st.th, st.vx, st.vy, st.w, st.fx, st.fy, st.tau, st.R,
             st.inv_m, st.inv_I, st.box, (st.pi, st.pj), st.ft, st.ref, c.kn0, c.kappa, c.mu,
             su.gamma_n, su.gamma_t, su.gamma_g, su.dt, su.p, pr.barostat_rate / su.tau_c,
             (2.0 / 3.0) * su.delta_p / (pr.barostat_time * su.tau_c), pr.skin, st.fire_state)
    st.pi, st.pj, st.ft = out[0], out[1], out[2]
    st.ref = (out[3], out[4])


def same_trajectory(cur, base):
    """(True if the two end states are equal to the bit, the number of velocities that are
    subnormal in base and zero in cur). Positions, angles, forces, torques, history and FIRE
    state must match exactly; a velocity may differ only where the baseline's is below
    2^-1022 and the current one is a zero (integrate._flush)."""
    same = all(np.array_equal(getattr(cur, v), getattr(base, v))
               for v in ("x", "y", "th", "fx", "fy", "tau", "ft", "fire_state"))
    flushed = 0
    for v in ("vx", "vy", "w"):
        c, b = getattr(cur, v), getattr(base, v)
        sub = (np.abs(b) < TINY) & (b != 0.0)
        same &= bool(np.array_equal(c[~sub], b[~sub]) and np.all(c[sub] == 0.0))
        flushed += int(sub.sum())
    return same, flushed


def timed(fn, st0, steps, n):
    """(thread CPU time, wall time) per particle-step in us, and the final state."""
    st = copy.deepcopy(st0)
    advance_with(fn, st, 10)
    t, w = time.thread_time(), time.perf_counter()
    advance_with(fn, st, steps)
    return ((time.thread_time() - t) / (steps * n) * 1e6, (time.perf_counter() - w) / (steps * n) * 1e6), st


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=1000)
    ap.add_argument("--mu", type=float, default=0.3)
    ap.add_argument("--p", type=float, default=1e-4)
    ap.add_argument("--skin", type=float, default=ProtocolParams().skin)
    ap.add_argument("--integrator", choices=("damped", "fire"), default="damped",
                    help="the step timed: damped (the default protocol) or FIRE")
    ap.add_argument("--steps", type=int, default=5000)
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--baseline", default=None, help="git revision whose kernel to time alongside")
    ap.add_argument("--out", default=None,
                    help="write the result as JSON here (the tracked record: benchmarks/results/kernel.json); "
                         "default: print only, so a speed check beside a time changes no file")
    a = ap.parse_args()
    st0 = jammed_preparation(a.n, a.mu, a.p, 1, skin=a.skin, integrator=a.integrator)
    kernels = {"current": None}
    with tempfile.TemporaryDirectory() as tmp:
        if a.baseline:
            kernels[f"baseline {a.baseline}"] = baseline_kernel(a.baseline, tmp)
        per = {k: [] for k in kernels}
        wall = {k: [] for k in kernels}
        ends = {}
        for _ in range(a.repeats):  # alternated, so that machine noise hits all alike
            for k, fn in kernels.items():
                (t, w), ends[k] = timed(fn, st0, a.steps, a.n)
                per[k].append(t)
                wall[k].append(w)
    identical, flushed = None, None
    if a.baseline:
        identical, flushed = same_trajectory(ends["current"], ends[f"baseline {a.baseline}"])
    c = st0.setup.contact
    base = []
    for _ in range(a.repeats):
        t = time.thread_time()
        for _ in range(20):
            pair_forces_numpy(st0.x, st0.y, st0.vx, st0.vy, st0.w, st0.R, st0.L, 0.0, st0.pi,
                              st0.pj, st0.ft, c.kn0, c.kappa, c.mu, 0.0, 0.0, st0.setup.dt)
        base.append((time.thread_time() - t) / (20 * a.n) * 1e6)
    med = {k: statistics.median(v) for k, v in per.items()}
    wmed = {k: statistics.median(v) for k, v in wall.items()}
    bmed = statistics.median(base)
    for k, v in per.items():
        print(f"{k:22s} N={a.n} mu={a.mu} p={a.p} skin={a.skin} {a.integrator}: {med[k]:.4f} us/particle-step "
              f"CPU (median of {a.repeats}; min {min(v):.4f} max {max(v):.4f}), {wmed[k]:.4f} wall; "
              f"ratio to current {med[k] / med['current']:.3f}")
    print(f"NumPy forces alone {bmed:.3f} us/particle ({bmed / med['current']:.1f}x the current kernel); "
          f"{st0.pi.size} pairs in list" + ("" if identical is None else f"; trajectories bit-identical: {identical}"
                                           f" ({flushed} subnormal velocities of the baseline are 0 here)"))
    res = dict(n=a.n, mu=a.mu, p=a.p, skin=a.skin, integrator=a.integrator, steps=a.steps, repeats=a.repeats,
               us_per_particle_step_median=med, us_per_particle_step_all=per,
               wall_us_per_particle_step_median=wmed, wall_us_per_particle_step_all=wall,
               numpy_forces_only_us_per_particle_median=bmed, pairs_in_list=int(st0.pi.size),
               bit_identical_to_baseline=identical,
               baseline_subnormal_velocities_flushed=flushed, cpu=os.cpu_count())
    if a.out:
        os.makedirs(os.path.dirname(a.out) or ".", exist_ok=True)
        with open(a.out, "w") as f:
            json.dump(res, f, indent=1)


if __name__ == "__main__":
    main()
