"""Microseconds per particle-step of fricjam's kernel and of LAMMPS's two granular pair styles
on the same jammed packing, one core each, runs alternated, median of --repeats.

A jammed N = 1000 packing at p = 1e-4 (mu = 0.3) is prepared; N = 4000 and 16000 are its 2 x 2
and 4 x 4 periodic tilings (the same local structure, so the same cost per disc). Each code
then advances the same state by --steps steps: fricjam's run_chunk (velocity Verlet, drag,
barostat, Verlet list with skin 0.3); LAMMPS with fix nve/sphere disc, fix enforce2d,
neighbor 0.3 bin, one MPI rank (OMP_NUM_THREADS=1), the pair style set up as fricjam's law
(fricjam.lammps_peer.pair_styles). Wall time of `run` only (setup excluded).

    python benchmarks/bench_lammps.py --n 1000 4000 16000 --repeats 5 --out benchmarks/results/lammps.json
"""
import argparse
import copy
import json
import os
import statistics
import sys
import tempfile
import time

import numpy as np

os.environ.setdefault("OMP_NUM_THREADS", "1")
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from bench_kernel import advance_with, jammed_state  # noqa: E402

from fricjam import lammps_peer as lp  # noqa: E402
from fricjam.integrate import run_chunk  # noqa: E402


def tile(st, k):
    """A Preparation state repeated k x k times (positions, radii, box; velocities zero)."""
    import math

    from fricjam.neighbors import build_pairs

    s = copy.deepcopy(st)
    L = st.L
    off = [(a, b) for a in range(k) for b in range(k)]
    rep = lambda v: np.concatenate([v] * (k * k))  # noqa: E731
    s.x = np.concatenate([st.x + a * L for a, b in off])
    s.y = np.concatenate([st.y + b * L for a, b in off])
    s.R, s.inv_m, s.inv_I, s.m, s.I = (rep(getattr(st, v)) for v in ("R", "inv_m", "inv_I", "m", "I"))
    z = np.zeros(s.x.size)
    s.th, s.vx, s.vy, s.w, s.fx, s.fy, s.tau = (z.copy() for _ in range(7))
    s.n = s.x.size
    s.box = np.array([k * L, 0.0, k * L])
    s.pi, s.pj = build_pairs(s.x, s.y, s.R, k * L, st.protocol.skin)
    s.ft = np.zeros(s.pi.size)
    s.ref = (s.x.copy(), s.y.copy())
    assert math.isclose(s.L, k * L)
    return s


class Lammps:
    def __init__(self, st, style_lines, dt, tmp):
        path = os.path.join(tmp, f"n{st.x.size}.data")
        z = np.zeros(st.x.size)
        lp.write_data(path, st.x, st.y, st.R, st.L, z, z, z)
        self.lmp = lp.open_lammps()
        for line in ["units lj", "dimension 2", "boundary p p p", "atom_style sphere",
                     "atom_modify map array", "comm_modify vel yes", f"read_data {path}",
                     "neighbor 0.3 bin", "neigh_modify delay 0 every 1 check yes", *style_lines,
                     "fix 1 all nve/sphere disc", "fix 2 all enforce2d", f"timestep {dt!r}",
                     "thermo 0", "run 100"]:
            self.lmp.command(line)

    def run(self, steps):
        t = time.perf_counter()
        self.lmp.command(f"run {steps} pre no post no")
        return time.perf_counter() - t


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, nargs="+", default=[1000, 4000, 16000])
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--out", default="benchmarks/results/lammps.json")
    a = ap.parse_args()
    base = jammed_state(1000, 0.3, 1e-4, 1, 0.3)
    res = {}
    with tempfile.TemporaryDirectory() as tmp:
        for n in a.n:
            k = int(round(np.sqrt(n / 1000)))
            st = base if k == 1 else tile(base, k)
            steps = max(200, a.steps * 1000 // st.x.size)
            codes = {"fricjam": None}
            for style, lines in lp.pair_styles(0.3).items():
                codes[f"LAMMPS {style}"] = Lammps(st, lines, st.dt, tmp)
            times = {c: [] for c in codes}
            s = copy.deepcopy(st)
            advance_with(run_chunk, s, 10)
            for _ in range(a.repeats):
                for c, obj in codes.items():
                    if obj is None:
                        t = time.perf_counter()
                        advance_with(run_chunk, s, steps)
                        dt = time.perf_counter() - t
                    else:
                        dt = obj.run(steps)
                    times[c].append(dt / (steps * st.x.size) * 1e6)
            for obj in codes.values():
                if obj is not None:
                    obj.lmp.close()
            med = {c: statistics.median(v) for c, v in times.items()}
            res[n] = dict(us_per_particle_step=med, runs=times, steps=steps, pairs=int(st.pi.size))
            print(f"N = {st.x.size:6d}: " + "; ".join(
                f"{c} {m:.4f} us ({m / med['fricjam']:.2f}x fricjam)" for c, m in med.items()), flush=True)
    os.makedirs(os.path.dirname(a.out), exist_ok=True)
    with open(a.out, "w") as f:
        json.dump(res, f, indent=1)


if __name__ == "__main__":
    main()
