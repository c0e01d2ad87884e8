"""Subcommands ``gentle`` (the gentleness ladder's fits, fricjam.studies.gentle) and
``gentle-figure`` (its two figures).

    python -m fricjam gentle --table results/gentle/gentle.nc --settings JSON --root results/gentle \\
        --out results/gentle/gentle_fits.nc
    python -m fricjam gentle-figure fig_gentle --fits results/gentle/gentle_fits.nc --out f.pdf f.png

``--settings`` is the study's JSON (rules/targets.smk PREP_SETTINGS): the classes files of the
smallest pressure are found from it (fricjam.studies.preparation_design.study_files)."""
from __future__ import annotations

import json
import sys

from fricjam.store.paths import GENTLE_FIGURES


def run_gentle(a):
    from fricjam.store.ncio import check_writable, open_dataset_checked, write_atomic
    from fricjam.store.records import read_classes
    from fricjam.studies.gentle import compute
    from fricjam.studies.preparation_design import study_files, study_points

    s = json.loads(a.settings)
    for key in ("base", "protocols", "n_discs", "mu", "pressures", "seeds"):
        if key not in s:
            raise ValueError(f"--settings lacks key {key!r}")
    if a.n_boot < 10:
        raise ValueError(f"parameter 'n_boot' = {a.n_boot!r} must be >= 10 (a 95 % interval)")
    check_writable(a.out)
    table = open_dataset_checked(a.table, "preparation")
    p_min = min(float(p) for p in s["pressures"])
    classes = {}
    for (name, n, mu, p, k), f in zip(study_points(s), study_files(s, "classes", a.root)):
        if abs(p - p_min) <= 1e-12 * p_min:
            cl = read_classes(f)
            if int(cl.attrs.get("packing_converged", 0)):
                classes[(name, int(n), float(mu), int(k))] = cl
    fits = compute(table, classes, n_boot=a.n_boot)
    fits.attrs["settings"] = a.settings
    write_atomic(fits, a.out, kind="gentle")
    print(f"{a.out}: {fits.sizes['protocol']} rungs x {fits.sizes['N']} N x {fits.sizes['mu']} mu; "
          f"controls pass at {int((fits['control_pass'] == 1).sum())} of {int(fits['control_pass'].notnull().sum())}",
          file=sys.stderr)
    return 0


def run_gentle_figure(a):
    from fricjam.pages import figures
    from fricjam.store.ncio import check_writable, open_dataset_checked

    for o in a.out:
        check_writable(o, suffix=None)
    getattr(figures, a.name)(open_dataset_checked(a.fits, "gentle"), a.out)
    return 0


def add_commands(sub):
    p = sub.add_parser("gentle", help="the gentleness ladder's fits per rung, controls and threshold")
    p.add_argument("--table", required=True, help="the ladder's preparation table (results/gentle/gentle.nc)")
    p.add_argument("--settings", required=True, help="JSON: the study's settings (rules/targets.smk PREP_SETTINGS)")
    p.add_argument("--root", default="results/gentle", help="folder of the study's own packings")
    p.add_argument("--n-boot", dest="n_boot", type=int, default=200, help="bootstrap resamples over seeds (default 200)")
    p.add_argument("--out", required=True, help="output fits (.nc)")
    p.set_defaults(run=run_gentle)
    p = sub.add_parser("gentle-figure", help="one of the gentleness ladder's figures")
    p.add_argument("name", choices=GENTLE_FIGURES)
    p.add_argument("--fits", required=True, help="the ladder's fits (fricjam gentle)")
    p.add_argument("--out", nargs="+", required=True, help="output files (.pdf, .png)")
    p.set_defaults(run=run_gentle_figure)
