"""What each rung of the gentleness ladder costs (issue #50): one packing per rung and N at the
ladder's hardest point, its steps and time, beside the kernel speed measured in the same run.

The rungs are configs/gentle.yaml's protocols (the base, the fixed damping gamma_g = 0.05 in the
units of the contact at p = 2.4e-4, and each rung varied alone from it) plus the stronger drags
the ladder does not run (gamma_g = 5, 50), each packed once at mu = 0.1, p = 3e-7, seed 0 (the
smallest pressure: the slowest relaxation), at each --n. A rung whose packing would pass
--max-steps stops there, flagged: its steps are then a lower bound, and the line says so. The
kernel speed (benchmarks/bench_kernel.py's median us per particle-step at N = 1000) is measured
before and after, so the times can be set beside another machine's.

    python benchmarks/gentle_cost.py --n 256 1000 --max-steps 25000000

Prints a table (rung, N, converged, steps, wall s, steps / the base's steps) and writes
benchmarks/results/gentle_cost.json.
"""
from __future__ import annotations

import argparse
import json
import os
import re
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
RUNGS = {  # name: overrides of the base protocol (configs/gentle.yaml's names)
    "base": {},
    "gamma_g=0.5": {"gamma_g": 0.5},
    "gamma_g=5": {"gamma_g": 5.0},
    "gamma_g=50": {"gamma_g": 50.0},
    "barostat_rate=0.0001@barostat_time=100": {"barostat_rate": 1e-4, "barostat_time": 100.0},
    "gamma_n+gamma_t=0.1@gamma_g=0.005": {"gamma_n": 0.1, "gamma_t": 0.1, "gamma_g": 0.005},
    "tol_f=0.0001": {"tol_f": 1e-4},
    "tol_f=1e-08": {"tol_f": 1e-8},
}


def kernel_speed() -> float:
    """bench_kernel.py's median CPU us per particle-step at N = 1000 (3 repeats), this moment."""
    r = subprocess.run([sys.executable, os.path.join(ROOT, "benchmarks", "bench_kernel.py"), "--n", "1000",
                        "--repeats", "3", "--steps", "2000"], capture_output=True, text=True, check=True)
    return float(re.search(r"current .*?: ([\d.]+) us/particle-step", r.stdout).group(1))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, nargs="+", default=[256, 1000])
    ap.add_argument("--mu", type=float, default=0.1)
    ap.add_argument("--p", type=float, default=3e-7)
    ap.add_argument("--rungs", nargs="+", default=list(RUNGS), choices=list(RUNGS))
    ap.add_argument("--max-steps", dest="max_steps", type=int, default=25_000_000)
    ap.add_argument("--out", default=os.path.join(ROOT, "benchmarks", "results", "gentle_cost.json"))
    a = ap.parse_args()
    from fricjam.packer.pack import prepare
    from fricjam.params import ContactParams, ProtocolParams

    before = kernel_speed()
    prepare(64, 0, ContactParams(mu=a.mu), 1e-4, progress=None)  # the kernels compiled outside the timings
    rows = []
    for n in a.n:
        for name in a.rungs:
            proto = ProtocolParams(**{**RUNGS[name], "max_steps": a.max_steps})
            t = time.perf_counter()
            pk = prepare(n, 0, ContactParams(mu=a.mu), a.p, proto, progress=None)
            rows.append(dict(rung=name, N=n, mu=a.mu, p=a.p, converged=int(pk.attrs["converged"]),
                             steps=int(pk.attrs["steps"]), wall_s=time.perf_counter() - t,
                             stop_reason=str(pk.attrs["stop_reason"])))
            base = next((r["steps"] for r in rows if r["N"] == n and r["rung"] == "base"), None)
            r = rows[-1]
            print(f"{name:40s} N={n:5d} {'converged' if r['converged'] else 'STOPPED at max_steps (lower bound)':34s} "
                  f"steps {r['steps']:>10d}  wall {r['wall_s']:8.1f} s" + (f"  {r['steps'] / base:6.1f}x the base's steps"
                                                                            if base else ""), flush=True)
    after = kernel_speed()
    print(f"bench_kernel (N = 1000, median us per particle-step): {before:.4f} before, {after:.4f} after")
    os.makedirs(os.path.dirname(a.out), exist_ok=True)
    with open(a.out, "w") as f:
        json.dump(dict(command=" ".join(sys.argv), kernel_us_before=before, kernel_us_after=after, cpu=os.cpu_count(),
                       rows=rows), f, indent=1)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
