"""The finite-size study's tables (RESULTS.md sections 12, 23, 24): its results page.

Kept for the commands quoted in RESULTS; the tables are now the library's
(:func:`fricjam.pages.report.finite_size_page`), the page that

    python -m fricjam report finite_size --out docs/results/finite_size.md

writes. This prints the same page from a results folder (default results):

    python benchmarks/summarize_finite_size.py [results]
"""
import sys

from fricjam.pages.report import page


def main(results="results"):
    try:
        print(page("finite_size", results), end="")
    except FileNotFoundError as e:
        sys.exit(str(e))


if __name__ == "__main__":
    main(*sys.argv[1:])
