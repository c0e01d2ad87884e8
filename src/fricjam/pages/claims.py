"""The page of the claims ledger: ``docs/results/claims.md``, and its table in README.

Contract
--------
:func:`claims_page` renders the page (``python -m fricjam report claims --file results --out
docs/results/claims.md``; Snakemake target ``claims`` writes ``results/claims/claims.md``) in
one call into the numbers, :func:`fricjam.studies.ledger.study`, and one into the writer,
:func:`render_page`: the sources read, the ledger's table (number, claim, verdict, key
number), then one section per claim with the paper's words, the test, the verdict and its
reason, the claim's lines and the files and commands behind it. The ledger's table goes into
README between :data:`LEDGER_BEGIN` and :data:`LEDGER_END` (:func:`with_ledger`);
:func:`with_changes` and :func:`with_comparison` add the verdicts changed since the previous
page, or beside another ledger page. Text only: no number is computed here.
"""
from __future__ import annotations

import re

from fricjam import __version__
from fricjam.studies.ledger import Claim, Ledger, VERDICTS, study
from fricjam.text import table as _table

PAGE = "docs/results/claims.md"  # the ledger's page


def claims_page(root: str = "results", n_boot: int = 200, out: str | None = None) -> str:
    """The ledger (module contract): the table of claims, verdicts and key numbers, then one
    section per claim; out: the page's path, named in its first line (default PAGE)."""
    return render_page(study(root, n_boot), out or PAGE)


LEDGER_BEGIN, LEDGER_END = "<!-- claims-ledger: written by `python -m fricjam report claims --readme README.md` -->", \
    "<!-- /claims-ledger -->"


def ledger_lines(cl: list[Claim]) -> list[str]:
    """The ledger's table: number, claim, verdict, key number (the page's and README's)."""
    return _table(("#", "claim", "verdict", "key number"), [(k.number, k.title, k.verdict, k.key) for k in cl])


def with_ledger(text: str, table: list[str]) -> str:
    """text (README.md) with the lines between LEDGER_BEGIN and LEDGER_END replaced by table;
    ValueError if the markers are missing."""
    if LEDGER_BEGIN not in text or LEDGER_END not in text:
        raise ValueError(f"README has no ledger markers ({LEDGER_BEGIN!r} ... {LEDGER_END!r})")
    head, rest = text.split(LEDGER_BEGIN, 1)
    _, tail = rest.split(LEDGER_END, 1)
    return head + LEDGER_BEGIN + "\n" + "\n".join(table) + "\n" + LEDGER_END + tail


def ledger_of_page(text: str) -> list[str]:
    """The ledger's table lines of a claims page (the rows under '## The ledger')."""
    rest = text.split("## The ledger", 1)[1].lstrip("\n").splitlines()
    out = []
    for line in rest:
        if not line.startswith("|"):
            break
        out.append(line)
    return out


def _rows(ledger: list[str]) -> dict:
    """{claim title: (number, verdict, key number)} of a ledger table's lines."""
    out = {}
    for line in ledger[2:]:
        cells = [c.strip() for c in line.strip("|").split("|")]
        if len(cells) >= 3 and cells[0].isdigit():
            out[cells[1]] = (int(cells[0]), cells[2], cells[3] if len(cells) > 3 else "")
    return out


def _insert_section(text: str, lines: list[str]) -> str:
    """text (a claims page) with lines inserted after the ledger, before the first claim."""
    head, tail = text.split("\n## 1. ", 1)
    return head.rstrip("\n") + "\n" + "\n".join(lines) + "\n\n## 1. " + tail


def with_changes(text: str, previous: str | None, label: str) -> str:
    """The claims page text with a section, after the ledger, listing the claims whose verdict
    differs from those of the previous page (its text, None: none) and the claims it lacked."""
    if previous is None or "## The ledger" not in previous:
        return text
    old, new = _rows(ledger_of_page(previous)), _rows(ledger_of_page(text))
    changed = [(t, old[t][1], v) for t, (_, v, _) in new.items() if t in old and old[t][1] != v]
    added = [t for t in new if t not in old]
    lines = ["", f"## Verdicts changed since the previous page ({label})", ""]
    lines += [f"- {new[t][0]}. {t}: {a} -> **{b}**" for t, a, b in changed] or ["- none"]
    if added:
        lines += ["", "New claims: " + "; ".join(f"{new[t][0]}. {t} ({new[t][1]})" for t in added) + "."]
    return _insert_section(text, lines)


def with_comparison(text: str, other: str, label: str) -> str:
    """The claims page text with a section, after the ledger, setting it beside another ledger
    page (other: its text, e.g. the same claims on a study of another size; label: what it is):
    every claim whose verdict differs, with both verdicts and both key numbers, then the count
    of claims with the same verdict. ValueError if other has no ledger."""
    if "## The ledger" not in other:
        raise ValueError(f"{label} has no '## The ledger' table")
    here, there = _rows(ledger_of_page(text)), _rows(ledger_of_page(other))
    common = [t for t in here if t in there]
    differ = [t for t in common if here[t][1] != there[t][1]]
    lines = ["", f"## Verdicts beside {label}", "", f"Written by `--beside {label.strip('`')}`: each claim "
             "whose verdict differs, here and there, with both key numbers.", ""]
    lines += [f"- {here[t][0]}. {t}: **{here[t][1]}** here ({here[t][2]}); {there[t][1]} there ({there[t][2]})"
              for t in differ] or ["- no verdict differs"]
    lines += ["", f"{len(common) - len(differ)} of {len(common)} claims have the same verdict on both pages."]
    return _insert_section(text, lines)


