# Path and wildcard helpers, the canonical spelling of floats in paths, code hashes.
import ast
import hashlib
import json
from pathlib import Path

SRC = Path(workflow.basedir) / "src" / "fricjam"
TREATMENTS = ("slip", "elastic", "soft", "frictionless")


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
    mu=r"[0-9.e+-]+",
    p=r"[0-9.e+-]+",
    seed=r"\d+",
    N=r"\d+",
    treatment="|".join(TREATMENTS),


def code_hash(*modules):
    """Hash of the fricjam modules a step uses: a params entry, so editing them reruns it."""
    h = hashlib.sha256()
    for m in modules:
        h.update((SRC / f"{m}.py").read_bytes())
    return h.hexdigest()[:16]


def figure_hash(name):
    """Hash of one figure's function in figures.py plus the module's shared code (helpers
    named _*, imports, constants): editing one figure reruns only that figure."""
    src = (SRC / "figures.py").read_text()
    h = hashlib.sha256()
    for node in ast.parse(src).body:
        is_fn = isinstance(node, ast.FunctionDef)
        if not is_fn or node.name == name or node.name.startswith("_"):
            h.update((ast.get_source_segment(src, node) or "").encode())
    h.update((SRC / "cli" / "study.py").read_bytes())
    return h.hexdigest()[:16]


def point(stage, mu, p, seed, treatment=None):
    t = f"{treatment}/" if treatment else ""
    return f"results/{stage}/{t}N{N}/mu{mu}/p{p}/seed{seed}.nc"


def modes_needed():
    """(treatment, mu, p) whose eigenvalues the figures need (SPEC 7), nothing else."""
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


def protocol_args():
    out = [f"--poisson {config['contact']['poisson']}"]
    for k, v in config["protocol"].items():
        out.append(f"--{k.replace('_', '-')} {v}")
    return " ".join(out)


def spectrum_args():
    d = config["dos"]
    b = d["bins"]
    return (f"--method {d.get('method', 'auto')} --bins {b['w_min']},{b['w_max']},{b['n']} "
            f"--bandwidth {d['omega_star_bandwidth']} --zero-tol {d['zero_tol']}")


def dataset_settings():
    d = config["dos"]
    return json.dumps(dict(mu=config["mu"], p=config["pressures"], seeds=config["seeds"], N=N,
                           dos_bins=d["bins"], omega_star_bandwidth=d["omega_star_bandwidth"],
                           bootstrap=d["bootstrap"], config=config))
