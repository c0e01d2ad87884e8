"""w* at the bandwidth the finite-size study uses at large N, checked against dense eigenvalues.

The finite-size study shrinks the w* bandwidth with the box above N = 1000 (config
dos.bandwidth_ref_n; h = 0.01 at N = 4000, 0.005 at N = 16000). For each given slip
dynamical matrix this computes, at each bandwidth h:

* w*_exact: the kernel density estimate on the exact frequencies (dos.omega_star, dense
  eigvalsh), the paper's estimator;
* w*_dense: the count estimator (dos.omega_star_counts) on C(w) from those eigenvalues, which
  is what the dataset gets from a dense modes file;
* w*_slice: the count estimator on C(w) by spectrum slicing (eigen.slice_counts), what the
  dataset gets above 3000 dof; and whether its counts equal the dense ones at every point;
* the lowest non-zero mode, the other half of the resolution limit.

    python benchmarks/check_bandwidth.py results/dynmat/slip/N4000/mu0.001/p1e-05/seed0.nc ... \
        --bandwidth 0.02 0.01 0.005 --out benchmarks/results/check_bandwidth.jsonl
"""
import argparse
import json
import time

import numpy as np


def check(path: str, hs, edges) -> list[dict]:
    from fricjam.spectrum import eigen
    from fricjam.store.records import read_dynmat as load_matrix
    from fricjam.spectrum.dos import count_grid, omega2_at, omega_star, omega_star_counts, rescaled_frequencies

    dm = load_matrix(path)
    D, p = dm.D, float(dm.attrs["p_target"])
    t0 = time.perf_counter()
    s = eigen.spectrum(D)
    t_dense = time.perf_counter() - t0
    lam = s["omega2"]
    w = rescaled_frequencies(lam, s["tol"], p)
    rows = []
    for h in hs:
        grid = count_grid(edges, h)
        sig = omega2_at(grid, p)
        c_dense = eigen.counts_from_eigenvalues(lam, s["tol"], sig)
        t0 = time.perf_counter()
        c_slice = eigen.slice_counts(D, sig)["count_below"]
        t_slice = time.perf_counter() - t0
        rows.append(dict(source=path, N=int(dm.attrs["n_particles"]), mu=float(dm.attrs["mu"]), p=p,
                         h=h, n_counts=int(grid.size), lowest_w=float(w.min()),
                         omega_star_exact=omega_star(w, h), omega_star_dense=omega_star_counts(grid, c_dense, h),
                         omega_star_slice=omega_star_counts(grid, c_slice, h),
                         counts_equal=bool(np.array_equal(c_dense, c_slice)),
                         dense_s=round(t_dense, 1), slice_s=round(t_slice, 1)))
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("matrices", nargs="+")
    ap.add_argument("--bandwidth", type=float, nargs="+", default=[0.02, 0.01, 0.005])
    ap.add_argument("--out", default="benchmarks/results/check_bandwidth.jsonl")
    a = ap.parse_args()
    edges = np.linspace(0.0, 3.0, 61)
    print(f"{'matrix':58s} {'h':>6s} {'lowest':>7s} {'w*exact':>8s} {'w*dense':>8s} {'w*slice':>8s} "
          f"{'C equal':>7s} {'dense s':>7s} {'slice s':>7s}")
    with open(a.out, "a") as f:
        for path in a.matrices:
            for r in check(path, a.bandwidth, edges):
                f.write(json.dumps(r) + "\n")
                f.flush()
                print(f"{path[-58:]:58s} {r['h']:6.3f} {r['lowest_w']:7.4f} {r['omega_star_exact']:8.4f} "
                      f"{r['omega_star_dense']:8.4f} {r['omega_star_slice']:8.4f} {str(r['counts_equal']):>7s} "
                      f"{r['dense_s']:7.1f} {r['slice_s']:7.1f}", flush=True)


if __name__ == "__main__":
    main()
