"""A number that README.md or docs/findings.md quotes beside a generated results page is on that
page (or in the section of benchmarks/RESULTS.md the same text cites): one source for each number.

Each top-level bullet (and each paragraph) of the two files is one claim of text; the pages it
cites are the docs/results/*.md it names, with those the paragraph that leads into it names; the
RESULTS sections it cites are the "RESULTS §N.M" it names. Every decimal number in a text that
cites a page must be one of those sources' numbers to its printed precision (0.195 matches
0.1952, 1.2e-4 matches 0.00012)."""
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PAGE = re.compile(r"(?:docs/)?results/([a-z_]+)\.md")
SECTION = re.compile(r"RESULTS(?:\.md)?\s*((?:§\s*[\d.]*\d(?:,\s*|\s+and\s+)?)+)")
NUMBER = re.compile(r"(?<![\w.])[-+]?\d+\.\d+(?:e[-+]?\d+)?|(?<![\w.])[-+]?\d+e[-+]?\d+")


def blocks(text: str):
    """(lead, block) for every top-level bullet and paragraph under a '## ' heading; lead is the
    paragraph that introduces a bullet (the last paragraph before it), '' for a paragraph."""
    for part in re.split(r"^## ", text, flags=re.M)[1:]:
        body = part.split("\n", 1)[1] if "\n" in part else ""
        lead = ""
        for c in re.split(r"\n(?=- |\n)", body):
            if not c.strip() or c.lstrip().startswith(("|", "```", "    ", "<!--", "![")):
                continue
            is_bullet = c.lstrip().startswith("- ")
            yield (lead if is_bullet else ""), c
            if not is_bullet:
                lead = c


def results_sections(numbers: list[str]) -> str:
    text = (ROOT / "benchmarks" / "RESULTS.md").read_text()
    out = []
    for n in numbers:
        depth = n.count(".") + 2
        m = re.search(rf"^{'#' * depth} {re.escape(n)}\.? .*?(?=^#{{2,{depth}}} |\Z)", text, re.M | re.S)
        if m:
            out.append(m.group(0))
    return "\n".join(out)


def values(text: str) -> list[float]:
    return [float(x) for x in NUMBER.findall(text.replace("−", "-"))]


def matches(token: str, pool: list[float]) -> bool:
    v = float(token)
    if "e" in token.lower():
        mant = token.lower().split("e")[0]
        digits = len(mant.split(".")[1]) if "." in mant else 0
        tol = 0.5 * 10 ** (-digits) * abs(v) / max(abs(float(mant)), 1e-300)
    else:
        tol = 0.5 * 10 ** (-len(token.split(".")[1]))
    return any(abs(abs(y) - abs(v)) <= tol * (1 + 1e-9) for y in pool)


def unsourced(path: Path) -> list[str]:
    out = []
    for lead, block in blocks(path.read_text()):
        pages = set(PAGE.findall(block)) | set(PAGE.findall(lead))
        pages = {p for p in pages if (ROOT / "docs" / "results" / f"{p}.md").exists()}
        if not pages:
            continue
        secs = [s.strip() for m in SECTION.findall(block) for s in re.findall(r"[\d.]*\d", m)]
        pool = values(" ".join((ROOT / "docs" / "results" / f"{p}.md").read_text() for p in pages))
        pool += values(results_sections(secs))
        for tok in NUMBER.findall(block):
            if not matches(tok.lstrip("+-"), pool):
                out.append(f"{path.name}: {tok} (cites {', '.join(sorted(pages))}"
                           + (f", RESULTS §{', §'.join(secs)}" if secs else "") + f"): {block.strip()[:80]}...")
    return out


@pytest.mark.parametrize("name", ["README.md", "docs/findings.md"])
def test_every_number_beside_a_page_is_on_it(name):
    bad = unsourced(ROOT / name)
    assert not bad, "\n".join(bad)


def test_a_stale_number_is_caught(tmp_path):
    """The check itself: a number the cited page does not hold is reported."""
    page = (ROOT / "docs" / "results" / "claims.md").read_text()
    assert "1.2345678" not in page
    f = tmp_path / "doc.md"
    f.write_text("# t\n\n## Findings\n\n- The ledger ([results/claims.md](results/claims.md)) says 1.2345678.\n")
    assert len(unsourced(f)) == 1


CITED = re.compile(r"RESULTS(?:\.md)?,?\s*(?:§|sections?\s+)((?:\s*[\d.]*\d(?:,\s*§|\s+and\s+§?|-§)?)+)")


def citations(text: str) -> list[str]:
    """The section numbers a text cites as RESULTS §N.M (lists "§26, §31", "sections 10 and 12")."""
    return [s.rstrip(".") for m in CITED.findall(text) for s in re.findall(r"\d+(?:\.\d+)?", m)]


def headings() -> set[str]:
    text = (ROOT / "benchmarks" / "RESULTS.md").read_text()
    return set(re.findall(r"^#{2,3} (\d+(?:\.\d+)?)\.? ", text, re.M))


def test_the_citation_check_catches_a_missing_section():
    """The input that must fail first: a citation of a section that does not exist."""
    assert citations("see benchmarks/RESULTS.md §26.4 and RESULTS §99.9") == ["26.4", "99.9"]
    assert citations("RESULTS §23.2, 0.0259 us; RESULTS §26, §31") == ["23.2", "26", "31"]
    assert citations("RESULTS.md sections 10 and 12") == ["10", "12"]
    assert "99.9" not in headings() and "26.4" in headings()


def test_every_results_citation_names_a_section():
    files = [ROOT / "README.md", *(ROOT / "docs").rglob("*.md"), *(ROOT / "src").rglob("*.py"),
             *(ROOT / "rules").glob("*.smk"), *(ROOT / "configs").glob("*.yaml"),
             *(ROOT / "benchmarks").glob("*.py"), ROOT / "config.yaml"]
    have = headings()
    bad = [f"{f.relative_to(ROOT)}: §{n}" for f in files for n in citations(f.read_text()) if n not in have]
    assert not bad, bad


def test_the_contents_lists_every_section():
    text = (ROOT / "benchmarks" / "RESULTS.md").read_text()
    contents = text.split("## Contents by topic", 1)[1].split("\n## ", 1)[0]
    listed = {n for row in contents.splitlines() if row.startswith("| ") for n in
              re.findall(r"\b(\d+)(?:\.\d+)?\b", row.rsplit("|", 2)[-2])}
    top = set(re.findall(r"^## (\d+)\. ", text, re.M))
    assert top - listed == set(), f"sections not in the contents: {sorted(top - listed, key=int)}"
