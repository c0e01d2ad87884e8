"""Cost per particle-step as a run goes on, against an earlier revision's kernel: rattlers'
velocities decay under the drag into the subnormal range (below 2^-1022), where every
operation costs a microcode assist, and before integrate._flush they stayed there.

From the jammed state of bench_kernel (N, mu, p), the current kernel and the --baseline
revision's (loaded from git as in bench_kernel.py) each run --chunks chunks of --steps
steps, alternated chunk by chunk on one core; printed per chunk: the thread CPU time per
particle-step of both and the number of subnormal velocities of both states.

    python benchmarks/bench_subnormal.py --baseline e61174f --chunks 10 --steps 2000
"""
import argparse
import copy
import json
import os
import tempfile
import time

import numpy as np

from bench_kernel import advance_with, baseline_kernel
from fricjam.packer.integrate import TINY
from fricjam.packer.pack import jammed_preparation


def subnormals(st) -> int:
    return sum(int(np.sum((np.abs(v) < TINY) & (v != 0.0))) for v in (st.vx, st.vy, st.w))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=1000)
    ap.add_argument("--mu", type=float, default=0.3)
    ap.add_argument("--p", type=float, default=1e-4)
    ap.add_argument("--baseline", required=True)
    ap.add_argument("--chunks", type=int, default=10)
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--out", default="benchmarks/results/subnormal.json")
    a = ap.parse_args()
    st0 = jammed_preparation(a.n, a.mu, a.p, 1)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        kernels = {"current": None, a.baseline: baseline_kernel(a.baseline, tmp)}
        states = {k: copy.deepcopy(st0) for k in kernels}
        for k, mod in kernels.items():
            advance_with(mod, states[k], 10)  # compile / load outside the timing
        for c in range(a.chunks):
            row = dict(chunk=c, steps=(c + 1) * a.steps)
            for k, mod in kernels.items():
                t = time.thread_time()
                advance_with(mod, states[k], a.steps)
                row[k] = dict(us_per_particle_step=(time.thread_time() - t) / (a.steps * a.n) * 1e6,
                              subnormal_velocities=subnormals(states[k]))
            rows.append(row)
            print(f"after {row['steps']:>7d} steps: " + "; ".join(
                f"{k} {row[k]['us_per_particle_step']:.4f} us/particle-step, "
                f"{row[k]['subnormal_velocities']} subnormal velocities" for k in kernels))
    same = all(np.array_equal(getattr(states["current"], v), getattr(states[a.baseline], v))
               for v in ("x", "y", "th", "fx", "fy", "tau", "ft"))
    print(f"positions, angles, forces and history equal to the bit: {same}")
    os.makedirs(os.path.dirname(a.out), exist_ok=True)
    with open(a.out, "w") as f:
        json.dump(dict(n=a.n, mu=a.mu, p=a.p, baseline=a.baseline, rows=rows,
                       state_equal_but_velocities=same), f, indent=1)


if __name__ == "__main__":
    main()
