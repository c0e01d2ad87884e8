"""The ledger's slip (paper eq. 2 through the dynamical matrix's constraint vectors) against fig4's.

Claims 9 and 16 of the ledger read the normal and tangential relative motion of every backbone
contact in the stored lowest eigenvectors through fricjam.spectrum.measures.mode_contact_motion;
fig4 draws the slip with its own helpers (fricjam.pages.figures._mode_displacement and
contact_slip). For every stored eigenvector file of a results folder this prints the largest
difference of the two, relative to the largest |dn| and |dt| of the mode, and the seconds each
takes (one run, the same packings).

    python benchmarks/ledger_slip_check.py --root results
"""
from __future__ import annotations

import argparse
import os
import time

import numpy as np

from fricjam.pages.figures import _mode_displacement, contact_slip
from fricjam.spectrum.measures import mode_contact_motion
from fricjam.store.contactset import from_packing, separations
from fricjam.store.records import read_classes, read_modes, read_packing
from fricjam.studies.ledger import Sources


def compare(src: Sources, mu: float, p: float, s: int):
    """(relative difference, seconds of the ledger's way, seconds of the figures' way) or None."""
    f = src.path("vectors", mu, p, s, "slip")
    if not os.path.exists(f):
        return None
    mo = read_modes(f, vectors=True)
    pk, cl = read_packing(src.path("packings", mu, p, s)), read_classes(src.path("classes", mu, p, s))
    back = cl.backbone
    t0 = time.perf_counter()
    dn, dt = mode_contact_motion(from_packing(pk).subset(back), pk.radius, mo)
    t1 = time.perf_counter()
    ci, cj = pk.contact_i[back], pk.contact_j[back]
    dx, dy, r = separations(pk.x, pk.y, ci, cj, pk.box_length)
    err = 0.0
    for k in range(mo.vectors.shape[1]):
        u = _mode_displacement(mo, k, pk.n)
        t = contact_slip(u, pk.radius, ci, cj, dx / r, dy / r)
        n = (u[cj, 0] - u[ci, 0]) * dx / r + (u[cj, 1] - u[ci, 1]) * dy / r
        err = max(err, np.abs(t - dt[:, k]).max() / np.abs(t).max(), np.abs(n - dn[:, k]).max() / np.abs(n).max())
    return err, t1 - t0, time.perf_counter() - t1


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--root", default="results", help="a results folder with the claims target's eigenvectors")
    a = ap.parse_args(argv)
    src = Sources(a.root, scans=())
    if src.default is None:
        raise SystemExit(f"{a.root}/dataset.nc: not found (run the default study, then `snakemake -j2 claims`)")
    rows = [r for mu in src.default["mu"].values for p in src.default["p"].values for s in src.seeds
            if (r := compare(src, float(mu), float(p), s)) is not None]
    if not rows:
        raise SystemExit(f"{a.root}/vectors: no eigenvector files (run `snakemake -j2 claims`)")
    e, t_l, t_f = (np.array(c) for c in zip(*rows))
    print(f"{len(rows)} eigenvector files: largest relative difference {e.max():.2e} (median {np.median(e):.2e}); "
          f"seconds per file, ledger {np.median(t_l):.4f}, figures' helpers {np.median(t_f):.4f} (medians)")


if __name__ == "__main__":
    main()
