"""Subcommands ``dataset`` (collect the grid into results/dataset.nc) and ``figure``.

xarray and matplotlib are imported inside the subcommands, not at module level."""
from __future__ import annotations

import json
import os
import sys

import numpy as np

from fricjam.cli import write_text
from fricjam.store.ncio import check_writable, open_dataset_checked, write_atomic
from fricjam.store.records import read_classes, read_modes, read_packing
from fricjam.params import SOFT_SCALE
from fricjam.store.paths import FIGURES


def run_dataset(a):
    from fricjam.studies.dataset import build_dataset

    s = json.loads(a.settings)
    for key in ("mu", "p", "seeds", "dos_bins", "omega_star_bandwidth"):
        if key not in s:
            raise ValueError(f"--settings lacks key {key!r}")
    b = s["dos_bins"]
    edges = np.linspace(b["w_min"], b["w_max"], int(b["n"]) + 1)
    check_writable(a.out)
    ds = build_dataset(a.classes, a.modes, s["mu"], s["p"], int(s["seeds"]), edges,
                       float(s["omega_star_bandwidth"]), n_boot=int(s.get("bootstrap", 200)),
                       config=s)
    write_atomic(ds, a.out, kind="dataset")
    return 0


def run_approach(a):
    from fricjam.studies.approach import build_approach

    if not a.classes:
        raise ValueError("approach needs --classes (the classes files of the grid)")
    check_writable(a.out)
    write_atomic(build_approach(a.classes), a.out, kind="approach")
    return 0


def run_preparation(a):
    from fricjam.studies.preparation import build_preparation

    s = json.loads(a.settings)
    for key in ("base", "protocols", "n_discs", "mu", "pressures", "seeds"):
        if key not in s:
            raise ValueError(f"--settings lacks key {key!r}")
    check_writable(a.out)
    ds = build_preparation(s, root=a.root, n_boot=int(s.get("bootstrap", 200)))
    write_atomic(ds, a.out, kind="preparation")
    return 0


def run_report(a):
    from fricjam.pages.report import page

    if a.readme and a.study != "claims":
        raise ValueError("parameter 'readme' is for the claims page (its ledger goes into README)")
    if a.readme and not os.path.isfile(a.readme):
        raise ValueError(f"parameter 'readme' = {a.readme!r}: no such file")
    if a.beside and a.study != "claims":
        raise ValueError("parameter 'beside' is for the claims page (another ledger page to set it beside)")
    if a.beside and not os.path.isfile(a.beside):
        raise ValueError(f"parameter 'beside' = {a.beside!r}: no such file")
    text = page(a.study, a.file, out=None if a.out == "-" else a.out)
    if a.study == "claims" and a.out != "-" and os.path.isfile(a.out):
        from fricjam.pages.claims import with_changes

        text = with_changes(text, open(a.out).read(), f"the {a.out} this command replaced")
    if a.beside:
        from fricjam.pages.claims import with_comparison

        text = with_comparison(text, open(a.beside).read(), f"`{a.beside}`")
    if a.readme:
        from fricjam.pages.claims import ledger_of_page, with_ledger

        write_text(a.readme, with_ledger(open(a.readme).read(), ledger_of_page(text)))
    if a.out == "-":
        print(text, end="")
        return 0
    write_text(a.out, text)
    return 0


def run_figure(a):
    from fricjam.pages import figures

    outs = a.out
    for o in outs:
        check_writable(o, suffix=None)
    if a.name == "fig5":
        if not a.datasets:
            raise ValueError("fig5 needs --datasets (one study dataset per N)")
        r = figures.fig5([open_dataset_checked(d, "dataset") for d in a.datasets], outs,
                         beyond=[open_dataset_checked(d, "dataset") for d in a.beyond])
        for b in r["beyond"]:
            print(f"fig5, beyond the grid: N = {b['N']}, mu = {b['mu']:g}, p = {b['p']:.3g}: dz = {b['dz']:.4f}, "
                  f"w* = {b['w']:.4f} [{b['lo']:.4f}, {b['hi']:.4f}] (resolved {b['flag']}, limit {b['res']:.4f}); "
                  f"fit there {b['line']:.4f} [{b['band_low']:.4f}, {b['band_high']:.4f}]: {b['where']}; "
                  f"N = {b['N']}'s own fit there {b['own_line']:.4f} [{b['own_band_low']:.4f}, "
                  f"{b['own_band_high']:.4f}]: {b['own_where']}",
                  file=sys.stderr)
        return 0
    if a.name == "fig1_sizes":
        if not a.datasets:
            raise ValueError("fig1_sizes needs --datasets (one study dataset per N)")
        from fricjam.studies.finite_size import classes_samples

        extra = classes_samples(a.extra_classes)
        r = figures.fig1_sizes([open_dataset_checked(d, "dataset") for d in a.datasets], outs, extra=extra)
        print(f"fig1_sizes: N = {', '.join(map(str, r['shown']))} shown; limits at {len(r['limits'])} (mu, p); "
              f"classify-only points: {', '.join(f'N = {n}, mu = {mu:g}, p = {p:g}' for n, mu, p in extra) or 'none'}",
              file=sys.stderr)
        return 0
    if a.name == "fig_approach":
        if not a.dataset:
            raise ValueError("fig_approach needs --dataset (the approach table)")
        figures.fig_approach(open_dataset_checked(a.dataset, "approach"), outs)
        return 0
    if a.name.startswith("fig_prep") or a.name == "fig_intensive":
        if not a.dataset:
            raise ValueError(f"{a.name} needs --dataset (the preparation table)")
        getattr(figures, a.name)(open_dataset_checked(a.dataset, "preparation"), outs)
        return 0
    if a.name == "fig2b":
        figures.fig2b(outs)
        return 0
    if a.name == "fig_dos":
        if not a.modes:
            raise ValueError("fig_dos needs --modes (one packing's modes file, fricjam dos)")
        r = figures.fig_dos(read_modes(a.modes), outs)
        print(f"{a.modes}: w* = {r['w_star']:.4f}", file=sys.stderr)
        return 0
    if a.name == "fig4":
        if not (a.packing and a.classes and a.modes):
            raise ValueError("fig4 needs --packing, --classes and --modes")
        figures.fig4(read_packing(a.packing), read_classes(a.classes), read_modes(a.modes, vectors=True),
                     outs, choice=a.choice)
        return 0
    if not a.dataset:
        raise ValueError(f"{a.name} needs --dataset")
    ds = open_dataset_checked(a.dataset, "dataset")
    fn = getattr(figures, a.name)
    if a.name in ("fig3c", "fig3d") and a.mu is None:
        raise ValueError(f"{a.name} needs --mu")
    if a.name == "fig3c":
        fn(ds, outs, a.mu, choice=a.choice)
    elif a.name == "fig3d":
        fn(ds, outs, a.mu, a.soft_scale, choice=a.choice)
    else:
        fn(ds, outs)
    return 0


