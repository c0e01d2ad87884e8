# fricjam: frictional jamming in the generalized isostaticity picture (Henkes et al. 2010).
# Thin: configuration, validation, stage rules, the default target. See README.md.
from snakemake.utils import min_version, validate

min_version("8.0")


configfile: "config.yaml"


validate(config, "schemas/config.schema.yaml")


include: "rules/common.smk"
include: "rules/pack.smk"
include: "rules/classify.smk"
include: "rules/dynmat.smk"
include: "rules/dos.smk"
include: "rules/dataset.smk"
include: "rules/figures.smk"


rule all:
    input:
        "results/dataset.nc",
        all_figures(),
    default_target: True
