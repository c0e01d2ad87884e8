"""Subcommand ``speed-error``: the measurements of the speed-against-error report
(:mod:`fricjam.studies.speed_error`), one action each, so that the workflow runs them as rules.

    fricjam speed-error packer --packings FILES --settings JSON --reference NAME --out packer.json
    fricjam speed-error spectrum MATRIX --method M --setting S --bins ... --bandwidth H --out row.json
    fricjam speed-error bootstrap --modes FILES --bins ... --bandwidth H --out bootstrap.json
    fricjam speed-error lammps --n 1000 4000 16000 --repeats 5 --out lammps.json
    fricjam speed-error report --packer ... --spectrum ... --bootstrap ... [--lammps ...] --outdir DIR
"""
from __future__ import annotations

import json
import os

from fricjam.store.ncio import check_writable


def method_of(path: str) -> str:
    """The protocol variant of a packing file: the folder after speed_error/packings/, or
    'default' for the main pipeline's packings."""
    parts = path.replace(os.sep, "/").split("/")
    if "speed_error" in parts and "packings" in parts:
        return parts[parts.index("packings") + 1]
    return "default"


def run_packer(a):
    from fricjam.studies.speed_error import dump_json, packer_rows, packer_summary

    settings = json.loads(a.settings)
    groups = {}
    for pk in a.packings:
        groups.setdefault(method_of(pk), []).append((pk, pk.replace("packings/", "classes/", 1)))
    rows = []
    for name, pairs in groups.items():
        rows += packer_rows(pairs, name, json.dumps(settings.get(name, {}), sort_keys=True))
    check_writable(a.out, suffix=".json")
    dump_json(dict(rows=rows, summary=packer_summary(rows, a.reference), reference=a.reference), a.out)
    return 0


def run_spectrum(a):
    from fricjam.store.records import parse_bins, read_dynmat
    from fricjam.studies.speed_error import dump_json, spectrum_measure

    check_writable(a.out, suffix=".json")
    dm = read_dynmat(a.matrix)
    at = dm.attrs
    r = spectrum_measure(dm.D, float(at["p_target"]), a.method, a.setting, parse_bins(a.bins), a.bandwidth)
    r.update(N=int(at["n_particles"]), mu=float(at["mu"]), p=float(at["p_target"]),
             seed=int(at["seed"]), source=a.matrix)
    dump_json(r, a.out)
    return 0


def run_bootstrap(a):
    import numpy as np

    from fricjam.store.records import parse_bins
    from fricjam.spectrum.dos import count_grid
    from fricjam.store.records import read_modes
    from fricjam.studies.speed_error import bootstrap_vs_seeds, dump_json

    grid = count_grid(parse_bins(a.bins), a.bandwidth)
    by = {}
    for path in a.modes:
        m = read_modes(path)
        if int(m.attrs.get("packing_converged", 0)):
            by.setdefault((float(m.attrs["mu"]), float(m.attrs["p_target"])), []).append(
                (int(m.attrs["seed"]), m.count_below))
    counts = {k: np.array([c for _, c in sorted(v, key=lambda t: t[0])]) for k, v in by.items()}
    rows, need = bootstrap_vs_seeds(counts, grid, a.bandwidth)
    check_writable(a.out, suffix=".json")
    dump_json(dict(rows=rows, seeds_for_5_percent=[dict(mu=k[0], p=k[1], seeds=v) for k, v in need.items()]),
              a.out)
    return 0


def run_lammps(a):
    import tempfile

    from fricjam.peers.lammps_peer import benchmark
    from fricjam.studies.speed_error import dump_json

    check_writable(a.out, suffix=".json")
    with tempfile.TemporaryDirectory() as tmp:
        dump_json(benchmark(a.n, a.repeats, a.steps, tmp), a.out)
    return 0


