"""Summarize a finished study: per-packing cost and classification, w* with its resolution,
and the fit, read from the files alone.

    python benchmarks/summarize_study.py results          # after snakemake -j2 [--configfile ...]
"""
import glob
import os
import sys

import numpy as np
from fricjam.store.ncio import open_dataset_checked
from fricjam.store.records import packing_attrs


def main(results):
    rows = []
    for f in sorted(glob.glob(os.path.join(results, "packings", "N*", "*", "*", "*.nc"))):
        a = packing_attrs(f)
        rows.append((a["n_particles"], a["mu"], a["p_target"], a["seed"], a["steps"],
                     a["wall_time_s"], a["converged"], a.get("p_max_over_target", np.nan)))
    print("N      mu        p  seed     steps  wall s conv p_max/p_t")
    for r in sorted(rows):
        print("%d %7g %8.3g %5d %9d %7.1f %4d %9.5f" % r)
    for p in sorted({r[2] for r in rows}):
        w = [r[5] for r in rows if r[2] == p]
        print(f"p = {p:g}: wall median {np.median(w):.1f} s, max {max(w):.1f} s over {len(w)}")
    ds = open_dataset_checked(os.path.join(results, "dataset.nc"), "dataset")
    slip = {"treatment": "slip"}
    print("\ndz_mean (rows mu, columns p):\n", ds["dz_mean"].to_pandas().round(3))
    print("\nomega_star slip:\n", ds["omega_star"].sel(slip).to_pandas().round(4))
    print("\nresolved:\n", ds["omega_star_resolved"].sel(slip).to_pandas())
    print(f"\ncensored fit over {int(ds['fit_n_resolved'])} resolved packings and {int(ds['fit_n_upper_limits'])} upper limits: a = {float(ds['fit_slope']):.4f} "
          f"[{float(ds['fit_slope_low']):.4f}, {float(ds['fit_slope_high']):.4f}], "
          f"b = {float(ds['fit_intercept']):.4f} [{float(ds['fit_intercept_low']):.4f}, "
          f"{float(ds['fit_intercept_high']):.4f}], R^2 = {float(ds['fit_r2']):.3f}; "
          f"unconverged packings: {ds.attrs['n_unconverged']}")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "results")
