# Each study's files and targets (what `snakemake` builds for config key `study`), one
# section per study; the rules that make them are in rules/<study>.smk.
STUDY = config.get("study", "paper")


def study_targets():
    """What `snakemake` builds for the configured study (config key `study`)."""
    if STUDY == "finite_size":
        return finite_size_targets()
    if STUDY == "approach":
        return approach_targets()
    if STUDY == "speed_error":
        return se_targets()
    if STUDY in ("preparation", "intensive", "gentle"):
        return preparation_targets() + gentle_targets()
    return [f"{OUT}/dataset.nc"] + all_figures()


# --- finite_size (rules/finite_size.smk) -----
FS = config.get("finite_size", {})
FS_DIR = f"{RESULTS}/finite_size"


def fs_seeds(n):
    """Seeds at N: enough that every (mu, p) pools at least pooled_discs discs, and at least
    min_seeds (default 2, the bootstrap's least): n_m's seed-to-seed spread does not shrink as
    N^(-1/2) (0.026 at N = 16000 against 0.036 at 1000), so pooled discs alone leave the large
    boxes a 2-seed SE."""
    return max(int(FS.get("min_seeds", 2)), math.ceil(FS["pooled_discs"] / n))


def fs_pressures(n):
    """The grid's pressures, with the low pressure only up to low_pressure_max_n discs."""
    ps = [float(p) for p in config["pressures"]]
    if "low_pressure" in FS and n <= FS["low_pressure_max_n"]:
        ps.append(float(FS["low_pressure"]))
    return sorted(set(ps))


def fs_files(stage, n, treatment=None):
    return [point(stage, mu, fnum(p), s, treatment, n=n) for mu in MUS for p in fs_pressures(n)
            for s in range(fs_seeds(n))]


def fs_settings(n, mu=None, p=None, seeds=None, **extra):
    """fricjam dataset --settings at N: the grid's mu, pressures and seeds unless given."""
    d = config["dos"]
    return json.dumps(dict(mu=config["mu"] if mu is None else mu, p=fs_pressures(n) if p is None else p,
                           seeds=fs_seeds(n) if seeds is None else seeds, N=n,
                           dos_bins=d["bins"], omega_star_bandwidth=bandwidth(n),
                           bootstrap=d["bootstrap"], **extra, config=config))


def fs_beyond():
    """The points beyond the grid (finite_size.beyond_grid): {(N, mu, p): seeds}, mu and p as
    in the per-packing paths; seeds default to fs_seeds(N)."""
    out = {}
    for b in FS.get("beyond_grid", []):
        n = int(b["n_discs"])
        out[(n, fnum(b["mu"]), fnum(b["p"]))] = int(b.get("seeds", fs_seeds(n)))
    return out


def fs_beyond_dataset(n, mu, p):
    return f"{FS_DIR}/beyond/N{n}/mu{mu}/p{p}/dataset.nc"


def fs_beyond_files(stage, n, mu, p, treatment=None):
    return [point(stage, mu, p, s, treatment, n=n) for s in range(fs_beyond()[(n, mu, p)])]


def fs_beyond_settings(n, mu, p):
    return fs_settings(n, [float(mu)], [float(p)], fs_beyond()[(n, mu, p)], beyond_grid=True)


def fs_classify_only():
    """The classes files of finite_size.classify_only: z, n_m and dz at a box too large for the
    slip spectrum (N = 64000), measured without spectra."""
    return [point("classes", fnum(c["mu"]), fnum(c["p"]), s, n=int(c["n_discs"]))
            for c in FS.get("classify_only", []) for s in range(int(c["seeds"]))]


def fs_approach_classes():
    """The classes files of the approach pressures (finite_size.approach_pressures at every mu and
    N <= low_pressure_max_n, fs_seeds(N) seeds), without spectra: enough pressures at each N for
    dz = dz0 + A p^alpha."""
    return [point("classes", mu, fnum(p), s, n=n) for n in FS["n_discs"] if n <= FS.get("low_pressure_max_n", 0)
            for p in FS.get("approach_pressures", []) for mu in MUS for s in range(fs_seeds(n))]


def fs_creep():
    """The creep records of finite_size.creep (fricjam.studies.creep): one JSON per (N, mu, p, seed)."""
    return [f"{FS_DIR}/creep/N{n}/mu{fnum(c['mu'])}/p{fnum(c['p'])}/seed{s}.json"
            for c in FS.get("creep", []) for n in c["n_discs"] for s in range(int(c["seeds"]))]


