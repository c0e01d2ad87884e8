"""Where one preparation's wall time goes, with T threads: the imports, Preparation()
(overlap removal by the serial Gauss-Seidel projection, the first neighbour list, and the
loading of the cached kernels), then chunks of check_every steps (rebuilds counted) and the
convergence checks between them, as prepare() runs them. One process per --threads value,
run alternately --repeats times; medians printed.

    python benchmarks/pack_phases.py --threads 1 2 --repeats 3 -- --n 16000 --mu 0.3 --p 1e-4 --seed 0 --max-steps 3000
"""
import argparse
import json
import os
import statistics
import subprocess
import sys

CHILD = r"""
import json, sys, time
t0 = time.perf_counter()
from fricjam.packer.pack import Preparation, use_threads
from fricjam.params import ContactParams, ProtocolParams
n, mu, p, seed, steps, T = sys.argv[1:7]
n, seed, steps, T = int(n), int(seed), int(steps), int(T)
use_threads(T)
t1 = time.perf_counter()
st = Preparation(n, seed, ContactParams(mu=float(mu)), float(p), ProtocolParams(max_steps=steps), T)
t2 = time.perf_counter()
adv = chk = 0.0
every = st.setup.protocol.check_every
while st.steps < steps:
    a = time.perf_counter(); st.advance(min(every, steps - st.steps)); b = time.perf_counter()
    st.converged(st.static_state()); c = time.perf_counter()
    adv += b - a; chk += c - b
print(json.dumps(dict(imports_s=t1 - t0, preparation_init_s=t2 - t1, steps_s=adv, checks_s=chk,
                      rebuilds=st.rebuilds, steps=st.steps)))
"""


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--out", default="benchmarks/results/pack_phases.json")
    ap.add_argument("pack_args", nargs=argparse.REMAINDER,
                    help="after --: --n --mu --p --seed --max-steps (the default protocol)")
    a = ap.parse_args()
    p = argparse.ArgumentParser()
    for k in ("--n", "--mu", "--p", "--seed", "--max-steps"):
        p.add_argument(k, required=True)
    q = p.parse_args([x for x in a.pack_args if x != "--"])
    runs = {t: [] for t in a.threads}
    for _ in range(a.repeats):
        for t in a.threads:
            out = subprocess.run([sys.executable, "-c", CHILD, q.n, q.mu, q.p, q.seed, q.max_steps,
                                  str(t)], check=True, capture_output=True, text=True).stdout
            runs[t].append(json.loads(out.strip().splitlines()[-1]))
    med = {t: {k: statistics.median(r[k] for r in rs) for k in rs[0]} for t, rs in runs.items()}
    for t, m in med.items():
        total = m["imports_s"] + m["preparation_init_s"] + m["steps_s"] + m["checks_s"]
        print(f"T = {t}: imports {m['imports_s']:.2f} s, Preparation() {m['preparation_init_s']:.2f} s, "
              f"{m['steps']:.0f} steps {m['steps_s']:.2f} s ({m['rebuilds']:.0f} rebuilds), "
              f"checks {m['checks_s']:.2f} s; sum {total:.2f} s")
    os.makedirs(os.path.dirname(a.out), exist_ok=True)
    with open(a.out, "w") as f:
        json.dump(dict(args=vars(q), runs={str(t): r for t, r in runs.items()}), f, indent=1)


if __name__ == "__main__":
    main()
