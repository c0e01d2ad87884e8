# The gentleness ladder (config study: gentle, configs/gentle.yaml; issue #50): a preparation
# study whose protocols are rungs of gentleness down to the smallest p (rules/preparation.smk
# packs, classifies and tables them into results/gentle/gentle.nc), then the fits per rung with
# their controls and the mobilization threshold (fricjam.studies.gentle) and their figures.
rule gentle_fits:
    input:
        table=PREP_TABLE,
        classes=prep_files("classes"),
    output:
        f"{PREP_DIR}/gentle_fits.nc",
    log:
        f"logs/{PREP_STUDY}/fits.log",
    benchmark:
        f"logs/timings/{PREP_STUDY}/fits.tsv"
    params:
        settings=json.dumps(PREP_SETTINGS),
        root=lambda wc, output: os.path.dirname(output[0]),  # results/gentle
        version=STAGES["gentle"],
        n_boot=config["dos"]["bootstrap"],  # the study's bootstrap resamples (200 by default)
    threads: 1
    resources:
        mem_mb=2000,
        runtime=30,
    conda:
        "../envs/fricjam.yaml"
    shell:
        "python -m fricjam gentle --table {input.table} --settings '{params.settings}' "
        "--root {params.root} --n-boot {params.n_boot} --out {output} 2> {log}"


rule gentle_figure:
    input:
        f"{PREP_DIR}/gentle_fits.nc",
    output:
        pdf=f"{PREP_DIR}/figures/{{gfig}}.pdf",
        png=f"{PREP_DIR}/figures/{{gfig}}.png",
    log:
        f"logs/{PREP_STUDY}/{{gfig}}.log",
    benchmark:
        f"logs/timings/{PREP_STUDY}/{{gfig}}.tsv"
    wildcard_constraints:
        gfig="|".join(GENTLE_FIGURES),
    params:
        code=lambda wc: figure_hash(wc.gfig, "studies/gentle.py"),
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    conda:
        "../envs/fricjam.yaml"
    shell:
        "python -m fricjam gentle-figure {wildcards.gfig} --fits {input} --out {output.pdf} {output.png} 2> {log}"


rule gentle:
    input:
        preparation_targets() + gentle_targets() if STUDY == "gentle" else [],
