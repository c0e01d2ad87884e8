# Path and wildcard helpers, the canonical spelling of floats in paths, stage versions.
import ast
import functools
import hashlib
import json
import math
import os
from pathlib import Path

import numpy as np

from fricjam.dos import bandwidth_at, count_grid
from fricjam.dynmat import TREATMENTS
from fricjam.versions import STAGES, pack_version  # each rule's params: what its stage computes

SRC = Path(workflow.basedir) / "src" / "fricjam"


def fnum(x):
    """The one spelling of a number in a path: 12 significant digits, %g style."""
    return f"{float(x):.12g}"


def check_config(cfg):
    """Checks the JSON schema cannot express, each naming the key; returns the figure choices."""
    if cfg["dos"]["bins"]["w_max"] <= cfg["dos"]["bins"]["w_min"]:
        raise ValueError("config dos.bins.w_max must be > dos.bins.w_min")
    return figure_choices(cfg)


FIGC = check_config(config)

N = config["n_discs"]
MUS = [fnum(m) for m in config["mu"]]
PS = [fnum(p) for p in config["pressures"]]
SEEDS = list(range(config["seeds"]))
P_MIN = fnum(min(config["pressures"]))


wildcard_constraints:
    variant=r"[A-Za-z0-9_=.+-]+",
    method=r"dense|slice|shift-invert",
    setting=r"[0-9.]+",
    mu=r"[0-9.e+-]+",
    p=r"[0-9.e+-]+",
    seed=r"\d+",
    N=r"\d+",
    treatment="|".join(TREATMENTS),


@functools.lru_cache(maxsize=None)
def _figures_source():
    """figures.py as (name or None, source) per top-level node, parsed once per run."""
    src = (SRC / "figures.py").read_text()
    return tuple((node.name if isinstance(node, ast.FunctionDef) else None,
                  ast.get_source_segment(src, node) or "") for node in ast.parse(src).body)


def figure_hash(name):
    """Hash of one figure's function in figures.py plus the module's shared code (helpers
    named _*, imports, constants): editing one figure reruns only that figure."""
    h = hashlib.sha256()
    for fn, segment in _figures_source():
        if fn is None or fn == name or fn.startswith("_"):
            h.update(segment.encode())
    h.update((SRC / "cli" / "study.py").read_bytes())
    return h.hexdigest()[:16]


# --- resources, sized from measurements (benchmarks/RESULTS.md, "Cluster resources") ------
# Median steps of a preparation at the default protocol: 7.5e5 (N/1000)^0.72 (p/1.41e-6)^-0.70
# (fit to N = 256 / 1000 / 4000 and p = 1e-5 / 1.41e-6, 4-16 seeds); the slowest of 48
# packings took 4.7x the median, so a job asks for 6x the median time and 2 minutes more.
STEP_SECONDS_PER_DISC = 4.5e-8  # one step, per disc, two packings sharing a 2-core node


def median_steps(n, p):
    return 7.5e5 * (n / 1000.0) ** 0.72 * (p / 1.41e-6) ** -0.70


def pack_runtime(wildcards):
    """Minutes a packing may take: 6 x the median preparation time + 2."""
    n, p = int(wildcards.N), float(wildcards.p)
    return int(6 * median_steps(n, p) * n * STEP_SECONDS_PER_DISC / 60) + 2


def pack_priority(wildcards):
    """Long packings first (small p, large N), so that the last ones to finish are short."""
    return int(10 * -math.log10(float(wildcards.p)) + 10 * math.log10(int(wildcards.N)))


def spectrum_method(n):
    """The method `fricjam dos --method auto` takes (fricjam.eigen.AUTO_SLICE_DOF = 3000 dof, at
    ~2.8 dof per disc), or the configured one."""
    m = config["dos"].get("method", "auto")
    return m if m != "auto" else ("slice" if 2.8 * n > 3000 else "dense")


def dos_runtime(wildcards):
    """Minutes of one spectrum: dense eigvalsh grows as n^3 (2-3 s at N = 1000), slicing as
    about n^1.3 times the number of counts (40 s for 160 counts at N = 16000); 4x that and 2
    minutes more."""
    n = int(wildcards.N)
    if spectrum_method(n) == "dense":
        s = 3.0 * (n / 1000.0) ** 3
    else:
        b = config["dos"]["bins"]
        edges = np.linspace(b["w_min"], b["w_max"], b["n"] + 1)  # as fricjam dos --bins makes them
        s = 40.0 * (n / 16000.0) ** 1.3 * len(count_grid(edges, bandwidth(n))) / 160.0
    return int(4 * s / 60) + 2


def dos_mem_mb(wildcards):
    """Memory of one spectrum: two dense copies of D (8 (3n)^2 bytes each), or the sparse
    factorisation (about 60 kB a disc at N = 16000), plus 300 MB for the interpreter."""
    n = int(wildcards.N)
    if spectrum_method(n) == "dense":
        return int(300 + 2 * 8 * (3 * n) ** 2 / 1e6)
    return int(300 + 0.06 * n)


def point(stage, mu, p, seed, treatment=None, n=None):
    t = f"{treatment}/" if treatment else ""
    return f"results/{stage}/{t}N{N if n is None else n}/mu{mu}/p{p}/seed{seed}.nc"


def modes_needed():
    """(treatment, mu, p) whose eigenvalues the figures need (model §7), nothing else."""
    need = {("slip", mu, p) for mu in MUS for p in PS}  # fig2a, fig3a, fig3c
    need |= {("elastic", mu, P_MIN) for mu in MUS}  # fig3b
    need |= {("soft", fnum(FIGC["fig3d_mu"]), p) for p in PS}  # fig3d
    return sorted(need)