def run_report(a):
    import numpy as np

    from fricjam.studies import speed_error as se
    from fricjam.store.records import parse_bins

    os.makedirs(os.path.join(a.outdir, "figures"), exist_ok=True)
    packer = json.load(open(a.packer))
    spec_rows = [json.load(open(p)) for p in a.spectrum]
    edges = parse_bins(a.bins)
    spectrum = se.spectrum_summary(spec_rows, edges)
    boot = json.load(open(a.bootstrap))
    table = packer["summary"] + spectrum + boot["rows"]
    lam = json.load(open(a.lammps)) if a.lammps else None
    if lam:
        for n, r in lam.items():
            for code, us in r["us_per_particle_step"].items():
                table.append(dict(kind="kernel", method=code, N=int(n), us_per_particle_step=us,
                                  ratio_to_fricjam=us / r["us_per_particle_step"]["fricjam"]))
    se.write_table(table, os.path.join(a.outdir, "speed_error.csv"))
    se.write_table(packer["rows"], os.path.join(a.outdir, "packings.csv"))
    fig = lambda name: [os.path.join(a.outdir, "figures", f"{name}.{e}") for e in ("pdf", "png")]  # noqa: E731
    for q in se.QUANTITIES:
        se.pareto_figure(packer["summary"], q, a.default, packer["reference"], fig(f"pareto_{q}"))
    se.spectrum_figure(spec_rows, fig("spectrum"))
    need = {(r["mu"], r["p"]): r["seeds"] for r in boot["seeds_for_5_percent"]}
    se.bootstrap_figure(boot["rows"], need, fig("bootstrap"))
    if lam:
        se.lammps_figure(lam, fig("lammps"))
    print(f"{len(table)} rows; w* 5 % needs a median of {np.median(list(need.values())) if need else float('nan'):.0f} seeds")
    return 0


def add_commands(sub):
    top = sub.add_parser("speed-error", help="measurements of the speed-against-error report")
    s = top.add_subparsers(dest="action", required=True)
    p = s.add_parser("packer", help="z, n_m, dz and cost per protocol variant, errors vs a reference")
    p.add_argument("--packings", nargs="+", required=True,
                   help="packing files; the variant is the folder after speed_error/packings/ "
                        "(else default); the classes file is beside it under classes/")
    p.add_argument("--settings", default="{}", help="JSON {variant: protocol overrides}")
    p.add_argument("--reference", required=True)
    p.add_argument("--out", required=True)
    p.set_defaults(run=run_packer)
    p = s.add_parser("spectrum", help="time, memory, C(w) and w* of one eigen-method on one matrix")
    p.add_argument("matrix")
    p.add_argument("--method", choices=("dense", "slice", "shift-invert"), required=True)
    p.add_argument("--setting", type=float, default=2, help="slice: fine spacing h/k; shift-invert: K")
    p.add_argument("--bins", default="0,3,60")
    p.add_argument("--bandwidth", type=float, default=0.02)
    p.add_argument("--out", required=True)
    p.set_defaults(run=run_spectrum)
    p = s.add_parser("bootstrap", help="the w* interval against the number of seeds")
    p.add_argument("--modes", nargs="+", required=True)
    p.add_argument("--bins", default="0,3,60")
    p.add_argument("--bandwidth", type=float, default=0.02)
    p.add_argument("--out", required=True)
    p.set_defaults(run=run_bootstrap)
    p = s.add_parser("lammps", help="us per particle-step of fricjam and LAMMPS (optional extra)")
    p.add_argument("--n", type=int, nargs="+", default=[1000, 4000, 16000])
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--steps", type=int, default=2000)
    p.add_argument("--out", required=True)
    p.set_defaults(run=run_lammps)
    p = s.add_parser("report", help="the tidy table and the figures")
    p.add_argument("--packer", required=True)
    p.add_argument("--spectrum", nargs="+", required=True)
    p.add_argument("--bootstrap", required=True)
    p.add_argument("--lammps", default=None)
    p.add_argument("--bins", default="0,3,60")
    p.add_argument("--default", default="default", help="the method to mark (the default protocol)")
    p.add_argument("--outdir", required=True)
    p.set_defaults(run=run_report)
