"""``fricjam laws``: the two contact laws side by side (fricjam.studies.laws), one page and its figure.

    python -m fricjam laws --study LABEL DATASET COMMAND ... --out docs/results/laws.md \
        --figure docs/fig_laws.png

Each ``--study`` is a label, a study dataset (fricjam.studies.dataset) and the command that made it
(written on the page). Every file is checked (a missing or foreign file is refused by name)
before anything is drawn; the page and the figure are written atomically.
"""
from __future__ import annotations

import os

from fricjam.cli import write_text


def run_laws(a):
    from fricjam.pages import figures
    from fricjam.pages.laws import page
    from fricjam.studies.laws import compare
    from fricjam.store.ncio import check_writable, open_dataset_checked

    studies = a.study
    if len({label for label, _, _ in studies}) < len(studies):
        raise ValueError("parameter 'study': two studies with one label")
    for o in (a.out, a.figure):
        if o:
            check_writable(o, suffix=None)
    data = [(label, open_dataset_checked(path, "dataset")) for label, path, _ in studies]
    cmp = compare(data, {label: cmd for label, _, cmd in studies})
    if a.figure:
        tmp = f"{a.figure}.tmp{os.path.splitext(a.figure)[1]}"
        figures.fig_laws(cmp, [tmp])
        os.replace(tmp, a.figure)
    rel = os.path.relpath(a.figure, os.path.dirname(os.path.abspath(a.out))) if a.figure else None
    write_text(a.out, page(cmp, rel))
    return 0


def add_commands(sub) -> None:
    p = sub.add_parser("laws", help="the contact laws side by side: a page and its figure (fricjam.studies.laws)")
    p.add_argument("--study", action="append", required=True, nargs=3, metavar=("LABEL", "DATASET", "COMMAND"),
                   help="a study: its label, its dataset, the command that made it (repeat for each)")
    p.add_argument("--out", required=True, help="the Markdown page to write")
    p.add_argument("--figure", default=None, help="the figure to write (PNG or PDF)")
    p.set_defaults(run=run_laws)
