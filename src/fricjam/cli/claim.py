"""Subcommand ``claim``: one claim of the ledger recomputed alone and written into an existing
ledger page (and README's ledger), the other sections left as the page's last full
regeneration made them.

    python -m fricjam claim 1 --file results --page docs/results/claims.md --readme README.md

For a machine that has some of the studies the ledger reads but not all (the full page,
``python -m fricjam report claims``, rereads every study): the section says that it was
recomputed alone, from which results folder, and the page's "Verdicts changed" section is
rewritten for this change."""
from __future__ import annotations

import os
import sys


def run_claim(a):
    from fricjam.cli import write_text
    from fricjam.pages.claims import (BESIDE, ledger_of_page, with_changes, with_claim, with_comparison, with_ledger,
                                      without_changes)
    from fricjam.studies.ledger import study

    for name, path in (("page", a.page), ("readme", a.readme), ("beside", a.beside)):
        if path and not os.path.isfile(path):
            raise ValueError(f"parameter '{name}' = {path!r}: no such file")
    if not os.path.isfile(os.path.join(a.file, "dataset.nc")):
        raise ValueError(f"parameter 'file' = {a.file!r}: no {a.file}/dataset.nc (run snakemake -j2 claims first)")
    old = open(a.page).read()
    (k,) = study(a.file, a.n_boot, only=(a.number,)).claims
    note = (f"*Recomputed alone* (`python -m fricjam claim {a.number} --file {a.file} --page {a.page}`) from the "
            f"results under `{a.file}`; the other sections are from this page's last full regeneration.")
    text = with_claim(without_changes(without_changes(old), BESIDE), k, note)
    if a.beside:  # the comparison with the other ledger page, rewritten for this change
        text = with_comparison(text, open(a.beside).read(), f"`{a.beside}`")
    text = with_changes(text, old, f"the {a.page} this command replaced")
    write_text(a.page, text)
    if a.readme:
        write_text(a.readme, with_ledger(open(a.readme).read(), ledger_of_page(text)))
    print(f"{a.page}: claim {k.number} {k.verdict} ({k.reason})", file=sys.stderr)
    return 0


def add_commands(sub):
    p = sub.add_parser("claim", help="recompute one claim of the ledger and write it into an existing page")
    p.add_argument("number", type=int, help="the claim's number (1 ...)")
    p.add_argument("--file", default="results", help="the results folder (default results)")
    p.add_argument("--page", required=True, help="the ledger page to update (docs/results/claims.md)")
    p.add_argument("--readme", default=None, help="also write the page's ledger into this README")
    p.add_argument("--beside", default=None, help="the other ledger page to set this one beside (its section rewritten)")
    p.add_argument("--n-boot", dest="n_boot", type=int, default=200, help="bootstrap resamples (default 200)")
    p.set_defaults(run=run_claim)
