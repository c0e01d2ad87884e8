"""Where the study's files live: the one spelling of a number in a path, and each file's path.

Contract
--------
* :func:`fnum` spells a number as every path does (12 significant digits, ``%g`` style), so
  that 1.41e-6 from YAML and "1.41e-06" from the command line name the same file.
* ``PAPER_FIGURES``, ``PREPARATION_FIGURES`` and ``FIGURES`` name the figures (files
  ``{name}.pdf`` and ``.png``; one function of :mod:`fricjam.pages.figures` each).
* :func:`point` is the path of one per-packing file of the shared tree,
  ``{tree}/{stage}/[{treatment}/]N{n}/mu{mu}/p{p}/seed{seed}.nc``; :func:`variant_point` the
  path of a study's own variant of it, ``{root}/{stage}/{variant}/N{n}/mu{mu}/p{p}/seed{seed}.nc``.
* :func:`tree_root` is the shared tree of a protocol: ``results`` for the default protocol,
  ``results/protocol-{preset}`` for a named preset, ``results/protocol-{hash}`` for any other,
  so that studies run under two protocols at one N never overwrite each other's packings;
  all of it under :func:`law_root`, ``results/law-{law}`` for a contact law other than the
  default (``results`` for Hertz–Mindlin, so its files keep their paths).

The Snakefile (rules/common.smk) and the library's study tables use these functions, so the
paths a rule writes and the paths a table reads cannot disagree. Pure Python.
"""
from __future__ import annotations

from fricjam.law import DEFAULT_LAW, get as get_law
from fricjam.params import PROTOCOL_DEFAULTS, PROTOCOL_PRESETS, has_dashpots


PAPER_FIGURES = ("fig1", "fig2a", "fig2b", "fig3a", "fig3b", "fig3c", "fig3d", "fig4")
"""The paper study's figures, results/figures/{name}.{pdf,png} (model §7)."""
PREPARATION_FIGURES = ("fig_prep_nm", "fig_prep_dz", "fig_prep_hist", "fig_prep_fig1", "fig_prep_nm_mu")
"""The preparation study's figures, results/preparation/figures/{name}.{pdf,png}."""
INTENSIVE_FIGURES = ("fig_intensive",)
GENTLE_FIGURES = ("fig_gentle", "fig_threshold")  # drawn by `fricjam gentle-figure` (rules/gentle.smk)
"""The intensive study's figure, results/intensive/figures/fig_intensive.{pdf,png}."""
FIGURES = PAPER_FIGURES + ("fig5", "fig1_sizes", "fig_approach", "fig_dos") + PREPARATION_FIGURES + INTENSIVE_FIGURES
"""Every figure ``fricjam figure NAME`` draws (one function of fricjam.pages.figures each)."""


def fnum(x) -> str:
    """The one spelling of a number in a path: 12 significant digits, %g style."""
    return f"{float(x):.12g}"


def point(stage: str, mu, p, seed, treatment: str | None = None, n: int = 1000,
          tree: str = "results") -> str:
    t = f"{treatment}/" if treatment else ""
    return f"{tree}/{stage}/{t}N{int(n)}/mu{fnum(mu)}/p{fnum(p)}/seed{int(seed)}.nc"


HASH_NEW_KEYS = ("barostat_time_ref_n",)  # protocol keys younger than the tree names


def _hashed(full: dict) -> dict:
    """The protocol values a tree's name hashes: keys added later (HASH_NEW_KEYS) only when
    set, dashpot_update only for a protocol with dashpots integrated pairwise (explicit was
    the only update before the key), so older trees keep their names."""
    dashpots = has_dashpots(full)
    return {k: full[k] for k in sorted(full)
            if not (k in HASH_NEW_KEYS and full[k] is None)
            and not (k == "dashpot_update" and (not dashpots or full[k] == "explicit"))}


def law_root(law: str | None = None, root: str = "results") -> str:
    """Where a contact law's files live under a config's results folder root (config
    ``results_root``, ``results`` by default): root for the default law (Hertz–Mindlin),
    ``root/law-{law}`` for another, so two laws never share a file."""
    name = get_law(law).NAME
    return root if name == DEFAULT_LAW else f"{root}/law-{name}"


def tree_root(protocol: dict, defaults: dict, presets: dict, preset: str | None = None,
              law: str | None = None, root: str = "results") -> str:
    """The per-packing tree of a protocol (every key of defaults, resolved) under a law's
    root R (:func:`law_root`): R when it is the default protocol; ``R/protocol-{preset}``
    when it is exactly the named preset; else ``R/protocol-{12 hex digits of its values}``."""
    root = law_root(law, root)
    full = {k: protocol.get(k, v) for k, v in defaults.items()}
    if full == defaults:
        return root
    if preset is not None and full == {**defaults, **presets.get(preset, {})}:
        return f"{root}/protocol-{preset}"
    import hashlib
    import json

    text = json.dumps(_hashed(full), sort_keys=True, default=str)
    return f"{root}/protocol-{hashlib.sha256(text.encode()).hexdigest()[:12]}"


def variant_point(root: str, stage: str, variant: str, mu, p, seed, n: int) -> str:
    return f"{root}/{stage}/{variant}/N{int(n)}/mu{fnum(mu)}/p{fnum(p)}/seed{int(seed)}.nc"


def protocol_tree(protocol: dict, root: str = "results") -> str:
    """The per-packing tree of a study dataset's protocol (its config's, keys beyond the
    defaults ignored): :func:`tree_root` with the preset it equals, if any, placed under the
    results folder root instead of ``results``."""
    full = {k: protocol.get(k, v) for k, v in PROTOCOL_DEFAULTS.items()}
    preset = next((k for k, v in PROTOCOL_PRESETS.items() if full == {**PROTOCOL_DEFAULTS, **v}), None)
    return root + tree_root(full, PROTOCOL_DEFAULTS, PROTOCOL_PRESETS, preset)[len("results"):]


__all__ = ["FIGURES", "PAPER_FIGURES", "PREPARATION_FIGURES", "INTENSIVE_FIGURES", "GENTLE_FIGURES", "fnum", "point", "tree_root", "law_root",
           "protocol_tree", "variant_point"]
