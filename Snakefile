# fricjam: frictional jamming in the generalized isostaticity picture (Henkes et al. 2010).
# Thin: configuration (numbers from --config coerced, then validated), stage rules, the
# default target. See README.md.
import sys
from pathlib import Path

import yaml
from snakemake.utils import min_version, validate

min_version("8.0")


configfile: "config.yaml"


sys.path.insert(0, str(Path(workflow.basedir) / "src"))
from fricjam.config import check_finite, check_keys, coerce_numbers, figure_choices, resolve_preset  # noqa: E402
from fricjam.params import PROTOCOL_DEFAULTS, PROTOCOL_PRESETS  # noqa: E402
from fricjam.law import DEFAULT_LAW, get as get_law  # noqa: E402
from fricjam.store.paths import law_root, tree_root  # noqa: E402

SCHEMA = Path(workflow.basedir) / "schemas" / "config.schema.yaml"
_SCHEMA = yaml.safe_load(SCHEMA.read_text())
check_keys(config, _SCHEMA)  # an unknown key named in one line, not the schema printed whole
config.update(coerce_numbers(config, _SCHEMA))
check_finite(config)  # YAML .nan / .inf pass the schema's bounds: refused here, naming the key
PRESET = (config.get("protocol") or {}).get("preset")
config.update(resolve_preset(config, PROTOCOL_PRESETS))
# The per-packing tree of this run's protocol: results/ for the default, its own folder for
# another (fricjam.store.paths.tree_root), so two protocols at one N never share a packing file.
# The contact law (config contact.law; absent: the default, Hertz-Mindlin): another law's
# files, the dataset and figures too, live under results/law-{law}/ (fricjam.store.paths.law_root).
LAW = (config.get("contact") or {}).get("law", DEFAULT_LAW)
# Each config's own tree (config results_root): results/ for the default config, its own folder
# for a config that sets one (tests/config.tiny.yaml: results/tiny), so no two configs whose files
# differ overwrite each other's dataset, figures or per-packing files.
RESULTS = str(config.get("results_root") or "results").rstrip("/")
OUT = law_root(LAW, RESULTS)
TREE = tree_root(config["protocol"], PROTOCOL_DEFAULTS, PROTOCOL_PRESETS, PRESET, LAW, RESULTS)
# The per-packing rules' logs and timings follow the tree (logs/pack/... for the default,
# logs/protocol-{preset}/pack/... for another), so one point's log under two protocols is two files.
RUN = "" if TREE == "results" else TREE.removeprefix("results/") + "/"
OUTRUN = "" if OUT == "results" else OUT.removeprefix("results/") + "/"  # the law's logs


validate(config, str(SCHEMA))


# Every rule runs one thread: keep BLAS from starting one per core in each of the parallel
# jobs (two dense eigvalsh jobs with 2 threads each on 2 cores take 1.9x as long).
shell.prefix("export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1; ")


include: "rules/common.smk"
include: "rules/resources.smk"
include: "rules/targets.smk"
include: "rules/pack.smk"
include: "rules/classify.smk"
include: "rules/dynmat.smk"
include: "rules/dos.smk"
include: "rules/dataset.smk"
include: "rules/figures.smk"
include: "rules/finite_size.smk"
include: "rules/approach.smk"
include: "rules/speed_error.smk"
include: "rules/preparation.smk"
include: "rules/gentle.smk"
include: "rules/claims.smk"


rule all:
    input:
        study_targets(),
    default_target: True


onsuccess:
    cancel_scheduler_timers()


onerror:
    cancel_scheduler_timers()