def all_modes():
    return [point("modes", mu, p, s, t) for t, mu, p in modes_needed() for s in SEEDS]


def all_classes():
    return [point("classes", mu, p, s) for mu in MUS for p in PS for s in SEEDS]


FIGS = ("fig1", "fig2a", "fig2b", "fig3a", "fig3b", "fig3c", "fig3d", "fig4")


def all_figures():
    return [f"results/figures/{f}.{ext}" for f in FIGS for ext in ("pdf", "png")]


STUDY = config.get("study", "paper")


def study_targets():
    """What `snakemake` builds for the configured study (config key `study`)."""
    if STUDY == "finite_size":
        return finite_size_targets()
    if STUDY == "approach":
        return approach_targets()
    if STUDY == "speed_error":
        return se_targets()
    return ["results/dataset.nc"] + all_figures()


def protocol_args(overrides=None):
    out = [f"--poisson {config['contact']['poisson']}"]
    for k, v in {**config["protocol"], **(overrides or {})}.items():
        out.append(f"--{k.replace('_', '-')} {v}")
    return " ".join(out)


def bandwidth(n):
    """The w* bandwidth at n discs (config dos.omega_star_bandwidth, shrinking as 1/L above
    dos.bandwidth_ref_n where that is set): fricjam.dos.bandwidth_at."""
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


# --- the finite-size study (rules/finite_size.smk) --------------------------------------
FS = config.get("finite_size", {})
FS_DIR = "results/finite_size"


def fs_seeds(n):
    """Seeds at N: enough that every (mu, p) pools at least pooled_discs discs, at least 2."""
    return max(2, math.ceil(FS["pooled_discs"] / n))


def fs_pressures(n):
    """The grid's pressures, with the low pressure only up to low_pressure_max_n discs."""
    ps = [float(p) for p in config["pressures"]]
    if "low_pressure" in FS and n <= FS["low_pressure_max_n"]:
        ps.append(float(FS["low_pressure"]))
    return sorted(set(ps))


def fs_files(stage, n, treatment=None):
    return [point(stage, mu, fnum(p), s, treatment, n=n) for mu in MUS for p in fs_pressures(n)
            for s in range(fs_seeds(n))]


def fs_settings(n):
    d = config["dos"]
    return json.dumps(dict(mu=config["mu"], p=fs_pressures(n), seeds=fs_seeds(n), N=n,
                           dos_bins=d["bins"], omega_star_bandwidth=bandwidth(n),
                           bootstrap=d["bootstrap"], config=config))


def finite_size_targets():
    figs = [f"{FS_DIR}/figures/fig5.{ext}" for ext in ("pdf", "png")]
    return [f"{FS_DIR}/N{n}/dataset.nc" for n in FS["n_discs"]] + figs


# --- the approach to the line (rules/approach.smk) ---------------------------------------
AP_DIR = "results/approach"


def approach_targets():
    return [f"{AP_DIR}/approach.nc"] + [f"{AP_DIR}/figures/fig_approach.{ext}" for ext in ("pdf", "png")]


# --- speed against error (rules/speed_error.smk) ----------------------------------------
SE = config.get("speed_error", {})
SE_DIR = "results/speed_error"


def _se_points(n, seeds):
    return [(fnum(mu), fnum(p), s) for mu in SE["mu"] for p in SE["pressures"] for s in range(seeds)]


def se_packings():
    """Every packing of the packer part: the default variant from the main pipeline (its
    protocol is the configured one), the others from se_pack; default and founding also at
    defaults_n_discs."""
    out = []
    for v in SE.get("variants", {}):
        pts = [(SE["n_discs"], pt) for pt in _se_points(SE["n_discs"], SE["seeds"])]
        if v in ("default", "founding") and "defaults_n_discs" in SE:
            pts += [(SE["defaults_n_discs"], pt) for pt in _se_points(SE["defaults_n_discs"], SE["defaults_seeds"])]
        for n, (mu, p, s) in pts:
            out.append(point("packings", mu, p, s, n=n) if v == "default" else
                       f"{SE_DIR}/packings/{v}/N{n}/mu{mu}/p{p}/seed{s}.nc")
    return out


def se_classes():
    return [f.replace("packings/", "classes/", 1) for f in se_packings()]


def se_spectrum_rows():
    sp = SE.get("spectrum", {})
    out = []
    for n in sp.get("n_discs", []):
        if n <= sp["dense_max_n"]:
            out.append(f"{SE_DIR}/spectrum/dense-0/N{n}.json")
        out += [f"{SE_DIR}/spectrum/slice-{k}/N{n}.json" for k in sp["slice"]]
        out += [f"{SE_DIR}/spectrum/shift-invert-{k}/N{n}.json" for k in sp["shift_invert"]]
    return out


def se_bootstrap_modes():
    if not SE:
        return []
    return [point("modes", mu, p, s, "slip", n=SE["n_discs"]) for mu, p, s in _se_points(SE["n_discs"], SE["seeds"])]


def se_figures():
    names = [f"pareto_{q}" for q in ("z", "n_m", "dz")] + ["spectrum", "bootstrap"]
    names += ["lammps"] if SE.get("lammps") else []
    return [f"{SE_DIR}/figures/{n}.{e}" for n in names for e in ("pdf", "png")]


def se_targets():
    return [f"{SE_DIR}/speed_error.csv", f"{SE_DIR}/packings.csv"] + se_figures()
