"""Spectrum cost and plateau measurements on real packings (issue #3).

For each packing file: time of the dynamical-matrix assembly, of a bare dense
`scipy.linalg.eigvalsh` of the same matrix, and of the whole `python -m fricjam dos` command
(interpreter start, read, densify, diagonalise, write: what a job costs) in the same run (median of --repeats); and D_s(w=0.1)/D_s(1) of
the slip and elastic treatments (smoothed DOS of this one packing, bandwidth --h).

    python benchmarks/bench_spectrum.py results/bench/pk_mu0.001.nc results/bench/pk_mu1000.nc
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np
import scipy.linalg

from fricjam.spectrum.classify import classify
from fricjam.store.contactset import from_packing as contact_set_of
from fricjam.spectrum.dos import _grid, rescaled_frequencies, smoothed_dos
from fricjam.spectrum.dynmat import dynamical_matrix
from fricjam.spectrum.eigen import spectrum
from fricjam.store.records import read_packing as load_packing


def cli(args):
    """One fricjam command, as a job runs it."""
    subprocess.run([sys.executable, "-m", "fricjam", *args], check=True, stderr=subprocess.DEVNULL)


def ratio_low(w, h):
    """D_s(0.1) / D_s(1) of the smoothed DOS (the standard grid of fricjam.spectrum.dos)."""
    grid = _grid()
    d = smoothed_dos(w, grid, h)
    return float(np.interp(0.1, grid, d) / np.interp(1.0, grid, d))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("packings", nargs="+")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--h", type=float, default=0.05)
    ap.add_argument("--out", default="benchmarks/results/spectrum.json")
    a = ap.parse_args()
    rows = []
    for path in a.packings:
        pk = load_packing(path, allow_unconverged=False)
        mu, p = float(pk.attrs["mu"]), float(pk.attrs["p_target"])
        row = dict(file=path, mu=mu, p=p, n=pk.n)
        for treatment in ("slip", "elastic"):
            t_asm, t_eig, t_cmd = [], [], []
            with tempfile.TemporaryDirectory() as tmp:
                for _ in range(a.repeats):
                    t = time.perf_counter()
                    cs = contact_set_of(pk, 1e-6)
                    c = classify(cs, pk.n, mu)
                    D, mass, _, _ = dynamical_matrix(cs, pk.radius, c["rattler"], treatment, 2 / 3)
                    t_asm.append(time.perf_counter() - t)
                    A = D.toarray()
                    t = time.perf_counter()
                    scipy.linalg.eigvalsh(A)
                    t_eig.append(time.perf_counter() - t)
                    m = os.path.join(tmp, "dm.nc")
                    cli(["dynmat", path, "--treatment", treatment, "--out", m])
                    t = time.perf_counter()
                    cli(["dos", m, "--out", os.path.join(tmp, "md.nc")])
                    t_cmd.append(time.perf_counter() - t)
            s = spectrum(D)
            w = rescaled_frequencies(s["omega2"], s["tol"], p)
            med = lambda v: statistics.median(v)
            row[treatment] = dict(n_dof=int(D.shape[0]), assembly_s=med(t_asm), eigvalsh_s=med(t_eig),
                                  dos_command_s=med(t_cmd), assembly_over_eig=med(t_asm) / med(t_eig),
                                  dos_over_eigvalsh=med(t_cmd) / med(t_eig), n_zero=s["n_zero"],
                                  n_negative=s["n_negative"], D01_over_D1=ratio_low(w, a.h))
            r = row[treatment]
            print(f"{os.path.basename(path)} mu={mu:g} p={p:g} {treatment:8s} dof={r['n_dof']} "
                  f"assembly {r['assembly_s']:.3f}s eigvalsh {r['eigvalsh_s']:.2f}s "
                  f"(assembly/eig {r['assembly_over_eig']:.3f}) fricjam dos {r['dos_command_s']:.2f}s "
                  f"(ratio {r['dos_over_eigvalsh']:.3f}) zero {r['n_zero']} neg {r['n_negative']} "
                  f"D(0.1)/D(1) {r['D01_over_D1']:.3f}", flush=True)
        rows.append(row)
    os.makedirs(os.path.dirname(a.out), exist_ok=True)
    with open(a.out, "w") as f:
        json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main()
