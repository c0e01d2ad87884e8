"""The contact-rule scan of a study, from its files: what eps_f and the rattler rule change.

    python benchmarks/summarize_contact_rule.py --dataset results/dataset.nc

prints, from the dataset's z_eps_f, n_m_eps_f, dz_eps_f (every converged packing), the means
over packings per mu for each (rattler rule, eps_f), the number of dropped contacts, and
the changes between neighbouring eps_f (where z and n_m stop changing); with --packings, the
distribution of f_n / <f_n> of the small forces in the packing files themselves.
"""
from __future__ import annotations

import argparse
import glob

import numpy as np

from fricjam.store.ncio import open_dataset_checked
from fricjam.store.records import read_packing


def scan_table(ds):
    ok = ds["converged"].values == 1
    rules = [str(r) for r in ds["rattler_rule"].values]
    eps = ds["eps_f"].values
    print(f"{'rule':>9} {'eps_f':>7} {'mu':>7} {'z':>8} {'n_m':>8} {'dz':>8} {'dropped':>8} "
          f"{'|dz - dz(eps_f=0)| max':>22}")
    for r, rule in enumerate(rules):
        for i, mu in enumerate(ds["mu"].values):
            okm = ok[i]
            base = ds["dz_eps_f"].values[i][..., r, 0][okm]
            for f, e in enumerate(eps):
                z = ds["z_eps_f"].values[i][..., r, f][okm]
                nm = ds["n_m_eps_f"].values[i][..., r, f][okm]
                dz = ds["dz_eps_f"].values[i][..., r, f][okm]
                print(f"{rule:>9} {e:7.0e} {mu:7.3g} {z.mean():8.4f} {nm.mean():8.4f} {dz.mean():8.4f} "
                      f"{'':>8} {np.max(np.abs(dz - base)):22.4f}")
    print("\nchange of the mean over all converged packings between neighbouring eps_f (degree rule):")
    r = rules.index("degree")
    for f in range(1, len(eps)):
        d = {k: np.nanmean(np.abs(ds[f"{k}_eps_f"].values[..., r, f] - ds[f"{k}_eps_f"].values[..., r, f - 1])[ok])
             for k in ("z", "n_m", "dz")}
        print(f"  {eps[f - 1]:.0e} -> {eps[f]:.0e}: mean |dz change| {d['dz']:.5f}, |z| {d['z']:.5f}, |n_m| {d['n_m']:.5f}")
    t = list(ds["treatment"].values).index("slip")
    nz = ds["n_zero"].values[t][ok]
    nf = ds["n_free_rotations"].values[t][ok]
    print(f"\nslip zero modes per packing at the dataset's rule (eps_f = {ds.attrs['eps_f']:g}, "
          f"{ds.attrs['rattler_rule']}): median {np.nanmedian(nz):.0f}, max {np.nanmax(nz):.0f}, "
          f"packings with more than the 2 box translations: {int(np.sum(nz > 2))} of {int(np.isfinite(nz).sum())}; "
          f"free rotations median {np.nanmedian(nf):.0f}, max {np.nanmax(nf):.0f}")
    print(f"dropped contacts per packing: median {np.nanmedian(ds['n_dropped'].values[ok]):.0f}, "
          f"max {np.nanmax(ds['n_dropped'].values[ok]):.0f}")


def force_table(pattern):
    ratios, per = [], []
    for path in sorted(glob.glob(pattern)):
        pk = read_packing(path)
        if not int(pk.attrs.get("converged", 0)):
            continue
        fn = pk.f_n
        r = fn / fn.mean()
        ratios.append(r)
        per.append([(r < e).sum() for e in (1e-7, 1e-6, 1e-5, 1e-4, 1e-3, 1e-2)])
    r = np.concatenate(ratios)
    per = np.array(per)
    print(f"\n{len(per)} packings, {r.size} contacts; contacts a packing with f_n / <f_n> below:")
    for k, e in enumerate((1e-7, 1e-6, 1e-5, 1e-4, 1e-3, 1e-2)):
        print(f"  {e:.0e}: median {np.median(per[:, k]):.0f}, max {per[:, k].max()}, all packings {per[:, k].sum()}")
    print("  (the packer's force tolerance tol_f = 1e-6 <f_n> bounds the residual force on a disc)")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dataset", required=True)
    ap.add_argument("--packings", help="glob of packing files, e.g. 'results/packings/N1000/*/*/*.nc'")
    a = ap.parse_args(argv)
    scan_table(open_dataset_checked(a.dataset, "dataset"))
    if a.packings:
        force_table(a.packings)


if __name__ == "__main__":
    main()