def finite_size_targets():
    figs = [f"{FS_DIR}/figures/{f}.{ext}" for f in ("fig5", "fig1_sizes") for ext in ("pdf", "png")]
    beyond = [fs_beyond_dataset(*k) for k in fs_beyond()]
    return ([f"{FS_DIR}/N{n}/dataset.nc" for n in FS["n_discs"]] + beyond + figs + fs_classify_only()
            + fs_approach_classes() + fs_creep())


# --- approach (rules/approach.smk) -----
AP_DIR = f"{RESULTS}/approach"


def approach_targets():
    return [f"{AP_DIR}/approach.nc"] + [f"{AP_DIR}/figures/fig_approach.{ext}" for ext in ("pdf", "png")]


# --- speed_error (rules/speed_error.smk) -----
SE = config.get("speed_error", {})
SE_DIR = f"{RESULTS}/speed_error"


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


# --- preparation (rules/preparation.smk) -----
from fricjam.store.paths import GENTLE_FIGURES, INTENSIVE_FIGURES, PREPARATION_FIGURES
from fricjam.studies.preparation_design import protocol_design, protocol_values, study_files

# The intensive study (configs/intensive.yaml) is a preparation study over box sizes, and the
# gentleness ladder (configs/gentle.yaml) one over protocol rungs down to the smallest p: the same
# rules, each its own folder, table name and figures.
PREP = config.get("preparation", {})
PREP_STUDY = STUDY if STUDY in ("intensive", "gentle") else "preparation"
PREP_DIR = f"{RESULTS}/{PREP_STUDY}"
PREP_TABLE = f"{PREP_DIR}/{PREP_STUDY}.nc"
# The axes' keys are checked here, before any job is planned (ValueError naming the key).
PROTOCOLS = protocol_design(config["protocol"], PREP.get("axes", {}), PREP.get("extra", {})) if PREP else {}
# The study's settings: the one list of its points (fricjam.studies.preparation_design.study_points), for the
# Snakefile's inputs and the table alike.
PREP_SETTINGS = dict(base=config["protocol"], tree=TREE, protocols=PROTOCOLS, n_discs=N, mu=config["mu"],
                     pressures=config["pressures"], seeds=config["seeds"],
                     pressures_of=PREP.get("pressures_of", {}), large=PREP.get("large"),
                     **({"seeds_of": PREP["seeds_of"]} if PREP.get("seeds_of") else {}),
                     bootstrap=config["dos"]["bootstrap"], **({"sizes": PREP["sizes"]} if PREP.get("sizes") else {}))


def prep_files(kind):
    return study_files(PREP_SETTINGS, kind, PREP_DIR) if PREP else []


# the gentleness ladder's figures read its fits, not the table (rules/gentle.smk)
PREP_FIGS = {"intensive": INTENSIVE_FIGURES, "gentle": ()}.get(PREP_STUDY, PREPARATION_FIGURES)


def preparation_targets():
    return [PREP_TABLE] + [f"{PREP_DIR}/figures/{f}.{e}" for f in PREP_FIGS for e in ("pdf", "png")]


# --- gentle (rules/gentle.smk) -----
def gentle_targets():
    """The gentleness ladder's own table beyond the preparation table: the fits per rung with
    their controls and the mobilization threshold (fricjam.studies.gentle)."""
    if PREP_STUDY != "gentle":
        return []
    return [f"{PREP_DIR}/gentle_fits.nc"] + [f"{PREP_DIR}/figures/{f}.{e}" for f in GENTLE_FIGURES for e in ("pdf", "png")]


# --- claims (rules/claims.smk) -----
def claims_inputs():
    """What the ledger reads beyond the default target, at the smallest p: the frictionless
    treatment's spectra and the lowest eigenvectors of every packing (fricjam.studies.ledger), and the
    packings and classes files whose slip matrices claim 10 doctors (fricjam.studies.counting)."""
    return dict(dataset=f"{OUT}/dataset.nc",
                frictionless=[point("modes", mu, P_MIN, s, "frictionless") for mu in MUS for s in SEEDS],
                vectors=[point("vectors", mu, P_MIN, s, "slip") for mu in MUS for s in SEEDS],
                doctored=[point(stage, mu, P_MIN, s) for stage in ("packings", "classes") for mu in MUS
                          for s in SEEDS])
