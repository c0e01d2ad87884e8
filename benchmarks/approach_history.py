"""When is n_m set? z and n_m along the preparation, at two box sizes (issue #29).

Prepares packings with fricjam.packer.pack.prepare's diagnostic trace (one row per convergence
check: step, p / p_target, z, n_m among the non-rattlers, contacts at the Coulomb cap) and
reports n_m at three moments of each run: when the pressure first reaches half the target
(the jamming of the compression), when it first comes within 1 % of it, and at the end; means
+- SE over seeds per N. The trace classifies with the kernel's contact test (f_n > 0, no
eps_f), so its n_m is a little above the classification's; the comparison is between sizes.
Rows go to a JSON-lines file (one per run, with its whole trace).

    python benchmarks/approach_history.py --n 1000 4000 --seeds 6 --mu 0.3 --p 1e-5 --jobs 2 \\
        --out benchmarks/results/approach_history.jsonl
"""
import argparse
import json
import math
import statistics
from concurrent.futures import ProcessPoolExecutor

from fricjam.packer.pack import prepare
from fricjam.params import ContactParams, ProtocolParams


def run(args):
    n, seed, mu, p = args
    trace = []
    pk = prepare(n, seed, ContactParams(mu=mu), p, ProtocolParams(), progress=None, trace=trace)
    return dict(n=n, seed=seed, mu=mu, p=p, converged=pk.attrs["converged"], steps=pk.attrs["steps"],
                trace=[{k: r[k] for k in ("step", "p_ratio", "z", "n_m", "n_sliding", "n_contacts")} for r in trace])


def moments(tr):
    """n_m (and z, step) at p first >= 0.5 p_t, first within 1 % of p_t, and at the end."""
    half = next(r for r in tr if r["p_ratio"] >= 0.5)
    near = next(r for r in tr if abs(r["p_ratio"] - 1) <= 0.01)
    return dict(half=half, near=near, end=tr[-1])


def mean_se(x):
    return statistics.mean(x), statistics.stdev(x) / math.sqrt(len(x)) if len(x) > 1 else float("nan")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, nargs="+", default=[1000, 4000])
    ap.add_argument("--seeds", type=int, default=6)
    ap.add_argument("--mu", type=float, default=0.3)
    ap.add_argument("--p", type=float, default=1e-5)
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--out", default="benchmarks/results/approach_history.jsonl")
    a = ap.parse_args()
    todo = [(n, s, a.mu, a.p) for n in a.n for s in range(a.seeds)]
    with ProcessPoolExecutor(a.jobs) as ex:
        rows = list(ex.map(run, todo))
    with open(a.out, "w") as f:
        for r in rows:
            f.write(json.dumps(r) + "\n")
    print(f"mu = {a.mu:g}, p = {a.p:g}: n_m and z (mean +- SE over seeds) at three moments of the preparation")
    print(f"{'N':>6} {'moment':>28} {'step':>8} {'n_m':>16} {'z':>16}")
    for n in a.n:
        ms = [moments(r["trace"]) for r in rows if r["n"] == n and r["converged"]]
        for key, label in (("half", "p first >= 0.5 p_t"), ("near", "p first within 1 % of p_t"), ("end", "converged")):
            nm, z = mean_se([m[key]["n_m"] for m in ms]), mean_se([m[key]["z"] for m in ms])
            step = statistics.median([m[key]["step"] for m in ms])
            print(f"{n:>6} {label:>28} {step:>8.0f} {nm[0]:>8.3f} +- {nm[1]:.3f} {z[0]:>8.3f} +- {z[1]:.3f}")


if __name__ == "__main__":
    main()
