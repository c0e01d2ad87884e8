"""The results pages' one spelling of numbers and tables (Markdown), shared by every page.

Contract
--------
* :func:`pm` writes a mean and its standard error as ``m ± e`` in one format (``-`` for a
  point not run, the mean alone where the error is not finite).
* :func:`table` writes a Markdown table from a header and rows (any values, by ``str``).
* :func:`seed_mean_se` is the mean and standard error over one point's seeds
  (:func:`fricjam.stats.mean_se`) as plain floats.
* :func:`beyond` is the pages' one test of "d > 0 beyond its error": more than
  :data:`SE_LEVEL` (2) standard errors.
* :func:`w_text` writes one w* (a row of :func:`fricjam.studies.finite_size.point_rows`) as
  "w [lo, hi]", or "< limit" where unresolved: the finite-size page and fig5 both print it.

No units of its own: the numbers are the callers'. It imports nothing of the pages, so that
:mod:`fricjam.pages.report` (which dispatches to the pages) and the pages (:mod:`fricjam.pages.claims`,
:mod:`fricjam.studies.intensive`) can all import it.
"""
from __future__ import annotations

import numpy as np

from fricjam.stats import mean_se

SE_LEVEL = 2.0  # a difference "beyond its error": more than 2 standard errors


def pm(m, e, fmt=".3f") -> str:
    if not np.isfinite(m):
        return "-"
    return f"{m:{fmt}} ± {e:{fmt}}" if np.isfinite(e) else f"{m:{fmt}}"


def seed_mean_se(x) -> tuple[float, float]:
    """(mean, SE) of one point's seeds as floats (fricjam.stats.mean_se)."""
    m, e, _ = mean_se(np.asarray(x, float))
    return float(m), float(e)


def beyond(d, e, k=SE_LEVEL) -> bool:
    """d > 0 by more than k standard errors."""
    return bool(np.isfinite(d) and np.isfinite(e) and d > k * e)


def table(header, rows) -> list[str]:
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    return out + ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]


def w_text(r: dict) -> str:
    """A point_rows row's w* as text: "w [lo, hi]", or "< limit" when unresolved."""
    return f"{r['w']:.4f} [{r['lo']:.4f}, {r['hi']:.4f}]" if r["flag"] == 1 else f"< {r['res']:.4f}"


__all__ = ["SE_LEVEL", "beyond", "pm", "seed_mean_se", "table", "w_text"]
