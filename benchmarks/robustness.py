"""The robustness table of the w* = a dz + b verdict (issue: contacts that carry no force).

For every packing of a study (results/packings/N{N}/...), every contact rule (eps_f of the
scan x rattler rule), bandwidth h/2, h, 2h and level 0.15, 0.2, 0.3: the censored per-packing
fit (fricjam.studies.robustness, fricjam.studies.linearity). Writes the per-packing rows and the fits as CSV
and prints the table.

    python benchmarks/robustness.py --n 1000 --mu 0.001 0.01 0.1 0.3 1 10 1000 \
        --p 1.41e-6 1e-5 1e-4 1e-3 --seeds 3 --h 0.02 --processes 2 \
        --out benchmarks/results/robustness_default

(the default study; the finite-size study: --n 256 or 1000, its mu, p and seeds, its h).

    python benchmarks/robustness.py --render benchmarks/results/robustness_default_fits.csv

prints the Markdown table of RESULTS section 15 from a fits file (and the zero modes from the
packings file beside it);

    python benchmarks/robustness.py --refit benchmarks/results/robustness_default_packings.csv \
        --mu 0.001 0.3 1000 --p 1.41e-6 1e-5 1e-4

refits a subset of the stored per-packing rows (here the finite-size study's (mu, p) at
N = 1000) at every contact rule, h and level 0.2, and prints the table.
"""
from __future__ import annotations

import argparse
import csv
import os
import sys
import time
from multiprocessing import Pool

import numpy as np

from fricjam.spectrum.classify import EPS_F_LIST
from fricjam.studies.robustness import all_settings, fit_rows, packing_rows, rows_from_files

COLS = ("eps_f", "rattler_rule", "h_factor", "level", "n_resolved", "n_upper_limits", "slope",
        "slope_low", "slope_high", "intercept", "intercept_low", "intercept_high",
        "intercept_zero_pvalue", "intrinsic_scatter", "chi2_reduced", "quadratic", "quadratic_low",
        "quadratic_high", "mu_slope", "mu_slope_low", "mu_slope_high", "p_slope", "p_slope_low",
        "p_slope_high", "r2", "dz_mean", "n_zero_median")


def _paths(a):
    out = []
    for mu in a.mu:
        for p in a.p:
            for s in range(a.seeds):
                path = os.path.join(a.results, "packings", f"N{a.n}", f"mu{mu:.12g}", f"p{p:.12g}", f"seed{s}.nc")
                if os.path.exists(path):
                    out.append(path)
    return out


def _rows(args):
    path, edges, h, settings = args
    return packing_rows([path], edges, h, settings=settings)


def write_csv(path, rows, cols):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=cols, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)


