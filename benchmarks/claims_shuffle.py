"""Claim 8's rule on the default study's own packings, and on the same packings with dz shuffled.

The ledger's claim 8 (w* = a dz + b, fricjam.studies.verdicts.rule_law) must be able to fail: with the
per-packing dz permuted across packings (w* kept), no law links the two, and the rule must say
"fails". This script reads a results folder (the default study and its slip spectra), builds the
claim's per-packing table (fricjam.studies.ledger.packing_w_stars), fits it as the claim does
(fricjam.studies.ledger.estimator_fits) and prints the primary estimator's fit and the verdict, for the
packings as they are and for --shuffles permutations of dz (with its error).

    python benchmarks/claims_shuffle.py --root results --shuffles 3
"""
from __future__ import annotations

import argparse

import numpy as np

from fricjam.studies import ledger as C
from fricjam.studies import verdicts as V


def verdict(pw: dict, n_boot: int) -> tuple[dict, tuple]:
    fits = C.estimator_fits(pw, n_boot)
    primary = next(r for r in fits if r["estimator"] == "h" and r["censored"] and r["weighted"])
    return primary, V.rule_law(primary, [r for r in fits if r is not primary], [])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--root", default="results")
    ap.add_argument("--shuffles", type=int, default=3)
    ap.add_argument("--n-boot", dest="n_boot", type=int, default=100)
    a = ap.parse_args(argv)
    src = C.Sources(a.root)
    pw = C.packing_w_stars(src, float(src.default.attrs["omega_star_bandwidth"]))
    rng = np.random.default_rng(0)
    runs = [("as measured", pw)]
    for k in range(a.shuffles):
        order = rng.permutation(pw["dz"].size)
        runs.append((f"dz shuffled ({k + 1})", {**pw, "dz": pw["dz"][order], "sigma_dz": pw["sigma_dz"][order]}))
    print(f"{pw['dz'].size} packings of {a.root}; primary estimator (h, censored, weighted)")
    for name, table in runs:
        r, (v, why) = verdict(table, a.n_boot)
        print(f"{name:20s} a = {r['slope']:.3f} [{r['slope_low']:.3f}, {r['slope_high']:.3f}]  "
              f"b = {r['intercept']:+.3f} [{r['intercept_low']:+.3f}, {r['intercept_high']:+.3f}]  -> {v}: {why}")


if __name__ == "__main__":
    main()
