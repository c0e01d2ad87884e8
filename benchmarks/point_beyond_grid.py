"""One (N, mu, p) point measured outside the finite-size grid, set beside the study's line.

The finite-size study is the full mu x p product at each N (configs/finite_size.yaml). A single
point beyond it (for example N = 16000, mu = 1000, p = 1.41e-6, the cheapest way to a resolved
w* at dz < 0.1) is made by asking Snakemake for its files under the same config, so that its
spectra use the study's bins and the bandwidth of that N. The points listed under the config's
finite_size.beyond_grid are part of the study: each gets a one-point dataset
(results/finite_size/beyond/N{N}/mu{mu}/p{p}/dataset.nc) and a star on fig5, read against the
band of fig5's censored per-packing fit. This script reads any point against the pooled
straight line of RESULTS 12.3 instead:

    snakemake -j2 --configfile configs/finite_size.yaml --rerun-triggers mtime input -- \\
        results/modes/slip/N16000/mu1000/p1.41e-06/seed{0,1}.nc \\
        results/classes/N16000/mu1000/p1.41e-06/seed{0,1}.nc

This script pools those files exactly as the study's datasets do (fricjam.studies.dataset.build_dataset
on a one-point grid: mean dz, w* with its bootstrap interval, the resolution test), and prints
the point beside the line fitted to the resolved points of results/finite_size/N*/dataset.nc
(the line's value and 95 % bootstrap band at the point's dz).

    python benchmarks/point_beyond_grid.py --n 16000 --mu 1000 --p 1.41e-6 [--config configs/finite_size.yaml]
"""
import argparse
import glob
import os
import sys

import numpy as np
import yaml

from fricjam.studies.dataset import build_dataset
from fricjam.spectrum.dos import bandwidth_at
from fricjam.pages.report import point_text
from fricjam.studies.finite_size import datasets, line_at, resolved_points
from fricjam.store.paths import fnum


def point_files(results, n, mu, p):
    sub = os.path.join(f"N{n}", f"mu{fnum(mu)}", f"p{fnum(p)}")
    modes = sorted(glob.glob(os.path.join(results, "modes", "slip", sub, "seed*.nc")))
    classes = [m.replace(os.path.join("modes", "slip"), "classes") for m in modes]
    missing = [c for c in classes if not os.path.exists(c)]
    if not modes or missing:
        sys.exit(f"no complete set of modes and classes files under {sub} (missing: {missing or 'all'}); "
                 "make them with the snakemake command in this script's docstring")
    return classes, modes


def measure(cfg, results, n, mu, p):
    """The one-point dataset of (n, mu, p) (the study's bins, bandwidth and bootstrap) and h."""
    d = cfg["dos"]
    edges = np.linspace(d["bins"]["w_min"], d["bins"]["w_max"], d["bins"]["n"] + 1)
    h = bandwidth_at(d["omega_star_bandwidth"], n, d.get("bandwidth_ref_n"))
    classes, modes = point_files(results, n, mu, p)
    seeds = 1 + max(int(os.path.basename(f)[4:-3]) for f in modes)
    return build_dataset(classes, modes, [mu], [p], seeds, edges, h, n_boot=d["bootstrap"]), h


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--n", type=int, required=True)
    ap.add_argument("--mu", type=float, required=True)
    ap.add_argument("--p", type=float, required=True)
    ap.add_argument("--config", default="configs/finite_size.yaml")
    ap.add_argument("--results", default="results")
    a = ap.parse_args(argv)
    with open(a.config) as f:
        cfg = yaml.safe_load(f)
    ds, h = measure(cfg, a.results, a.n, a.mu, a.p)
    t = list(ds["treatment"].values).index("slip")
    resolved = int(ds["omega_star_resolved"].values[t, 0, 0]) == 1
    dz = float(ds["dz_mean"].values[0, 0])
    value = float(ds["omega_star" if resolved else "omega_star_resolution"].values[t, 0, 0])
    print(f"N = {a.n}, mu = {a.mu:g}, p = {a.p:.3g}, h = {h:.3g}, {int(ds['n_converged'].values[0, 0])} "
          f"packings: dz, w* = {point_text(ds, 0, 0)} (raw estimate {float(ds['omega_star_raw'].values[t, 0, 0]):.4f}, "
          f"resolution {float(ds['omega_star_resolution'].values[t, 0, 0]):.4f})")
    pts = resolved_points(datasets(a.results))
    if len(pts) < 3:
        print(f"no study line here: {len(pts)} resolved points in {a.results}/finite_size/N*/dataset.nc "
              "(run the finite-size study first); the point alone is above")
        return
    x, y = np.array([q[1] for q in pts]), np.array([q[2] for q in pts])
    r = line_at(x, y, dz, value)
    f = r["fit"]
    scatter = np.sqrt(np.sum((y - f["slope"] * x - f["intercept"]) ** 2) / (x.size - 2))
    print(f"the study's line ({f['n_points']} resolved points, a = {f['slope']:.3f}, "
          f"b = {f['intercept']:.4f}) at dz = {dz:.3f}: {r['line']:.4f} [{r['lo']:.4f}, {r['hi']:.4f}] "
          f"(95 % band of the line); this point's {'w*' if resolved else 'upper limit'} is {r['where']} "
          f"the band, {value - r['line']:+.4f} from the line (the study's points scatter about it by "
          f"{scatter:.4f} rms)")


if __name__ == "__main__":
    main()