def render(fits_csv):
    """Markdown tables from a fits CSV (and the zero modes from the packings CSV beside it)."""
    with open(fits_csv) as f:
        fits = list(csv.DictReader(f))
    iv = lambda r, k, d=3: (f"{float(r[k]):.{d}f} [{float(r[k + '_low']):.{d}f}, "  # noqa: E731
                            f"{float(r[k + '_high']):.{d}f}]")
    print("| eps_f | rattlers | h | level | resolved + limits | a | b | p(b = 0) | quadratic c | "
          "mu-slope | p-slope | chi2/dof | R^2 |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in fits:
        print(f"| {float(r['eps_f']):.0e} | {r['rattler_rule']} | {float(r['h_factor']):g} h | "
              f"{float(r['level']):g} | {r['n_resolved']} + {r['n_upper_limits']} | {iv(r, 'slope')} | "
              f"{iv(r, 'intercept', 4)} | {float(r['intercept_zero_pvalue']):.2g} | {iv(r, 'quadratic')} | "
              f"{iv(r, 'mu_slope', 4)} | {iv(r, 'p_slope', 4)} | {float(r['chi2_reduced']):.2f} | "
              f"{float(r['r2']):.2f} |")
    packings = fits_csv.replace("_fits.csv", "_packings.csv")
    if os.path.exists(packings):
        with open(packings) as f:
            rows = [r for r in csv.DictReader(f) if float(r["h_factor"]) == 1 and float(r["level"]) == 0.2]
        print("\n| eps_f | rattlers | zero modes a packing: median, max | packings with > 2 | "
              "dropped contacts (median) | mean dz |")
        print("|---|---|---|---|---|---|")
        keys = sorted({(float(r["eps_f"]), r["rattler_rule"]) for r in rows}, key=lambda k: (k[1], k[0]))
        for e, rule in keys:
            rr = [r for r in rows if float(r["eps_f"]) == e and r["rattler_rule"] == rule]
            nz = np.array([int(r["n_zero"]) for r in rr])
            print(f"| {e:.0e} | {rule} | {np.median(nz):.0f}, {nz.max()} | {int((nz > 2).sum())} of {nz.size} | "
                  f"{np.median([float(r['n_dropped']) for r in rr]):.0f} | "
                  f"{np.mean([float(r['dz']) for r in rr]):.4f} |")


def refit(argv):
    """Fits of a (mu, p) subset of a packings CSV (module docstring), printed as Markdown."""
    ap = argparse.ArgumentParser()
    ap.add_argument("--refit", required=True)
    ap.add_argument("--mu", type=float, nargs="+", required=True)
    ap.add_argument("--p", type=float, nargs="+", required=True)
    ap.add_argument("--boot", type=int, default=100)
    a = ap.parse_args(argv)
    with open(a.refit) as f:
        rows = []
        for r in csv.DictReader(f):
            r = {k: (v if k in ("path", "rattler_rule") else float(v)) for k, v in r.items()}
            r["resolved"] = int(r["resolved"])
            if any(np.isclose(r["mu"], m) for m in a.mu) and any(np.isclose(r["p"], p) for p in a.p):
                rows.append(r)
    fits = [f for f in fit_rows(rows, n_boot=a.boot) if f["level"] == 0.2]
    out = a.refit.replace("_packings.csv", "_subset_fits.csv")
    write_csv(out, fits, COLS)
    print(f"{len(rows) // 9} (packing, rule) rows of mu {a.mu}, p {a.p}; fits in {out}")
    render(out)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    if argv is None and len(sys.argv) == 3 and sys.argv[1] == "--render":
        return render(sys.argv[2])
    if argv is None and len(sys.argv) > 1 and sys.argv[1] == "--refit":
        return refit(sys.argv[1:])
    ap.add_argument("--results", default="results")
    ap.add_argument("--n", type=int, required=True)
    ap.add_argument("--mu", type=float, nargs="+", required=True)
    ap.add_argument("--p", type=float, nargs="+", required=True)
    ap.add_argument("--seeds", type=int, required=True)
    ap.add_argument("--h", type=float, default=0.02, help="the study's w* bandwidth at this N")
    ap.add_argument("--bins", default="0,3,60")
    ap.add_argument("--boot", type=int, default=100)
    ap.add_argument("--eps-f", dest="eps_f", type=float, default=1e-5, help="the study's force threshold")
    ap.add_argument("--rattler-rule", dest="rattler_rule", default="degree", help="the study's rattler rule")
    ap.add_argument("--degree-eps-f", dest="degree_eps_f", type=float, nargs="*", default=None,
                    help="eps_f values of the degree rule (default: the whole scan)")
    ap.add_argument("--stability-eps-f", dest="stability_eps_f", type=float, nargs="*", default=None,
                    help="eps_f values of the stability rule (default: the whole scan)")
    ap.add_argument("--processes", type=int, default=1)
    ap.add_argument("--from-files", dest="from_files", action="store_true",
                    help="no new spectra: the study's own classes and slip modes files (its contact rule)")
    ap.add_argument("--out", required=True, help="prefix: OUT_packings.csv and OUT_fits.csv")
    a = ap.parse_args(argv)
    lo, hi, nb = a.bins.split(",")
    edges = np.linspace(float(lo), float(hi), int(nb) + 1)
    paths = _paths(a)
    if not paths:
        sys.exit(f"no packing files under {a.results}/packings/N{a.n} for this grid")
    settings = all_settings(EPS_F_LIST if a.degree_eps_f is None else a.degree_eps_f, ("degree",))
    settings += all_settings(EPS_F_LIST if a.stability_eps_f is None else a.stability_eps_f, ("stability",))
    t0 = time.perf_counter()
    rows = []
    if a.from_files:
        pairs = [(p.replace(os.sep + "packings" + os.sep, os.sep + "classes" + os.sep, 1),
                  p.replace(os.sep + "packings" + os.sep, os.sep + os.path.join("modes", "slip") + os.sep, 1))
                 for p in paths]
        rows = rows_from_files([q for q in pairs if all(os.path.exists(x) for x in q)])
        settings = []
    with Pool(a.processes) as pool:
        for k, rr in enumerate(pool.imap(_rows, [(p, edges, a.h, settings) for p in paths] if settings else [])):
            rows += rr
            print(f"{k + 1}/{len(paths)} packings, {time.perf_counter() - t0:.0f} s", file=sys.stderr, flush=True)
    t1 = time.perf_counter()
    os.makedirs(os.path.dirname(a.out) or ".", exist_ok=True)
    write_csv(a.out + "_packings.csv", rows, list(rows[0]))  # before the fits: nothing lost
    fits = fit_rows(rows, n_boot=a.boot, eps_f=a.eps_f, rule=a.rattler_rule)
    if not fits:
        sys.exit("no packing rows to fit")
    t2 = time.perf_counter()
    write_csv(a.out + "_fits.csv", fits, COLS)
    print(f"{len(paths)} packings, N = {a.n}; spectra {t1 - t0:.0f} s on {a.processes} processes, "
          f"fits {t2 - t1:.0f} s")
    print(f"{'eps_f':>7} {'rule':>9} {'h':>4} {'lev':>4} {'res/lim':>7} {'a [95 %]':>22} "
          f"{'b [95 %]':>25} {'p(b=0)':>7} {'chi2r':>6} {'c quadratic [95 %]':>25} "
          f"{'mu-slope [95 %]':>26} {'p-slope [95 %]':>26} {'R2':>5} {'n_zero':>6}")
    for f in fits:
        iv = lambda k, d=3: f"{f[k]:.{d}f} [{f[k + '_low']:.{d}f}, {f[k + '_high']:.{d}f}]"  # noqa: E731
        print(f"{f['eps_f']:7.0e} {f['rattler_rule']:>9} {f['h_factor']:4.1f} {f['level']:4.2f} "
              f"{f['n_resolved']:3d}/{f['n_upper_limits']:<3d} {iv('slope'):>22} {iv('intercept', 4):>25} "
              f"{f['intercept_zero_pvalue']:7.2g} {f['chi2_reduced']:6.1f} {iv('quadratic'):>25} "
              f"{iv('mu_slope', 4):>26} {iv('p_slope', 4):>26} {f['r2']:5.2f} {f['n_zero_median']:6.0f}")


if __name__ == "__main__":
    main()
