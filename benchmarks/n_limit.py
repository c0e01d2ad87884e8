"""Does n_m have a large-N limit? z, n_m and dz against N under the fixed damping, with their
finite-size laws (issue #40, step 3), from the stored protocol scans.

Reads the scans' rows of the default protocol (the fixed damping: variant 'default' or its
spelled-out overrides 'damping_p_ref=0.00024,gamma_g=0.05'), eps_f = 1e-5, at (mu, p), and
prints per N the seeds, mean +- SE of z, n_m and dz, then per quantity the power law
q = q_inf + c N^(-x) against q = a + b log10 N (fricjam.studies.intensive.size_law: AIC, q_inf with its
95 % bootstrap interval where the power law wins, else "no limit within N <= the largest").

    python benchmarks/n_limit.py --mu 0.3 --p 1e-5 benchmarks/results/intensive_scan.jsonl \
        benchmarks/results/intensive_N16000.jsonl benchmarks/results/intensive_N64000.jsonl
"""
from __future__ import annotations

import argparse
import json

import numpy as np

from fricjam.studies.intensive import size_law

DEFAULT = ("default", "damping_p_ref=0.00024,gamma_g=0.05")


def samples(paths, mu: float, p: float, q: str) -> dict:
    out = {}
    for path in paths:
        for line in open(path):
            r = json.loads(line)
            if (r.get("variant") in DEFAULT and r["mu"] == mu and r["p"] == p and r.get("eps_f") == 1e-5
                    and r["converged"]):
                out.setdefault(int(r["n"]), []).append(float(r[q]))
    return {n: np.asarray(v) for n, v in sorted(out.items())}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scans", nargs="+")
    ap.add_argument("--mu", type=float, default=0.3)
    ap.add_argument("--p", type=float, default=1e-5)
    ap.add_argument("--n-boot", dest="n_boot", type=int, default=400)
    a = ap.parse_args(argv)
    data = {q: samples(a.scans, a.mu, a.p, q) for q in ("z", "n_m", "dz")}
    print(f"mu = {a.mu:g}, p = {a.p:g}, the fixed damping, eps_f = 1e-5")
    print("| N | seeds | z | n_m | dz |\n|---|---|---|---|---|")
    for n in data["z"]:
        cells = [f"{v.mean():.3f} ± {v.std(ddof=1) / np.sqrt(v.size):.3f}" for v in (data[q][n] for q in data)]
        print(f"| {n} | {data['z'][n].size} | " + " | ".join(cells) + " |")
    print("\n| quantity | power law q_inf + c N^-x: q_inf, x, chi^2 | log law a + b log10 N: b, chi^2 | "
          "AIC power, log | the limit |\n|---|---|---|---|---|")
    for q, s in data.items():
        r = size_law(s, a.n_boot)
        if "power" not in r:
            print(f"| {q} | - | - | - | {r['winner']} |")
            continue
        pw, lg = r["power"], r["log"]
        limit = (f"q_inf = {r['q_inf']:.3f} [{r['q_inf_low']:.3f}, {r['q_inf_high']:.3f}]"
                 if r["winner"] == "power" and np.isfinite(r["q_inf_low"]) else
                 f"no limit within N <= {max(r['sizes'])} ({r['winner']} law preferred)")
        print(f"| {q} | {pw[0]:.3f}, {pw[2]:.2f}, {pw[3]:.1f} | {lg[1]:+.4f}, {lg[2]:.1f} | "
              f"{r['aic_power']:.1f}, {r['aic_log']:.1f} | {limit} |")


if __name__ == "__main__":
    main()
