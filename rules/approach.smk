# The approach to the generalized isostaticity line (config study: approach,
# configs/approach.yaml): dz against p for the grid's mu, with a power-law fit per mu. Needs
# the classification of every packing only (no spectra).
rule approach_table:
    input:
        all_classes(),
    output:
        f"{AP_DIR}/approach.nc",
    log:
        "logs/approach/table.log",
    benchmark:
        "logs/timings/approach/table.tsv"
    params:
        version=STAGES["approach"],
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    conda:
        "../envs/fricjam.yaml"
    shell:
        "python -m fricjam approach --classes {input} --out {output} 2> {log}"


rule fig_approach:
    input:
        f"{AP_DIR}/approach.nc",
    output:
        pdf=report(f"{AP_DIR}/figures/fig_approach.pdf", caption="../report/fig_approach.rst",
                   category="Approach to the line"),
        png=f"{AP_DIR}/figures/fig_approach.png",
    log:
        "logs/approach/figure.log",
    benchmark:
        "logs/timings/approach/figure.tsv"
    params:
        code=figure_hash("fig_approach"),
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    conda:
        "../envs/fricjam.yaml"
    shell:
        "python -m fricjam figure fig_approach --dataset {input} --out {output.pdf} {output.png} 2> {log}"
