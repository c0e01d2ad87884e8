"""Is a new preparation protocol faithful to the one it replaces? The statistical test.

Reads the rows of `protocol_scan.py` (JSON lines) for a reference variant and a candidate and,
for every (N, mu, p), compares the distributions of z, n_m and dz over seeds:

* the means agree within 2 combined standard errors, |m_a - m_b| <= 2 sqrt(se_a^2 + se_b^2);
* (where asked, e.g. N = 256 with >= 16 seeds) a two-sample Kolmogorov-Smirnov test does not
  reject equal distributions at the 5 % level (p-value > 0.05).

A quantity that is identical by construction (n_m = 0 at mu = 1000: no contact can reach a
Coulomb cap of 1000 f_n) passes trivially and is marked so. It also prints the cost: median
steps and wall time of each, and their ratio. Output is a Markdown table (for RESULTS.md) and
a JSON summary.

    python benchmarks/faithfulness.py benchmarks/results/faithfulness_n256.jsonl \
        --reference founding --candidate default --ks --min-seeds 16
"""
import argparse
import json
import statistics
import sys

import numpy as np
from scipy.stats import ks_2samp

QUANTITIES = ("z", "n_m", "dz")


def compare(a, b, ks: bool):
    """Per quantity: means, standard errors, |difference| in combined s.e., KS p-value, pass."""
    out = {}
    for q in QUANTITIES:
        xa, xb = np.array([r[q] for r in a]), np.array([r[q] for r in b])
        ma, mb = xa.mean(), xb.mean()
        sa, sb = xa.std(ddof=1) / np.sqrt(xa.size), xb.std(ddof=1) / np.sqrt(xb.size)
        se = np.hypot(sa, sb)
        trivial = se == 0 and ma == mb
        k = float(abs(ma - mb) / se) if se > 0 else (0.0 if ma == mb else np.inf)
        pks = float(ks_2samp(xa, xb).pvalue) if ks and not trivial else float("nan")
        ok = k <= 2.0 and (not ks or trivial or pks > 0.05)
        out[q] = dict(mean_ref=float(ma), se_ref=float(sa), mean_new=float(mb), se_new=float(sb),
                      k=k, ks_p=pks, trivial=bool(trivial), ok=bool(ok))
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("rows", nargs="+", help="protocol_scan.py JSON-lines files")
    ap.add_argument("--reference", default="founding")
    ap.add_argument("--candidate", default="default")
    ap.add_argument("--ks", action="store_true", help="also require the KS test (p > 0.05)")
    ap.add_argument("--min-seeds", type=int, default=4)
    ap.add_argument("--json", default=None, help="write the summary here")
    a = ap.parse_args()
    rows = [json.loads(line) for f in a.rows for line in open(f)]
    groups = {}
    for r in rows:
        if r["converged"] and r["variant"] in (a.reference, a.candidate):
            groups.setdefault((r["n"], r["mu"], r["p"]), {}).setdefault(r["variant"], []).append(r)
    unconverged = sum(1 for r in rows if not r["converged"] and r["variant"] in (a.reference, a.candidate))
    print(f"reference `{a.reference}` against candidate `{a.candidate}`; {unconverged} unconverged "
          "packing(s) left out\n")
    print("| N | mu | p | seeds | z ref / new (k) | n_m ref / new (k) | dz ref / new (k) | KS p (z, n_m, dz) "
          "| median steps ref / new (ratio) | median wall s ref / new (ratio) | pass |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    summary, all_ok = [], True
    for (n, mu, p), g in sorted(groups.items(), key=lambda t: (t[0][0], t[0][1], -t[0][2])):
        ra, rb = g.get(a.reference, []), g.get(a.candidate, [])
        if min(len(ra), len(rb)) < a.min_seeds:
            print(f"| {n} | {mu:g} | {p:.3g} | {len(ra)}/{len(rb)} | too few seeds | | | | | | - |")
            all_ok = False
            continue
        c = compare(ra, rb, a.ks)
        ok = all(v["ok"] for v in c.values())
        all_ok &= ok
        cell = lambda q: (f"{c[q]['mean_ref']:.4f} ± {c[q]['se_ref']:.4f} / {c[q]['mean_new']:.4f} ± "  # noqa: E731
                          f"{c[q]['se_new']:.4f} ({c[q]['k']:.2f})" + (" (identical)" if c[q]["trivial"] else ""))
        ksp = ", ".join("-" if np.isnan(c[q]["ks_p"]) else f"{c[q]['ks_p']:.2f}" for q in QUANTITIES)
        sa, sb = statistics.median(r["steps"] for r in ra), statistics.median(r["steps"] for r in rb)
        wa, wb = statistics.median(r["wall_time_s"] for r in ra), statistics.median(r["wall_time_s"] for r in rb)
        print(f"| {n} | {mu:g} | {p:.3g} | {len(ra)}/{len(rb)} | {cell('z')} | {cell('n_m')} | {cell('dz')} | {ksp} "
              f"| {sa:.0f} / {sb:.0f} ({sa / sb:.2f}x) | {wa:.1f} / {wb:.1f} ({wa / wb:.2f}x) | {'yes' if ok else 'NO'} |")
        summary.append(dict(n=n, mu=mu, p=p, seeds=[len(ra), len(rb)], stats=c, ok=ok,
                            steps_median=[sa, sb], wall_median=[wa, wb]))
    print(f"\nall points pass: {all_ok}")
    if a.json:
        with open(a.json, "w") as f:
            json.dump(dict(reference=a.reference, candidate=a.candidate, ks=a.ks, points=summary,
                           all_pass=all_ok), f, indent=1)
    return 0 if all_ok else 1


if __name__ == "__main__":
    sys.exit(main())