def add_commands(sub):
    p = sub.add_parser("dataset", help="collect classes and modes files into one dataset")
    p.add_argument("--classes", nargs="*", default=[], help="classes files (all packings)")
    p.add_argument("--modes", nargs="*", default=[], help="modes files (eigenvalues)")
    p.add_argument("--settings", required=True,
                   help="JSON: mu, p, seeds, dos_bins {w_min, w_max, n}, omega_star_bandwidth, bootstrap")
    p.add_argument("--out", required=True, help="output dataset file (.nc)")
    p.set_defaults(run=run_dataset)

    p = sub.add_parser("approach", help="dz against p with a power-law fit per mu")
    p.add_argument("--classes", nargs="*", default=[], help="classes files of the grid")
    p.add_argument("--out", required=True, help="output approach table (.nc)")
    p.set_defaults(run=run_approach)

    p = sub.add_parser("preparation", help="the preparation study's table (protocol, N, mu, p, seed)")
    p.add_argument("--settings", required=True,
                   help="JSON: base (protocol), protocols {name: overrides}, n_discs, mu, pressures, "
                        "seeds, pressures_of, large, bootstrap (fricjam.studies.preparation.study_points)")
    p.add_argument("--root", default="results/preparation", help="folder of the study's own packings")
    p.add_argument("--out", required=True, help="output preparation table (.nc)")
    p.set_defaults(run=run_preparation)

    p = sub.add_parser("report", help="a study's results page in Markdown (fricjam.pages.report)")
    p.add_argument("study", choices=("paper", "approach", "preparation", "finite_size", "claims", "intensive"))
    p.add_argument("--file", default=None, help="the study's result file (default: its path under results/; "
                   "finite_size and claims: the results folder, default results)")
    p.add_argument("--out", default="-", help="Markdown file to write (default: stdout)")
    p.add_argument("--readme", default=None,
                   help="claims: also write the ledger into this file (README.md) between its ledger markers")
    p.add_argument("--beside", default=None,
                   help="claims: another ledger page (the default study's, for a page at another scale); "
                        "the page lists every verdict that differs from it")
    p.set_defaults(run=run_report)

    p = sub.add_parser("figure", help="draw one of the paper's figures")
    p.add_argument("name", choices=FIGURES)
    p.add_argument("--dataset", help="the study's dataset (fig1, fig2a, fig3a-d; the approach or "
                                     "preparation table for fig_approach, fig_prep_*, fig_intensive)")
    p.add_argument("--datasets", nargs="*", default=[], help="fig5: one dataset per N")
    p.add_argument("--beyond", nargs="*", default=[],
                   help="fig5: one-point datasets beyond the grid, drawn beside the fit, not in it")
    p.add_argument("--packing", help="fig4: the packing file")
    p.add_argument("--classes", help="fig4: the packing's classes file")
    p.add_argument("--extra-classes", dest="extra_classes", nargs="*", default=[],
                   help="fig1_sizes: classes files of the points packed without spectra (finite_size.classify_only)")
    p.add_argument("--modes", help="fig4: its modes file with eigenvectors (dos --vectors); fig_dos: any "
                                   "one packing's modes file")
    p.add_argument("--mu", type=float, default=None, help="mu of fig3c / fig3d")
    p.add_argument("--soft-scale", dest="soft_scale", type=float, default=SOFT_SCALE,
                   help=f"fig3d: s of the soft treatment, k_t = s^2 k_n (default {SOFT_SCALE:g})")
    p.add_argument("--choice", default="", help="how the figure's mu was chosen, written on it")
    p.add_argument("--out", nargs="+", required=True, help="output files (.pdf, .png)")
    p.set_defaults(run=run_figure)