def render_page(ledger: Ledger, out: str = PAGE) -> str:
    """The page of a :class:`fricjam.studies.ledger.Ledger` (claims_page)."""
    src, cl, root = ledger.sources, ledger.claims, ledger.sources.root
    lines = ["# Every claim of the paper, tested", "",
             f"Generated by `python -m fricjam report claims --file {root} --out {out}` "
             f"(fricjam {__version__}; `snakemake -j2 claims` builds what it reads). Means ± standard "
             "errors over seeds; intervals 95 %. Verdicts: " + ", ".join(VERDICTS) + ".", ""]
    lines += _sources_lines(src)
    lines += ["", "## The ledger", ""]
    lines += ledger_lines(cl)
    lines += ["", "Each verdict is decided by its rule (fricjam.studies.verdicts; stated under Test below), from the "
              "numbers on the page; tests/test_claims.py holds, for every rule, an input that must make it "
              "fail and one that must make it hold. Equivalence claims use margins fixed in the code before "
              "the numbers; too little data reads \"not tested here\", with its reason."]
    for k in cl:
        lines += claim_section(k)
    return "\n".join(lines) + "\n"


def claim_section(k: Claim, note: str = "") -> list[str]:
    """One claim's section of the page (its lines, from the blank line before its heading)."""
    lines = ["", f"## {k.number}. {k.title}", "", f"> \"{k.quote}\" ({k.section})", "",
             f"**Test.** {k.test}.", "", f"**Verdict: {k.verdict}** ({k.reason}).", ""] + ([note, ""] if note else []) + k.lines
    return lines + ["", f"**Made by** `{k.command}`, then `python -m fricjam report claims`; from "
                    + "; ".join(k.sources) + "." if k.sources else ""]


CHANGED = "\n## Verdicts changed since the previous page"
BESIDE = "\n## Verdicts beside "


def with_claim(text: str, k: Claim, note: str) -> str:
    """A claims page (text) with one claim's section and ledger row replaced by k's (recomputed
    alone: `fricjam claim`), the note said under its verdict; ValueError if the page lacks it."""
    head = f"\n## {k.number}. "
    if head not in text:
        raise ValueError(f"the page has no section '## {k.number}. '")
    before, rest = text.split(head, 1)
    nxt = rest.find(f"\n## {k.number + 1}. ")
    section = before.rstrip("\n") + "\n" + "\n".join(claim_section(k, note))
    text = section + ("\n\n" + rest[nxt:].lstrip("\n") if nxt >= 0 else "\n")
    row = next(l for l in ledger_lines([k]) if l.startswith(f"| {k.number} |"))
    lines = text.split("\n")
    at = [i for i, l in enumerate(lines) if l.startswith(f"| {k.number} | ")]
    if not at:
        raise ValueError(f"the page's ledger has no row for claim {k.number}")
    lines[at[0]] = row
    head = "Verdicts: " + ", ".join(VERDICTS) + "."  # the header's list, as render_page writes it today
    lines[:6] = [re.sub(r"Verdicts: [^.]*\.", head, line) for line in lines[:6]]
    return "\n".join(lines)


def without_changes(text: str, heading: str = CHANGED) -> str:
    """A claims page without its 'Verdicts changed since the previous page' section (or the
    section of another heading: BESIDE)."""
    if heading not in text:
        return text
    head, rest = text.split(heading, 1)
    return head.rstrip("\n") + "\n" + rest[rest.index("\n## "):]


def _sources_lines(src) -> list[str]:
    def state(x, path):
        return f"`{path}`" if x is not None and (not isinstance(x, (dict, list)) or x) else f"`{path}` (not run here)"

    out = ["Sources: the default study " + state(src.default, f"{src.root}/dataset.nc")]
    if src.default is not None:
        out[0] += f" (N = {src.n}, {len(src.seeds)} seeds, protocol tree `{src.tree}`)"
    out += [f"; the approach study {state(src.approach, f'{src.root}/approach/approach.nc')}; the preparation "
            f"study {state(src.preparation, f'{src.root}/preparation/preparation.nc')}; the finite-size study "
            f"{state(src.finite_size, f'{src.root}/finite_size/N*/dataset.nc')}; the speed-error study "
            f"{state(src.speed_error, f'{src.root}/speed_error/speed_error.csv')} (no claim of the paper is "
            "about speed: the page does not use it); protocol scans "
            + (", ".join(f"`{s}`" for s in src.scans) or "(none)") + "."]
    return ["".join(out)]


__all__ = ["PAGE", "claims_page", "render_page", "claim_section", "with_claim", "without_changes", "ledger_lines", "with_ledger", "ledger_of_page", "with_changes",
           "with_comparison", "LEDGER_BEGIN", "LEDGER_END"]
