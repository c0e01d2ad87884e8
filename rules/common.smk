# Shared by every stage: the config's grid, wildcard constraints, paths, figure hashes and the
# arguments of the command line. Resources: rules/resources.smk; each study's targets: its own
# rules/<study>.smk.
import ast
import functools
import hashlib
import json
import math
import os
import re
from pathlib import Path

import numpy as np

from fricjam.spectrum.dos import bandwidth_at, count_grid
from fricjam.spectrum.dynmat import TREATMENTS
from fricjam.params import has_dashpots
from fricjam.store.paths import PAPER_FIGURES, fnum, point as _point  # the one spelling of numbers and paths
from fricjam.versions import STAGES, pack_version  # each rule's params: what its stage computes

SRC = Path(workflow.basedir) / "src" / "fricjam"


def check_config(cfg):
    """Checks the JSON schema cannot express, each naming the key; returns the figure choices."""
    if cfg["dos"]["bins"]["w_max"] <= cfg["dos"]["bins"]["w_min"]:
        raise ValueError("config dos.bins.w_max must be > dos.bins.w_min")
    study = cfg.get("study", "paper")
    if LAW != DEFAULT_LAW and study != "paper":
        raise ValueError(f"config contact.law = {LAW!r} runs the paper study only (its files under "
                         f"{OUT}/); the {study} study's pages and folders are Hertz-Mindlin's")
    return figure_choices(cfg)


FIGC = check_config(config)

N = config["n_discs"]
MUS = [fnum(m) for m in config["mu"]]
PS = [fnum(p) for p in config["pressures"]]
SEEDS = list(range(config["seeds"]))
P_MIN = fnum(min(config["pressures"]))


wildcard_constraints:
    variant=r"[A-Za-z0-9_=.+@,-]+",
    method=r"dense|slice|shift-invert",
    setting=r"[0-9.]+",
    mu=r"[0-9.e+-]+",
    p=r"[0-9.e+-]+",
    seed=r"\d+",
    N=r"\d+",
    treatment="|".join(TREATMENTS),


# The sub-packages by layer (src/fricjam/<layer>/): a module's layer is where it lives, not what
# it computes, so the figure hashes read every import path and module name as if the module
# stood in src/fricjam itself (fricjam.studies.finite_size -> fricjam.finite_size): moving a
# module between layers reruns no figure, editing its code does.
_LAYER = re.compile(r"\bfricjam([./])(?:store|spectrum|packer|studies|peers|pages)[./]|\bfricjam\.(?:store|spectrum|packer|studies|peers|pages)(?= import )")


def _layerless(text):
    return _LAYER.sub(lambda m: "fricjam" + (m.group(1) or ""), text)


@functools.lru_cache(maxsize=None)
def _figures_source():
    """pages/figures.py as (name or None, source) per top-level node, parsed once per run."""
    src = (SRC / "pages" / "figures.py").read_text()
    return tuple((node.name if isinstance(node, ast.FunctionDef) else None,
                  _layerless(ast.get_source_segment(src, node) or "")) for node in ast.parse(src).body)


def figure_hash(name, *modules):
    """Hash of one figure's function in pages/figures.py plus the module's shared code
    (helpers named _*, imports, constants) and of the library modules whose analysis it draws
    (file names under src/fricjam), each read layer-free (_layerless): editing one figure
    reruns only that figure."""
    h = hashlib.sha256()
    for fn, segment in _figures_source():
        if fn is None or fn == name or fn.startswith("_"):
            h.update(segment.encode())
    for m in ("cli/study.py",) + modules:
        h.update(_layerless((SRC / m).read_text()).encode())
    return h.hexdigest()[:16]


def point(stage, mu, p, seed, treatment=None, n=None):
    return _point(stage, mu, p, seed, treatment, N if n is None else n, TREE)


def modes_needed():
    """(treatment, mu, p) whose eigenvalues the figures need (model §7), nothing else."""
    need = {("slip", mu, p) for mu in MUS for p in PS}  # fig2a, fig3a, fig3c
    if LAW != DEFAULT_LAW:  # fig1 only (FIGS): the slip spectra give the dataset's w* for the laws page
        return sorted(need)
    need |= {("elastic", mu, P_MIN) for mu in MUS}  # fig3b
    need |= {("soft", fnum(FIGC["fig3d_mu"]), p) for p in PS}  # fig3d
    return sorted(need)


def all_modes():
    return [point("modes", mu, p, s, t) for t, mu, p in modes_needed() for s in SEEDS]


def all_classes():
    return [point("classes", mu, p, s) for mu in MUS for p in PS for s in SEEDS]


# Under a law other than the default, fig1 only: the figures in w (2a, 3a-d, 4) write the Hertz
# unit omega / p^(1/6) on their axes; the laws page (python -m fricjam laws) draws w* against dz
# in each law's own unit, from this study's dataset.
FIGS = PAPER_FIGURES if LAW == DEFAULT_LAW else ("fig1",)


def all_figures():
    return [f"{OUT}/figures/{f}.{ext}" for f in FIGS for ext in ("pdf", "png")]


def protocol_args(overrides=None):
    out = [f"--poisson {config['contact']['poisson']}"]
    if LAW != DEFAULT_LAW:  # the default law is not passed: its command lines as before the key
        out.append(f"--law {LAW}")
    proto = {**config["protocol"], **(overrides or {})}
    dashpots = has_dashpots(proto)
    for k, v in proto.items():
        if v is None and k != "damping_p_ref":  # unset optional keys: not passed, as before they existed
            continue
        if k == "dashpot_update" and not dashpots:  # no effect without dashpots: not passed
            continue
        out.append(f"--{k.replace('_', '-')} {'target' if v is None else v}")  # None: damping_p_ref
    return " ".join(out)


def bandwidth(n):
    """The w* bandwidth at n discs (config dos.omega_star_bandwidth, shrinking as 1/L above
    dos.bandwidth_ref_n where that is set): fricjam.spectrum.dos.bandwidth_at."""
    d = config["dos"]
    return bandwidth_at(float(d["omega_star_bandwidth"]), int(n), d.get("bandwidth_ref_n"))


def spectrum_args(wildcards):
    d = config["dos"]
    b = d["bins"]
    return (f"--method {d.get('method', 'auto')} --bins {b['w_min']},{b['w_max']},{b['n']} "
            f"--bandwidth {bandwidth(wildcards.N)} --zero-tol {d['zero_tol']}")


def dataset_settings():
    d = config["dos"]
    return json.dumps(dict(mu=config["mu"], p=config["pressures"], seeds=config["seeds"], N=N,
                           dos_bins=d["bins"], omega_star_bandwidth=bandwidth(N),
                           bootstrap=d["bootstrap"], config=config))


def cancel_scheduler_timers():
    """Cancel the threading.Timer threads Snakemake's scheduler leaves behind, so that snakemake
    exits when its last job ends. Each scheduling round that ends with jobs still waiting
    starts a timer that reruns the round after max-jobs-per-timespan's timespan
    (profiles/default sets a long one, benchmarks/RESULTS.md §23); once the workflow has
    ended nothing waits for them, but as non-daemon threads they would hold the interpreter
    open until they fire."""
    import threading

    for t in threading.enumerate():
        if isinstance(t, threading.Timer):
            t.cancel()
