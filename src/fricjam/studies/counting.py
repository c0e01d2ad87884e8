"""Maxwell counting across generalized isostaticity: slip matrices doctored to both sides of dz = 0.

Contract
--------
No stable packing reaches dz = z - 3 - n_m <= 0, so the paper's statement that floppy modes
arise at z = 3 + n_m (claim 10) is tested on doctored networks: :func:`doctored_rows` takes a
classified packing and, for each target distance, treats a random share of its sticking
backbone contacts as sliding (k_t = 0, as the slip treatment does at a fully mobilized
contact), which lowers dz by one per such contact over N' while the geometry and forces stay
the packing's. Each doctored slip matrix (fricjam.spectrum.dynmat) is diagonalised densely
(fricjam.spectrum.eigen.spectrum) and gives one row: dz, N', the zero and negative modes, and the free
spins (discs whose every contact slides). Maxwell's count bounds the floppy modes from below
by 3 N' - (2 N_c - N_m) = -N' dz (the two box translations among them); at dz > 0 none but
those and the free spins are needed. fricjam.studies.verdicts.rule_floppy decides.

Units: dz dimensionless; the matrices in the units of fricjam.spectrum.dynmat.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from fricjam.spectrum.dynmat import dynamical_matrix
from fricjam.store.contactset import file_kappa, from_packing
from fricjam.spectrum.eigen import spectrum
from fricjam.store.records import classes_for_packing, read_packing

TARGETS = (0.2, 0.1, 0.05, -0.05, -0.1, -0.2)  # dz of the doctored networks (their nearest)


def doctored_rows(cs, radius, rattler, kappa: float, n_prime: int, dz: float, targets=TARGETS,
                  seed: int = 0, zero_tol: float = 1e-9) -> list[tuple]:
    """(dz', N', zero + negative modes, free spins) of the slip matrix with k sticking backbone
    contacts made sliding, k = round((dz - target) N') for each target below dz (k at most the
    sticking contacts). cs: the contacts that carry force with their mobilized flags
    (fricjam.store.records.classes_for_packing); rattler (N,) bool; dz, n_prime the packing's."""
    back = ~(rattler[cs.i] | rattler[cs.j])
    sticking = np.flatnonzero(back & ~cs.mobilized)
    order = np.random.default_rng(seed).permutation(sticking)
    rows = []
    for t in targets:
        k = int(round((dz - t) * n_prime))
        if not 0 < k <= order.size:
            continue
        mob = cs.mobilized.copy()
        mob[order[:k]] = True
        D, _, _, free = dynamical_matrix(dataclasses.replace(cs, mobilized=mob), radius, rattler, "slip", kappa)
        s = spectrum(D, zero_tol)
        rows.append((dz - k / n_prime, int(n_prime), s["n_zero"] + s["n_negative"], int(free)))
    return rows


def packing_rows(packing_path: str, classes_path: str, targets=TARGETS, seed: int = 0,
                 eps_m: float = 1e-6) -> list[tuple]:
    """:func:`doctored_rows` of one packing file and its classes file (converged only: [] else)."""
    pk = read_packing(packing_path)
    if not int(pk.attrs.get("converged", 0)):
        return []
    cs, c = classes_for_packing(classes_path, packing_path, pk, from_packing(pk, eps_m), eps_m)
    if not c["n_nonrattlers"]:
        return []
    return doctored_rows(cs, pk.radius, c["rattler"], file_kappa(pk.attrs),
                         int(c["n_nonrattlers"]), float(c["dz"]), targets, seed)


__all__ = ["TARGETS", "doctored_rows", "packing_rows"]
