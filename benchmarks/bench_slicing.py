"""Cost of a full spectrum by slicing against dense eigvalsh, N = 1000 ... 64000.

For each N, the slip dynamical matrix of one packing (a packing file if given with --packing
N=PATH, else the k x k tiling of the N = 1000 packing --base, a valid periodic packing with
the same local structure) is analysed, each measurement in a fresh process (so its peak RSS
is its own): `slice` = C(w) on the standard grids (dos.count_grid: DOS bin edges + the fine
grid of spacing h/2) plus the 50 lowest modes by shift-invert (eigen.analyse); `dense` =
eigvalsh of the dense matrix, where it fits (up to --dense-max). Counts of both are compared
at every grid point where both exist.

    python benchmarks/bench_slicing.py --base results/packings/N1000/mu0.3/p0.0001/seed0.nc \
        --n 1000 4000 16000 64000 --packing 16000=results/packings/N16000/mu0.3/p0.0001/seed0.nc
"""
import argparse
import json
import os
import resource
import subprocess
import sys
import time

import numpy as np


def matrix_of(base: str, n: int, packing: str | None):
    """The slip dynamical matrix (CSR), p, and what it was built from."""
    from fricjam.spectrum.classify import classify
    from fricjam.store.contactset import build_contact_set
    from fricjam.spectrum.dynmat import dynamical_matrix
    from fricjam.store.records import read_packing

    src = packing or base
    pk = read_packing(src)
    x, y, R, L = pk.x, pk.y, pk.radius, pk.box_length
    ci, cj, fn, ft = pk.contact_i, pk.contact_j, pk.f_n, pk.f_t
    mu = float(pk.attrs["mu"])
    k = 1 if packing else int(round(np.sqrt(n / x.size)))
    if k > 1:
        from fricjam.store.contactset import separations

        dx, dy, _ = separations(x, y, ci, cj, L)
        cells = [(a, b) for a in range(k) for b in range(k)]
        I, J = [], []
        for a, b in cells:
            xj, yj = x[ci] + a * L + dx, y[ci] + b * L + dy
            cell = (np.floor(xj / L).astype(int) % k) * k + np.floor(yj / L).astype(int) % k
            I.append(ci + (a * k + b) * x.size)
            J.append(cj + cell * x.size)
        x = np.concatenate([x + a * L for a, b in cells])
        y = np.concatenate([y + b * L for a, b in cells])
        R, fn, ft = np.tile(R, k * k), np.tile(fn, k * k), np.tile(ft, k * k)
        ci, cj, L = np.concatenate(I), np.concatenate(J), k * L
    cs = build_contact_set(x, y, R, L, ci, cj, ft, mu, f_n=fn)
    c = classify(cs, x.size, mu)
    D = dynamical_matrix(cs, R, c["rattler"], "slip", 2 / 3)[0]
    return D, float(pk.attrs["p_target"]), (src if k == 1 else f"{k}x{k} tiling of {src}"), x.size


def measure(base, n, packing, method, h):
    """One measurement (run in its own process): time, peak RSS, counts."""
    from fricjam.spectrum.dos import count_grid
    from fricjam.spectrum.eigen import analyse

    D, p, what, n_real = matrix_of(base, n, packing)
    grid = count_grid(np.linspace(0, 3, 61), h)
    rss0 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    t = time.perf_counter()
    r = analyse(D, p, grid, method, n_lowest=50)
    wall = time.perf_counter() - t
    return dict(N=n_real, dof=int(D.shape[0]), method=method, built_from=what, wall_s=wall,
                peak_rss_mb=resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
                rss_before_mb=rss0, n_grid=int(grid.size), n_shifted=int(r["n_shifted"]),
                count_below=np.asarray(r["count_below"]).tolist(),
                lowest=np.asarray(r["lowest_omega2"])[:5].tolist())


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--base", required=True, help="an N = 1000 packing file")
    ap.add_argument("--n", type=int, nargs="+", default=[1000, 4000, 16000, 64000])
    ap.add_argument("--packing", action="append", default=[], help="N=PATH: a real packing for N")
    ap.add_argument("--dense-max", type=int, default=4000)
    ap.add_argument("--bandwidth", type=float, default=0.02)
    ap.add_argument("--out", default="benchmarks/results/slicing.json")
    ap.add_argument("--one", nargs=2, metavar=("N", "METHOD"), help=argparse.SUPPRESS)
    a = ap.parse_args()
    real = dict(kv.split("=", 1) for kv in a.packing)
    if a.one:
        n, method = int(a.one[0]), a.one[1]
        print(json.dumps(measure(a.base, n, real.get(str(n)), method, a.bandwidth)))
        return
    rows = []
    for n in a.n:
        for method in (["dense"] if n <= a.dense_max else []) + ["slice"]:
            cmd = [sys.executable, __file__, "--base", a.base, "--bandwidth", str(a.bandwidth),
                   "--one", str(n), method] + sum((["--packing", kv] for kv in a.packing), [])
            out = subprocess.run(cmd, capture_output=True, text=True, env=dict(os.environ, OMP_NUM_THREADS="1",
                                                                            OPENBLAS_NUM_THREADS="1"))
            if out.returncode:
                print(out.stderr[-2000:], file=sys.stderr)
                continue
            r = json.loads(out.stdout.strip().splitlines()[-1])
            rows.append(r)
            print(f"N = {r['N']:6d} ({r['dof']} dof, {r['built_from']}): {method:5s} {r['wall_s']:8.1f} s, "
                  f"peak {r['peak_rss_mb']:7.0f} MB, {r['n_grid']} counts, {r['n_shifted']} shifted", flush=True)
    for n in {r["N"] for r in rows}:
        d = [r for r in rows if r["N"] == n and r["method"] == "dense"]
        s = [r for r in rows if r["N"] == n and r["method"] == "slice"]
        if d and s:
            same = d[0]["count_below"] == s[0]["count_below"]
            print(f"N = {n}: slice counts equal dense at all {len(s[0]['count_below'])} grid points: {same}")
    os.makedirs(os.path.dirname(a.out), exist_ok=True)
    with open(a.out, "w") as f:
        json.dump(rows, f)


if __name__ == "__main__":
    main()
