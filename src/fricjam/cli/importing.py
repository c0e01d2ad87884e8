"""Subcommand ``import``: a packing made elsewhere as a fricjam packing file (issue #31).

``fricjam import --format contacts-csv|lammps-data|lammps-dump FILE [--pairs DUMP] --mu MU
--out OUT.nc`` reads FILE with
:mod:`fricjam.peers.importers` (every check before anything is written), prints its balance and
writes the packing file atomically; ``classify``, ``dynmat``, ``dos`` take it unchanged.
"""
from __future__ import annotations

import sys


def run_import(a):
    from fricjam.peers.importers import read
    from fricjam.store.ncio import check_writable, write_atomic
    from fricjam.store.records import packing_record

    if not 0 < a.balance_tol < 1:
        raise ValueError(f"parameter 'balance_tol' = {a.balance_tol!r} must be in (0, 1)")
    check_writable(a.out)
    pk = read(a.format, a.file, a.mu, seed=a.seed, balance_tol=a.balance_tol, poisson=a.poisson,
              kn0=a.kn0, pairs=a.pairs)
    write_atomic(packing_record(pk), a.out, kind="packing")
    at = pk.attrs
    print(f"{a.file}: N = {pk.n}, {pk.contact_i.size} contacts, p = {at['p_measured']:.4g}, "
          f"max |F_i| = {at['force_imbalance']:.3g} <f_n>, max |tau_i|/R_i = "
          f"{at['torque_imbalance']:.3g} <f_n>, {at['coulomb_violations']} contacts above mu f_n",
          file=sys.stderr)
    if at.get("tangential_history") == "absent":
        print("warning: no tangential history (give --pairs): m, n_m, dz and the slip and soft "
              "matrices cannot be computed; z, rattlers, the elastic and frictionless matrices can",
              file=sys.stderr)
    if "import_warning" in at:
        print(f"warning: {at['import_warning']} (recorded in {a.out})", file=sys.stderr)
    return 0


def add_commands(sub):
    from fricjam.peers.importers import FORMATS

    p = sub.add_parser("import", help="a packing made elsewhere as a fricjam packing file")
    p.add_argument("file", help="the packing to read")
    p.add_argument("--format", choices=FORMATS, required=True,
                   help="contacts-csv (positions, radii, box, contact forces; docs/usage.md), "
                        "lammps-data (atom_style sphere) or lammps-dump (dump custom id x y radius)")
    p.add_argument("--mu", type=float, required=True, help="the friction coefficient it was made with")
    p.add_argument("--seed", type=int, default=0, help="the number it carries as its seed")
    p.add_argument("--poisson", type=float, default=0.5, help="Poisson ratio (Mindlin k_t / k_n)")
    p.add_argument("--kn0", type=float, default=1.0, help="Hertz prefactor of its normal forces")
    p.add_argument("--balance-tol", dest="balance_tol", type=float, default=1e-2,
                   help="forces that do not balance to this many <f_n> are flagged in the file")
    p.add_argument("--pairs", default=None,
                   help="lammps-data / lammps-dump: a dump local of 'patom1 patom2 dist force p1 p2' "
                        "of the same step (the pairs' tangential forces; docs/usage.md)")
    p.add_argument("--out", required=True, help="output packing file (.nc)")
    p.set_defaults(run=run_import)
