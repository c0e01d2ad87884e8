"""Microseconds per particle-step of fricjam's kernel and of LAMMPS's two granular pair styles
on the same jammed packing, one core each, runs alternated, median of --repeats
(fricjam.peers.lammps_peer.benchmark; the speed_error study runs the same as a rule).

A jammed N = 1000 packing at p = 1e-4 (mu = 0.3) is prepared; N = 4000 and 16000 are its 2 x 2
and 4 x 4 periodic tilings (the same local structure, so the same cost per disc). fricjam:
Preparation.advance (velocity Verlet, drag, barostat, Verlet list with skin 0.3); LAMMPS:
fix nve/sphere disc, fix enforce2d, neighbor 0.3 bin, one MPI rank, the pair style set up as
fricjam's law. Wall time of the runs only.

    python benchmarks/bench_lammps.py --n 1000 4000 16000 --repeats 5
"""
import argparse
import json
import os
import tempfile

os.environ.setdefault("OMP_NUM_THREADS", "1")

from fricjam.peers.lammps_peer import benchmark  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, nargs="+", default=[1000, 4000, 16000])
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--out", default="benchmarks/results/lammps.json")
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        res = benchmark(a.n, a.repeats, a.steps, tmp)
    for n, r in res.items():
        m = r["us_per_particle_step"]
        print(f"N = {int(n):6d}: " + "; ".join(f"{c} {v:.4f} us ({v / m['fricjam']:.2f}x fricjam)"
                                              for c, v in m.items()))
    os.makedirs(os.path.dirname(a.out), exist_ok=True)
    with open(a.out, "w") as f:
        json.dump(res, f, indent=1)


if __name__ == "__main__":
    main()
